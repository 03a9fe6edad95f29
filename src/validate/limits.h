// Per-version limits of ps.1.1-1.4 as one table (CONTRIBUTING.md style rule 3), one row per
// version, straight from docs/hardware.md section 1 ("Quick limits per version") and section 3
// (counting).
#pragma once

#include <cstdint>

#include "asm/program.h"

namespace ps1x::validate {

struct VersionLimits {
  int version;        // 11 .. 14
  int temps;          // r#: r0..r(temps-1)
  int textures;       // t#
  int constants;      // c#
  int colors;         // v#
  int arith_slots;    // per phase in 1.4
  int texture_slots;  // per phase in 1.4
  int phases;         // 2 in 1.4 (phase marker allowed), else 1
  // Read ports: distinct registers of one type per instruction (section 1).
  int ports_temp;
  int ports_texture;
  int ports_const;
  int ports_color;
  int pair_ports;          // distinct registers of one type over a co-issued pair (D81-REG)
  int min_shift;           // most negative instruction shift (_d2 = -1, _d8 = -3)
  int max_shift;           // _x4 = 2, _x8 = 3
  bool source_x2;          // source _x2 modifier (1.4 only)
  bool any_selector;       // .r .g .b .a replicates (1.4); else only .a and .b (with an .a write)
  bool any_mask;           // any ordered subset of rgba (1.4); else .rgba/.rgb/.a
  int cmp_cost;            // arithmetic slots of cmp (2 in 1.2/1.3, section 3)
  int dp4_cost;            // arithmetic slots of dp4
  int max_cmp;             // per shader, 0 = unlimited
  int max_dp4;             // per shader, 0 = unlimited
  bool cnd_any_condition;  // 1.4: per-component condition from any src0; else r0.a only
};

// clang-format off
inline constexpr VersionLimits kVersionLimits[] = {
    // ver r  t  c  v  ar tx ph  pR pT pC pV pair  shifts   sx2    anysel anymask cmp dp4 maxc maxd cnd
    {11, 2, 4, 8, 2, 8, 4, 1, 2, 2, 2, 2, 3, -1, 2, false, false, false, 1, 1, 0, 0, false},
    {12, 2, 4, 8, 2, 8, 4, 1, 2, 3, 2, 2, 3, -1, 2, false, false, false, 2, 2, 3, 4, false},
    {13, 2, 4, 8, 2, 8, 4, 1, 2, 3, 2, 2, 3, -1, 2, false, false, false, 2, 2, 3, 4, false},
    {14, 6, 6, 8, 2, 8, 6, 2, 3, 1, 2, 2, 3, -3, 3, true, true, true, 1, 1, 0, 0, true},
};
// clang-format on

// nullptr for a version outside 1.1-1.4.
const VersionLimits* LimitsFor(int version);

// Number of registers of a file in a version (r#, t#, c#, v#).
int RegisterCount(const VersionLimits& l, RegFile file);
// Read ports of a file per instruction.
int ReadPorts(const VersionLimits& l, RegFile file);

}  // namespace ps1x::validate
