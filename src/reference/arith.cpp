#include "reference/arith.h"

namespace ps1x::ref {

namespace {
// The few value-type specific pieces; everything else is written once below.
Exact One(Exact) {
  return {1, 1};
}
float One(float) {
  return 1.0f;
}
// cnd: "s0 > 0.5" (D3D and ATI CND, docs/hardware.md 7 "cnd threshold"): 2n > q, exactly.
bool GreaterThanHalf(Exact v) {
  return 2 * v.n > v.q;
}
bool GreaterThanHalf(float v) {
  return v > 0.5f;
}
// cmp: "s0 >= 0" (ATI CND0 since rev 1.3).
bool NonNegative(Exact v) {
  return v.n >= 0;
}
bool NonNegative(float v) {
  return v >= 0.0f;
}

// The arithmetic steps. Exact values are exact; a float step is one rounded 32-bit operation
// whose denormal result is flushed to a zero of its sign (FlushDenormal, docs/arithmetic.md
// "Float profile"), so a * b + c is two steps, never a fused multiply-add.
Exact Add(Exact a, Exact b) {
  return a + b;
}
Exact Sub(Exact a, Exact b) {
  return a - b;
}
Exact Mul(Exact a, Exact b) {
  return a * b;
}
float Add(float a, float b) {
  return FlushDenormal(a + b);
}
float Sub(float a, float b) {
  return FlushDenormal(a - b);
}
float Mul(float a, float b) {
  return FlushDenormal(a * b);
}

template <class V>
std::array<V, 4> Splat(V v) {
  return {v, v, v, v};
}

template <class V>
V Dot(const std::array<V, 4>& a, const std::array<V, 4>& b, int n) {
  V sum = Mul(a[0], b[0]);
  for (int c = 1; c < n; ++c) sum = Add(sum, Mul(a[c], b[c]));
  return sum;
}
}  // namespace

template <class V>
std::array<V, 4> EvalArith(Opcode op, const ArithArgs<V>& args) {
  const auto& s0 = args.src[0];
  const auto& s1 = args.src[1];
  const auto& s2 = args.src[2];
  std::array<V, 4> d{};
  switch (op) {
    case Opcode::kAdd:  // d = s0 + s1
      for (int c = 0; c < 4; ++c) d[c] = Add(s0[c], s1[c]);
      return d;
    case Opcode::kSub:  // d = s0 - s1
      for (int c = 0; c < 4; ++c) d[c] = Sub(s0[c], s1[c]);
      return d;
    case Opcode::kMul:  // d = s0 s1
      for (int c = 0; c < 4; ++c) d[c] = Mul(s0[c], s1[c]);
      return d;
    case Opcode::kMad:  // d = s0 s1 + s2
      for (int c = 0; c < 4; ++c) d[c] = Add(Mul(s0[c], s1[c]), s2[c]);
      return d;
    case Opcode::kLrp:  // d = s0 s1 + (1 - s0) s2, exactly as the docs write it (no clamp of s0)
      for (int c = 0; c < 4; ++c) d[c] = Add(Mul(s0[c], s1[c]), Mul(Sub(One(s0[c]), s0[c]), s2[c]));
      return d;
    case Opcode::kMov:  // d = s0
      return s0;
    case Opcode::kCnd:  // d.c = (s0.c > 0.5) ? s1.c : s2.c; 1.1-1.3 test r0.a (cnd_component 3)
      for (int c = 0; c < 4; ++c) {
        int tested = args.cnd_component < 0 ? c : args.cnd_component;
        d[c] = (args.cnd_always_src1 || GreaterThanHalf(s0[tested])) ? s1[c] : s2[c];
      }
      return d;
    case Opcode::kCmp:  // d.c = (s0.c >= 0) ? s1.c : s2.c
      for (int c = 0; c < 4; ++c) d[c] = NonNegative(s0[c]) ? s1[c] : s2[c];
      return d;
    case Opcode::kDp3:  // scalar s0.rgb . s1.rgb to every component
      return Splat(Dot(s0, s1, 3));
    case Opcode::kDp4:  // scalar s0 . s1 to every component
      return Splat(Dot(s0, s1, 4));
    case Opcode::kBem: {  // d.r = s0.r + M00 s1.r + M10 s1.g; d.g = s0.g + M01 s1.r + M11 s1.g
      const auto& m = args.bump;
      d[0] = Add(Add(s0[0], Mul(m[0], s1[0])), Mul(m[2], s1[1]));
      d[1] = Add(Add(s0[1], Mul(m[1], s1[0])), Mul(m[3], s1[1]));
      d[2] = s0[2];  // not written: bem's mask must be .rg
      d[3] = s0[3];
      return d;
    }
    // Not arithmetic: the interpreter never asks (texture ops run in sampling/interpreter).
    case Opcode::kNop:
    case Opcode::kDef:
    case Opcode::kPhase:
    case Opcode::kTex:
    case Opcode::kTexcoord:
    case Opcode::kTexkill:
    case Opcode::kTexbem:
    case Opcode::kTexbeml:
    case Opcode::kTexreg2ar:
    case Opcode::kTexreg2gb:
    case Opcode::kTexreg2rgb:
    case Opcode::kTexm3x2pad:
    case Opcode::kTexm3x2tex:
    case Opcode::kTexm3x2depth:
    case Opcode::kTexm3x3pad:
    case Opcode::kTexm3x3tex:
    case Opcode::kTexm3x3:
    case Opcode::kTexm3x3spec:
    case Opcode::kTexm3x3vspec:
    case Opcode::kTexdp3:
    case Opcode::kTexdp3tex:
    case Opcode::kTexld:
    case Opcode::kTexcrd:
    case Opcode::kTexdepth: return d;
  }
  return d;
}

template std::array<Exact, 4> EvalArith<Exact>(Opcode, const ArithArgs<Exact>&);
template std::array<float, 4> EvalArith<float>(Opcode, const ArithArgs<float>&);

}  // namespace ps1x::ref
