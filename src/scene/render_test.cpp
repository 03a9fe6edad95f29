#include "scene/render.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "engine/engine.h"
#include "scene/scene.h"

namespace ps1x::scene {
namespace {

// Two small objects (a generated per-pixel-exponent Phong sphere on nv2x and one on r200 with
// a wrinkled normal map) over a background: every engine consumes the same rasterized inputs,
// so the composed images must be identical to the bit, and the pixels no object owns must hold
// the background.
const char* kScene = R"({
  "size": [41, 27],
  "background": [0.25, 0.5, 0.75, 1],
  "camera": {"eye": [0, 0, 6], "target": [0, 0, 0], "fov": 40},
  "lights": [{"direction": [0.4, 0.5, 1], "ambient": [0.2, 0.2, 0.2]}],
  "objects": [
    {"type": "sphere", "center": [-1.1, 0, 0], "radius": 1, "segments": 16, "rings": 8,
     "material": {"m": 8, "exponent_map": {"procedural": "faceted", "facets": 3, "n_min": 16,
                  "n_max": 100, "size": 16}}},
    {"type": "sphere", "center": [1.1, 0, 0], "radius": 1, "segments": 16, "rings": 8,
     "profile": "r200",
     "material": {"m": 8, "n": 48, "normal_map": {"procedural": "wrinkled", "size": 16},
                  "specular_map": {"procedural": "spotted", "size": 16}}}
  ]
})";

TEST(RenderScene, ReferenceMultipassAndFusedAreBitIdenticalOnASmallScene) {
  Diagnostics d;
  auto scene = ParseScene(kScene, "small.json", &d);
  ASSERT_TRUE(scene) << (d.empty() ? "" : FormatDiagnostic(d[0]));
  engine::Session session(Backend::kOsMesa);
  std::vector<std::vector<glm::vec4>> images;
  for (auto kind : {Engine::kReference, Engine::kMultipass, Engine::kFused}) {
    RenderOptions options;
    options.engine = kind;
    Diagnostics rd;
    auto r = RenderScene(*scene, options, session, &rd);
    ASSERT_TRUE(r) << EngineName(kind) << ": " << (rd.empty() ? "" : FormatDiagnostic(rd.back()));
    ASSERT_EQ(r->jobs.jobs.size(), 2u);
    images.push_back(r->image);
    int64_t background = 0;
    for (size_t p = 0; p < r->image.size(); ++p)
      if (r->jobs.owner[p] < 0) {
        EXPECT_EQ(r->image[p], glm::vec4(0.25f, 0.5f, 0.75f, 1.0f));
        ++background;
      }
    EXPECT_GT(background, 0);
  }
  for (size_t e = 1; e < images.size(); ++e)
    for (size_t p = 0; p < images[0].size(); ++p)
      ASSERT_EQ(images[e][p], images[0][p]) << "engine " << e << " pixel " << p;
}

int64_t Sum(const ChannelCounts& c) {
  int64_t s = 0;
  for (int ch = 0; ch < 4; ++ch) s += c.clipped[ch] + c.saturated[ch];
  return s;
}

// A plain render (RenderOptions::statistics false, what `ps1x render` asks without --json or
// --dump) leaves the clip/saturate counts out on the GL engines and draws the same image; asked
// for, the GL engines' per-object totals are the reference interpreter's.
TEST(RenderScene, PlainRenderDrawsTheSameImageWithoutTheCounts) {
  Diagnostics d;
  auto scene = ParseScene(kScene, "small.json", &d);
  ASSERT_TRUE(scene) << (d.empty() ? "" : FormatDiagnostic(d[0]));
  engine::Session session(Backend::kOsMesa);
  auto render = [&](Engine kind, bool statistics) {
    RenderOptions options;
    options.engine = kind;
    options.statistics = statistics;
    Diagnostics rd;
    auto r = RenderScene(*scene, options, session, &rd);
    EXPECT_TRUE(r) << (rd.empty() ? "" : FormatDiagnostic(rd.back()));
    return r;
  };
  auto ref = render(Engine::kReference, true);
  ASSERT_TRUE(ref);
  int64_t ref_total = 0;
  for (const auto& o : ref->outputs) ref_total += Sum(o.result.totals);
  EXPECT_GT(ref_total, 0) << "the scene clips or saturates somewhere";
  for (auto kind : {Engine::kMultipass, Engine::kFused}) {
    auto plain = render(kind, false);
    auto stats = render(kind, true);
    ASSERT_TRUE(plain && stats);
    EXPECT_TRUE(plain->image == ref->image) << EngineName(kind);
    EXPECT_TRUE(stats->image == ref->image) << EngineName(kind);
    ASSERT_EQ(stats->outputs.size(), ref->outputs.size());
    for (size_t j = 0; j < ref->outputs.size(); ++j) {
      EXPECT_EQ(Sum(plain->outputs[j].result.totals), 0) << EngineName(kind) << j;
      EXPECT_EQ(stats->outputs[j].result.totals.clipped, ref->outputs[j].result.totals.clipped)
          << EngineName(kind) << " object " << j;
      EXPECT_EQ(stats->outputs[j].result.totals.saturated, ref->outputs[j].result.totals.saturated)
          << EngineName(kind) << " object " << j;
    }
  }
}

// A scene pays for what it covers: each job runs over the bounding rectangle of the pixels its
// object owns (found here from the owner map directly), and nothing else.
TEST(RenderScene, EachJobRunsOverItsObjectsBoundingRectangle) {
  Diagnostics d;
  auto scene = ParseScene(kScene, "small.json", &d);
  ASSERT_TRUE(scene);
  engine::Session session(Backend::kOsMesa);
  RenderOptions options;
  options.engine = Engine::kFused;
  auto r = RenderScene(*scene, options, session, &d);
  ASSERT_TRUE(r) << (d.empty() ? "" : FormatDiagnostic(d.back()));
  const int w = r->jobs.width;
  for (size_t j = 0; j < r->jobs.jobs.size(); ++j) {
    const ObjectJob& job = r->jobs.jobs[j];
    int x0 = w, y0 = r->jobs.height, x1 = -1, y1 = -1;
    int64_t owned = 0;
    for (size_t p = 0; p < r->jobs.owner.size(); ++p)
      if (r->jobs.owner[p] == job.object) {
        const int x = static_cast<int>(p) % w, y = static_cast<int>(p) / w;
        x0 = std::min(x0, x);
        y0 = std::min(y0, y);
        x1 = std::max(x1, x);
        y1 = std::max(y1, y);
        ++owned;
      }
    EXPECT_EQ(job.rect.x, x0);
    EXPECT_EQ(job.rect.y, y0);
    EXPECT_EQ(job.rect.width, x1 - x0 + 1);
    EXPECT_EQ(job.rect.height, y1 - y0 + 1);
    EXPECT_LT(job.rect.width, w);  // two side-by-side spheres: neither spans the frame
    EXPECT_EQ(job.inputs.pixels.width, job.rect.width);
    EXPECT_EQ(job.inputs.pixels.height, job.rect.height);
    EXPECT_EQ(r->outputs[j].result.width, job.rect.width);
    EXPECT_EQ(r->outputs[j].result.height, job.rect.height);
    int64_t covered = 0;
    for (uint8_t c : job.inputs.pixels.coverage) covered += c;
    EXPECT_EQ(covered, owned);
    EXPECT_EQ(job.covered, owned);
    // InFrame puts the rectangle's r0 back where the object owns the frame's pixels.
    RunResult framed = InFrame(r->jobs, job, r->outputs[j].result);
    ASSERT_EQ(framed.r0.values.size(), r->jobs.owner.size());
    const float scale = 1.0f / static_cast<float>(framed.grid_denominator);
    for (size_t p = 0; p < r->jobs.owner.size(); ++p) {
      if (r->jobs.owner[p] != job.object) continue;
      ASSERT_EQ(framed.r0.values[p] * scale, r->image[p]) << "pixel " << p;
    }
  }
}

TEST(RenderScene, ObjectOutsideTheViewRunsNothing) {
  Diagnostics d;
  auto scene = ParseScene(R"({"size": [16, 16], "lights": [{"direction": [0, 0, 1]}],
    "objects": [{"type": "sphere", "center": [0, 0, 0], "material": {"n": 16}},
                {"type": "sphere", "center": [40, 0, 0], "material": {"n": 16}}]})",
                          "two.json", &d);
  ASSERT_TRUE(scene);
  engine::Session session(Backend::kOsMesa);
  RenderOptions options;
  options.engine = Engine::kReference;
  auto r = RenderScene(*scene, options, session, &d);
  ASSERT_TRUE(r);
  ASSERT_EQ(r->jobs.jobs.size(), 1u);
  EXPECT_EQ(r->jobs.skipped, std::vector<int>{1});
}

}  // namespace
}  // namespace ps1x::scene
