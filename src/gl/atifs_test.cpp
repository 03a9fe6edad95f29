// Peer check: ps.1.4 shaders through Mesa's GL_ATI_fragment_shader (the GL twin of
// ps.1.4, docs/hardware.md 10) against the CPU reference under the `float` profile. Where the
// two implement the same semantics they agree to float rounding; every other difference is
// asserted to be exactly the one docs/atifs-peer.md explains.
#include "gl/atifs.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "asm/parser.h"
#include "gl/context.h"
#include "profile/profile.h"
#include "reference/interpreter.h"
#include "validate/validate.h"

namespace ps1x::gl {
namespace {

// Not powers of two; 8 (2y+1) / (2H) is never an integer for H = 8 * odd, so no default texture
// coordinate of an 8x8 texture sits on a nearest-filter texel boundary (docs/atifs-peer.md).
constexpr int kWidth = 24;
constexpr int kHeight = 40;

class Atifs : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    s_context = CreateContext(Backend::kOsMesa, &s_reason);
    if (s_context) s_renderer = AtifsRenderer::Create(*s_context, &s_reason);
  }
  static void TearDownTestSuite() {
    s_renderer.reset();
    s_context.reset();
  }
  void SetUp() override {
    if (!s_context) GTEST_SKIP() << "no OSMesa context: " << s_reason;
    if (!s_renderer) GTEST_SKIP() << s_reason;
  }
  static std::unique_ptr<GlContext> s_context;
  static std::unique_ptr<AtifsRenderer> s_renderer;
  static std::string s_reason;
};
std::unique_ptr<GlContext> Atifs::s_context;
std::unique_ptr<AtifsRenderer> Atifs::s_renderer;
std::string Atifs::s_reason;

const Profile& Float() {
  return *FindBuiltinProfile("float");
}

std::string ReadText(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct Parsed {
  Program program;
  Plan plan;
};

// Parse and validate under `float`; fails the test with the diagnostics otherwise.
std::optional<Parsed> Front(const std::string& text, const std::string& name) {
  ParseResult parsed = Parse(text, name);
  if (!parsed.program) {
    ADD_FAILURE() << name << ": does not parse";
    return std::nullopt;
  }
  ValidationResult v = Validate(*parsed.program, &Float());
  if (!v.valid() || !v.report.plan) {
    std::string all;
    for (const auto& d : v.diagnostics) all += d.code + " " + d.message + "\n";
    ADD_FAILURE() << name << ": not valid under float:\n" << all;
    return std::nullopt;
  }
  return Parsed{*parsed.program, *v.report.plan};
}

// The inputs every peer run uses (docs/atifs-peer.md "Inputs"): distinct 8x8 rgba8 textures
// (nearest, wrap) on all six stages, colours on the 8-bit grid (the `float` profile iterates v#
// at 8 bits), t0 with a varying q for the projective forms, t1 transposed.
ShaderInputs PeerInputs() {
  ShaderInputs in;
  in.pixels.width = kWidth;
  in.pixels.height = kHeight;
  for (int s = 0; s < kMaxTextureStages; ++s) {
    StageBinding& b = in.stages[static_cast<size_t>(s)];
    b.bound = true;
    b.texture.width = 8;
    b.texture.height = 8;
    for (int y = 0; y < 8; ++y)
      for (int x = 0; x < 8; ++x)
        b.texture.texels.insert(b.texture.texels.end(),
                                {static_cast<uint8_t>((37 * x + 11 * y + 53 * s) % 256),
                                 static_cast<uint8_t>((19 * x + 41 * y + 7 * s) % 256),
                                 static_cast<uint8_t>((9 * x * y + 29 * s + 3) % 256),
                                 static_cast<uint8_t>(255 - (13 * x + 5 * y + 3 * s) % 200)});
  }
  const size_t n = static_cast<size_t>(kWidth) * kHeight;
  for (auto& c : in.pixels.color) c.resize(n);
  for (auto& t : in.pixels.texcoord) t.resize(n);
  for (int y = 0; y < kHeight; ++y) {
    for (int x = 0; x < kWidth; ++x) {
      const size_t i = static_cast<size_t>(y) * kWidth + static_cast<size_t>(x);
      auto k = [](int v) { return static_cast<float>(v % 256) / 255.0f; };
      in.pixels.color[0][i] = {k(11 * x + 3), k(13 * y + 7), k(7 * (x + y)), k(200 + x)};
      in.pixels.color[1][i] = {k(5 * x + 9 * y), k(255 - 6 * y), k(17 * x + 100), 1.0f};
      const float u = (static_cast<float>(x) + 0.5f) / kWidth;
      const float v = (static_cast<float>(y) + 0.5f) / kHeight;
      const float q = 1.0f + 0.5f * u;
      in.pixels.texcoord[0][i] = {u * q, v * q, 0.5f, q};
      in.pixels.texcoord[1][i] = {v, u, 0.25f, 1.0f};
      for (int s = 2; s < kMaxTextureStages; ++s)
        in.pixels.texcoord[static_cast<size_t>(s)][i] = {u, v, 0.0f, 1.0f};
    }
  }
  return in;
}

struct Comparison {
  std::vector<glm::vec4> atifs, reference;
  double max_abs = 0;  // over all channels
  double max_rel = 0;  // |d| / max(1, |reference|)
  int differing = 0;   // pixels with any channel not bit-equal
  std::array<double, 4> max_abs_channel{};
};

struct PeerRun {
  bool ok = false;
  std::string why;
  AtifsProgram program;
  Comparison cmp;
};

PeerRun RunPeer(AtifsRenderer& renderer, const Parsed& p, const ShaderInputs& in,
                const AtifsOptions& options = {}, AtiTexels texels = AtiTexels::kExactFloat) {
  PeerRun run;
  ReferenceOptions ro;
  ro.keep_stage_images = false;
  const ExecutionPlan x = Resolve(p.program, p.plan, Float(), in, ro);
  AtifsTranslation t = TranslateToAtifs(p.program, EffectiveConstants(x), options);
  if (!t.program) {
    run.why = "untranslatable: " + t.unsupported;
    return run;
  }
  run.program = *t.program;
  if (!renderer.Render(&run.program, x, &run.cmp.atifs, &run.why, texels)) return run;
  ReferenceOutput ref = RunReference(x);
  run.cmp.reference = ref.result.r0.values;
  if (run.cmp.reference.size() != run.cmp.atifs.size()) {
    run.why = "size mismatch";
    return run;
  }
  for (size_t i = 0; i < run.cmp.atifs.size(); ++i) {
    bool differs = false;
    for (int c = 0; c < 4; ++c) {
      const double a = run.cmp.atifs[i][c], r = run.cmp.reference[i][c];
      const double d = std::fabs(a - r);
      differs = differs || a != r;
      run.cmp.max_abs = std::max(run.cmp.max_abs, d);
      run.cmp.max_abs_channel[static_cast<size_t>(c)] =
          std::max(run.cmp.max_abs_channel[static_cast<size_t>(c)], d);
      run.cmp.max_rel = std::max(run.cmp.max_rel, d / std::max(1.0, std::fabs(r)));
    }
    run.cmp.differing += differs;
  }
  run.ok = true;
  return run;
}

TEST_F(Atifs, EntryPoints_LoadedAndATrivialShaderReplacesFixedFunction) {
  // docs/design.md pitfall 1: a call bound to libGL's dispatcher would do nothing and leave the
  // fixed-function result. Fixed function with no texture outputs the primary colour; MOV
  // REG_0 <- CON_0 must output the constant instead.
  ShaderInputs in;
  in.pixels.width = 4;
  in.pixels.height = 3;
  in.pixels.color[0].assign(12, glm::vec4(1.0f, 0.0f, 0.0f, 1.0f));
  std::vector<glm::vec4> fixed, shaded;
  std::string why;
  auto parsed = Front("ps.1.4\nmov r0, c0\n", "t.psh");
  ASSERT_TRUE(parsed);
  const ExecutionPlan x = Resolve(parsed->program, parsed->plan, Float(), in);
  ASSERT_TRUE(s_renderer->Render(nullptr, x, &fixed, &why)) << why;
  AtifsProgram p;
  p.constants[0] = {0.25f, 0.5f, 0.75f, 0.125f};
  AtiCall color;
  color.kind = AtiCallKind::kColorOp;
  color.args = {AtiArg{AtiSourceKind::kConst, 0, AtiRep::kNone, 0}};
  AtiCall alpha = color;
  alpha.kind = AtiCallKind::kAlphaOp;
  p.calls = {color, alpha};
  ASSERT_TRUE(s_renderer->Render(&p, x, &shaded, &why)) << why;
  for (size_t i = 0; i < 12; ++i) {
    EXPECT_EQ(fixed[i], glm::vec4(1.0f, 0.0f, 0.0f, 1.0f)) << i;
    EXPECT_EQ(shaded[i], glm::vec4(0.25f, 0.5f, 0.75f, 0.125f)) << i;
  }
}

// --- translation, checked against docs/hardware.md section 10 (no GL needed) -----------------

std::string Translated(const std::string& body, const AtifsOptions& options = {}) {
  auto p = Front("ps.1.4\n" + body, "t.psh");
  if (!p) return "invalid";
  ShaderInputs none;
  AtifsTranslation t = TranslateToAtifs(
      p->program, EffectiveConstants(Resolve(p->program, p->plan, Float(), none)), options);
  if (!t.program) return "unsupported: " + t.unsupported;
  std::string text = AtifsText(*t.program);
  // Drop the constant lines: the cases below state only the calls.
  std::string calls;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);)
    if (line.rfind("SetFragmentShaderConstantATI", 0) != 0) calls += line + "\n";
  return calls;
}

TEST(AtifsTranslate, CndAndCmp_ConditionBecomesTheLastArgument) {
  // cnd d, s0, s1, s2 = CND_ATI(s1, s2, s0); cmp likewise with CND0_ATI (10).
  EXPECT_EQ(
      Translated("texld r0, t0\ntexld r1, t1\ncnd r0.rgb, r0, r1, v0\n+cmp r0.a, r1, r0, v0\n"),
      "SampleMapATI(GL_REG_0_ATI, GL_TEXTURE0_ARB, GL_SWIZZLE_STR_ATI)\n"
      "SampleMapATI(GL_REG_1_ATI, GL_TEXTURE1_ARB, GL_SWIZZLE_STR_ATI)\n"
      "ColorFragmentOp3ATI(GL_CND_ATI, GL_REG_0_ATI, GL_NONE, GL_NONE, GL_REG_1_ATI, "
      "GL_NONE, GL_NONE, GL_PRIMARY_COLOR_ARB, GL_NONE, GL_NONE, GL_REG_0_ATI, GL_NONE, "
      "GL_NONE)\n"
      "AlphaFragmentOp3ATI(GL_CND0_ATI, GL_REG_0_ATI, GL_NONE, GL_REG_0_ATI, GL_NONE, "
      "GL_NONE, GL_PRIMARY_COLOR_ARB, GL_NONE, GL_NONE, GL_REG_1_ATI, GL_NONE, GL_NONE)\n");
}

TEST(AtifsTranslate, ModifiersMasksAndSelectors_MapOneToOne) {
  // _bx2 = BIAS|2X, 1-x = COMP, -x = NEGATE; _x4 = 4X, _sat = SATURATE; .rg = RED|GREEN;
  // .b = argRep BLUE; lrp d, f, a, b = LERP_ATI(f, a, b) (6.3, 10).
  EXPECT_EQ(Translated("texld r0, t0\ntexld r1, t1_dw.xyw\nlrp_x4_sat r0.rg, -r1_bx2.b, 1-r0, r1\n"
                       "mov r0.b, r0\nmov r0.a, r1_x2\n"),
            "SampleMapATI(GL_REG_0_ATI, GL_TEXTURE0_ARB, GL_SWIZZLE_STR_ATI)\n"
            "SampleMapATI(GL_REG_1_ATI, GL_TEXTURE1_ARB, GL_SWIZZLE_STQ_DQ_ATI)\n"
            "ColorFragmentOp3ATI(GL_LERP_ATI, GL_REG_0_ATI, GL_RED_BIT_ATI|GL_GREEN_BIT_ATI, "
            "GL_4X_BIT_ATI|GL_SATURATE_BIT_ATI, GL_REG_1_ATI, GL_BLUE, "
            "GL_BIAS_BIT_ATI|GL_2X_BIT_ATI|GL_NEGATE_BIT_ATI, GL_REG_0_ATI, GL_NONE, "
            "GL_COMP_BIT_ATI, GL_REG_1_ATI, GL_NONE, GL_NONE)\n"
            "ColorFragmentOp1ATI(GL_MOV_ATI, GL_REG_0_ATI, GL_BLUE_BIT_ATI, GL_NONE, "
            "GL_REG_0_ATI, GL_NONE, GL_NONE)\n"
            "AlphaFragmentOp1ATI(GL_MOV_ATI, GL_REG_0_ATI, GL_NONE, GL_REG_1_ATI, GL_NONE, "
            "GL_2X_BIT_ATI)\n");
}

TEST(AtifsTranslate, Phase_RoutesPhaseOneRegistersIntoPassTwo) {
  // Registers cross into pass 2 only through PassTexCoordATI(REG_x, REG_x, STR) (2.5, 10); the
  // dependent read is SampleMapATI(REG_2, REG_0).
  EXPECT_EQ(Translated("texcrd r0.rgb, t0\ntexld r1, t1\nadd r0.rgb, r0, r1\nphase\n"
                       "texld r2, r0\nmul r0, r2, v0\n"),
            "PassTexCoordATI(GL_REG_0_ATI, GL_TEXTURE0_ARB, GL_SWIZZLE_STR_ATI)\n"
            "SampleMapATI(GL_REG_1_ATI, GL_TEXTURE1_ARB, GL_SWIZZLE_STR_ATI)\n"
            "ColorFragmentOp2ATI(GL_ADD_ATI, GL_REG_0_ATI, GL_NONE, GL_NONE, GL_REG_0_ATI, "
            "GL_NONE, GL_NONE, GL_REG_1_ATI, GL_NONE, GL_NONE)\n"
            "SampleMapATI(GL_REG_2_ATI, GL_REG_0_ATI, GL_SWIZZLE_STR_ATI)\n"
            "PassTexCoordATI(GL_REG_0_ATI, GL_REG_0_ATI, GL_SWIZZLE_STR_ATI)\n"
            "PassTexCoordATI(GL_REG_1_ATI, GL_REG_1_ATI, GL_SWIZZLE_STR_ATI)\n"
            "ColorFragmentOp2ATI(GL_MUL_ATI, GL_REG_0_ATI, GL_NONE, GL_NONE, GL_REG_2_ATI, "
            "GL_NONE, GL_NONE, GL_PRIMARY_COLOR_ARB, GL_NONE, GL_NONE)\n"
            "AlphaFragmentOp2ATI(GL_MUL_ATI, GL_REG_0_ATI, GL_NONE, GL_REG_2_ATI, GL_NONE, "
            "GL_NONE, GL_PRIMARY_COLOR_ARB, GL_NONE, GL_NONE)\n");
}

TEST(AtifsTranslate, AlphaReadingItsOwnColourResult_RunsFirst) {
  // 6.6: an instruction reads before it writes; Mesa evaluates a pair colour-then-alpha, so the
  // alpha half (r0.b * r1.a) is emitted first, as its own pair (docs/atifs-peer.md D5).
  EXPECT_EQ(Translated("texld r0, t0\ntexld r1, t1\nmul r0, r0.b, r1\n"),
            "SampleMapATI(GL_REG_0_ATI, GL_TEXTURE0_ARB, GL_SWIZZLE_STR_ATI)\n"
            "SampleMapATI(GL_REG_1_ATI, GL_TEXTURE1_ARB, GL_SWIZZLE_STR_ATI)\n"
            "AlphaFragmentOp2ATI(GL_MUL_ATI, GL_REG_0_ATI, GL_NONE, GL_REG_0_ATI, GL_BLUE, "
            "GL_NONE, GL_REG_1_ATI, GL_NONE, GL_NONE)\n"
            "ColorFragmentOp2ATI(GL_MUL_ATI, GL_REG_0_ATI, GL_NONE, GL_NONE, GL_REG_0_ATI, "
            "GL_BLUE, GL_NONE, GL_REG_1_ATI, GL_NONE, GL_NONE)\n");
}

TEST(AtifsTranslate, Unsupported_SaysWhy) {
  EXPECT_NE(Translated("texld r0, t0\ntexkill t1\nmov r0, r0\n").find("unsupported: "),
            std::string::npos);
  EXPECT_NE(Translated("texld r0, t0\nmul r0, r0, v1\n").find("secondary alpha"),
            std::string::npos);
}

// --- fixtures -----------------------------------------------------------------------------------

// What each ps.1.4 fixture is expected to give (docs/atifs-peer.md, table "Fixtures").
// Tolerance: |atifs - reference| <= abs + rel * |reference| per channel, derived in the doc from
// the float operations whose rounding differs (Mesa fuses MAD, lowers LERP and DOT, multiplies by
// a reciprocal for _dw/_dz); 0 where both sides compute the same IEEE operations.
struct Tolerance {
  double abs;
  double rel;
};
struct FixtureRow {
  const char* file;  // under fixtures/shaders/
  Tolerance exact;   // AtiTexels::kExactFloat: the shader arithmetic alone
  Tolerance rgba8;   // AtiTexels::kRgba8: plus llvmpipe's texel conversion
};
// Bounds derived in docs/atifs-peer.md "Tolerances" (u = 2^-24, the unit roundoff of [0.5, 1)).
constexpr double kU = 1.0 / (1 << 24);
constexpr double kChain = 1.0 / (1 << 16);  // 8 r dz / z over the m = 8 chains, see the doc
constexpr FixtureRow kFixtures[] = {
    // selects of inputs and an exact _bias: bit-equal; rgba8: the selected texel's 1 ulp
    {"ps14_cnd_cmp.psh", {0, 0}, {kU, 0}},
    // coordinates differ in ulps only, never by a texel (min distance 1/16320): bit-equal
    {"ps14_dependent_read.psh", {0, 0}, {2 * kU, 0}},
    // lowered LERP and a fused mad_d4: <= 8 u at |r| <= 1; rgba8 adds 8 u through _x8 / lrp
    {"ps14_masks.psh", {8 * kU, 0}, {16 * kU, 0}},
    // one mad; rgba8: u (|a| + |b|) + 2 ulp of a result in [1, 2) = 5 u
    {"ps14_modulate.psh", {0, 0}, {5 * kU, 0}},
    // x (1/q) vs x / q moves coordinates by ulps only: bit-equal; rgba8: a product, 3 u
    {"ps14_projected.psh", {0, 0}, {3 * kU, 0}},
    // fdot3 / fused mad differ by ulps, amplified by the x4 chain
    {"generated/phong_perpixel_m8_r200.psh", {kChain, kChain}, {2 * kChain, 2 * kChain}},
    // c1.a stored as (c + 1) / 2: one rounding of c + 1, amplified by the x8 chain
    {"generated/plain_n100_m8_x8_r200.psh", {kChain, kChain}, {2 * kChain, 2 * kChain}},
};

bool IsPs14(const std::string& text) {
  ParseResult p = Parse(text, "probe");
  return p.program && p.program->version.Number() == 14;
}

TEST(AtifsFixtures, EveryPs14FixtureHasARow) {
  const auto root = std::filesystem::path(PS1X_SOURCE_DIR) / "fixtures" / "shaders";
  if (!std::filesystem::exists(root)) GTEST_SKIP() << "no fixtures";
  for (const auto& entry : std::filesystem::recursive_directory_iterator(root)) {
    if (entry.path().extension() != ".psh" || !IsPs14(ReadText(entry.path()))) continue;
    const std::string rel = std::filesystem::relative(entry.path(), root).generic_string();
    bool listed = false;
    for (const auto& row : kFixtures) listed = listed || rel == row.file;
    EXPECT_TRUE(listed) << rel << " is ps.1.4 but has no row in kFixtures / docs/atifs-peer.md";
  }
}

TEST_F(Atifs, Fixtures_AgreeWithTheFloatReferenceWithinTheDocumentedTolerance) {
  const auto root = std::filesystem::path(PS1X_SOURCE_DIR) / "fixtures" / "shaders";
  const ShaderInputs in = PeerInputs();
  std::printf("%-40s %-6s %10s %10s %9s  per channel\n", "fixture", "texels", "max |d|", "max rel",
              "differing");
  for (const auto& row : kFixtures) {
    const auto path = root / row.file;
    if (!std::filesystem::exists(path)) {
      ADD_FAILURE() << row.file << " listed but missing";
      continue;
    }
    auto p = Front(ReadText(path), row.file);
    if (!p) continue;
    for (AtiTexels texels : {AtiTexels::kExactFloat, AtiTexels::kRgba8}) {
      const bool exact = texels == AtiTexels::kExactFloat;
      const Tolerance tol = exact ? row.exact : row.rgba8;
      PeerRun run = RunPeer(*s_renderer, *p, in, {}, texels);
      ASSERT_TRUE(run.ok) << row.file << ": " << run.why;
      const auto& ch = run.cmp.max_abs_channel;
      std::printf("%-40s %-6s %10.3g %10.3g %5d/%d  %.3g %.3g %.3g %.3g\n", row.file,
                  exact ? "exact" : "rgba8", run.cmp.max_abs, run.cmp.max_rel, run.cmp.differing,
                  kWidth * kHeight, ch[0], ch[1], ch[2], ch[3]);
      if (exact)
        for (const auto& note : run.program.notes) std::printf("    note: %s\n", note.c_str());
      int failures = 0;
      for (size_t i = 0; i < run.cmp.atifs.size(); ++i) {
        for (int c = 0; c < 4; ++c) {
          const double a = run.cmp.atifs[i][c], r = run.cmp.reference[i][c];
          if (std::fabs(a - r) <= tol.abs + tol.rel * std::fabs(r)) continue;
          if (++failures <= 3)
            ADD_FAILURE() << row.file << (exact ? " (exact texels)" : " (rgba8)") << " pixel ("
                          << i % kWidth << ", " << i / kWidth << ") channel " << c << ": ATI_fs "
                          << a << ", reference " << r;
        }
      }
    }
  }
}

// --- documented differences, each asserted as explained ------------------------------------------

TEST_F(Atifs, AlphaAfterPhase_MesaKeepsThePhaseOneAlphaTheReferenceZeroesIt) {
  // docs/hardware.md 2.5: crossing `phase` destroys every r#'s alpha (the reference: 0); ATI_fs
  // makes the 4th loopback component undefined, and Mesa's STR swizzle passes it through.
  auto p = Front(
      "ps.1.4\ndef c0, 0.25, 0.5, 0.75, 0.625\ntexld r1, t1\nmov r0, c0\nphase\n"
      "texld r2, t2\nmul r0.rgb, r0, r2\n",
      "alpha_phase.psh");
  ASSERT_TRUE(p);
  PeerRun run = RunPeer(*s_renderer, *p, PeerInputs());
  ASSERT_TRUE(run.ok) << run.why;
  for (size_t i = 0; i < run.cmp.atifs.size(); ++i) {
    for (int c = 0; c < 3; ++c) EXPECT_EQ(run.cmp.atifs[i][c], run.cmp.reference[i][c]) << i;
    EXPECT_EQ(run.cmp.reference[i].w, 0.0f) << i;
    EXPECT_EQ(run.cmp.atifs[i].w, 0.625f) << i;
  }
}

TEST_F(Atifs, TexcrdFourthChannel_MesaPassesQTheReferenceWritesZero) {
  // 5.2: texcrd's 4th channel is undefined (the reference: 0). PassTexCoordATI with
  // SWIZZLE_STR_ATI leaves (s, t, r, undefined) (ATIFS table 3.20); Mesa passes q through.
  auto p = Front("ps.1.4\ntexcrd r0, t0\n", "texcrd4.psh");
  ASSERT_TRUE(p);
  const ShaderInputs in = PeerInputs();
  PeerRun run = RunPeer(*s_renderer, *p, in);
  ASSERT_TRUE(run.ok) << run.why;
  for (size_t i = 0; i < run.cmp.atifs.size(); ++i) {
    for (int c = 0; c < 3; ++c) EXPECT_EQ(run.cmp.atifs[i][c], run.cmp.reference[i][c]) << i;
    EXPECT_EQ(run.cmp.reference[i].w, 0.0f) << i;
    EXPECT_EQ(run.cmp.atifs[i].w, in.pixels.texcoord[0][i].w) << i;
  }
}

TEST_F(Atifs, RegisterRange_NoClampAtEightOnEitherSide) {
  // ATIFS: "internal precision allows values in the range [-8, 8]" (R200 clamps, 8); Mesa's
  // translation has no clamp and neither has the `float` profile: 1 x8 = 8, 8 * 8 x8 = 512.
  auto p = Front("ps.1.4\ndef c0, 1, 1, 1, 1\nmov_x8 r0, c0\nmul_x8 r0, r0, r0\n", "range.psh");
  ASSERT_TRUE(p);
  PeerRun run = RunPeer(*s_renderer, *p, PeerInputs());
  ASSERT_TRUE(run.ok) << run.why;
  for (size_t i = 0; i < run.cmp.atifs.size(); ++i) {
    EXPECT_EQ(run.cmp.atifs[i], glm::vec4(512.0f)) << i;
    EXPECT_EQ(run.cmp.reference[i], glm::vec4(512.0f)) << i;
  }
}

TEST_F(Atifs, OffGridColours_DifferByTheReferencesEightBitIteration) {
  // The `float` profile iterates v# at 8 bits (fixed_point ColorValue, docs/hardware.md 2.2);
  // ATI_fs gets the float colour. mad r0, r0, r1, v0 adds v0, so the difference is v0's
  // rounding to k/255: at most 0.5/255 (+ the fused mad's rounding), and not zero.
  auto p = Front(ReadText(std::filesystem::path(PS1X_SOURCE_DIR) / "fixtures" / "shaders" /
                          "ps14_modulate.psh"),
                 "ps14_modulate.psh");
  ASSERT_TRUE(p);
  ShaderInputs in = PeerInputs();
  for (size_t i = 0; i < in.pixels.color[0].size(); ++i)
    in.pixels.color[0][i] =
        glm::vec4(0.3f + 0.001f * static_cast<float>(i % 97), 0.7f, 0.1234f, 0.5f);
  PeerRun run = RunPeer(*s_renderer, *p, in);
  ASSERT_TRUE(run.ok) << run.why;
  EXPECT_GT(run.cmp.max_abs, 1e-4);
  EXPECT_LE(run.cmp.max_abs, 0.5 / 255 + 2.4e-7);
}

TEST_F(Atifs, PairHazard_MesaEvaluatesColourBeforeAlpha) {
  // 6.6: both halves of a pair read before either writes, so r0.a gets the texel's blue. Mesa's
  // compile_instruction runs the colour op first: as one pair, the alpha op sees the product.
  // The translator splits such a pair (alpha first), which restores the D3D result.
  auto p = Front("ps.1.4\ntexld r0, t0\ntexld r1, t1\nmul r0.rgb, r0, r1\n+mov r0.a, r0.b\n",
                 "hazard.psh");
  ASSERT_TRUE(p);
  const ShaderInputs in = PeerInputs();
  PeerRun split = RunPeer(*s_renderer, *p, in);
  ASSERT_TRUE(split.ok) << split.why;
  AtifsOptions paired;
  paired.split_pair_hazards = false;
  PeerRun one = RunPeer(*s_renderer, *p, in, paired);
  ASSERT_TRUE(one.ok) << one.why;
  int alpha_differs = 0;
  for (size_t i = 0; i < split.cmp.atifs.size(); ++i) {
    EXPECT_EQ(split.cmp.atifs[i], split.cmp.reference[i]) << i;
    EXPECT_EQ(one.cmp.atifs[i].w, one.cmp.atifs[i].z) << i << ": alpha = the new blue";
    alpha_differs += one.cmp.atifs[i].w != one.cmp.reference[i].w;
  }
  EXPECT_GT(alpha_differs, 0);
}

TEST_F(Atifs, NegativeConstants_RawValuesWorkOnMesaAndTheEncodingCostsOneRounding) {
  // ATIFS constants are [0,1]; Mesa neither clamps nor checks (atifragshader.c
  // SetFragmentShaderConstantATI), so the raw -0.5 gives the exact result; the conformant
  // (c + 1) / 2 with BIAS|2X gives 2 (0.25 - 0.5) = -0.5 exactly too (0.25 is exact).
  auto p = Front("ps.1.4\ndef c0, -0.5, 0.25, -1, 1\ntexld r0, t0\nadd r0, r0, c0\n", "neg.psh");
  ASSERT_TRUE(p);
  const ShaderInputs in = PeerInputs();
  AtifsOptions raw;
  raw.constants = AtiConstantEncoding::kRaw;
  for (const AtifsOptions& o : {AtifsOptions{}, raw}) {
    PeerRun run = RunPeer(*s_renderer, *p, in, o);
    ASSERT_TRUE(run.ok) << run.why;
    EXPECT_EQ(run.cmp.differing, 0) << AtifsText(run.program);
  }
  // The x8 chain's only difference is that encoding: raw, it is bit-equal; encoded, c1.a is off
  // by <= 2^-25 and the chain turns that into <= 8 r dz / z with dz = 8 * 2^-25 (the doc).
  auto chain = Front(ReadText(std::filesystem::path(PS1X_SOURCE_DIR) / "fixtures" / "shaders" /
                              "generated" / "plain_n100_m8_x8_r200.psh"),
                     "plain_n100_m8_x8_r200.psh");
  ASSERT_TRUE(chain);
  PeerRun encoded = RunPeer(*s_renderer, *chain, in);
  PeerRun as_is = RunPeer(*s_renderer, *chain, in, raw);
  ASSERT_TRUE(encoded.ok && as_is.ok) << encoded.why << as_is.why;
  EXPECT_EQ(as_is.cmp.differing, 0);
  EXPECT_GT(encoded.cmp.differing, 0);
  for (size_t i = 0; i < encoded.cmp.atifs.size(); ++i) {
    for (int c = 0; c < 4; ++c) {
      const double r = encoded.cmp.reference[i][c];
      const double z = std::pow(r / (1 << 21), 1.0 / 8);  // r = 8^7 z^8
      const double dz = 8 * std::ldexp(1.0, -25);
      EXPECT_LE(std::fabs(encoded.cmp.atifs[i][c] - r), z > 0 ? 8 * r * dz / z * 1.01 : 0)
          << i << " " << c;
    }
  }
}

}  // namespace
}  // namespace ps1x::gl
