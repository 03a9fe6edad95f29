// The fused engine's program: the whole shader as one GLSL program, each stage the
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

// gl_FragData of the fused program: r0 always first; the others only where FusedShader says.
inline constexpr int kFusedR0 = 0;  // final r0 (counts; reals under `float`)
// `float` profile only: a vec4 uniform the engine sets to (1, 1, 1, 1).
inline constexpr char kFusedOneUniform[] = "ps_one";

struct FusedShader {
  std::string fragment;  // complete text, FragmentPrelude(profile) included
  // What to bind, as for a stage (stage_emitter.h StageInterface): input register textures
  // (v#: registers no live stage writes; unwritten r#/t# read as 0 without a texture), constants,
  // bem matrices, TC planes, images and texbem state. io.outputs is empty: the outputs are
  // kFusedR0 and the *_output below. io.state_output (a state texture read) stays -1: the
  // state starts at 0 in the program.
  StageInterface io;
  // Further gl_FragData, -1 when not written (docs/design.md decision 10): per channel, how many
  // stages saturated it here + 256 x how many clipped it (statistics only; a program has fewer
  // than 256 stages), and (killed, depth, has depth, 0) (when a live stage kills or writes
  // depth).
  int counts_output = -1;
  int state_output = -1;
  int outputs = 1;  // gl_FragData written
};

// Expects a validated program and its plan; runs the live stages in order, the ps.1.4 phase
// included. Summing counts_output over the covered pixels gives the run's
// totals exactly; the per-stage split is multipass's job. false and a reason when an
// instruction cannot be emitted. `statistics` false: r0 (and the kill/depth state) alone.
bool EmitFused(const Program& program, const Plan& plan, const Profile& profile, FusedShader* out,
               std::string* why, const SamplerKeys* keys = nullptr, bool statistics = true);

}  // namespace ps1x::codegen
