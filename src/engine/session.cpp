#include <chrono>

#include "engine/engine.h"

namespace ps1x::engine {

// GL state of a session: filled in by the GL engines (gl_engines.cpp).
struct Session::Impl {};

Session::Session(BackendKind backend) : m_backend(backend) {}
Session::~Session() = default;

std::string Session::RendererDescription() const { return {}; }

std::optional<RunOutput> Session::Run(EngineKind engine, const RunRequest& r, std::string* reason) {
  auto start = std::chrono::steady_clock::now();
  RunOutput out;
  switch (engine) {
    case EngineKind::kReference: {
      ReferenceOutput ref = RunReference(*r.program, *r.plan, *r.profile, *r.inputs, r.options);
      out.result = std::move(ref.result);
      out.trace = std::move(ref.trace);
      out.diagnostics = std::move(ref.diagnostics);
      break;
    }
    case EngineKind::kMultipass:
    case EngineKind::kFused:
      *reason = "the GL engines are not in this build yet";
      return std::nullopt;
  }
  out.milliseconds =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace ps1x::engine
