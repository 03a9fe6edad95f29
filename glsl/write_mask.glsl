// docs/arithmetic.md step 9 (docs/hardware.md 6.5 and 6.6), shared by every profile.

// Step 9: the write mask. The register texture keeps its old value in unwritten components,
// selected rather than blended so that no arithmetic touches them (-0.0 and all).
// A co-issued pair is two calls on values both halves read before either wrote
// (docs/hardware.md 6.6); the generator orders that.
vec4 ps_write_mask(vec4 old_value, vec4 value, bvec4 mask) {
  vec4 r = old_value;
  for (int i = 0; i < 4; ++i) {
    if (mask[i]) r[i] = value[i];
  }
  return r;
}

vec4 ps_write_mask(vec4 old_value, ivec4 k, bvec4 mask) {
  return ps_write_mask(old_value, vec4(k), mask);
}
