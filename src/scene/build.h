// Scene -> one job per visible object: its validated shader, its profile and the per-pixel
// inputs over the pixels it owns after the depth test. Engines then run each job; Compose puts
// the results together. Only what a shader samples is built (docs/design.md decision 4): no texture
// for a stage no instruction reads, no job for an object that covers no pixel. A scene pays for
// what it covers (docs/design.md decision 11): each job runs over its object's bounding rectangle
// alone, and its results are pasted into the frame.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "asm/program.h"
#include "common/diagnostic.h"
#include "common/inputs.h"
#include "profile/profile.h"
#include "reference/run_result.h"
#include "scene/maps.h"
#include "scene/raster.h"
#include "scene/scene.h"
#include "validate/plan.h"

namespace ps1x::scene {

// A rectangle of the frame (x right, y down); jobs, their inputs and their results cover one.
struct PixelRect {
  int x = 0, y = 0, width = 0, height = 0;
  size_t Pixels() const { return static_cast<size_t>(width) * static_cast<size_t>(height); }
  // The frame index of the rectangle's pixel `i` (row-major in the rectangle).
  size_t FrameIndex(size_t i, int frame_width) const {
    const size_t w = static_cast<size_t>(width);
    return (static_cast<size_t>(y) + i / w) * static_cast<size_t>(frame_width) +
           static_cast<size_t>(x) + i % w;
  }
};

struct ObjectJob {
  int object = 0;  // index into Scene::objects
  std::string name;
  std::string shader_text;
  std::string shader_origin;  // the .psh path, or "generated: phong, n = 32, m = 8"
  Program program;
  Plan plan;
  Profile profile;
  PixelRect rect;       // the bounding rectangle of the pixels this object owns
  ShaderInputs inputs;  // over `rect`; coverage = the pixels this object owns
  int64_t covered = 0;
  std::vector<int> textures_built;  // stages bound
  // What the generated Phong material was built from, for ExactPhong (float, not quantized).
  bool generated_phong = false;
  Plane<glm::vec3> normals;
  Plane<float> exponents;
  Plane<glm::vec4> diffuse, specular;
  glm::vec3 ambient_product{0}, light_diffuse{0}, light_specular{0};
};

struct SceneJobs {
  int width = 0, height = 0;
  glm::vec4 background{0, 0, 0, 1};
  std::vector<int> owner;       // per pixel: object index or -1
  std::vector<ObjectJob> jobs;  // objects that cover at least one pixel, in scene order
  std::vector<int> skipped;     // objects that cover no pixel
};

struct BuildOptions {
  std::string profile;  // non-empty: overrides the scene's and every object's profile
};

// S1xx diagnostics: unreadable shader or texture files (paths relative to the scene file),
// generator refusals, invalid shaders, unknown profiles.
std::optional<SceneJobs> BuildScene(const Scene& scene, const BuildOptions& options,
                                    Diagnostics* diags);

// The final image: each object's r0 where it owns the pixel, the background elsewhere.
// `results` parallels `jobs.jobs` (each over its job's rectangle). Values are reals (count / D).
std::vector<glm::vec4> Compose(const SceneJobs& jobs, const std::vector<RunResult>& results);

// A job's result over the whole frame, for callers that index results by frame pixel (golden
// stage images): its images pasted at the rectangle, 0 outside it. Meaningful only where the
// object owns the pixel, as a full-frame job's images were.
RunResult InFrame(const SceneJobs& jobs, const ObjectJob& job, const RunResult& result);

// The ideal the approximation aims at: the same lighting with exact pow(N.H, n) in double
// precision from the same per-pixel inputs (normal map texels, interpolated v#) - the
// reference for the error heatmap of `ps1x render --compare-exact`.
std::vector<glm::vec4> ExactPhong(const Scene& scene, const SceneJobs& jobs);

}  // namespace ps1x::scene
