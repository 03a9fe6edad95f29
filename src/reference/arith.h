// The arithmetic op table (docs/hardware.md section 4, docs/arithmetic.md step 4): one row per
// opcode, written once over a value type V that is either `Exact` (a quantized profile: exact
// integer rationals, the docs' N/Q) or `float` (the float profile). Sources arrive after the
// replicate selector and source modifiers; the caller applies shift, rounding, _sat, the range
// clamp and the write mask (fixed_point.h).
#pragma once

#include <array>

#include "asm/opcode.h"
#include "reference/fixed_point.h"

namespace ps1x::ref {

template <class V>
struct ArithArgs {
  std::array<std::array<V, 4>, 3> src{};  // s0, s1, s2 after selector and modifiers
  // bem only: the bump matrix of stage n (n = the destination register number), D3DTSS order
  // m00, m01, m10, m11 (docs/hardware.md 4, `bem`).
  std::array<V, 4> bump{};
  // cnd: the component of s0 tested for every result component, or -1 to test per component.
  // ps.1.1-1.3 test r0.a for all components (src0 must be r0.a); ps.1.4 is per component.
  int cnd_component = -1;
  // docs/hardware.md 11.1: a co-issued (`+`) ps.1.1-1.3 cnd writing rgb ignores its condition
  // and returns src1 on real drivers; Wine does the same. Set by the interpreter.
  bool cnd_always_src1 = false;
};

// The operation's result per component, before shift and rounding.
template <class V>
std::array<V, 4> EvalArith(Opcode op, const ArithArgs<V>& args);

extern template std::array<Exact, 4> EvalArith<Exact>(Opcode, const ArithArgs<Exact>&);
extern template std::array<float, 4> EvalArith<float>(Opcode, const ArithArgs<float>&);

}  // namespace ps1x::ref
