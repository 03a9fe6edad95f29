// docs/arithmetic.md step 4: the operation, exact, on modified half-steps h (modifiers.glsl),
// giving a numerator over Q = 4D^2 as a ps_wide (int.glsl). Operations whose natural
// denominator is 2D (mov, add, sub, cnd, cmp) are lifted onto 4D^2 by ps_wide_from_half.
// docs/hardware.md 4 (the table of operations).

ps_wide ps_op_mov(ivec4 h0) {
  return ps_wide_from_half(h0);
}

ps_wide ps_op_add(ivec4 h0, ivec4 h1) {
  return ps_wide_from_half(h0 + h1);
}

ps_wide ps_op_sub(ivec4 h0, ivec4 h1) {
  return ps_wide_from_half(h0 - h1);
}

// s0 s1: N = h0 h1.
ps_wide ps_op_mul(ivec4 h0, ivec4 h1) {
  return ps_wide_mul(h0, h1);
}

// s0 s1 + s2: N = h0 h1 + 2D h2.
ps_wide ps_op_mad(ivec4 h0, ivec4 h1, ivec4 h2) {
  return ps_wide_add(ps_wide_mul(h0, h1), ps_wide_from_half(h2));
}

// s0 s1 + (1 - s0) s2: N = h0 h1 + (2D - h0) h2.
ps_wide ps_op_lrp(ivec4 h0, ivec4 h1, ivec4 h2) {
  return ps_wide_add(ps_wide_mul(h0, h1), ps_wide_mul(ps_W - h0, h2));
}

// The scalar goes to every component; the write mask picks the ones stored.
ps_wide ps_op_dp3(ivec4 h0, ivec4 h1) {
  return ps_wide_sum3(ps_wide_mul(h0, h1));
}

ps_wide ps_op_dp4(ivec4 h0, ivec4 h1) {
  return ps_wide_sum4(ps_wide_mul(h0, h1));
}

// s0 > 0.5 is h0 > D, per component (ps.1.4). For ps.1.1-1.3 the generator passes r0.a
// replicated (h0 = source of r0.aaaa), which tests the alpha for every component.
ps_wide ps_op_cnd(ivec4 h0, ivec4 h1, ivec4 h2) {
  return ps_wide_from_half(ps_select(greaterThan(h0, ivec4(PS_D)), h1, h2));
}

// s0 >= 0, per component.
ps_wide ps_op_cmp(ivec4 h0, ivec4 h1, ivec4 h2) {
  return ps_wide_from_half(ps_select(greaterThanEqual(h0, ivec4(0)), h1, h2));
}

// bem (ps.1.4, mask .rg): d.r = s0.r + M00 s1.r + M10 s1.g, d.g = s0.g + M01 s1.r + M11 s1.g.
// m = (m00, m01, m10, m11): the matrix entries as grid counts (quantized like constants, not
// clamped). With M = m / D and s1 = h1 / 2D, M s1 = 2 m h1 / 4D^2, so
// N = 2D h0 + 2 (m00 h1r + m10 h1g) over 4D^2 (the factor 2 turns counts into half-steps).
// Components b and a carry 2D h0 and are masked off by the generator.
ps_wide ps_op_bem(ivec4 h0, ivec4 h1, ivec4 m) {
  ps_wide rows = ps_wide_add(ps_wide_mul(h1.rrrr, 2 * ivec4(m.x, m.y, 0, 0)),
                             ps_wide_mul(h1.gggg, 2 * ivec4(m.z, m.w, 0, 0)));
  return ps_wide_add(ps_wide_from_half(h0), rows);
}

// The same operations on one 32-bit int per component: N itself, not split into limbs. The
// emitter calls these (ps_nop_*) only where its bound on |N| and on the rounding numerator
// stays below 2^31 for every value the profile's registers can hold
// (codegen/instruction_emitter.cpp NarrowBound); elsewhere the ps_wide forms above.
// bem has no narrow form: its matrix is not clamped, so |N| has no bound.
ivec4 ps_nop_mov(ivec4 h0) {
  return h0 * ps_W;
}
ivec4 ps_nop_add(ivec4 h0, ivec4 h1) {
  return (h0 + h1) * ps_W;
}
ivec4 ps_nop_sub(ivec4 h0, ivec4 h1) {
  return (h0 - h1) * ps_W;
}
ivec4 ps_nop_mul(ivec4 h0, ivec4 h1) {
  return h0 * h1;
}
ivec4 ps_nop_mad(ivec4 h0, ivec4 h1, ivec4 h2) {
  return h0 * h1 + h2 * ps_W;
}
ivec4 ps_nop_lrp(ivec4 h0, ivec4 h1, ivec4 h2) {
  return h0 * h1 + (ps_W - h0) * h2;
}
ivec4 ps_nop_dp3(ivec4 h0, ivec4 h1) {
  ivec4 p = h0 * h1;
  return ivec4(p.x + p.y + p.z);
}
ivec4 ps_nop_dp4(ivec4 h0, ivec4 h1) {
  ivec4 p = h0 * h1;
  return ivec4(p.x + p.y + p.z + p.w);
}
ivec4 ps_nop_cnd(ivec4 h0, ivec4 h1, ivec4 h2) {
  return ps_select(greaterThan(h0, ivec4(PS_D)), h1, h2) * ps_W;
}
ivec4 ps_nop_cmp(ivec4 h0, ivec4 h1, ivec4 h2) {
  return ps_select(greaterThanEqual(h0, ivec4(0)), h1, h2) * ps_W;
}
