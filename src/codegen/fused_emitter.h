// The fused engine's program (issue 4): the whole shader as one GLSL program, each stage the
// same statements as the per-stage programs (codegen/instruction_emitter.h,
// codegen/texture_emitter.h) on registers held in locals, so fused and multipass give
// bit-identical results.
#pragma once

#include <string>
#include <vector>

#include "asm/program.h"
#include "codegen/stage_emitter.h"
#include "profile/profile.h"
#include "validate/plan.h"

namespace ps1x::codegen {

// gl_FragData of the fused program.
inline constexpr int kFusedR0 = 0;         // final r0 (counts; reals under `float`)
inline constexpr int kFusedSaturated = 1;  // per channel: how many stages saturated it here
inline constexpr int kFusedClipped = 2;    // per channel: how many stages clipped it here
inline constexpr int kFusedState = 3;      // (killed, depth, has depth, 0)
inline constexpr int kFusedOutputs = 4;
// `float` profile only: a vec4 uniform the engine sets to (1, 1, 1, 1).
inline constexpr char kFusedOneUniform[] = "ps_one";

struct FusedShader {
  std::string fragment;  // complete text, FragmentPrelude(profile) included
  // What to bind, as for a stage (stage_emitter.h StageInterface): input register textures
  // (v#: registers no live stage writes; unwritten r#/t# read as 0 without a texture), constants,
  // bem matrices, TC planes, images and texbem state. io.outputs is empty: the outputs are the
  // kFused* above. io.state_output is kFusedState when a stage reads the state texture (never:
  // the state starts at 0 in the program), so it stays -1.
  StageInterface io;
};

// Expects a validated program and its plan; runs the live stages in order, the ps.1.4 phase
// included. Summing kFusedSaturated / kFusedClipped over the covered pixels gives the run's
// totals exactly; the per-stage split is multipass's job. false and a reason when an
// instruction cannot be emitted.
bool EmitFused(const Program& program, const Plan& plan, const Profile& profile, FusedShader* out,
               std::string* why, const SamplerKeys* keys = nullptr);

}  // namespace ps1x::codegen
