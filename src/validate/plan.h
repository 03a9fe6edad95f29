// Program -> stages (docs/design.md data flow "plan"). A stage is one texture instruction, one
// arithmetic instruction, or one co-issued pair (the `+` line joins the line before it).
// Only what the shader uses is modelled (docs/design.md decision 4): a stage none of whose results
// reach r0 (or a texkill/depth output) is marked dead and not run.
#pragma once

#include <cstdint>
#include <vector>

#include "asm/program.h"

namespace ps1x {

struct RegisterUse {
  Register reg;
  uint8_t channels = 0;  // kMaskR.. bits read or written
  friend bool operator==(const RegisterUse& a, const RegisterUse& b) {
    return a.reg == b.reg && a.channels == b.channels;
  }
};

struct Stage {
  int index = 0;                  // position among all stages, from 0
  std::vector<int> instructions;  // indices into Program::instructions (1, or 2 for a pair)
  bool texture = false;           // a texture-addressing stage
  int phase = 2;                  // ps.1.4: 1 before `phase`, 2 after; 1.1-1.3: always 2
  // texm3x2pad/texm3x3pad write their dot product to t(m) (all channels); the final matrix
  // row reads the pads' registers back, so liveness keeps the pads with it.
  std::vector<RegisterUse> reads;   // registers (and channels) read, merged per register
  std::vector<RegisterUse> writes;  // registers (and channels) written
  bool live = true;                 // false: nothing it writes is ever used
  // Live stages model only the channels used (docs/design.md decision 4): an arithmetic instruction
  // writes, counts and dumps only the channels of its destination that a later stage reads (or
  // r0's at the end); the half of a pair none of whose channels is read is dropped from
  // `instructions`, and `reads`/`writes` are those of what remains. One mask per entry of
  // `instructions`: the channels it writes (texture instructions keep all theirs).
  std::vector<uint8_t> masks;
};

struct Plan {
  std::vector<Stage> stages;        // def, nop and phase produce no stage
  std::vector<RegisterUse> inputs;  // t#/v#/c# the live stages read; for 1.1-1.3 a t# input
                                    // is the coordinate set TC(#) of a texture instruction
  std::vector<int> samplers;        // texture stages the live stages sample, ascending
  int live_stage_count() const;
};

// Expects a validated program (the validator's diagnostics were error-free).
Plan MakePlan(const Program& p);

// The program as the engines run it: every instruction of a live stage with its destination
// mask narrowed to Stage::masks. Texts and locations are unchanged.
Program LiveProgram(const Program& p, const Plan& plan);

}  // namespace ps1x
