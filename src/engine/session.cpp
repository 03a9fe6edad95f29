#include <chrono>

#include "engine/engine.h"
#include "engine/gl_engines.h"

namespace ps1x::engine {

// GL state of a session: the context (made on the first GL run, for the session's backend), its
// program cache and textures (engine/gl_engines.h).
struct Session::Impl {
  explicit Impl(Backend backend) : gl(backend) {}
  GlEngines gl;
};

Session::Session(Backend backend) : m_backend(backend), m_impl(std::make_unique<Impl>(backend)) {}
Session::~Session() = default;

std::string Session::RendererDescription() const {
  return m_impl->gl.RendererDescription();
}

std::optional<RunOutput> Session::Run(Engine engine, const RunRequest& r, std::string* reason) {
  auto start = std::chrono::steady_clock::now();
  RunOutput out;
  ExecutionPlan plan = Resolve(*r.program, *r.plan, *r.profile, *r.inputs, r.options);
  plan.statistics = r.statistics;
  switch (engine) {
    case Engine::kReference: {
      ReferenceOutput ref = RunReference(plan);
      out.result = std::move(ref.result);
      out.trace = std::move(ref.trace);
      out.diagnostics = std::move(ref.diagnostics);
      break;
    }
    case Engine::kMultipass:
    case Engine::kFused: {
      std::optional<RunOutput> gl = m_impl->gl.Run(engine, plan, reason);
      if (!gl) return std::nullopt;
      out = std::move(*gl);
      break;
    }
  }
  out.milliseconds =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace ps1x::engine
