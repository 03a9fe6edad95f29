// The execution plan (docs/design.md decision 9): everything an engine needs to run one shader
// on one set of inputs, resolved once. The reference interpreter, the multipass and fused GL
// engines and the ATI_fragment_shader peer consume it and only sequence and emit: none of them
// merges constants, fills a missing input plane, decides whether a stage can be sampled or where
// `phase` drops the alpha. A new input rule is one edit here.
//
// It lives beside the reference because it states its rules with the reference's fixed-point
// functions (fixed_point.h), and every other engine is built on top of the reference.
#pragma once

#include <array>
#include <cstdint>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>
#include <optional>
#include <utility>
#include <vector>

#include "asm/program.h"
#include "common/inputs.h"
#include "profile/profile.h"
#include "reference/fixed_point.h"
#include "validate/plan.h"

namespace ps1x {

// Which statistics and records the caller asked for (docs/design.md decision 10).
struct ReferenceOptions {
  std::optional<std::pair<int, int>> trace_pixel;  // (x, y)
  bool keep_stage_images = true;  // false: only r0 (faster, for benchmarks and searches)
};

// One texture stage as every engine reads it.
struct StageInputs {
  // Bound and its texels complete; otherwise the stage samples opaque black (0,0,0,1) from a
  // 1x1 image, nearest (docs/hardware.md 2.4), whatever its sampler says.
  bool sampleable = false;
  TextureType type = TextureType::k2D;  // of a sampleable stage; 2D otherwise
  bool wrap = false;                    // a sampleable stage's Wrap::kWrap
  bool linear = false;                  // a sampleable stage's Filter::kLinear
  glm::vec4 bumpenv{0};                 // texbem/texbeml: (M00, M01, M10, M11), reals
  glm::vec2 luminance{1, 0};            // texbeml: (LSCALE, LOFFSET)
  ref::Vec4d bem{};  // ps.1.4 bem: (M00, M01, M10, M11) on the grid, not clamped (counts)
  // D3DTTFF_PROJECTED for ps.1.1-1.3 `tex` (docs/hardware.md 5.1): the number of coordinates
  // (D3DTTFF_COUNTn, 2..4) whose last one divides the ones before it; 0 = not projected. Always
  // 0 in ps.1.4, which ignores the flag.
  int projected = 0;
};

struct ExecutionPlan {
  Program program;  // the live program: live stages only, masks narrowed (validate/plan.h)
  Plan plan;        // its stages
  const Profile* profile = nullptr;
  const ShaderInputs* inputs = nullptr;  // the planes themselves (read through the queries)
  int version = 0;                       // 11..14
  int width = 0, height = 0;
  size_t pixels = 0;  // width * height
  // Constants: each def, then an API-set value over it (docs/hardware.md 2.1), as written...
  std::array<glm::vec4, kMaxConstants> constant_reals{};
  // ...and as the registers hold them: clamped to the profile's range, on its grid (counts;
  // reals under `float`).
  std::array<ref::Vec4d, kMaxConstants> constants{};
  ref::Vec4d background{};                     // r0 of uncovered and killed pixels, in counts
  std::vector<uint8_t> covered;                // `pixels` entries: 1 = the shader runs here
  std::array<bool, kMaxColors> reads_color{};  // v# the live stages read
  std::array<bool, kMaxTextureStages> reads_texcoord{};  // TC(k) the live stages read
  std::array<StageInputs, kMaxTextureStages> stages{};
  // ps.1.4 `phase` (docs/hardware.md 2.5): the marker's index in the program as written, or
  // its size when there is none. Every r#.a is 0 from the first stage after it.
  size_t phase_boundary = 0;
  bool has_phase = false;
  bool has_kill = false;   // a live stage can discard pixels: RunResult::killed is filled
  bool has_depth = false;  // a live stage writes depth: RunResult::depth is filled
  ReferenceOptions requested;
  // Clip/saturate counts and depth asked for (docs/design.md decision 10); false: a plain render.
  bool statistics = true;

  // v# at a pixel (row-major index): the given value, or white where none is given (D3D's
  // missing diffuse colour).
  glm::vec4 Color(int i, size_t pixel) const;
  // TC(k) at pixel (x, y): the given value, or (u, v, 0, 1) at the pixel centre.
  glm::vec4 Texcoord(int k, int x, int y) const;
  // Fills a whole TC(k) plane with Texcoord's values (the same float operations).
  void TexcoordPlane(int k, std::vector<glm::vec4>* out) const;
  // Whether a live stage runs after `phase` (its r#.a were reset before it).
  bool AfterPhase(const Stage& stage) const;
  // The coordinate that `tex` at stage m samples: TC(m), divided by its last used component
  // when the stage is projected; a zero divisor gives 1.0 for each divided component, as
  // ps.1.4's _dw does (docs/arithmetic.md).
  glm::vec3 TexCoordinate(int m, const glm::vec4& tc) const;
};

// A v# the inputs do not give: white, D3D's missing diffuse colour.
glm::vec4 MissingColor();

// The centre of pixel i of n along one axis: (i + 0.5) / n, in float.
float PixelCentre(int i, int n);

// Expects a validated program and its plan (MakePlan).
ExecutionPlan Resolve(const Program& program, const Plan& plan, const Profile& profile,
                      const ShaderInputs& inputs, const ReferenceOptions& requested = {});

}  // namespace ps1x
