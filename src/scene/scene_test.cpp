#include "scene/scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "scene/build.h"
#include "scene/geometry.h"
#include "scene/maps.h"
#include "scene/raster.h"

namespace ps1x::scene {
namespace {

const char* kMinimal = R"({
  "size": [32, 16],
  "lights": [{"direction": [0, 0, 1]}],
  "objects": [{"type": "sphere", "material": {"n": 16, "m": 8}}]
})";

TEST(ParseScene, Minimal_GetsDefaultsAndValues) {
  Diagnostics d;
  auto s = ParseScene(kMinimal, "min.json", &d);
  ASSERT_TRUE(s) << (d.empty() ? "" : FormatDiagnostic(d[0]));
  EXPECT_EQ(s->width, 32);
  EXPECT_EQ(s->height, 16);
  ASSERT_EQ(s->objects.size(), 1u);
  EXPECT_EQ(s->objects[0].material.m, 8);
  EXPECT_DOUBLE_EQ(s->objects[0].material.n, 16);
  EXPECT_TRUE(s->lights[0].directional);
}

struct BadCase {
  const char* json;
  const char* code;
  const char* message_part;  // must include the key path
};

class ParseSceneErrors : public ::testing::TestWithParam<BadCase> {};

TEST_P(ParseSceneErrors, ReportsCodeAndKeyPath) {
  Diagnostics d;
  auto s = ParseScene(GetParam().json, "bad.json", &d);
  EXPECT_FALSE(s);
  ASSERT_FALSE(d.empty());
  bool found = false;
  for (const auto& x : d)
    if (x.code == GetParam().code && x.message.find(GetParam().message_part) != std::string::npos)
      found = true;
  EXPECT_TRUE(found) << "first diagnostic: " << FormatDiagnostic(d[0]);
}

INSTANTIATE_TEST_SUITE_P(
    Cases, ParseSceneErrors,
    ::testing::Values(
        BadCase{"{", "S001", "expected JSON"}, BadCase{"[]", "S002", "expected an object"},
        BadCase{R"({"sise": [1,1], "lights":[{"direction":[0,0,1]}], "objects":[{"material":{}}]})",
                "S003", "sise: unknown key"},
        BadCase{R"({"lights":[{"direction":[0,0,1]}], "objects":[{"material":{"m": 3}}]})", "S005",
                "objects[0].material.m: expected a power of two"},
        BadCase{
            R"({"lights":[{"direction":[0,0,1]}], "objects":[{"material":{"normal_map":{"procedural":"wavy"}}}]})",
            "S005", "objects[0].material.normal_map.procedural: expected one of"},
        BadCase{R"({"lights":[{"direction":[0,0]}], "objects":[{"material":{}}]})", "S004",
                "lights[0].direction: expected an array of 3 numbers"},
        BadCase{
            R"({"lights":[{"direction":[0,0,1], "position":[1,1,1]}], "objects":[{"material":{}}]})",
            "S006", "lights[0]: expected exactly one of"},
        BadCase{R"({"lights":[{"direction":[0,0,1]}], "objects":[]})", "S007",
                "objects: expected a non-empty"},
        BadCase{R"({"lights":[{"direction":[0,0,1]}], "objects":[{"type":"cube","material":{}}]})",
                "S005", "objects[0].type: expected one of"},
        BadCase{R"({"size":[0, 5], "lights":[{"direction":[0,0,1]}], "objects":[{"material":{}}]})",
                "S005", "size[0]: expected a number in [1, 8192]"},
        BadCase{
            R"({"lights":[{"direction":[0,0,1]}], "objects":[{"material":{"constants":{"c9":[0,0,0,0]}}}]})",
            "S003", "objects[0].material.constants.c9"},
        BadCase{R"({"lights":[{"direction":[0,0,1]}], "objects":[{"radius": -1, "material":{}}]})",
                "S005", "objects[0].radius"},
        BadCase{R"({"lights":[{"direction":[0,0,1]}], "objects":[{"material":{"design":"fast"}}]})",
                "S005", "objects[0].material.design: expected one of article, article-opt, best"}));

// A split design (4 (1 - x) for high n, 1 - x for low n, chosen per texel by a flag in the
// diffuse map's alpha). With n = 8 everywhere the flag must pick the low regime: 4 (1 - x)
// clamps to 1 below x = 3/4, so the high regime holds y(3/4) ~ (3/4)^8 = 0.100 at x = 0, where
// x^8 = 0, an error above 0.1 that 1 - x does not have.
const char* kSplitScene = R"({
  "size": [24, 24],
  "camera": {"eye": [0, 0, 4], "target": [0, 0, 0], "fov": 40},
  "lights": [{"direction": [0.4, 0.5, 1]}],
  "objects": [{"type": "sphere", "segments": 12, "rings": 6,
    "material": {"design": "split", "diffuse": [0.5, 0.25, 1],
                 "exponent_map": {"procedural": "faceted", "facets": 2, "n_min": 8, "n_max": 8,
                                  "size": 8}}}]
})";

TEST(BuildScene, SplitDesign_LowExponentTakesTheLowRegime_FlagInDiffuseAlpha) {
  Diagnostics d;
  auto scene = ParseScene(kSplitScene, "split.json", &d);
  ASSERT_TRUE(scene) << (d.empty() ? "" : FormatDiagnostic(d[0]));
  auto jobs = BuildScene(*scene, {}, &d);
  ASSERT_TRUE(jobs) << (d.empty() ? "" : FormatDiagnostic(d[0]));
  ASSERT_EQ(jobs->jobs.size(), 1u);
  const ObjectJob& job = jobs->jobs[0];
  EXPECT_NE(job.shader_text.find("cnd r1.a, r0.a"), std::string::npos) << job.shader_text;
  const StageBinding& t1 = job.inputs.stages[1];
  ASSERT_TRUE(t1.bound);
  ASSERT_EQ(t1.texture.texels.size(), 4u * 8 * 8);
  for (size_t i = 0; i < t1.texture.texels.size(); i += 4) {
    EXPECT_EQ(t1.texture.texels[i + 3], 0) << "texel " << i / 4;
    // The diffuse colour is kept in rgb: round(255 (0.5, 0.25, 1)).
    EXPECT_EQ(t1.texture.texels[i + 0], 128);
    EXPECT_EQ(t1.texture.texels[i + 1], 64);
    EXPECT_EQ(t1.texture.texels[i + 2], 255);
  }
}

TEST(BuildScene, DesignWithoutExponentMap_S107) {
  Diagnostics d;
  auto scene = ParseScene(
      R"({"lights":[{"direction":[0,0,1]}], "objects":[{"material":{"design":"best"}}]})", "d.json",
      &d);
  ASSERT_TRUE(scene);
  EXPECT_FALSE(BuildScene(*scene, {}, &d));
  ASSERT_FALSE(d.empty());
  EXPECT_EQ(d.back().code, "S107");
  EXPECT_NE(d.back().message.find("objects[0].material.design"), std::string::npos);
}

TEST(Tessellate, SphereFramesAreOrthonormalAndOnTheSurface) {
  Object o;
  o.center = {1, 2, 3};
  o.radius = 2;
  o.segments = 12;
  o.rings = 6;
  Mesh m = Tessellate(o);
  EXPECT_EQ(m.vertices.size(), 13u * 7u);
  for (const auto& v : m.vertices) {
    EXPECT_NEAR(glm::length(v.position - o.center), 2.0f, 1e-5f);
    EXPECT_NEAR(glm::length(v.normal), 1.0f, 1e-5f);
    EXPECT_NEAR(glm::length(v.tangent), 1.0f, 1e-5f);
    EXPECT_NEAR(glm::dot(v.normal, v.tangent), 0.0f, 1e-5f);
    EXPECT_NEAR(glm::dot(v.normal, v.bitangent), 0.0f, 1e-5f);
    EXPECT_NEAR(glm::dot(v.tangent, v.bitangent), 0.0f, 1e-5f);
  }
  // Poles have one triangle per segment, other rings two: 12 * (2 * 6 - 2).
  EXPECT_EQ(m.indices.size(), 3u * 12u * 10u);
}

TEST(Tessellate, RectangleFrameHasTheSphereHandedness) {
  // On the sphere N = B x T; the rectangle must match so one normal map reads the same on both.
  Object o;
  o.type = Object::Type::kQuad;
  o.normal = {0, 0, 1};
  Mesh m = Tessellate(o);
  for (const auto& v : m.vertices) {
    glm::vec3 n = glm::cross(v.bitangent, v.tangent);
    EXPECT_NEAR(glm::dot(n, v.normal), 1.0f, 1e-5f);
  }
  Object s;
  Mesh sm = Tessellate(s);
  for (const auto& v : sm.vertices) {
    if (std::fabs(v.normal.y) > 0.99f) continue;  // frames degenerate at the poles
    EXPECT_NEAR(glm::dot(glm::cross(v.bitangent, v.tangent), v.normal), 1.0f, 1e-4f);
  }
}

TEST(Rasterize, TwoTrianglesSharingAnEdgeCoverEveryPixelExactlyOnce) {
  // A full-screen quad (NDC corners), split along its diagonal: with the top-left rule each
  // pixel centre belongs to exactly one of the two triangles.
  Mesh quad;
  auto vert = [](float x, float y) {
    return Vertex{{x, y, 0}, {0, 0, 1}, {1, 0, 0}, {0, -1, 0}, {0, 0}};
  };
  quad.vertices = {vert(-1, 1), vert(-1, -1), vert(1, 1), vert(1, -1)};
  std::vector<VertexInputs> in(4, VertexInputs{glm::vec4(1), glm::vec4(1), glm::vec4(1)});
  const int w = 7, h = 5;  // odd sizes put pixel centres exactly on the diagonal for some rows
  Mesh t0 = quad, t1 = quad;
  t0.indices = {0, 1, 2};
  t1.indices = {2, 1, 3};
  Framebuffer a = MakeFramebuffer(w, h), b = MakeFramebuffer(w, h);
  Rasterize(t0, in, glm::mat4(1.0f), 0, &a);
  Rasterize(t1, in, glm::mat4(1.0f), 1, &b);
  for (int i = 0; i < w * h; ++i)
    EXPECT_EQ((a.owner[i] >= 0) + (b.owner[i] >= 0), 1) << "pixel " << i % w << "," << i / w;
}

TEST(Rasterize, BackFacesAreCulledAndAttributesInterpolateLinearlyOnAScreenAlignedQuad) {
  Mesh quad;
  auto vert = [](float x, float y) {
    return Vertex{{x, y, 0}, {0, 0, 1}, {1, 0, 0}, {0, -1, 0}, {0, 0}};
  };
  quad.vertices = {vert(-1, 1), vert(-1, -1), vert(1, 1), vert(1, -1)};
  quad.indices = {0, 1, 2, 2, 1, 3};
  // u runs 0 at the left edge to 1 at the right edge.
  std::vector<VertexInputs> in = {{{0, 0, 0, 1}, {}, {}},
                                  {{0, 0, 0, 1}, {}, {}},
                                  {{1, 0, 0, 1}, {}, {}},
                                  {{1, 0, 0, 1}, {}, {}}};
  Framebuffer fb = MakeFramebuffer(8, 4);
  Rasterize(quad, in, glm::mat4(1.0f), 0, &fb);
  for (int x = 0; x < 8; ++x)
    EXPECT_NEAR(fb.color0[static_cast<size_t>(x)].x, (static_cast<float>(x) + 0.5f) / 8.0f, 1e-6f);
  Mesh back = quad;
  back.indices = {0, 2, 1};  // clockwise: culled
  Framebuffer fb2 = MakeFramebuffer(8, 4);
  Rasterize(back, in, glm::mat4(1.0f), 0, &fb2);
  for (int o : fb2.owner) EXPECT_EQ(o, -1);
}

TEST(Maps, WrinkledNormalsAreUnitAndFacetedExponentsStayInRange) {
  TextureSpec w;
  w.kind = TextureSpec::Kind::kWrinkled;
  w.size = 32;
  auto n = NormalMap(w);
  bool any_tilted = false;
  for (const auto& v : n.values) {
    EXPECT_NEAR(glm::length(v), 1.0f, 1e-5f);
    EXPECT_GT(v.z, 0.0f);
    any_tilted |= v.z < 0.999f;
  }
  EXPECT_TRUE(any_tilted);
  TextureSpec f;
  f.kind = TextureSpec::Kind::kFaceted;
  f.size = 32;
  f.n_min = 10;
  f.n_max = 90;
  auto e = ExponentMap(f, 0);
  float lo = 1e9f, hi = -1e9f;
  for (float v : e.values) lo = std::min(lo, v), hi = std::max(hi, v);
  EXPECT_GE(lo, 10.0f);
  EXPECT_LE(hi, 90.0f);
  EXPECT_GT(hi - lo, 10.0f);  // several facets with different exponents
}

}  // namespace
}  // namespace ps1x::scene
