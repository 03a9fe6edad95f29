// Differential tests of the glsl/ quantized helpers against docs/arithmetic.md, evaluated here
// in int64 (an independent statement: it does not share code with glsl/ or src/reference).
// One case per pixel of one pass (glsl/test_arith.frag); every pixel is compared exactly.
//   nv2x (D = 255) and d3d8-min (D = 256): exhaustive over the register range for one source,
//     all pairs for two, with every modifier combination, shift and _sat cycled through;
//   r200 (D = 4096): adversarial - the largest magnitudes (products past 2^34, dp4 _x8 past
//     2^41), ties of nearest rounding, negative truncation - plus random full-range cases.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <random>
#include <sstream>

#include "gl/gl_test_util.h"
#include "profile/profile.h"
#if PS1X_GL_HAS_REFERENCE
#include "reference/arith.h"
#include "reference/fixed_point.h"
#endif

namespace ps1x::gl {
namespace {

using testing::GlHarness;
using Vec = std::array<int64_t, 4>;

// The harness's op numbering (glsl/test_arith.frag).
enum Op { kMov, kAdd, kSub, kMul, kMad, kLrp, kDp3, kDp4, kCnd, kCmp, kBem, kSource, kOpCount };
constexpr const char* kOpNames[] = {"mov", "add", "sub", "mul", "mad", "lrp",
                                    "dp3", "dp4", "cnd", "cmp", "bem", "source"};
// Source modifier bits (glsl/test_arith.frag).
enum : int { kInvert = 1, kBias = 2, kBx2 = 4, kX2 = 8, kNegate = 16, kModCount = 32 };
constexpr int kShiftCount = 7;  // none x2 x4 x8 d2 d4 d8

struct Case {
  Op op = kMov;
  std::array<int, 3> mods{};
  int shift = 0;
  bool sat = false;
  std::array<Vec, 3> k{};  // k[2] holds the matrix counts for bem
};

struct Expected {
  Vec result{}, flags{}, rounded{};
  std::array<bool, 4> tie{};       // nearest rounding met an exact half
  std::array<bool, 4> neg_frac{};  // negative, non-integral exact value
};

int64_t FloorDiv(int64_t n, int64_t d) {
  int64_t q = n / d;
  if (n % d != 0 && ((n < 0) != (d < 0))) --q;
  return q;
}

// docs/arithmetic.md step 3 (docs/hardware.md 6.3), in half-steps.
int64_t Modify(int64_t k, int bits, const Profile& p) {
  const int64_t d = p.grid_denominator;
  int64_t h = 2 * k;
  if (p.unsigned_mapping_clamps && (bits & (kInvert | kBias | kBx2))) {
    h = std::max<int64_t>(h, 0);
    if (bits & kInvert) h = std::min<int64_t>(h, 2 * d);
  }
  if (bits & kInvert) h = 2 * d - h;
  if (bits & kBias) h = h - d;
  if (bits & kBx2) h = 2 * (h - d);
  if (bits & kX2) h = 2 * h;
  if (bits & kNegate) h = -h;
  return h;
}

// Steps 3-8 for one case.
Expected Evaluate(const Case& c, const Profile& p) {
  const int64_t d = p.grid_denominator;
  std::array<Vec, 3> h{};
  for (int s = 0; s < 3; ++s)
    for (int i = 0; i < 4; ++i) h[s][i] = Modify(c.k[s][i], c.mods[s], p);
  const Vec& m = c.k[2];  // bem matrix counts, unmodified
  Expected e;
  for (int i = 0; i < 4; ++i) {
    // Step 4: the real value as numerator n over denominator q.
    int64_t n = 0, q = 4 * d * d;
    const int64_t h0 = h[0][i], h1 = h[1][i], h2 = h[2][i];
    switch (c.op) {
      case kMov: n = h0, q = 2 * d; break;
      case kAdd: n = h0 + h1, q = 2 * d; break;
      case kSub: n = h0 - h1, q = 2 * d; break;
      case kMul: n = h0 * h1; break;
      case kMad: n = h0 * h1 + 2 * d * h2; break;
      case kLrp: n = h0 * h1 + (2 * d - h0) * h2; break;
      case kDp3: n = h[0][0] * h[1][0] + h[0][1] * h[1][1] + h[0][2] * h[1][2]; break;
      case kDp4:
        n = h[0][0] * h[1][0] + h[0][1] * h[1][1] + h[0][2] * h[1][2] + h[0][3] * h[1][3];
        break;
      case kCnd: n = h0 > d ? h1 : h2, q = 2 * d; break;
      case kCmp: n = h0 >= 0 ? h1 : h2, q = 2 * d; break;
      case kBem:
        // s0 + M s1 with M = m / D and s = h / 2D: (D h0 + m00 h1r + m10 h1g) / (2 D^2) for r,
        // (D h0 + m01 h1r + m11 h1g) / (2 D^2) for g; b and a pass s0 through.
        q = 2 * d * d;
        n = d * h0;
        if (i == 0) n += m[0] * h[1][0] + m[2] * h[1][1];
        if (i == 1) n += m[1] * h[1][0] + m[3] * h[1][1];
        break;
      case kSource: n = h0, q = 1; break;
      case kOpCount: break;
    }
    // Step 5: shift (the harness's `source` shows the half-steps unshifted).
    if (c.op != kSource && c.shift >= 1 && c.shift <= 3) n <<= c.shift;
    if (c.op != kSource && c.shift >= 4) q <<= (c.shift - 3);
    // Step 6: round once to the grid. n / q is the real value, so the exact count is
    // n D / q (below 2^53 here: |n| < 2^41, D <= 4096).
    int64_t k = 0;
    const int64_t nd = c.op == kSource ? n : n * d;
    if (c.op == kSource) {
      k = n;
    } else if (p.rounding == Rounding::kNearest) {
      k = FloorDiv(2 * nd + q, 2 * q);
      e.tie[i] = (2 * nd + q) % (2 * q) == 0;
    } else {
      k = FloorDiv(nd, q);
    }
    e.neg_frac[i] = nd < 0 && nd % q != 0;
    e.rounded[i] = k;
    // Step 7: _sat; step 8: range clamp.
    int64_t v = k, flags = 0;
    if (c.sat) {
      v = std::clamp<int64_t>(v, 0, d);
      if (v != k) flags |= 1;
    }
    const int64_t clamped = std::clamp<int64_t>(v, p.range_min, p.range_max);
    if (clamped != v) flags |= 2;
    e.result[i] = clamped;
    e.flags[i] = flags;
  }
  return e;
}

#if PS1X_GL_HAS_REFERENCE
// The same case through the CPU reference interpreter's arithmetic (src/reference), the peer
// implementation every engine must match (CONTRIBUTING.md style rule 4: C++ and GLSL agree).
// Returns the result and saturated + 2 clipped per component; the harness's `source` op has no
// peer.
bool EvaluateWithReference(const Case& c, const Profile& p, Vec* result, Vec* flags) {
  constexpr Opcode kOpcodes[] = {Opcode::kMov, Opcode::kAdd, Opcode::kSub, Opcode::kMul,
                                 Opcode::kMad, Opcode::kLrp, Opcode::kDp3, Opcode::kDp4,
                                 Opcode::kCnd, Opcode::kCmp, Opcode::kBem};
  if (c.op == kSource) return false;
  auto ir_mods = [](int bits) {
    uint8_t m = 0;
    if (bits & kInvert) m |= kModInvert;
    if (bits & kBias) m |= kModBias;
    if (bits & kBx2) m |= kModBx2;
    if (bits & kX2) m |= kModX2;
    if (bits & kNegate) m |= kModNegate;
    return m;
  };
  ref::ArithArgs<ref::Exact> args;
  for (int s = 0; s < 3; ++s)
    for (int j = 0; j < 4; ++j)
      args.src[s][j] = ref::ModifiedExact(static_cast<double>(c.k[s][j]), ir_mods(c.mods[s]), p);
  for (int j = 0; j < 4; ++j) args.bump[j] = {c.k[2][j], p.grid_denominator};
  const auto value = ref::EvalArith(kOpcodes[c.op], args);
  const int shift = c.shift <= 3 ? c.shift : 3 - c.shift;
  for (int j = 0; j < 4; ++j) {
    const ref::Finished f = ref::FinishExact(value[j], shift, c.sat, p);
    (*result)[j] = static_cast<int64_t>(f.value);
    (*flags)[j] = (f.saturated ? 1 : 0) + (f.clipped ? 2 : 0);
  }
  return true;
}
#endif

std::string Describe(const Case& c) {
  std::ostringstream s;
  s << kOpNames[c.op] << " mods=" << c.mods[0] << "," << c.mods[1] << "," << c.mods[2]
    << " shift=" << c.shift << " sat=" << c.sat;
  for (int i = 0; i < 3; ++i)
    s << " k" << i << "=(" << c.k[i][0] << "," << c.k[i][1] << "," << c.k[i][2] << "," << c.k[i][3]
      << ")";
  return s.str();
}

struct Coverage {
  int64_t compared = 0, ties = 0, negative_ties = 0, negative_fractions = 0, clipped = 0;
  int64_t past_2_24 = 0;      // rounded counts whose exact numerator exceeds float's integers
  int64_t peer_compared = 0;  // cases also checked against src/reference
};

class Arith : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { s_harness = std::make_unique<GlHarness>(); }
  static void TearDownTestSuite() { s_harness.reset(); }

  // Renders every case as one pixel and compares all four outputs exactly.
  // narrow: the operations through their one-int forms (glsl/ops.glsl ps_nop_*), which the
  // emitter uses where its bound allows; small grids are always inside it.
  Coverage RunCases(const Profile& profile, const std::vector<Case>& cases, bool narrow = false) {
    Coverage cov;
    GlHarness& h = *s_harness;
    EXPECT_NE(h.context, nullptr) << h.reason;
    if (!h.context) return cov;
    std::string why;
    EXPECT_TRUE(GlArithmeticExact(profile, &why)) << why;
    const GlProgram* program = h.Program(FragmentPrelude(profile), "test_arith.frag");
    if (!program) return cov;

    const int w = 1021;  // prime: rows never line up with the case structure
    const int rows = static_cast<int>((cases.size() + w - 1) / w);
    const size_t n = static_cast<size_t>(w) * static_cast<size_t>(rows);
    std::array<std::vector<glm::vec4>, 4> in;
    for (auto& v : in) v.assign(n, glm::vec4(0));
    for (size_t i = 0; i < cases.size(); ++i) {
      const Case& c = cases[i];
      for (int s = 0; s < 3; ++s)
        for (int j = 0; j < 4; ++j) in[s][i][j] = static_cast<float>(c.k[s][j]);
      in[3][i] = glm::vec4(static_cast<float>(c.mods[0]), static_cast<float>(c.mods[1]),
                           static_cast<float>(c.mods[2]),
                           static_cast<float>(c.shift + 7 * (c.sat ? 1 : 0) +
                                              14 * (c.op + (narrow && c.op < kBem ? 12 : 0))));
    }
    std::array<std::unique_ptr<FloatTexture>, 4> inputs, outputs;
    for (int i = 0; i < 4; ++i) {
      inputs[i] = h.Texture(w, rows, in[i]);
      outputs[i] = h.Texture(w, rows);
    }
    Pass pass;
    pass.program = program;
    pass.inputs = {{"ps_k0", inputs[0].get()},
                   {"ps_k1", inputs[1].get()},
                   {"ps_k2", inputs[2].get()},
                   {"ps_ctl", inputs[3].get()}};
    for (auto& o : outputs) pass.outputs.push_back(o.get());
    EXPECT_TRUE(h.runner->Run(pass, &why)) << why;
    std::array<std::vector<glm::vec4>, 4> got;
    for (int i = 0; i < 4; ++i) got[i] = outputs[i]->Read();

    int64_t failures = 0, peer_failures = 0;
    for (size_t i = 0; i < cases.size(); ++i) {
      const Expected e = Evaluate(cases[i], profile);
#if PS1X_GL_HAS_REFERENCE
      Vec peer_result{}, peer_flags{};
      if (EvaluateWithReference(cases[i], profile, &peer_result, &peer_flags)) {
        ++cov.peer_compared;
        for (int j = 0; j < 4; ++j) {
          const auto result = static_cast<int64_t>(got[0][i][j]);
          const auto flags = static_cast<int64_t>(got[1][i][j]);
          if ((result != peer_result[j] || flags != peer_flags[j]) && ++peer_failures <= 10)
            ADD_FAILURE() << profile.name << " pixel " << i << " component " << j
                          << " differs from src/reference: " << Describe(cases[i])
                          << "\n  reference result " << peer_result[j] << " flags " << peer_flags[j]
                          << "\n  GLSL      result " << result << " flags " << flags;
        }
      }
#endif
      for (int j = 0; j < 4; ++j) {
        const int64_t result = static_cast<int64_t>(got[0][i][j]);
        const int64_t flags = static_cast<int64_t>(got[1][i][j]);
        const int64_t rounded =
            4096 * static_cast<int64_t>(got[2][i][j]) + static_cast<int64_t>(got[3][i][j]);
        ++cov.compared;
        cov.ties += e.tie[j];
        cov.negative_ties += e.tie[j] && e.rounded[j] < 0;
        cov.negative_fractions += e.neg_frac[j];
        cov.clipped += (e.flags[j] & 2) != 0;
        cov.past_2_24 +=
            std::llabs(e.rounded[j]) * 4 * profile.grid_denominator > (int64_t{1} << 24);
        if (result != e.result[j] || flags != e.flags[j] || rounded != e.rounded[j]) {
          if (++failures <= 10)
            ADD_FAILURE() << profile.name << " pixel " << i << " component " << j << ": "
                          << Describe(cases[i]) << "\n  expected result " << e.result[j]
                          << " flags " << e.flags[j] << " rounded " << e.rounded[j]
                          << "\n  found    result " << result << " flags " << flags << " rounded "
                          << rounded;
        }
      }
    }
    EXPECT_EQ(failures, 0) << "of " << cov.compared << " components";
    EXPECT_EQ(peer_failures, 0) << "against src/reference";
#if PS1X_GL_HAS_REFERENCE
    EXPECT_GT(cov.peer_compared, 0);
#endif
    return cov;
  }

  static std::unique_ptr<GlHarness> s_harness;
};

std::unique_ptr<GlHarness> Arith::s_harness;

Profile WithRounding(Profile p, Rounding r) {
  p.rounding = r;
  p.name += r == Rounding::kNearest ? "-nearest" : "-truncate";
  return p;
}

// The profiles whose whole register range is enumerated.
std::vector<Profile> SmallGridProfiles() {
  std::vector<Profile> out;
  for (const char* name : {"nv2x", "d3d8-min"})
    for (Rounding r : {Rounding::kNearest, Rounding::kTruncate})
      out.push_back(WithRounding(*FindBuiltinProfile(name), r));
  return out;
}

// Every count in the range, as consecutive components; modifiers, shift and _sat from the case
// index so that every combination meets many values.
std::vector<Case> UnaryExhaustive(const Profile& p) {
  std::vector<Case> cases;
  for (Op op : {kSource, kMov}) {
    const int controls = op == kSource ? 2 : 2 * kShiftCount;
    for (int mods = 0; mods < kModCount; ++mods) {
      for (int ctl = 0; ctl < controls; ++ctl) {
        for (int64_t k = p.range_min; k <= p.range_max; k += 4) {
          Case c;
          c.op = op;
          c.mods = {mods, 0, 0};
          c.shift = op == kSource ? 0 : ctl % kShiftCount;
          c.sat = op == kSource ? ctl == 1 : ctl >= kShiftCount;
          for (int j = 0; j < 4; ++j) c.k[0][j] = std::min<int64_t>(k + j, p.range_max);
          cases.push_back(c);
        }
      }
    }
  }
  return cases;
}

// Every pair (k0, k1) of the range for add, sub and mul.
std::vector<Case> BinaryAllPairs(const Profile& p) {
  std::vector<Case> cases;
  int index = 0;
  for (Op op : {kAdd, kSub, kMul}) {
    for (int64_t a = p.range_min; a <= p.range_max; ++a) {
      for (int64_t b = p.range_min; b <= p.range_max; b += 4, ++index) {
        Case c;
        c.op = op;
        c.mods = {(index * 7) % kModCount, (index / kModCount * 13 + index) % kModCount, 0};
        c.shift = (index / 3) % kShiftCount;
        c.sat = (index / 5) % 2 == 1;
        for (int j = 0; j < 4; ++j) {
          c.k[0][j] = a;
          c.k[1][j] = std::min<int64_t>(b + j, p.range_max);
        }
        cases.push_back(c);
      }
    }
  }
  return cases;
}

// The values where rules change: range ends, 0, +-0.5, +-1 and their neighbours.
std::vector<int64_t> EdgeValues(const Profile& p) {
  const int64_t d = p.grid_denominator;
  std::vector<int64_t> v = {
      p.range_min, p.range_min + 1, -d - 1, -d, -d + 1, -d / 2 - 1,      -d / 2,     -1, 0, 1,
      d / 2,       d / 2 + 1,       d - 1,  d,  d + 1,  p.range_max - 1, p.range_max};
  v.erase(std::remove_if(v.begin(), v.end(),
                         [&](int64_t x) { return x < p.range_min || x > p.range_max; }),
          v.end());
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  return v;
}

// Three-source and dot-product ops: all edge triples with cycled modifiers, then random cases.
std::vector<Case> MixedCases(const Profile& p, int random_count, uint32_t seed) {
  std::vector<Case> cases;
  const std::vector<int64_t> edges = EdgeValues(p);
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int64_t> value(p.range_min, p.range_max);
  std::uniform_int_distribution<int> mod(0, kModCount - 1), shift(0, kShiftCount - 1), coin(0, 1);
  const int64_t d = p.grid_denominator;
  std::uniform_int_distribution<int64_t> matrix(-2 * d, 2 * d);
  int index = 0;
  for (Op op : {kMad, kLrp, kCnd, kCmp, kDp3, kDp4, kBem}) {
    for (int64_t a : edges) {
      for (int64_t b : edges) {
        for (size_t e = 0; e < edges.size(); e += 4, ++index) {
          Case c;
          c.op = op;
          c.mods = {index % kModCount, (index * 5 + 3) % kModCount, (index * 11 + 7) % kModCount};
          c.shift = index % kShiftCount;
          c.sat = index % 3 == 0;
          for (int j = 0; j < 4; ++j) {
            c.k[0][j] = j == 0 ? a : edges[(e + j) % edges.size()];
            c.k[1][j] = j == 1 ? a : b;
            c.k[2][j] = op == kBem ? matrix(rng) : edges[std::min(e + j, edges.size() - 1)];
          }
          cases.push_back(c);
        }
      }
    }
    for (int r = 0; r < random_count; ++r) {
      Case c;
      c.op = op;
      c.mods = {mod(rng), mod(rng), mod(rng)};
      c.shift = shift(rng);
      c.sat = coin(rng) == 1;
      for (int s = 0; s < 3; ++s)
        for (int j = 0; j < 4; ++j) c.k[s][j] = op == kBem && s == 2 ? matrix(rng) : value(rng);
      cases.push_back(c);
    }
  }
  return cases;
}

TEST_F(Arith, SmallGrids_OneSource_ExhaustiveOverRangeModifiersShiftsSat) {
  for (const Profile& p : SmallGridProfiles()) {
    SCOPED_TRACE(p.name);
    const Coverage cov = RunCases(p, UnaryExhaustive(p));
    RunCases(p, UnaryExhaustive(p), /*narrow=*/true);
    EXPECT_GT(cov.compared, 100000);
    if (p.rounding == Rounding::kNearest) {
      EXPECT_GT(cov.negative_ties, 100);
    } else {
      EXPECT_GT(cov.negative_fractions, 1000);
    }
  }
}

TEST_F(Arith, SmallGrids_AddSubMul_AllPairsOfTheRange) {
  for (const Profile& p : SmallGridProfiles()) {
    SCOPED_TRACE(p.name);
    const Coverage cov = RunCases(p, BinaryAllPairs(p));
    RunCases(p, BinaryAllPairs(p), /*narrow=*/true);
    const int64_t span = p.range_max - p.range_min + 1;
    EXPECT_GE(cov.compared, 3 * span * span);
  }
}

TEST_F(Arith, SmallGrids_MadLrpCndCmpDotBem_EdgesAndRandom) {
  uint32_t seed = 1;
  for (const Profile& p : SmallGridProfiles()) {
    SCOPED_TRACE(p.name);
    const Coverage cov = RunCases(p, MixedCases(p, 4000, seed));
    RunCases(p, MixedCases(p, 4000, seed++), /*narrow=*/true);
    EXPECT_GT(cov.clipped, 1000);
  }
}

// r200: the values that stress the limb arithmetic of glsl/int.glsl.
std::vector<Case> R200Adversarial(const Profile& p, uint32_t seed) {
  std::vector<Case> cases;
  const int64_t d = p.grid_denominator;
  // Largest magnitudes: every modifier that grows |h| on the range ends; products past 2^34,
  // lrp/mad sums, dp4 _x8 past 2^41.
  const int grow[] = {0,
                      kNegate,
                      kBx2,
                      kBx2 | kX2,
                      kBx2 | kX2 | kNegate,
                      kInvert | kBx2 | kX2,
                      kBias | kX2 | kNegate,
                      kInvert | kX2};
  const int64_t big[] = {p.range_min, p.range_min + 1, p.range_max - 1,
                         p.range_max, -d * 3 - 1,      d * 5 + 3};
  int index = 0;
  for (Op op : {kMul, kMad, kLrp, kDp3, kDp4, kAdd, kSub, kBem}) {
    for (int m0 : grow) {
      for (int m1 : grow) {
        for (int shift = 0; shift < kShiftCount; ++shift, ++index) {
          Case c;
          c.op = op;
          c.mods = {m0, m1, grow[index % 8]};
          c.shift = shift;
          c.sat = index % 5 == 0;
          for (int s = 0; s < 3; ++s)
            for (int j = 0; j < 4; ++j) c.k[s][j] = big[(index + s * 2 + j) % 6];
          if (op == kBem) c.k[2] = {8 * d - 1, -8 * d + 1, 7 * d + 3, -5 * d - 1};
          cases.push_back(c);
        }
      }
    }
  }
  // Ties: the shifts down of odd and even counts land on exact halves, positive and negative;
  // products of k = odd 2^e do too.
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int64_t> odd(-63, 63), exponent(0, 11),
      any(p.range_min, p.range_max);
  std::uniform_int_distribution<int> mod(0, kModCount - 1), shift(0, kShiftCount - 1), coin(0, 1);
  for (int64_t k = -3 * d; k <= 3 * d; k += 4) {
    Case c;
    c.op = kMov;
    c.shift = 4 + static_cast<int>((k / 4) % 3 + 3) % 3;  // d2, d4, d8
    for (int j = 0; j < 4; ++j) c.k[0][j] = k + j;
    cases.push_back(c);
  }
  for (int r = 0; r < 20000; ++r) {
    Case c;
    c.op = r % 3 == 0 ? kMul : r % 3 == 1 ? kDp3 : kMad;
    c.mods = {coin(rng) ? kNegate : 0, coin(rng) ? kX2 : 0, 0};
    c.shift = shift(rng);
    for (int s = 0; s < 3; ++s)
      for (int j = 0; j < 4; ++j)
        c.k[s][j] =
            std::clamp<int64_t>((2 * odd(rng) + 1) << exponent(rng), p.range_min, p.range_max);
    cases.push_back(c);
  }
  // Random full-range cases for every operation.
  std::uniform_int_distribution<int64_t> matrix(-8 * d, 8 * d);
  for (int r = 0; r < 40000; ++r) {
    Case c;
    c.op = static_cast<Op>(r % kOpCount);
    c.mods = {mod(rng), mod(rng), mod(rng)};
    c.shift = shift(rng);
    c.sat = coin(rng) == 1;
    for (int s = 0; s < 3; ++s)
      for (int j = 0; j < 4; ++j) c.k[s][j] = c.op == kBem && s == 2 ? matrix(rng) : any(rng);
    cases.push_back(c);
  }
  return cases;
}

TEST_F(Arith, R200_LargestMagnitudesTiesAndNegativeValues_Nearest) {
  const Profile p = WithRounding(*FindBuiltinProfile("r200"), Rounding::kNearest);
  const Coverage cov = RunCases(p, R200Adversarial(p, 7));
  EXPECT_GT(cov.ties, 5000);
  EXPECT_GT(cov.negative_ties, 2000);
  EXPECT_GT(cov.past_2_24, 10000);
  EXPECT_GT(cov.clipped, 1000);
}

TEST_F(Arith, R200_LargestMagnitudesAndNegativeFractions_Truncate) {
  const Profile p = WithRounding(*FindBuiltinProfile("r200"), Rounding::kTruncate);
  const Coverage cov = RunCases(p, R200Adversarial(p, 8));
  EXPECT_GT(cov.negative_fractions, 5000);
  EXPECT_GT(cov.past_2_24, 10000);
}

TEST_F(Arith, GlArithmeticExact_BuiltinsAccepted_HugeGridRefused) {
  std::string why;
  for (const Profile& p : BuiltinProfiles()) EXPECT_TRUE(GlArithmeticExact(p, &why)) << why;
  Profile huge = *FindBuiltinProfile("r200");
  huge.grid_denominator = 65536;
  EXPECT_FALSE(GlArithmeticExact(huge, &why));
  EXPECT_NE(why.find("D <= 8192"), std::string::npos) << why;
  Profile wide_range = *FindBuiltinProfile("r200");
  wide_range.range_max = 1 << 26;
  EXPECT_FALSE(GlArithmeticExact(wide_range, &why));
}

}  // namespace
}  // namespace ps1x::gl
