#include "bench/native_pass.h"

#include <chrono>
#include <map>

#include "gl/glsl_library.h"
#include "gl/pass.h"
#include "gl/program_cache.h"
#include "gl/texture.h"

namespace ps1x::bench {

namespace {
double MsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}
}  // namespace

struct NativePass::State {
  std::unique_ptr<gl::GlContext> context;
  std::unique_ptr<gl::ProgramCache> cache;
  std::unique_ptr<gl::PassRunner> runner;
};

std::string NativeFragmentShader(const std::string& expression) {
  // The register fetch of glsl/fetch.glsl, then one statement: nothing is quantized.
  return "#version 120\n" + std::string(gl::GlslFile("fetch.glsl")) +
         "uniform sampler2D ps_x;\nuniform vec4 ps_n;\nvoid main() {\n"
         "  float x = ps_fetch(ps_x).r;\n  float n = ps_n.x;\n"
         "  gl_FragData[0] = vec4(" +
         expression + ");\n}\n";
}

std::unique_ptr<NativePass> NativePass::Create(Backend backend, std::string* reason) {
  auto ctx = gl::CreateContext(backend, reason);
  if (!ctx) return nullptr;
  std::unique_ptr<NativePass> p(new NativePass());
  p->m_state = std::make_unique<State>();
  p->m_state->context = std::move(ctx);
  p->m_state->cache = std::make_unique<gl::ProgramCache>(*p->m_state->context);
  p->m_state->runner =
      std::make_unique<gl::PassRunner>(*p->m_state->context, p->m_state->cache.get());
  return p;
}

NativePass::~NativePass() {
  if (!m_state) return;
  // Textures and programs go before the context they live in.
  m_state->runner.reset();
  m_state->cache.reset();
  m_state->context.reset();
}

std::string NativePass::Renderer() const {
  const auto& info = m_state->context->info();
  return info.renderer + " (" + info.version + ")";
}

bool NativePass::Run(const std::string& expression, double n, const std::vector<float>& x,
                     int width, int height, NativeRun* out, std::string* reason) {
  const auto start = std::chrono::steady_clock::now();
  const gl::CompileStats before = m_state->cache->stats();
  std::string log;
  const gl::GlProgram* program = m_state->cache->Get(
      gl::FullScreenVertexShader(), NativeFragmentShader(expression), &log, "bench-native");
  if (!program) {
    *reason = "the native pass does not compile: " + log;
    return false;
  }
  const bool cold = program->first_draw_ms < 0;
  auto in = gl::FloatTexture::Create(*m_state->context, width, height, reason);
  auto target = gl::FloatTexture::Create(*m_state->context, width, height, reason);
  if (!in || !target) return false;
  std::vector<glm::vec4> texels(x.size());
  for (size_t i = 0; i < x.size(); ++i) texels[i] = glm::vec4(x[i], x[i], x[i], 1.0f);
  if (!in->Upload(texels)) {
    *reason = "the x texture has the wrong size";
    return false;
  }
  gl::Pass pass;
  pass.program = program;
  pass.inputs = {{"ps_x", in.get()}};
  pass.uniforms = {{"ps_n", glm::vec4(static_cast<float>(n), 0, 0, 0)}};
  pass.outputs = {target.get()};
  pass.finish = true;
  if (!m_state->runner->Run(pass, reason, &out->draw_milliseconds)) return false;
  std::vector<glm::vec4> back = target->Read();
  out->values.resize(back.size());
  for (size_t i = 0; i < back.size(); ++i) out->values[i] = back[i].r;
  out->milliseconds = MsSince(start);
  const gl::CompileStats& after = m_state->cache->stats();
  out->compile_milliseconds =
      (after.cold_ms - before.cold_ms) + (cold ? std::max(0.0, program->first_draw_ms) : 0.0);
  return true;
}

}  // namespace ps1x::bench
