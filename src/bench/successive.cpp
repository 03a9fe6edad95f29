#include "bench/successive.h"

#include <fmt/format.h>

#include <algorithm>

namespace ps1x::bench {

std::vector<int> DecomposeExponent(int n) {
  std::vector<int> out;
  for (int bit = 0; bit < 31 && n >= 1 && (1 << bit) <= n; ++bit)
    if (n & (1 << bit)) out.push_back(1 << bit);
  return out;
}

SuccessiveCount CountSuccessive(int n) {
  SuccessiveCount c;
  auto parts = DecomposeExponent(n);
  if (parts.empty()) return c;
  for (int p = parts.back(); p > 1; p >>= 1) ++c.squarings;
  c.products = static_cast<int>(parts.size()) - 1;
  return c;
}

namespace {
// A value held in a register: which register and which power of x it is.
struct Held {
  std::string reg;
  int power = 0;
};
}  // namespace

std::optional<SuccessiveShader> GenerateSuccessive(int n, int version) {
  if (n < 1 || (version != 11 && version != 14)) return std::nullopt;
  SuccessiveShader s;
  s.version = version;
  const bool v14 = version == 14;
  // Temporaries in order of preference; ps.1.1 has r0 and r1 (docs/hardware.md 1).
  const std::vector<std::string> temps =
      v14 ? std::vector<std::string>{"r1", "r0", "r2"} : std::vector<std::string>{"r1", "r0"};
  std::vector<std::string> lines;
  lines.push_back(v14 ? "texld r0, t0" : "tex t0");
  Held p{v14 ? "r0" : "t0", 1};  // x^(2^i)
  std::optional<Held> acc;       // product of the powers taken so far
  const int top = DecomposeExponent(n).back();
  const SuccessiveCount count = CountSuccessive(n);
  int emitted = 0;
  // The last instruction writes r0; any other avoids the registers still to be read.
  auto pick = [&](const std::optional<Held>& keep) {
    if (emitted + 1 == count.slots()) return std::string("r0");
    for (const auto& t : temps)
      if (!keep || keep->reg != t) return t;
    return temps.front();
  };
  for (int power = 1; power <= top; power *= 2) {
    if (n & power) {
      if (!acc) {
        acc = p;
      } else {
        std::string dst = pick(power < top ? std::optional<Held>(p) : std::nullopt);
        lines.push_back(fmt::format("mul {}, {}, {}", dst, acc->reg, p.reg));
        s.steps.push_back(fmt::format("x^{} = x^{} x^{}", acc->power + power, acc->power, p.power));
        acc = Held{dst, acc->power + power};
        ++emitted;
      }
    }
    if (power < top) {
      // The accumulator is read later (it may still be x^(2^i) itself): never overwrite it.
      std::string dst = pick(acc);
      lines.push_back(fmt::format("mul {}, {}, {}", dst, p.reg, p.reg));
      s.steps.push_back(fmt::format("x^{} = x^{} x^{}", 2 * p.power, p.power, p.power));
      p = Held{dst, 2 * p.power};
      ++emitted;
    }
  }
  if (count.slots() == 0) {  // n = 1
    lines.push_back(fmt::format("mov r0, {}", p.reg));
    s.steps.push_back("x^1 = x^1");
    emitted = 1;
  }
  s.arithmetic_slots = emitted;
  s.fits = emitted <= 8;
  s.text = fmt::format(
      "; successive multiplications: x^{} = {}\nps.1.{}\n", n,
      [&] {
        std::string t;
        for (int part : DecomposeExponent(n))
          t += (t.empty() ? "" : " ") + fmt::format("x^{}", part);
        return t;
      }(),
      version % 10);
  for (const auto& l : lines) s.text += l + "\n";
  return s;
}

}  // namespace ps1x::bench
