// Read ports (docs/hardware.md 1, D9-REG): distinct registers of one type per instruction, and
// at most 3 of one type over both halves of a co-issued pair (D81-REG).
#include <fmt/format.h>

#include "validate/context.h"

namespace ps1x::validate {

namespace {

constexpr const char* kFileName[] = {"r#", "t#", "c#", "v#"};

// Reports the first source that brings the number of distinct registers of its type above
// `limit(file)`. `prior` holds registers already read by the first half of a pair.
template <typename Limit>
void CountPorts(Checker& c, const Instruction& ins, std::vector<Register> seen, Rule rule,
                Limit limit, const char* what) {
  for (const Source& s : ins.srcs) {
    bool known = false;
    for (const Register& r : seen) known = known || r == s.reg;
    if (known) continue;
    seen.push_back(s.reg);
    int n = 0;
    std::string list;
    for (const Register& r : seen)
      if (r.file == s.reg.file) {
        ++n;
        list += (list.empty() ? "" : ", ") + Name(r);
      }
    int max = limit(s.reg.file);
    if (n == max + 1)
      c.Report(
          rule, s.loc,
          fmt::format("expected at most {} distinct {} {} in {}, found {} ({})", max,
                      kFileName[static_cast<int>(s.reg.file)], what, c.VersionName(), n, list));
  }
}

}  // namespace

void CheckReadPorts(Checker& c) {
  for (size_t i = 0; i < c.size(); ++i) {
    const Instruction& ins = c.At(i);
    CountPorts(
        c, ins, {}, Rule::kReadPorts, [&](RegFile f) { return ReadPorts(c.limits, f); },
        "per instruction");
    if (!c.IsSecondHalf(i)) continue;
    std::vector<Register> first;
    for (const Source& s : c.At(static_cast<size_t>(c.pair_first[i])).srcs) {
      bool known = false;
      for (const Register& r : first) known = known || r == s.reg;
      if (!known) first.push_back(s.reg);
    }
    CountPorts(
        c, ins, first, Rule::kPairReadPorts, [&](RegFile) { return c.limits.pair_ports; },
        "per co-issued pair");
  }
}

}  // namespace ps1x::validate
