// docs/arithmetic.md steps 2-3: replicate selector, then source modifiers, exactly, in
// half-steps h = 2k (units of 1 / (2D)). docs/hardware.md 6.1 (selectors before modifiers;
// ATI order: complement, bias, x2, negate) and 6.3 (the modifiers and NVRC Table 4).
//
// Step 2, the replicate selector (docs/hardware.md 6.4), is a GLSL swizzle written by the code
// generator on the count it passes in (k.aaaa); it commutes with everything here.

// The unsigned input mappings of NV register combiners floor negative inputs at 0 before
// _bias, _bx2 and 1-x, and 1-x also caps at 1 (docs/hardware.md 6.3, NVRC Table 4).
ivec4 ps_nv_unsigned_mapping(ivec4 h, bool invert, bool bias, bool bx2) {
#if PS_NV_CLAMPS
  if (invert || bias || bx2) h = ps_imax(h, ivec4(0));
  if (invert) h = ps_imin(h, ivec4(ps_W));
#endif
  return h;
}

// k: the source register's counts after the selector. Returns the modified half-steps.
ivec4 ps_source(ivec4 k, bool invert, bool bias, bool bx2, bool x2, bool negate) {
  ivec4 h = ps_nv_unsigned_mapping(2 * k, invert, bias, bx2);
  if (invert) h = ps_W - h;         // 1-x: 1 = 2D half-steps
  if (bias) h = h - PS_D;           // x - 0.5
  if (bx2) h = 2 * (h - PS_D);      // 2 (x - 0.5)
  if (x2) h = 2 * h;                // 2x (ps.1.4)
  if (negate) h = -h;               // last (docs/hardware.md 6.1)
  return h;
}
