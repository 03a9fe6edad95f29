// The power chain as a profile computes it, for the quantization-aware search.
//
// TEMPORARY: this is a small, literal statement of docs/arithmetic.md for the few operations
// the chain uses (mad, mul; negate, invert; shift; round once; _sat; range clamp). It should be
// switched to the reference interpreter's core (src/reference/fixed_point.h) once that is
// implemented; chain_eval_test.cpp pins the values it must keep giving.
//
// Values are what a register holds: integer counts of grid steps 1/D (in a double, exact) under
// a quantized profile, 32-bit float reals under `float`.
#pragma once

#include <cstdint>

#include "power/chain.h"
#include "profile/profile.h"

namespace ps1x::power {

// An 8-bit unsigned texel k (0..255) as a register value: Round(k D / 255) exactly.
double TexelValue(int k, const Profile& profile);
// A def constant: clamped to [-1,1] (profile.clamp_constants), then Round(c D) in double.
double ConstantValue(double c, const Profile& profile);
// A register value as a real number.
double RealValue(double value, const Profile& profile);

// The integer steps the chain is made of, for other shapes of chain (design.h). Operands in
// half-steps h = 2k (docs/arithmetic.md step 3); a product-type result N in units of 1/(4 D^2)
// (step 4: h0 h1, or 2D h for a plain operand), finished by steps 5-8: shift, round once,
// _sat, range clamp. Quantized profiles only.
int64_t FinishProduct(int64_t n, int shift, bool sat, const Profile& profile);
// `1-x` on half-steps, with the NV unsigned-mapping clamp first (docs/hardware.md 6.3).
int64_t InvertHalfSteps(int64_t h, const Profile& profile);
// `_bias` (x - 1/2) on half-steps, with the NV unsigned-mapping clamp first.
int64_t BiasHalfSteps(int64_t h, const Profile& profile);

// Uniform form (one n for the whole shader), every operand a register value:
//   mad_s0_sat z, x, A', B'      z = sat(2^s0 (x A' + B'))
//   mul_si y, y, y               i = 1..L
double EvalUniformChain(double x, double a_prime, double b_prime, const ModifierChain& chain,
                        const Profile& profile);

// Per-pixel form (docs/technique.md section 4): A' from a texel, c = K^(-1/m) shared:
//   mad_s0_sat z, -A', 1-x, c    z = sat(2^s0 (c - A' (1 - x)))
//   mul_si y, y, y
double EvalPerPixelChain(double x, double a_prime, double c, const ModifierChain& chain,
                         const Profile& profile);

}  // namespace ps1x::power
