// The IR: a parsed ps.1.x shader. Parse -> Program -> validate -> plan -> emit/run.
// Every token that a diagnostic may point at keeps its line:col.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "asm/opcode.h"
#include "common/diagnostic.h"

namespace ps1x {

// 11, 12, 13, 14 for ps.1.1 .. ps.1.4.
struct Version {
  int major = 1;
  int minor = 1;
  int Number() const { return 10 * major + minor; }
  friend bool operator==(const Version& a, const Version& b) {
    return a.major == b.major && a.minor == b.minor;
  }
};

enum class RegFile {
  kTemp,     // r#
  kTexture,  // t#
  kConst,    // c#
  kColor,    // v#
};

struct Register {
  RegFile file = RegFile::kTemp;
  int index = 0;
  friend bool operator==(const Register& a, const Register& b) {
    return a.file == b.file && a.index == b.index;
  }
  friend bool operator!=(const Register& a, const Register& b) { return !(a == b); }
};

// Write-mask bits; kMaskAll is the default (.rgba).
enum : uint8_t { kMaskR = 1, kMaskG = 2, kMaskB = 4, kMaskA = 8, kMaskRgb = 7, kMaskAll = 15 };

// Replicate selector on a source (section 6.4): none = full .rgba.
enum class Selector { kNone, kR, kG, kB, kA };

// ps.1.4 texld/texcrd source coordinate selection (section 5.2).
enum class TexSwizzle { kNone, kXyz, kXyw };

// Source modifiers (section 6.3) as bits; the spec order of application is
// invert -> bias -> x2 (bx2 = bias then x2) -> negate. kDz/kDw are the 1.4 projective divides
// (spelled _dz/_db and _dw/_da).
enum : uint8_t {
  kModNegate = 1,
  kModInvert = 2,
  kModBias = 4,
  kModBx2 = 8,
  kModX2 = 16,
  kModDz = 32,
  kModDw = 64,
};

struct Source {
  Register reg;
  uint8_t mods = 0;
  Selector selector = Selector::kNone;
  TexSwizzle swizzle = TexSwizzle::kNone;
  SourceLoc loc;  // of the register token (after any leading '-' or '1-')
  SourceLoc
      modifier_loc;  // of the first modifier token ('-', '1-' or the first '_suffix'); 0 if none
  SourceLoc selector_loc;  // of the '.' selector; 0 if none
};

struct Dest {
  Register reg;
  uint8_t mask = kMaskAll;
  bool mask_written = false;  // the text spelled a mask (".rgba" counts as written)
  SourceLoc loc;
  SourceLoc mask_loc;
};

struct Instruction {
  Opcode op = Opcode::kNop;
  bool coissue = false;   // line starts with '+': second half of a co-issued pair
  int shift = 0;          // result scale as a power of two: _x2 = 1, _x4 = 2, _x8 = 3, _d2 = -1 ...
  bool saturate = false;  // _sat
  std::optional<Dest> dst;  // the written (or, for texkill, tested) register
  std::vector<Source> srcs;
  std::array<float, 4> def_values{};  // def only, exactly as written (clamping is the validator's)
  std::array<SourceLoc, 4> def_locs{};
  SourceLoc loc;           // of the mnemonic (or of the '+')
  SourceLoc modifier_loc;  // of the first instruction modifier, 0 if none
  std::string text;        // the source line as written, trimmed, for comments in emitted GLSL
};

struct Program {
  std::string file;  // as given by the user, for diagnostics
  Version version;
  SourceLoc version_loc;
  std::vector<Instruction> instructions;  // in source order, def and phase included
};

// The index of ps.1.4's `phase` marker in `instructions`, or instructions.size() when there is
// none (docs/hardware.md 2.5).
size_t PhaseBoundary(const Program& p);

// Whether the instruction writes its destination register (what a stage image shows): the
// opcode table's effect column, for an instruction that has a destination.
bool WritesRegister(const Instruction& ins);
// The channels it writes: its mask for arithmetic and ps.1.4; all four for ps.1.1-1.3 texture
// instructions, which have no write masks (docs/hardware.md 5.1). 0 when it writes none.
uint8_t WrittenMask(const Instruction& ins, int version);

// IR equality ignoring locations and source text (for round-trip tests).
bool SameIr(const Program& a, const Program& b);

}  // namespace ps1x
