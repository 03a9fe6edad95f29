#include "common/inputs.h"

namespace ps1x {

std::vector<glm::vec4> EvaluateAffine(const AffineInput& a, int width, int height) {
  std::vector<glm::vec4> out(static_cast<size_t>(width) * static_cast<size_t>(height));
  for (int y = 0; y < height; ++y) {
    float v = (static_cast<float>(y) + 0.5f) / static_cast<float>(height);
    for (int x = 0; x < width; ++x) {
      float u = (static_cast<float>(x) + 0.5f) / static_cast<float>(width);
      out[static_cast<size_t>(y) * static_cast<size_t>(width) + static_cast<size_t>(x)] =
          a.origin + u * a.du + v * a.dv;
    }
  }
  return out;
}

}  // namespace ps1x
