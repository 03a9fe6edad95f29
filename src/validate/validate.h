// Program -> diagnostics + staging report (docs/design.md data flow "validate(version, profile)").
// Every rule of docs/hardware.md section 12 has its own code (validate/codes.h); one check per
// concern lives in its own check_*.cpp (SPIRV-Tools style).
#pragma once

#include <array>
#include <optional>
#include <vector>

#include "asm/program.h"
#include "common/diagnostic.h"
#include "profile/profile.h"
#include "validate/plan.h"

namespace ps1x {

struct SlotCount {
  int used = 0;
  int limit = 0;
};

struct PhaseSlots {
  int phase = 2;  // 1 or 2 (a shader without `phase` is all phase 2, docs/hardware.md 2.5)
  SlotCount arith;
  SlotCount texture;
};

struct ConstantReport {
  int index = 0;
  bool defined = false;            // a def sets it; otherwise the application does
  std::array<float, 4> value{};    // the def's values as written (last def wins)
  std::array<float, 4> clamped{};  // after the [-1,1] clamp (section 2.1)
  bool was_clamped = false;
  // Grid counts under the profile: Round(clamped * D) with its rounding; empty for `float`.
  std::optional<std::array<long long, 4>> counts;
  SourceLoc def_loc;
};

struct StagingReport {
  int version = 11;
  std::string profile;
  SlotCount arith;  // whole shader (1.4: limits are per phase, summed here)
  SlotCount texture;
  std::vector<PhaseSlots> phases;  // 1.4: one row per phase present; 1.1-1.3: one row
  int coissued_pairs = 0;
  int cmp_count = 0;
  int dp4_count = 0;
  std::vector<RegisterUse> registers_read;  // merged per register, in r, t, c, v order
  std::vector<RegisterUse> registers_written;
  std::vector<ConstantReport> constants;  // every c# read (or defined), by index
  std::optional<Plan> plan;               // set when the shader is valid
};

struct ValidationResult {
  Diagnostics diagnostics;  // codes V0xx
  StagingReport report;
  bool valid() const { return !HasErrors(diagnostics); }
};

// `profile` null: DefaultProfileFor(version). A profile that does not run the shader's version
// is diagnostic V001.
ValidationResult Validate(const Program& program, const Profile* profile);

// Grid count of a real value under a profile (docs/arithmetic.md "Inputs"), exact in double.
long long QuantizeToGrid(double value, const Profile& profile);

}  // namespace ps1x
