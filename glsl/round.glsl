// docs/arithmetic.md steps 5-6: the instruction's shift, then one rounding to the grid.
// docs/hardware.md 6.2 (shift before _sat) and 7 ("multiply should round to nearest").
//
// The operation gave the real value N / Q with Q = 4D^2 = W^2 (ops.glsl); the count on the grid
// is D N / Q = N / (2W). With the shift,
//   up   = 1, 2, 4, 8 for none, _x2, _x4, _x8:  N' = N up
//   down = 1, 2, 4, 8 for none, _d2, _d4, _d8:  Q' = 2W down
//   nearest  = floor((2N' + Q') / (2Q'))  (ties toward +infinity)
//   truncate = floor(N' / Q')
// Both are exact floor divisions on the limbs of ps_wide (int.glsl): once 0 <= c < W,
// floor((W X + c) / (W m)) = floor(X / m) with X = a W + b, which stays below 2^30.
ivec4 ps_round(ps_wide n, int up, int down) {
  // Normalize first so that scaling the limbs by 2 up <= 16 cannot overflow.
  n = ps_wide_normalize(n);
#if PS_NEAREST
  // 2N' + Q' = W (2 up (a W + b) + 2 down) + 2 up c, divided by 2Q' = W (4 down).
  n = ps_wide_normalize(ps_wide(2 * up * n.a, 2 * up * n.b + 2 * down, 2 * up * n.c));
  return ps_floor_div_exact(n.a * ps_W + n.b, 4 * down);
#else
  // N' = W (up (a W + b)) + up c, divided by Q' = W (2 down).
  n = ps_wide_normalize(ps_wide(up * n.a, up * n.b, up * n.c));
  return ps_floor_div_exact(n.a * ps_W + n.b, 2 * down);
#endif
}

// ps_round's formula on a narrow N (ops.glsl ps_nop_*): one floor division.
ivec4 ps_nround(ivec4 n, int up, int down) {
#if PS_NEAREST
  return ps_floor_div(2 * up * n + 2 * down * ps_W, 4 * down * ps_W);
#else
  return ps_floor_div(up * n, 2 * down * ps_W);
#endif
}
