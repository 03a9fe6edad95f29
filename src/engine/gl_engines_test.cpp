// The differential tests: multipass vs fused vs the CPU reference interpreter (a
// peer implementation of docs/arithmetic.md), identical grid integers - every stage's written
// registers and clip/saturate counts (multipass), r0, killed, depth and the totals (both) - for
// every valid fixture shader under every built-in profile that runs it, with textures bound
// (2D ramps and checkers, cube maps, volumes, signed bump maps) so that every texture op runs,
// and for randomly generated valid programs (fixed seed; the failing program is printed).
// Sizes are not powers of two.
#include "engine/gl_engines.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "asm/parser.h"
#include "engine/engine.h"
#include "validate/validate.h"

namespace ps1x::engine {
namespace {

constexpr int kWidth = 37, kHeight = 23;

struct Checked {
  Program program;
  Plan plan;
};

std::optional<Checked> Check(const std::string& text, const Profile* profile) {
  ParseResult parsed = Parse(text, "test.psh");
  if (!parsed.program) return std::nullopt;
  ValidationResult v = Validate(*parsed.program, profile);
  if (!v.valid() || !v.report.plan) return std::nullopt;
  return Checked{*parsed.program, *v.report.plan};
}

// PS1X_TEST_BACKEND=egl runs the same tests on EGL (tests/gl/CMakeLists.txt variants).
Backend TestBackend() {
  const char* env = std::getenv("PS1X_TEST_BACKEND");
  return env ? ParseBackend(env).value_or(Backend::kOsMesa) : Backend::kOsMesa;
}

std::string ReadText(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// How a stage's texture is used decides its type: a cube map for the texm3x3 lookups (a
// direction), a volume for texreg2rgb and 1.4 lookups of stage 2 (three coordinates), a signed
// V8U8 bump map for a texbem source, otherwise a 2D rgba8 ramp/checker.
enum class Kind { k2D, kCube, kVolume, kBump };

std::array<Kind, kMaxTextureStages> StageKinds(const Program& p) {
  std::array<Kind, kMaxTextureStages> kinds{};
  for (const Instruction& ins : p.instructions) {
    if (!ins.dst) continue;
    const int m = std::clamp(ins.dst->reg.index, 0, kMaxTextureStages - 1);
    switch (ins.op) {
      case Opcode::kTexm3x3tex:
      case Opcode::kTexm3x3spec:
      case Opcode::kTexm3x3vspec: kinds[static_cast<size_t>(m)] = Kind::kCube; break;
      case Opcode::kTexreg2rgb: kinds[static_cast<size_t>(m)] = Kind::kVolume; break;
      case Opcode::kTexld:
        if (m == 2) kinds[static_cast<size_t>(m)] = Kind::kVolume;
        break;
      case Opcode::kTexbem:
      case Opcode::kTexbeml:
      case Opcode::kBem:
        if (!ins.srcs.empty() && ins.srcs[0].reg.file == RegFile::kTexture)
          kinds[static_cast<size_t>(std::clamp(ins.srcs[0].reg.index, 0, 5))] = Kind::kBump;
        break;
      default: break;
    }
  }
  return kinds;
}

StageBinding MakeTexture(Kind kind, int stage, std::mt19937* rng) {
  std::uniform_int_distribution<int> byte(0, 255);
  StageBinding b;
  b.bound = true;
  Texture& t = b.texture;
  t.width = 5 + stage % 3;
  t.height = 3 + stage % 2;
  t.depth = 1;
  int layers = 1;
  switch (kind) {
    case Kind::k2D: break;
    case Kind::kCube:
      t.type = TextureType::kCube;
      t.width = t.height = 4;
      layers = 6;
      break;
    case Kind::kVolume:
      t.type = TextureType::kVolume;
      t.depth = 3;
      layers = 3;
      break;
    case Kind::kBump: t.format = TexelFormat::kV8U8; break;
  }
  const int count = t.width * t.height * layers;
  for (int i = 0; i < count; ++i) {
    const int x = i % t.width, y = (i / t.width) % t.height;
    // A ramp in r, a checker in g, noise in b and a: filtering sees slopes, edges and noise.
    t.texels.push_back(static_cast<uint8_t>(kind == Kind::kBump ? byte(*rng) : 40 * x + 7));
    t.texels.push_back(static_cast<uint8_t>((x + y) % 2 ? 230 : byte(*rng)));
    t.texels.push_back(static_cast<uint8_t>(byte(*rng)));
    t.texels.push_back(static_cast<uint8_t>(byte(*rng)));
  }
  b.sampler.filter = stage % 2 ? Filter::kLinear : Filter::kNearest;
  b.sampler.wrap = stage % 3 == 1 ? Wrap::kClamp : Wrap::kWrap;
  b.bumpenv = {0.5f, -0.25f, 0.3f, 0.6f, 0.8f, 0.1f};
  return b;
}

ShaderInputs MakeInputs(const Program& p, unsigned seed) {
  std::mt19937 rng(seed);
  ShaderInputs in;
  in.pixels.width = kWidth;
  in.pixels.height = kHeight;
  const size_t n = static_cast<size_t>(kWidth * kHeight);
  std::uniform_real_distribution<float> colour(-0.25f, 1.25f);  // saturated on input
  std::uniform_real_distribution<float> coord(-0.4f, 1.4f), signed_coord(-1.2f, 1.2f),
      q(-1.5f, 2.0f);
  for (auto& c : in.pixels.color) {
    c.resize(n);
    for (auto& v : c) v = {colour(rng), colour(rng), colour(rng), colour(rng)};
  }
  for (int k = 0; k < kMaxTextureStages; ++k) {
    auto& tc = in.pixels.texcoord[static_cast<size_t>(k)];
    tc.resize(n);
    for (auto& v : tc) {
      v = k % 2 ? glm::vec4(coord(rng), coord(rng), signed_coord(rng), q(rng))
                : glm::vec4(signed_coord(rng), signed_coord(rng), signed_coord(rng), q(rng));
      if (rng() % 16 == 0) v.w = 0;  // zero divisors of _dw
      if (rng() % 16 == 0) v.z = 0;  // and of _dz
    }
  }
  const auto kinds = StageKinds(p);
  for (int s = 0; s < kMaxTextureStages; ++s)
    in.stages[static_cast<size_t>(s)] = MakeTexture(kinds[static_cast<size_t>(s)], s, &rng);
  in.stages[5].bound = false;  // an unbound stage samples opaque black
  // D3DTTFF_PROJECTED on some stages (ps.1.1-1.3 `tex`), with every COUNT; q and z include 0.
  for (int s = 0; s < kMaxTextureStages; ++s)
    in.stages[static_cast<size_t>(s)].projected =
        std::array<int, 4>{0, 4, 3, 2}[(seed + static_cast<unsigned>(s)) % 4];
  in.pixels.coverage.resize(n);
  for (size_t i = 0; i < n; ++i) in.pixels.coverage[i] = (i % 11) != 3;
  in.pixels.background = {0.25f, 0.5f, 0.75f, 1.0f};
  return in;
}

// Counts mismatches between a GL result and the reference; reports the first few.
int CompareImages(const std::string& what, const std::vector<glm::vec4>& expect,
                  const std::vector<glm::vec4>& got, uint8_t mask) {
  if (expect.size() != got.size()) {
    ADD_FAILURE() << what << ": size " << got.size() << ", expected " << expect.size();
    return 1;
  }
  int bad = 0;
  for (size_t i = 0; i < expect.size(); ++i)
    for (int c = 0; c < 4; ++c)
      if ((mask >> c & 1) && std::memcmp(&expect[i][c], &got[i][c], sizeof(float)) != 0 &&
          ++bad <= 4)
        ADD_FAILURE() << what << " pixel (" << i % kWidth << ", " << i / kWidth << ") channel " << c
                      << ": reference " << expect[i][c] << ", GL " << got[i][c];
  return bad;
}

struct Totals {
  int runs = 0, stages = 0, texture_stages = 0;
};

// Runs the three engines and compares everything each reports. Returns false on a mismatch.
bool Differential(Session* session, const Checked& c, const Profile& profile, unsigned seed,
                  Totals* totals) {
  const ShaderInputs in = MakeInputs(c.program, seed);
  RunRequest request{&c.program, &c.plan, &profile, &in, {}};
  std::string reason;
  auto ref = session->Run(Engine::kReference, request, &reason);
  if (!ref) {
    ADD_FAILURE() << "reference: " << reason;
    return false;
  }
  int bad = 0;
  for (Engine kind : {Engine::kMultipass, Engine::kFused}) {
    const std::string name(EngineName(kind));
    auto gl = session->Run(kind, request, &reason);
    if (!gl) {
      ADD_FAILURE() << name << ": " << reason;
      return false;
    }
    const RunResult& e = ref->result;
    const RunResult& g = gl->result;
    auto codes = [](const Diagnostics& ds) {
      std::vector<std::string> out;
      for (const Diagnostic& d : ds)
        out.push_back(fmt::format("{}@{}:{}", d.code, d.loc.line, d.loc.col));
      return out;
    };
    EXPECT_EQ(codes(gl->diagnostics), codes(ref->diagnostics)) << name << " warnings";
    bad += codes(gl->diagnostics) != codes(ref->diagnostics);
    bad += CompareImages(name + " r0", e.r0.values, g.r0.values, kMaskAll);
    EXPECT_EQ(g.killed, e.killed) << name;
    bad += g.killed != e.killed;
    EXPECT_EQ(g.depth, e.depth) << name;
    bad += g.depth != e.depth;
    EXPECT_EQ(g.totals.clipped, e.totals.clipped) << name;
    EXPECT_EQ(g.totals.saturated, e.totals.saturated) << name;
    bad += g.totals.clipped != e.totals.clipped || g.totals.saturated != e.totals.saturated;
    if (kind != Engine::kMultipass) continue;
    EXPECT_EQ(g.stages.size(), e.stages.size());
    if (g.stages.size() != e.stages.size()) return false;
    for (size_t s = 0; s < e.stages.size(); ++s) {
      const StageResult& es = e.stages[s];
      const StageResult& gs = g.stages[s];
      const std::string at = fmt::format("{} stage {}", name, es.stage);
      EXPECT_EQ(gs.stage, es.stage);
      EXPECT_EQ(gs.counts.clipped, es.counts.clipped) << at;
      EXPECT_EQ(gs.counts.saturated, es.counts.saturated) << at;
      bad += gs.counts.clipped != es.counts.clipped || gs.counts.saturated != es.counts.saturated;
      EXPECT_EQ(gs.written.size(), es.written.size()) << at;
      for (const RegisterImage& im : es.written) {
        auto it = std::find_if(gs.written.begin(), gs.written.end(),
                               [&](const RegisterImage& x) { return x.reg == im.reg; });
        if (it == gs.written.end()) {
          ADD_FAILURE() << at << " did not report a written register";
          ++bad;
          continue;
        }
        EXPECT_EQ(it->mask, im.mask) << at;
        bad += CompareImages(at, im.values, it->values, im.mask);
      }
    }
    totals->stages += static_cast<int>(e.stages.size());
    for (const Stage& st : c.plan.stages) totals->texture_stages += st.live && st.texture;
  }
  ++totals->runs;
  return bad == 0;
}

std::vector<std::filesystem::path> FixtureShaders() {
  std::vector<std::filesystem::path> out;
  const std::filesystem::path root =
      std::filesystem::path(PS1X_SOURCE_DIR) / "fixtures" / "shaders";
  for (const auto& dir : {root, root / "generated"}) {
    if (!std::filesystem::exists(dir)) continue;
    for (const auto& entry : std::filesystem::directory_iterator(dir))
      if (entry.path().extension() == ".psh") out.push_back(entry.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

TEST(GlEngines, EveryFixture_EveryProfile_MultipassFusedReferenceIdentical) {
  Session session(TestBackend());
  Totals totals;
  int shaders = 0;
  for (const auto& path : FixtureShaders()) {
    const std::string text = ReadText(path);
    for (const Profile& profile : BuiltinProfiles()) {
      ParseResult parsed = Parse(text, path.filename().string());
      if (!parsed.program || !profile.Runs(parsed.program->version.Number())) continue;
      auto checked = Check(text, &profile);
      if (!checked) continue;
      SCOPED_TRACE(path.filename().string() + " under " + profile.name);
      if (!Differential(&session, *checked, profile, 17, &totals))
        ADD_FAILURE() << "program:\n" << text;
      ++shaders;
    }
  }
  std::printf("%d fixture runs, %d stages compared (%d texture stages); %s\n", totals.runs,
              totals.stages, totals.texture_stages, session.RendererDescription().c_str());
  EXPECT_GT(shaders, 40);
}

// docs/design.md decision 10: a plain render (no statistics) gives the reference's r0 and kills,
// bit for bit, and reports no counts and no depth. Every fixture under its default profile.
TEST(GlEngines, EveryFixture_PlainRender_R0AndKillsIdentical_NoStatistics) {
  Session session(TestBackend());
  int runs = 0, with_kill = 0;
  std::vector<std::pair<std::string, std::string>> shaders;  // name, text
  for (const auto& path : FixtureShaders())
    shaders.emplace_back(path.filename().string(), ReadText(path));
  // No fixture kills: a texkill whose negative coordinates discard some pixels.
  shaders.emplace_back("texkill", "ps.1.1\ntex t0\ntexkill t1\nmul r0, t0, v0\n");
  for (const auto& [name_of_shader, text] : shaders) {
    ParseResult parsed = Parse(text, name_of_shader);
    if (!parsed.program) continue;
    const Profile& profile = DefaultProfileFor(parsed.program->version.Number());
    auto c = Check(text, &profile);
    if (!c) continue;
    SCOPED_TRACE(name_of_shader);
    const ShaderInputs in = MakeInputs(c->program, 29);
    RunRequest request{&c->program, &c->plan, &profile, &in, {}};
    std::string reason;
    auto ref = session.Run(Engine::kReference, request, &reason);
    ASSERT_TRUE(ref) << reason;
    request.statistics = false;
    request.options.keep_stage_images = false;
    for (Engine kind : {Engine::kMultipass, Engine::kFused}) {
      const std::string name(EngineName(kind));
      auto gl = session.Run(kind, request, &reason);
      ASSERT_TRUE(gl) << name << ": " << reason;
      EXPECT_EQ(CompareImages(name + " r0", ref->result.r0.values, gl->result.r0.values, kMaskAll),
                0);
      EXPECT_EQ(gl->result.killed, ref->result.killed) << name;
      EXPECT_TRUE(gl->result.depth.empty()) << name;
      const std::array<int64_t, 4> none{};
      EXPECT_EQ(gl->result.totals.clipped, none) << name;
      EXPECT_EQ(gl->result.totals.saturated, none) << name;
      for (const StageResult& st : gl->result.stages) {
        EXPECT_EQ(st.counts.clipped, none) << name;
        EXPECT_TRUE(st.written.empty()) << name;
      }
      ++runs;
    }
    const auto& k = ref->result.killed;
    with_kill += std::count(k.begin(), k.end(), 1) > 0;
  }
  EXPECT_GT(runs, 40);
  EXPECT_GT(with_kill, 0);  // the kill state still reaches r0 without statistics
}

// The memory estimate that refuses impossible sizes, counted by hand for one small program:
// `tex t0` reads TC(0), `mul r0, t0, v0` reads v0; the caller holds two input planes.
TEST(GlEngines, EstimatedRunBytes_HandCountedPlanes) {
  auto c = Check("ps.1.1\ntex t0\nmul r0, t0, v0\n", &DefaultProfileFor(11));
  ASSERT_TRUE(c);
  ShaderInputs in;
  in.pixels.width = 1000;
  in.pixels.height = 300;
  RunRequest request{&c->program, &c->plan, &DefaultProfileFor(11), &in, {}};
  request.options.keep_stage_images = false;
  const uint64_t pixels = 300000, plane = 16 * pixels, coverage = pixels;
  // CPU: 2 inputs + r0 + a readback buffer. Fused GL: v0, TC(0), r0 and counts targets.
  EXPECT_EQ(EstimatedRunBytes(Engine::kFused, request, 2),
            kEstimatedBaseBytes + 4 * plane + 4 * plane + coverage);
  // Multipass GL: t0, v0, r0 textures, TC(0), and one stage's four outputs.
  EXPECT_EQ(EstimatedRunBytes(Engine::kMultipass, request, 2),
            kEstimatedBaseBytes + 4 * plane + 8 * plane + coverage);
  // With the stage images kept: one per written register per stage (t0, r0).
  request.options.keep_stage_images = true;
  EXPECT_EQ(EstimatedRunBytes(Engine::kMultipass, request, 2),
            kEstimatedBaseBytes + 4 * plane + 10 * plane + coverage);
  // A plain fused render drops the counts target.
  request.options.keep_stage_images = false;
  request.statistics = false;
  EXPECT_EQ(EstimatedRunBytes(Engine::kFused, request, 2),
            kEstimatedBaseBytes + 4 * plane + 3 * plane + coverage);
  EXPECT_GT(AvailableBytes(), uint64_t{0});  // Linux: /proc/meminfo
}

// ---- Random valid programs: propose random instructions from the opcode table, keep those the
// validator accepts (the program so far plus the proposal must be valid).
class Generator {
 public:
  Generator(int version, unsigned seed) : m_version(version), m_rng(seed) {}

  std::string Program(int arithmetic, int texture) {
    std::string text = fmt::format("ps.1.{}\n", m_version % 10);
    for (int c = 0; c < 4; ++c)
      text += fmt::format("def c{}, {:.3f}, {:.3f}, {:.3f}, {:.3f}\n", c, Real(), Real(), Real(),
                          Real());
    if (m_version < 14) {
      int next = 0;
      for (int i = 0; i < 30 && next < 4 && texture > 0; ++i) {
        std::string proposal = TextureBlock(&next);
        if (ValidPrefix(text + proposal)) {
          text += proposal;
          --texture;
        } else {
          next = m_accepted_next;
        }
        m_accepted_next = next;
      }
      text = ArithmeticLines(text, arithmetic);
    } else {
      for (int i = 0; i < 12 && texture > 0; ++i) {
        std::string proposal = Ps14Texture(false);
        if (ValidPrefix(text + proposal)) {
          text += proposal;
          --texture;
        }
      }
      text = ArithmeticLines(text, arithmetic / 2);
      if (ValidPrefix(text + "phase\n")) {
        text += "phase\n";
        for (int i = 0; i < 8; ++i) {
          std::string proposal = Ps14Texture(true);
          if (ValidPrefix(text + proposal)) text += proposal;
          if (i == 2) break;
        }
      }
      text = ArithmeticLines(text, arithmetic - arithmetic / 2);
    }
    return text;
  }

 private:
  float Real() { return std::uniform_real_distribution<float>(-1.0f, 1.0f)(m_rng); }
  int Pick(int n) { return std::uniform_int_distribution<int>(0, n - 1)(m_rng); }
  template <typename T, size_t N>
  const T& Pick(const std::array<T, N>& list) {
    return list[static_cast<size_t>(Pick(static_cast<int>(N)))];
  }

  bool Valid(const std::string& text) { return Check(text, nullptr).has_value(); }
  // Valid once r0 is written (V022 asks for a write to r0): a proposal may come before it.
  bool ValidPrefix(const std::string& text) { return Valid(text) || Valid(text + "mov r0, v0\n"); }

  std::string TextureBlock(int* next) {
    const int m = *next;
    const int n = m > 0 ? Pick(m) : 0;
    const std::string bx2 = Pick(2) ? "_bx2" : "";
    const int kind = Pick(12);
    auto line = [&](const char* op, int dst, const std::string& src) {
      return fmt::format("{} t{}{}\n", op, dst, src.empty() ? "" : ", " + src);
    };
    const std::string src = fmt::format("t{}{}", n, bx2);
    std::string out;
    static constexpr std::array<const char*, 9> kSingle = {"tex",        "texcoord",  "texbem",
                                                           "texbeml",    "texreg2ar", "texreg2gb",
                                                           "texreg2rgb", "texdp3",    "texdp3tex"};
    if (kind < 7 || m == 0) {
      const char* op = m == 0 ? (Pick(2) ? "tex" : "texcoord") : Pick(kSingle);
      const bool sourced = std::string(op) != "tex" && std::string(op) != "texcoord";
      out = line(op, m, sourced ? src : "");
      *next = m + 1;
    } else if (kind < 9) {
      static constexpr std::array<const char*, 2> kFinal = {"texm3x2tex", "texm3x2depth"};
      out = line("texm3x2pad", m, src) + line(Pick(kFinal), m + 1, src);
      *next = m + 2;
    } else if (kind < 10) {
      out = line("texkill", m, "");
      *next = m + 1;
    } else {
      static constexpr std::array<const char*, 4> kFinal = {"texm3x3tex", "texm3x3", "texm3x3spec",
                                                            "texm3x3vspec"};
      const char* op = Pick(kFinal);
      out = line("texm3x3pad", m, src) + line("texm3x3pad", m + 1, src) +
            line(op, m + 2,
                 std::string(op) == "texm3x3spec" ? src + ", c" + std::to_string(Pick(4)) : src);
      *next = m + 3;
    }
    return out;
  }

  std::string Ps14Texture(bool phase2) {
    const int m = Pick(6);
    const int k = Pick(6);
    static constexpr std::array<const char*, 5> kSuffix = {"", "_dz", "_dw", ".xyz", ".xyw"};
    std::string src = phase2 && Pick(2) ? fmt::format("r{}", Pick(6)) : fmt::format("t{}", k);
    const std::string suffix = Pick(kSuffix);
    if (suffix == "_dw" || suffix == ".xyw")
      src += suffix == "_dw" ? "_dw.xyw" : ".xyw";
    else
      src += suffix;
    switch (Pick(8)) {
      case 0: return fmt::format("texcrd r{}.rgb, {}\n", m, src);
      case 1:
        return fmt::format("texkill {}\n", Pick(2) ? fmt::format("t{}", k) : fmt::format("r{}", m));
      case 2: return phase2 ? "texdepth r5\n" : fmt::format("texcrd r{}, {}\n", m, src);
      default: return fmt::format("texld r{}, {}\n", m, src);
    }
  }

  std::string ArithmeticLines(std::string text, int count) {
    int opcodes = 0;
    const OpcodeInfo* table = OpcodeTable(&opcodes);
    std::vector<const OpcodeInfo*> ops;
    for (int i = 0; i < opcodes; ++i)
      if (table[i].kind == OpKind::kArith && table[i].min_version <= m_version &&
          table[i].max_version >= m_version)
        ops.push_back(&table[i]);
    const int temps = m_version < 14 ? 2 : 6;
    static constexpr std::array<const char*, 8> kResult = {"",    "",    "_sat",    "_x2",
                                                           "_x4", "_d2", "_x2_sat", "_x8"};
    static constexpr std::array<const char*, 7> kMasks = {"", "", ".rgb", ".a", ".rg", ".b", ".r"};
    static constexpr std::array<const char*, 7> kPre = {"", "", "", "-", "1-", "", ""};
    static constexpr std::array<const char*, 6> kPost = {"", "", "_bias", "_bx2", "_x2", ""};
    static constexpr std::array<const char*, 7> kSel = {"", "", "", ".a", ".b", ".r", ".g"};
    int added = 0;
    for (int attempt = 0; attempt < 40 * count && added < count; ++attempt) {
      const OpcodeInfo& op = *ops[static_cast<size_t>(Pick(static_cast<int>(ops.size())))];
      std::string line = fmt::format("{}{}{} r{}{}", Pick(5) == 0 ? "+" : "", op.name,
                                     Pick(kResult), Pick(temps), Pick(kMasks));
      for (int s = 0; s < op.num_sources; ++s) {
        std::string reg;
        switch (Pick(m_version < 14 ? 4 : 3)) {
          case 0: reg = fmt::format("r{}", Pick(temps)); break;
          case 1: reg = fmt::format("v{}", Pick(2)); break;
          case 2: reg = fmt::format("c{}", Pick(4)); break;
          default: reg = fmt::format("t{}", Pick(4)); break;
        }
        line += fmt::format("{} {}{}{}{}", s == 0 ? "," : ",", Pick(kPre), reg, Pick(kPost),
                            Pick(kSel));
      }
      std::string candidate = text + line + "\n";
      if (ValidPrefix(candidate)) {
        text = candidate;
        ++added;
      }
    }
    // Fold the texture registers into r0 so that the texture stages stay live, then make sure
    // r0 is written last so the run has an output that depends on the program.
    for (int t = 3; t >= 0; --t) {
      const std::string tail = fmt::format("add_d2 r0, r0, t{}\n", t);
      if (Valid(text + tail)) text += tail;
    }
    for (const char* tail : {"", "mov r0, r0\n", "mov r0, r1\n", "mov r0, v0\n"})
      if (Valid(text + tail)) return text + tail;
    return text;
  }

  int m_version;
  std::mt19937 m_rng;
  int m_accepted_next = 0;
};

TEST(GlEngines, RandomValidPrograms_MultipassFusedReferenceIdentical) {
  Session session(TestBackend());
  Totals totals;
  int generated = 0;
  const std::vector<const char*> profiles = {"nv2x", "d3d8-min", "r200", "float"};
  for (int version : {11, 12, 13, 14}) {
    Generator gen(version, 1234u + static_cast<unsigned>(version));
    for (int i = 0; i < 16; ++i) {
      const std::string text = gen.Program(version < 14 ? 4 : 6, 3);
      const Profile& profile =
          *FindBuiltinProfile(profiles[static_cast<size_t>(i) % profiles.size()]);
      if (!profile.Runs(version)) continue;
      auto checked = Check(text, &profile);
      if (!checked) continue;
      SCOPED_TRACE(
          fmt::format("random program {} of ps.1.{} under {}", i, version % 10, profile.name));
      if (std::getenv("PS1X_TEST_VERBOSE")) std::printf("%s\n", text.c_str());
      if (!Differential(&session, *checked, profile, 100u + static_cast<unsigned>(i), &totals))
        ADD_FAILURE() << "failing program:\n" << text;
      ++generated;
    }
  }
  std::printf("%d random programs, %d stages compared (%d texture stages)\n", generated,
              totals.stages, totals.texture_stages);
  EXPECT_GT(generated, 40);
}

// ---- Determinism across backends: the same run on OSMesa and on EGL (surfaceless Mesa here)
// gives identical bytes (integer-count arithmetic, docs/design.md pitfall 3).
TEST(GlEngines, OsMesaAndEgl_IdenticalBytes) {
  Session osmesa(Backend::kOsMesa), egl(Backend::kEgl);
  int compared = 0;
  for (const char* name : {"ps11_texm3x3spec.psh", "ps13_texm3x2depth.psh", "ps14_projected.psh",
                           "ps11_texbem.psh", "ps12_texreg2rgb.psh", "pow_m8.psh"}) {
    const std::string text =
        ReadText(std::filesystem::path(PS1X_SOURCE_DIR) / "fixtures" / "shaders" / name);
    auto parsed = Parse(text, name);
    ASSERT_TRUE(parsed.program) << name;
    const int version = parsed.program->version.Number();
    for (const Profile* profile : {&DefaultProfileFor(version), FindBuiltinProfile("float")}) {
      auto checked = Check(text, profile);
      if (!checked) continue;
      SCOPED_TRACE(std::string(name) + " under " + profile->name);
      const ShaderInputs in = MakeInputs(checked->program, 5);
      RunRequest request{&checked->program, &checked->plan, profile, &in, {}};
      for (Engine kind : {Engine::kMultipass, Engine::kFused}) {
        std::string why_a, why_b;
        auto a = osmesa.Run(kind, request, &why_a);
        auto b = egl.Run(kind, request, &why_b);
        ASSERT_TRUE(a) << why_a;
        if (!b) GTEST_SKIP() << "no EGL here: " << why_b;
        ASSERT_EQ(a->result.r0.values.size(), b->result.r0.values.size());
        EXPECT_EQ(std::memcmp(a->result.r0.values.data(), b->result.r0.values.data(),
                              a->result.r0.values.size() * sizeof(glm::vec4)),
                  0)
            << EngineName(kind);
        ASSERT_EQ(a->result.stages.size(), b->result.stages.size());
        for (size_t s = 0; s < a->result.stages.size(); ++s)
          for (size_t i = 0; i < a->result.stages[s].written.size(); ++i) {
            const auto& x = a->result.stages[s].written[i].values;
            const auto& y = b->result.stages[s].written[i].values;
            EXPECT_EQ(std::memcmp(x.data(), y.data(), x.size() * sizeof(glm::vec4)), 0)
                << "stage " << s;
          }
        ++compared;
      }
    }
  }
  std::printf("%d runs identical on %s and %s\n", compared, osmesa.RendererDescription().c_str(),
              egl.RendererDescription().c_str());
  EXPECT_GT(compared, 8);
}

// ---- Warnings: the GL engines report what the reference reports.
TEST(GlEngines, AlphaReadAfterPhase_WarnsX001OnEveryEngine_AndReadsZero) {
  Session session(TestBackend());
  // docs/hardware.md 2.5: r0.a is lost at `phase`; `mov r0, r0` in phase 2 reads it (X001, line
  // 6) and writes alpha 0, while rgb keeps 0.5 (r200's grid is 1/4096: 0.5 = 2048 counts).
  const std::string text =
      "ps.1.4\ndef c0, 0.5, 0.5, 0.5, 0.5\nmov r0, c0\nphase\nmov r1, c0\nmov r0, r0\n"
      "add r0, r0, r1\n";
  const Profile& profile = *FindBuiltinProfile("r200");
  auto checked = Check(text, &profile);
  ASSERT_TRUE(checked);
  const ShaderInputs in = MakeInputs(checked->program, 3);
  RunRequest request{&checked->program, &checked->plan, &profile, &in, {}};
  for (Engine kind : {Engine::kReference, Engine::kMultipass, Engine::kFused}) {
    std::string why;
    auto out = session.Run(kind, request, &why);
    ASSERT_TRUE(out) << why;
    const std::string name(EngineName(kind));
    ASSERT_EQ(out->diagnostics.size(), 1u) << name;
    EXPECT_EQ(out->diagnostics[0].code, "X001") << name;
    EXPECT_EQ(out->diagnostics[0].loc.line, 6) << name;
    // r0 = (0.5 + 0.5, ..., 0 + 0.5): rgb 4096 counts, alpha 2048.
    EXPECT_EQ(out->result.r0.values[0], glm::vec4(4096, 4096, 4096, 2048)) << name;
  }
}

// ---- Program cache (docs/design.md decision 5): a second run compiles nothing; identical stages
// share one program.
TEST(GlEngines, ProgramCache_IdenticalStagesCompileOnce_SecondRunCompilesNothing) {
  Session session(TestBackend());
  // Three identical mul_x4 stages (pow_m8.psh's squarings): one program for the three.
  const std::string text =
      "ps.1.1\ndef c0, 0.5, 0.5, 0.5, 0.5\ntex t0\nmad_x4_sat r0, t0, c0, c0\n"
      "mul_x4 r0, r0, r0\nmul_x4 r0, r0, r0\nmul_x4 r0, r0, r0\n";
  const Profile& profile = *FindBuiltinProfile("nv2x");
  auto checked = Check(text, &profile);
  ASSERT_TRUE(checked);
  const ShaderInputs in = MakeInputs(checked->program, 9);
  RunRequest request{&checked->program, &checked->plan, &profile, &in, {}};
  std::string why;
  auto cold = session.Run(Engine::kMultipass, request, &why);
  ASSERT_TRUE(cold) << why;
  EXPECT_EQ(cold->result.stages.size(), 5u);
  EXPECT_EQ(cold->programs_compiled, 3) << "tex, mad, and one mul_x4 for three stages";
  auto warm = session.Run(Engine::kMultipass, request, &why);
  ASSERT_TRUE(warm) << why;
  EXPECT_EQ(warm->programs_compiled, 0);
  EXPECT_EQ(warm->compile_milliseconds, 0.0);
  auto fused_cold = session.Run(Engine::kFused, request, &why);
  ASSERT_TRUE(fused_cold) << why;
  EXPECT_EQ(fused_cold->programs_compiled, 1);
  auto fused_warm = session.Run(Engine::kFused, request, &why);
  ASSERT_TRUE(fused_warm) << why;
  EXPECT_EQ(fused_warm->programs_compiled, 0);
  std::printf("cold multipass %.1f ms (%.1f compiling), warm %.1f ms; fused cold %.1f, warm %.1f\n",
              cold->milliseconds, cold->compile_milliseconds, warm->milliseconds,
              fused_cold->milliseconds, fused_warm->milliseconds);
}

}  // namespace
}  // namespace ps1x::engine
