// The hand-written GLSL of glsl/, embedded at build time (src/gl/embed_glsl.cmake) so that the
// binary is relocatable, and the prelude every generated fragment shader starts with.
#pragma once

#include <string>
#include <string_view>

#include "profile/profile.h"

namespace ps1x::gl {

// The text of glsl/<name> ("int.glsl", "fullscreen.vert"), or empty when there is none.
std::string_view GlslFile(std::string_view name);

// "#define PS_D 4096" and the rest of the profile constants the helpers read (glsl/int.glsl).
std::string ProfileDefines(const Profile& profile);

// "#version 120", the profile's defines, then the helpers in docs/arithmetic.md order:
// fetch, integer tools and wide numerators, source modifiers (step 3), operations (4), shift and
// rounding (5-6), _sat and range clamp (7-8), write mask (9), texture sampling ("Inputs") and
// the texture-addressing conversions (texture_ops.glsl). PS_PRECISE is `precise` where
// GL_ARB_gpu_shader5 is available (no contraction of float steps). The
// `float` profile gets the float helpers instead. A generated shader appends its uniforms and
// main().
std::string FragmentPrelude(const Profile& profile);

// glsl/fullscreen.vert: the vertex shader of every pass.
std::string FullScreenVertexShader();

// Whether glsl/'s 32-bit limb arithmetic is exact for every value this profile can produce
// (docs/arithmetic.md bounds, see glsl/int.glsl). false and a reason naming the bound that
// fails; the `float` profile is always accepted.
bool GlArithmeticExact(const Profile& profile, std::string* why);

}  // namespace ps1x::gl
