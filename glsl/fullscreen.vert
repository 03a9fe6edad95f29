#version 120
// The full-screen quad of every pass (src/gl/pass.h): two triangles covering clip space.
// Fragments address their texels through gl_FragCoord (fetch.glsl), so nothing is interpolated
// and no varying can round differently between passes.
attribute vec2 ps_position;

void main() {
  gl_Position = vec4(ps_position, 0.0, 1.0);
}
