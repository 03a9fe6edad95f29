// The pieces every generated power shader is printed from (shader_gen.cpp, design_shader.cpp):
// commented lines, co-issued slots, def rows, and the printer that lays them out.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "profile/profile.h"

namespace ps1x::power {

struct Line {
  std::string code;
  std::string comment;
};

// One arithmetic slot: an rgb (or full) instruction, an alpha one, or a co-issued pair.
struct Slot {
  std::optional<Line> vec;
  std::optional<Line> alpha;
};

struct Def {
  int reg;
  std::array<double, 4> v;
  std::string comment;
};

// Pairs vector work with an independent alpha chain, slot by slot.
std::vector<Slot> Pair(const std::vector<Line>& vec, const std::vector<Line>& alpha);
// Appends each line as a slot of its own.
void Alone(std::vector<Slot>* slots, const std::vector<Line>& lines);

std::string ShiftSuffix(int shift);  // "", "_x2", "_x4", "_x8", "_d2"
std::string Num(double v);           // a def value, 9 significant digits

// A def value that the profile quantizes to exactly `count` (the printed decimal is re-read as
// a float and rounded with the profile's rule, docs/hardware.md 2.1).
double DefValueForCount(int64_t count, const Profile& p);

// "; header" lines, then ps.1.V, the defs, the texture lines and the slots, comments aligned.
std::string PrintShader(const std::vector<std::string>& header, int version,
                        const std::vector<Def>& defs, const std::vector<Line>& tex_lines,
                        const std::vector<Slot>& slots);

}  // namespace ps1x::power
