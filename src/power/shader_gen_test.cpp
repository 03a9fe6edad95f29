#include "power/shader_gen.h"

#include <gtest/gtest.h>

#include <cmath>

#include "power/chain_eval.h"
#include "power/fit.h"

#ifdef PS1X_POWER_HAVE_PARSER
#include "asm/parser.h"
#endif
#ifdef PS1X_POWER_HAVE_VALIDATOR
#include "validate/validate.h"
#endif
#ifdef PS1X_POWER_HAVE_REFERENCE
#include "reference/interpreter.h"
#endif

namespace ps1x::power {
namespace {

ShaderOptions Options(ShaderUse use, std::optional<double> n, int m, const char* profile) {
  ShaderOptions o;
  o.use = use;
  o.n = n;
  o.m = m;
  o.profile = *FindBuiltinProfile(profile);
  o.n_step = 16;  // coarse per-pixel sampling keeps the tests fast; the CLI samples every integer
  return o;
}

std::optional<GeneratedShader> Generate(const ShaderOptions& o, Diagnostics* d = nullptr) {
  Diagnostics local;
  return GeneratePowerShader(o, d ? d : &local);
}

TEST(ShaderGen, PhongSeedLayout_PerPixelM8) {
  auto g = Generate(Options(ShaderUse::kPhong, std::nullopt, 8, "nv2x"));
  ASSERT_TRUE(g);
  EXPECT_EQ(g->version, 11);
  // Listing 14's budget: 1 dp3, 4 co-issued pairs, 2 closing slots; 3 texture stages.
  EXPECT_EQ(g->arithmetic_slots, 7);
  EXPECT_EQ(g->texture_stages, 3);
  // c0.a = K^(-1/8) = 0.0743254 (docs/technique.md 3); the chain starts with the per-pixel mad.
  EXPECT_NE(g->text.find("0.0743254"), std::string::npos) << g->text;
  EXPECT_NE(g->text.find("+ mad_x4_sat r1.a, -t0.a, 1-r1.a, c0.a"), std::string::npos) << g->text;
  EXPECT_NE(g->text.find("+ mul_x4 r1.a, r1.a, r1.a"), std::string::npos);
}

TEST(ShaderGen, SlotCounts) {
  struct Case {
    ShaderUse use;
    int m;
    const char* profile;
    int slots;
  };
  for (Case c : {Case{ShaderUse::kPlain, 8, "nv2x", 5}, Case{ShaderUse::kPlain, 8, "r200", 4},
                 Case{ShaderUse::kPlain, 1, "nv2x", 2}, Case{ShaderUse::kPhong, 16, "nv2x", 8},
                 Case{ShaderUse::kStep, 8, "nv2x", 7}, Case{ShaderUse::kSpot, 8, "nv2x", 6}}) {
    auto g = Generate(Options(c.use, std::nullopt, c.m, c.profile));
    ASSERT_TRUE(g) << ShaderUseName(c.use) << " m=" << c.m;
    EXPECT_EQ(g->arithmetic_slots, c.slots) << ShaderUseName(c.use) << " m=" << c.m << "\n"
                                            << g->text;
  }
}

TEST(ShaderGen, Refusals) {
  struct Case {
    ShaderOptions o;
    const char* code;
  };
  ShaderOptions x8 = Options(ShaderUse::kPlain, 100, 8, "nv2x");
  x8.chain = UniformChain(8, 3);
  for (const Case& c : {Case{Options(ShaderUse::kPlain, 117, 8, "nv2x"), "T040"},
                        Case{Options(ShaderUse::kPlain, 7, 8, "nv2x"), "T040"},
                        Case{Options(ShaderUse::kPlain, NAN, 8, "nv2x"), "T040"},
                        Case{Options(ShaderUse::kPhong, 200, 32, "nv2x"), "T041"},
                        Case{Options(ShaderUse::kPlain, 16, 6, "nv2x"), "T042"}, Case{x8, "T042"},
                        Case{Options(ShaderUse::kStep, 40, 32, "nv2x"), "T041"}}) {
    Diagnostics d;
    EXPECT_FALSE(GeneratePowerShader(c.o, &d));
    ASSERT_FALSE(d.empty());
    EXPECT_EQ(d.back().code, c.code) << d.back().message;
  }
  // _x8 is fine on ps.1.4 (r200 defaults to it).
  ShaderOptions r = x8;
  r.profile = *FindBuiltinProfile("r200");
  auto g = Generate(r);
  ASSERT_TRUE(g);
  EXPECT_EQ(g->version, 14);
}

TEST(ShaderGen, OptimizedConstantsNeverWorse) {
  ShaderOptions o = Options(ShaderUse::kPlain, 100, 8, "nv2x");
  o.optimize = true;
  auto g = Generate(o);
  ASSERT_TRUE(g);
  EXPECT_LE(g->quantized_error, g->float_fit_quantized_error);
  // The written def values quantize back to the constants whose error is reported.
  const Profile& p = o.profile;
  double worst = 0;
  for (int k = 0; k < 256; ++k)
    worst = std::max(
        worst, std::fabs(EvalUniformChain(k, ConstantValue(g->a_prime, p),
                                          ConstantValue(g->b_prime, p), UniformChain(8, 2), p) /
                             255.0 -
                         std::pow(k / 255.0, 100.0)));
  EXPECT_DOUBLE_EQ(worst, g->quantized_error);
}

// Every use, m, exponent form and version: parses and (when the validator exists) validates.
TEST(ShaderGen, GeneratedShadersParseAndValidate) {
#ifndef PS1X_POWER_HAVE_PARSER
  GTEST_SKIP() << "parser not built yet";
#else
  for (const char* profile : {"nv2x", "r200"})
    for (ShaderUse use : {ShaderUse::kPlain, ShaderUse::kPhong, ShaderUse::kStep, ShaderUse::kSpot})
      for (int m : {1, 2, 8, 16})
        for (bool per_pixel : {false, true}) {
          ShaderOptions o =
              Options(use, per_pixel ? std::nullopt : std::optional<double>(m + 0.5), m, profile);
          o.n_max = m + 1;  // the text does not depend on the range; a short one is fast
          Diagnostics d;
          auto g = GeneratePowerShader(o, &d);
          std::string what = std::string(profile) + " " + ShaderUseName(use) +
                             " m=" + std::to_string(m) + (per_pixel ? " per-pixel" : "");
          if (!g) {
            // Nothing up to m = 16 runs out of slots (step on ps.1.1 with m = 16 needs all 8).
            ADD_FAILURE() << what << ": " << FormatDiagnostic(d.back());
            ASSERT_FALSE(d.empty()) << what;
            EXPECT_EQ(d.back().code, "T041") << what << ": " << d.back().message;
            continue;
          }
          ParseResult pr = Parse(g->text, "gen.psh");
          ASSERT_TRUE(pr.program) << what << "\n" << g->text;
          EXPECT_FALSE(HasErrors(pr.diagnostics))
              << what << "\n"
              << (pr.diagnostics.empty() ? "" : FormatDiagnostic(pr.diagnostics[0])) << "\n"
              << g->text;
#ifdef PS1X_POWER_HAVE_VALIDATOR
          ValidationResult v = Validate(*pr.program, &o.profile);
          EXPECT_TRUE(v.valid()) << what << "\n"
                                 << (v.diagnostics.empty() ? ""
                                                           : FormatDiagnostic(v.diagnostics[0]))
                                 << "\n"
                                 << g->text;
          EXPECT_EQ(v.report.arith.used, g->arithmetic_slots) << what;
#endif
        }
#endif
}

#if defined(PS1X_POWER_HAVE_PARSER) && defined(PS1X_POWER_HAVE_VALIDATOR) && \
    defined(PS1X_POWER_HAVE_REFERENCE)
// A 256x1 frame: pixel x samples texel x of a ramp on stage 0 (x = k/255 in every channel) and,
// per-pixel, the A' texel on stage 1.
ShaderInputs RampInputs(std::optional<int> a_texel) {
  ShaderInputs in;
  in.pixels.width = 256;
  in.pixels.height = 1;
  for (int s = 0; s < 2; ++s) {
    in.pixels.texcoord[s].resize(256);
    for (int x = 0; x < 256; ++x)
      in.pixels.texcoord[s][x] = glm::vec4((static_cast<float>(x) + 0.5f) / 256, 0.5f, 0, 1);
  }
  auto bind = [&](int s, auto texel) {
    StageBinding& b = in.stages[s];
    b.bound = true;
    b.sampler.wrap = Wrap::kClamp;
    b.texture.width = 256;
    b.texture.height = 1;
    b.texture.texels.resize(4 * 256);
    for (int x = 0; x < 256; ++x)
      for (int c = 0; c < 4; ++c) b.texture.texels[4 * x + c] = static_cast<uint8_t>(texel(x, c));
  };
  bind(0, [](int x, int c) { return c == 3 ? 255 : x; });
  if (a_texel) bind(1, [&](int, int) { return *a_texel; });
  return in;
}

// The reference interpreter (an independent engine) computes the same chain as chain_eval.
TEST(ShaderGen, PlainShaderOnReference_MatchesChainEval) {
  for (const char* profile : {"nv2x", "r200", "d3d8-min"})
    for (bool per_pixel : {false, true}) {
      ShaderOptions o = Options(ShaderUse::kPlain,
                                per_pixel ? std::nullopt : std::optional<double>(100), 8, profile);
      auto g = Generate(o);
      ASSERT_TRUE(g) << profile;
      ParseResult pr = Parse(g->text, "gen.psh");
      ASSERT_TRUE(pr.program);
      ValidationResult v = Validate(*pr.program, &o.profile);
      ASSERT_TRUE(v.valid() && v.report.plan) << profile << "\n" << g->text;
      const int a_texel = 219;  // A' for n = 100 (translate_test.cpp)
      ReferenceOutput out =
          RunReference(*pr.program, *v.report.plan, o.profile,
                       RampInputs(per_pixel ? std::optional<int>(a_texel) : std::nullopt));
      ASSERT_EQ(out.result.r0.values.size(), 256u) << profile;
      const Profile& p = o.profile;
      ModifierChain chain = UniformChain(8, 2);
      for (int k = 0; k < 256; ++k) {
        double x = TexelValue(k, p);
        double want = per_pixel ? EvalPerPixelChain(x, TexelValue(a_texel, p),
                                                    ConstantValue(g->c, p), chain, p)
                                : EvalUniformChain(x, ConstantValue(g->a_prime, p),
                                                   ConstantValue(g->b_prime, p), chain, p);
        for (int c = 0; c < 4; ++c)
          ASSERT_EQ(out.result.r0.values[k][c], want)
              << profile << " k=" << k << " c=" << c << (per_pixel ? " per-pixel" : "");
      }
    }
}
#endif

}  // namespace
}  // namespace ps1x::power
