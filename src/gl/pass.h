// The full-screen-quad pass: one draw of a program into up to kMaxPassOutputs register
// textures (gl_FragData[i] -> outputs[i]) with input textures bound to named sampler2D
// uniforms. A pass covers every pixel exactly once; fragments find their texel through
// gl_FragCoord (glsl/fetch.glsl), so nothing is interpolated.
#pragma once

#include <glm/vec4.hpp>
#include <string>
#include <vector>

#include "gl/context.h"
#include "gl/program_cache.h"
#include "gl/texture.h"

namespace ps1x::gl {

inline constexpr int kMaxPassOutputs = 4;
// The uniform the runner sets to the target size in pixels (vec2), read by glsl/fetch.glsl.
inline constexpr char kTargetSizeUniform[] = "ps_target_size";

struct PassInput {
  std::string sampler;  // sampler2D uniform name in the fragment shader
  const FloatTexture* texture;
  // A register texture, read at the fragment's own texel, must match the outputs' size; a
  // texture image (glsl/sampling.glsl) may have any size.
  bool register_texture = true;
};

struct PassUniform {
  std::string name;  // a vec4 uniform; absent (optimized out) uniforms are skipped
  glm::vec4 value;
};

struct Pass {
  const GlProgram* program = nullptr;
  std::vector<PassInput> inputs;
  std::vector<PassUniform> uniforms;
  std::vector<FloatTexture*> outputs;  // 1..kMaxPassOutputs, all the same size
  bool finish = false;                 // glFinish after the draw, so that the time covers execution
};

class PassRunner {
 public:
  // Owns a framebuffer object and the quad's vertex buffer in `ctx`, which must outlive it.
  // `cache` (may be null) is told about first-draw times.
  explicit PassRunner(const GlContext& ctx, ProgramCache* cache = nullptr);
  ~PassRunner();
  PassRunner(const PassRunner&) = delete;
  PassRunner& operator=(const PassRunner&) = delete;

  // Draws the pass. false and a reason on a bad pass (no program, mismatched sizes, an
  // incomplete framebuffer, a missing sampler) or a GL error. `ms` (optional) receives the
  // wall time of the draw (including execution when pass.finish).
  bool Run(const Pass& pass, std::string* reason, double* ms = nullptr);

  // glClear of a register texture to `value`, unclamped (the context disables colour clamping).
  bool Clear(FloatTexture* target, const glm::vec4& value, std::string* reason);

 private:
  const GladGLContext* m_gl;
  ProgramCache* m_cache;
  GLuint m_fbo = 0;
  GLuint m_quad = 0;
};

}  // namespace ps1x::gl
