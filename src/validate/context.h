// State shared by the check_*.cpp files: the program, its version's limits, a per-instruction
// layout (phase, co-issue partner) and the diagnostics being collected. Internal to validate/.
#pragma once

#include <string>
#include <vector>

#include "asm/program.h"
#include "profile/profile.h"
#include "validate/codes.h"
#include "validate/limits.h"

namespace ps1x::validate {

struct Checker {
  const Program& program;
  const VersionLimits& limits;
  const Profile& profile;
  int version = 11;
  int phase_marker = -1;        // index of the first `phase` instruction, -1 if none
  std::vector<int> phase_of;    // per instruction: 1 before the marker, 2 after (or no marker)
  std::vector<int> pair_first;  // per instruction: index of the first half if this is a valid
                                // co-issued second half, else -1
  Diagnostics diagnostics;

  Checker(const Program& p, const VersionLimits& l, const Profile& prof);

  const Instruction& At(size_t i) const { return program.instructions[i]; }
  size_t size() const { return program.instructions.size(); }
  bool IsSecondHalf(size_t i) const { return pair_first[i] >= 0; }
  // The second half co-issued with instruction i, or -1.
  int Partner(size_t i) const;
  std::string VersionName() const;  // "ps.1.1"

  // Adds diagnostic `rule` (severity from the code table) at `loc`.
  void Report(Rule rule, SourceLoc loc, const std::string& message);
};

// "r0", "t3" (own copy so that messages need nothing from the printer).
std::string Name(const Register& r);
// ".rgb" style name of a mask ("" never: full mask is ".rgba").
std::string MaskName(uint8_t mask);
SourceLoc Or(SourceLoc preferred, SourceLoc fallback);

// One function per concern, in the order Validate runs them.
void CheckStructure(Checker& c);  // V002 V003 V009 V010 (check_structure.cpp)
void CheckRegisters(Checker& c);  // V004-V008
void CheckCoissue(Checker& c);    // V011-V014 (check_coissue.cpp)
void CheckSlots(Checker& c);      // V015-V018 (check_slots.cpp)
void CheckReadPorts(Checker& c);  // V019 V020 (check_read_ports.cpp)
void CheckDataflow(Checker& c);   // V021-V025 (check_dataflow.cpp)
void CheckMasks(Checker& c);      // V026-V029 (check_masks.cpp)
void CheckModifiers(Checker& c);  // V030-V036 (check_modifiers.cpp)
void CheckTexture(Checker& c);    // V037-V042 (check_texture.cpp)
void CheckOps(Checker& c);        // V043-V047 (check_ops.cpp)
void CheckPhase(Checker& c);      // V048-V056 (check_phase.cpp)
void CheckDefs(Checker& c);       // V057 (check_def.cpp)

}  // namespace ps1x::validate
