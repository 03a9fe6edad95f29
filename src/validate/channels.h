// Which registers and channels one instruction reads and writes (shared by the validator's
// data-flow checks and by MakePlan, so both agree). Channels are kMaskR.. bits.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "asm/program.h"

namespace ps1x::validate {

struct Operand {
  Register reg;
  uint8_t channels = 0;
  SourceLoc loc;
  int src_index = -1;  // index into Instruction::srcs; -1 when the register is the dst (texkill)
};

// Channels of source `i` that the operation consumes, after the replicate selector
// (docs/hardware.md 4, 5, 6.4): per-component ops read the written channels, dp3 rgb, dp4 rgba.
uint8_t SourceChannels(const Instruction& ins, size_t i, int version);

// Registers the instruction reads, one entry per source operand (plus texkill's and texdepth's
// tested register). 1.1-1.3 texture instructions read their own coordinate set TC(m), which is
// an input, not a register read, so it is not listed.
std::vector<Operand> RegisterReads(const Instruction& ins, int version);

// The register and channels written, if any. texkill, texdepth and texm3x2depth write no
// register (their effects are the pixel kill and depth).
std::optional<Operand> RegisterWrite(const Instruction& ins, int version);

// docs/hardware.md 11.1: the co-issued rgb cnd of ps.1.1-1.3 returns src1 whatever its
// condition (Wine's behaviour; docs/arithmetic.md "Values the spec leaves undefined"), so it
// consumes nothing of src0. The one statement of the rule: the reference, the emitters and the
// plan ask here.
bool CndReturnsSrc1(const Instruction& ins, int version);

// A texkill, texdepth or texm3x2depth: effects outside the registers, so always live.
bool HasSideEffect(Opcode op);

// Number of channels (bits set) in a mask.
int ChannelCount(uint8_t mask);

}  // namespace ps1x::validate
