// A hand-written float GLSL pass (the `exact` method; README "Engine performance"): what a modern
// translator such as Wine or DXVK runs for the same shader, one pass with native float
// arithmetic. Used for the exact `pow(x, n)` floor and for Schlick's rational form, which needs
// a divide that ps.1.x does not have.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "gl/context.h"

namespace ps1x::bench {

struct NativeRun {
  std::vector<float> values;        // red channel of the output, row-major
  double milliseconds = 0;          // upload of x + draw (finished) + readback, compiles included
  double compile_milliseconds = 0;  // link + first draw (llvmpipe JITs there), 0 when cached
  double draw_milliseconds = 0;     // the draw alone, finished (no upload, no readback)
};

class NativePass {
 public:
  // nullptr and a reason when the backend gives no context.
  static std::unique_ptr<NativePass> Create(Backend backend, std::string* reason);
  ~NativePass();
  NativePass(const NativePass&) = delete;
  NativePass& operator=(const NativePass&) = delete;

  // Evaluates `expression` (GLSL in float x and n) at every pixel of a width x height frame
  // whose x values are given row-major. false and a reason on a compile or GL failure.
  bool Run(const std::string& expression, double n, const std::vector<float>& x, int width,
           int height, NativeRun* out, std::string* reason);

  std::string Renderer() const;

 private:
  NativePass() = default;
  struct State;
  std::unique_ptr<State> m_state;
};

// The fragment shader text of a pass computing `expression` (for tests and the harness).
std::string NativeFragmentShader(const std::string& expression);

}  // namespace ps1x::bench
