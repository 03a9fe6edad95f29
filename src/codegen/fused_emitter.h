// The fused engine's program (issue 4): the whole shader as one GLSL program, each stage the
// same statements as the per-stage programs (codegen/instruction_emitter.h) on registers held in
// locals, so fused and multipass give bit-identical results.
#pragma once

#include <string>
#include <vector>

#include "asm/program.h"
#include "profile/profile.h"
#include "validate/plan.h"

namespace ps1x::codegen {

struct FusedShader {
  std::string fragment;  // complete text, FragmentPrelude(profile) included
  // Input register textures (v#, and t# read as registers), sampler SamplerName(reg).
  std::vector<Register> textures;
  // Constants: uniform vec4 UniformName(c#) in counts (reals under `float`).
  std::vector<Register> constants;
  std::vector<int> bump_stages;  // bem matrices, uniform vec4 BumpUniformName(n)
  // gl_FragData[0] = final r0; gl_FragData[1] = per channel, 1 if any stage saturated it and
  // 2 if any stage clipped it (the per-stage counts are multipass's job).
};

// Expects a validated program and its plan; runs the live stages in order. false and a reason
// when the plan has a texture stage (not emitted yet).
bool EmitFusedArithmetic(const Program& program, const Plan& plan, const Profile& profile,
                         FusedShader* out, std::string* why);

}  // namespace ps1x::codegen
