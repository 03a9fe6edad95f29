// Programs cached by their full text (docs/design.md decision 5): identical stages compile once.
// On llvmpipe a link costs tens of milliseconds cold, a lookup microseconds; both are counted
// so that benchmarks report cold (compiles) and warm (cache hits) separately.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <unordered_map>

#include "gl/context.h"

namespace ps1x::gl {

// The vertex attribute every program's full-screen quad position is bound to.
inline constexpr char kPositionAttribute[] = "ps_position";

class GlProgram {
 public:
  GlProgram(const GladGLContext& gl, GLuint id) : m_gl(&gl), m_id(id) {}
  ~GlProgram();
  GlProgram(const GlProgram&) = delete;
  GlProgram& operator=(const GlProgram&) = delete;

  GLuint id() const { return m_id; }
  // -1 when the program has no active uniform of that name (unused ones are optimized out).
  GLint UniformLocation(const std::string& name) const;

  double link_ms = 0;  // compile + link wall time
  // Time of this program's first draw, finished: llvmpipe JIT-compiles the shader variant
  // there, not at link. Negative until a pass measured it.
  mutable double first_draw_ms = -1;

 private:
  const GladGLContext* m_gl;
  GLuint m_id;
  mutable std::map<std::string, GLint> m_uniforms;
};

struct CompileStats {
  int compiles = 0;          // cache misses that compiled (successfully or not)
  int failures = 0;          // of those, how many failed
  int hits = 0;              // lookups answered from the cache
  double cold_ms = 0;        // total compile + link time of the misses
  double warm_ms = 0;        // total lookup time of the hits
  double first_draw_ms = 0;  // total first-draw time of the programs (JIT on llvmpipe)
};

class ProgramCache {
 public:
  explicit ProgramCache(const GlContext& ctx) : m_gl(&ctx.gl()) {}

  // The program for this text, compiled on first use. `options` is whatever else makes two
  // programs differ (it is part of the key). nullptr and the compiler's log (with the source
  // lines it names) when compilation or linking fails; a failed key fails again without
  // recompiling.
  const GlProgram* Get(const std::string& vertex, const std::string& fragment, std::string* log,
                       const std::string& options = {});

  const CompileStats& stats() const { return m_stats; }
  size_t size() const { return m_programs.size(); }
  // Called by the pass runner after a program's first, finished draw.
  void AddFirstDraw(double ms) { m_stats.first_draw_ms += ms; }

 private:
  struct Entry {
    std::unique_ptr<GlProgram> program;  // null: failed
    std::string log;
  };
  const GladGLContext* m_gl;
  std::unordered_map<std::string, Entry> m_programs;
  CompileStats m_stats;
};

}  // namespace ps1x::gl
