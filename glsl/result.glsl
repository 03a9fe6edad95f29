// docs/arithmetic.md steps 7-8: _sat, then the range clamp, with their counters.
// docs/hardware.md 6.2 (_sat after the shift) and 7 (register range).

// Step 7: _sat clamps the count to [0, D]. `saturated` is 1 where the clamp changed the value.
ivec4 ps_saturate(ivec4 k, bool sat, out ivec4 saturated) {
  ivec4 clamped = ps_imin(ps_imax(k, ivec4(0)), ivec4(PS_D));
  saturated = sat ? ivec4(notEqual(clamped, k)) : ivec4(0);
  return sat ? clamped : k;
}

// Step 8: clamp to [PS_RANGE_MIN, PS_RANGE_MAX]; `clipped` is 1 where the clamp changed it.
ivec4 ps_clamp_range(ivec4 k, out ivec4 clipped) {
  ivec4 clamped = ps_imin(ps_imax(k, ivec4(PS_RANGE_MIN)), ivec4(PS_RANGE_MAX));
  clipped = ivec4(notEqual(clamped, k));
  return clamped;
}
