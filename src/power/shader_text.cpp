#include "power/shader_text.h"

#include <fmt/format.h>

#include <cmath>

#include "power/chain_eval.h"

namespace ps1x::power {

std::vector<Slot> Pair(const std::vector<Line>& vec, const std::vector<Line>& alpha) {
  std::vector<Slot> slots;
  for (size_t i = 0; i < std::max(vec.size(), alpha.size()); ++i) {
    Slot s;
    if (i < vec.size()) s.vec = vec[i];
    if (i < alpha.size()) s.alpha = alpha[i];
    slots.push_back(s);
  }
  return slots;
}

void Alone(std::vector<Slot>* slots, const std::vector<Line>& lines) {
  for (const auto& l : lines) slots->push_back({l, std::nullopt});
}

std::string ShiftSuffix(int shift) {
  if (shift < 0) return fmt::format("_d{}", 1 << -shift);
  return shift == 0 ? "" : fmt::format("_x{}", 1 << shift);
}

std::string Num(double v) {
  return fmt::format("{:.9g}", v);
}

double DefValueForCount(int64_t count, const Profile& p) {
  double v = static_cast<double>(count) / p.grid_denominator;
  for (int i = 0; i < 64; ++i) {
    double printed = std::stod(fmt::format("{:.9g}", v));
    double got = ConstantValue(printed, p);
    if (got == static_cast<double>(count)) return printed;
    v = std::nextafter(static_cast<float>(v), got < static_cast<double>(count) ? 2.0f : -2.0f);
  }
  return static_cast<double>(count) / p.grid_denominator;
}

std::string PrintShader(const std::vector<std::string>& header, int version,
                        const std::vector<Def>& defs, const std::vector<Line>& tex_lines,
                        const std::vector<Slot>& slots) {
  std::string t;
  for (const auto& h : header) t += "; " + h + "\n";
  t += fmt::format("ps.1.{}\n", version % 10);
  for (const auto& d : defs)
    t += fmt::format("{:<44}; {}\n",
                     fmt::format("def c{}, {}, {}, {}, {}", d.reg, Num(d.v[0]), Num(d.v[1]),
                                 Num(d.v[2]), Num(d.v[3])),
                     d.comment);
  for (const auto& l : tex_lines) t += fmt::format("{:<44}; {}\n", l.code, l.comment);
  for (const auto& s : slots) {
    if (s.vec) t += fmt::format("{:<44}; {}\n", s.vec->code, s.vec->comment);
    if (s.alpha)
      t += fmt::format("{:<44}; {}\n", (s.vec ? "+ " : "") + s.alpha->code, s.alpha->comment);
  }
  return t;
}

}  // namespace ps1x::power
