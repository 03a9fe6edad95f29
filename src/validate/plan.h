// Program -> stages (design.md data flow "plan"). A stage is one texture instruction, one
// arithmetic instruction, or one co-issued pair (the `+` line joins the line before it).
// Only what the shader uses is modelled (design.md decision 4): a stage none of whose results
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

}  // namespace ps1x
