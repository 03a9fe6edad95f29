// Per-stage programs: the emitted text, compilation on OSMesa, and a stage-by-stage run of
// arithmetic-only shaders compared with the CPU reference interpreter (a peer implementation)
// on every register each stage writes, bit for bit, plus the clip/saturate counters.
#include "codegen/stage_emitter.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>

#include "asm/parser.h"
#include "codegen/fused_emitter.h"
#include "codegen/instruction_emitter.h"
#include "codegen/names.h"
#include "gl/gl_test_util.h"
#include "reference/fixed_point.h"
#include "reference/interpreter.h"
#include "validate/validate.h"

namespace ps1x::codegen {
namespace {

using gl::testing::GlHarness;

struct Checked {
  Program program;
  Plan plan;
};

std::optional<Checked> Check(const std::string& text, const Profile& profile) {
  ParseResult parsed = Parse(text, "test.psh");
  if (!parsed.program) {
    ADD_FAILURE() << "parse: "
                  << (parsed.diagnostics.empty() ? "" : FormatDiagnostic(parsed.diagnostics[0]));
    return std::nullopt;
  }
  ValidationResult v = Validate(*parsed.program, &profile);
  if (!v.valid() || !v.report.plan) {
    for (const auto& d : v.diagnostics) ADD_FAILURE() << FormatDiagnostic(d);
    return std::nullopt;
  }
  return Checked{*parsed.program, *v.report.plan};
}

// Arithmetic-only shaders that touch every op, modifier, shift, mask and the co-issue rules.
// Every instruction has a channel that reaches r0, so none is pruned away (validate/plan.h).
constexpr const char* kPs11 = R"(ps.1.1
def c0, 0.75, -0.5, 0.25, 1.0
def c1, 0.1, 0.9, -1.0, 0.5
mul r0, v0, c0
add_x2 r1, v1_bx2, -c1
lrp r0.rgb, v0.a, r0, r1
+mad_sat r0.a, 1-v1.a, c0.a, r1.a
dp3_x4 r1.rgb, r0_bx2, v1_bx2
+cnd r1.a, r0.a, v0.a, c1.a
sub_d2 r0, r1, v0_bias
mul r1.a, r0.a, c1.a
+cnd r1.rgb, r0.a, v0, c1
cnd r0.rgb, r0.a, r1, r0
+add r0.a, r1.a, -v0.a
)";

constexpr const char* kPs14 = R"(ps.1.4
def c0, 0.75, -0.5, 0.25, 1.0
def c1, 0.1, 0.9, -1.0, 0.5
def c2, -0.3, 0.6, 0.2, -0.7
mul_x8 r0.rg, v0, c0
mad_d4 r0.b, v1.r, r0.g, c1.b
+mov_x4 r0.a, v1_x2
cmp r1, r0_bias, v0, -v1
dp4_sat r2, r1, c2
lrp r3.rgb, r2.a, r0, r1
+mov_d8 r3.a, r1.b
cnd r4, r3_bx2, r0, -r1_x2
mad r0.rba, r4, c1.g, r3_x2
)";

TEST(StageEmitter, Text_MirrorsAsmNamesAndCarriesTheLine) {
  const Profile& p = *FindBuiltinProfile("nv2x");
  auto checked = Check(kPs11, p);
  ASSERT_TRUE(checked);
  StageShader s;
  std::string why;
  ASSERT_TRUE(EmitStage(checked->program, checked->plan.stages[0], p, &s, &why)) << why;
  for (const char* expect : {"// mul r0, v0, c0", "uniform sampler2D ps_v0;", "uniform vec4 ps_c0;",
                             "ps_nop_mul(h0, h1)", "ps_nround(n, 1, 1)", "#define PS_D 255",
                             "gl_FragData[1] = vec4(flags);"})
    EXPECT_NE(s.fragment.find(expect), std::string::npos) << expect << "\n" << s.fragment;
  ASSERT_EQ(s.io.outputs.size(), 1u);
  EXPECT_EQ(RegisterName(s.io.outputs[0]), "r0");
  EXPECT_EQ(s.io.flags_output, 1);
}

// NarrowBound by hand (instruction_emitter.h): W = 2D; a source holds |h| <= 2 max|range| half-
// steps before its modifiers; nearest rounding needs 2 up N + 2 down W plus one divisor 4 down W.
TEST(StageEmitter, NarrowBound_HandDerived_Nv2xNarrowR200WideBemWide) {
  const Profile& nv = *FindBuiltinProfile("nv2x");  // D = 255, range [-256, 255]: |h| <= 512
  const Profile& r2 = *FindBuiltinProfile("r200");  // D = 4096, range +-32768: |h| <= 65536
  auto one = [](const std::string& text, const Profile& p) {
    auto checked = Check(text, p);
    EXPECT_TRUE(checked) << text;
    return checked ? checked->program.instructions.back() : Instruction{};
  };
  // mul r0, v0, c0 on nv2x: N <= 512 * 512; 2 N + 2 * 510 + 4 * 510.
  EXPECT_EQ(NarrowBound(one("ps.1.1\nmul r0, v0, c0\n", nv), 11, nv),
            2 * 512 * 512 + 2 * 510 + 4 * 510);
  // dp3_x4 r0, t0_bx2, v0_bx2 (after tex t0): |h| <= 2 (512 + 255) = 1534; N <= 3 * 1534^2.
  EXPECT_EQ(NarrowBound(one("ps.1.1\ntex t0\ndp3_x4 r0, t0_bx2, v0_bx2\n", nv), 11, nv),
            2 * 4 * 3 * int64_t{1534} * 1534 + 2 * 510 + 4 * 510);
  // The same mul on r200: N <= 2^32, past 2^31: limbs.
  const Instruction wide = one("ps.1.4\nmul r0, v0, c0\n", r2);
  EXPECT_EQ(NarrowBound(wide, 14, r2), 2 * (int64_t{1} << 32) + 2 * 8192 + 4 * 8192);
  EXPECT_FALSE(UsesNarrowInts(wide, 14, r2));
  // mov on r200: N <= 65536 * 8192 = 2^29; 2 * 2^29 + 6 * 8192 < 2^31, but _x2 doubles the
  // numerator's first term to 2^31.
  EXPECT_TRUE(UsesNarrowInts(one("ps.1.4\nmov r0, v0\n", r2), 14, r2));
  EXPECT_FALSE(UsesNarrowInts(one("ps.1.4\nmov_x2 r0, v0\n", r2), 14, r2));
  // bem's matrix is not clamped; the float profile has no integers.
  auto bem = Check(
      "ps.1.4\ntexld r1, t1\ntexcrd r0.rgb, t0\nbem r0.rg, r0, r1\nphase\ntexld r0, r0\n", r2);
  ASSERT_TRUE(bem);
  EXPECT_EQ(bem->program.instructions[2].op, Opcode::kBem);
  EXPECT_EQ(NarrowBound(bem->program.instructions[2], 14, r2), -1);
  EXPECT_EQ(NarrowBound(one("ps.1.4\nmul r0, v0, c0\n", *FindBuiltinProfile("float")), 14,
                        *FindBuiltinProfile("float")),
            -1);
}

// The engine part the test needs: register textures in counts, one pass per live stage.
class MiniMultipass {
 public:
  MiniMultipass(GlHarness* h, const Profile& p, int w, int hgt)
      : m_h(h), m_p(p), m_w(w), m_hgt(hgt) {}

  void SetRegister(const Register& r, const std::vector<glm::vec4>& counts) {
    m_regs[Key(r)] = m_h->Texture(m_w, m_hgt, counts);
  }

  // Runs the stage; returns the new values of the registers it wrote and the flags image.
  bool Run(const Program& prog, const Stage& stage, const std::map<int, glm::vec4>& constants,
           std::map<int, std::vector<glm::vec4>>* written, std::vector<glm::vec4>* flags) {
    StageShader s;
    std::string why;
    if (!EmitStage(prog, stage, m_p, &s, &why)) {
      ADD_FAILURE() << why;
      return false;
    }
    const gl::GlProgram* program = nullptr;
    std::string log;
    program = m_h->cache->Get(gl::FullScreenVertexShader(), s.fragment, &log);
    if (!program) {
      ADD_FAILURE() << log;
      return false;
    }
    gl::Pass pass;
    pass.program = program;
    for (const Register& r : s.io.textures) {
      auto& t = m_regs[Key(r)];
      if (!t)
        t = m_h->Texture(m_w, m_hgt, std::vector<glm::vec4>(size_t(m_w * m_hgt), glm::vec4(0)));
      pass.inputs.push_back({SamplerName(r), t.get()});
    }
    for (const Register& r : s.io.constants) {
      auto it = constants.find(r.index);
      pass.uniforms.push_back({UniformName(r), it == constants.end() ? glm::vec4(0) : it->second});
    }
    std::vector<std::unique_ptr<gl::FloatTexture>> outs;
    for (size_t i = 0; i <= s.io.outputs.size(); ++i) outs.push_back(m_h->Texture(m_w, m_hgt));
    for (auto& o : outs) pass.outputs.push_back(o.get());
    if (!m_h->runner->Run(pass, &why)) {
      ADD_FAILURE() << why << "\n" << s.fragment;
      return false;
    }
    *flags = outs.back()->Read();
    for (size_t i = 0; i < s.io.outputs.size(); ++i) {
      (*written)[Key(s.io.outputs[i])] = outs[i]->Read();
      m_regs[Key(s.io.outputs[i])] = std::move(outs[i]);  // ping-pong: the new texture is current
    }
    return true;
  }

  static int Key(const Register& r) { return static_cast<int>(r.file) * 16 + r.index; }

 private:
  GlHarness* m_h;
  const Profile& m_p;
  int m_w, m_hgt;
  std::map<int, std::unique_ptr<gl::FloatTexture>> m_regs;
};

// Returns how many register channels were compared.
int64_t CompareWithReference(GlHarness& h, const char* text, const Profile& profile) {
  SCOPED_TRACE(profile.name);
  int64_t compared = 0, flagged = 0;
  auto checked = Check(text, profile);
  if (!checked) return 0;
  const int w = 29, hgt = 17;  // not powers of two
  ShaderInputs in;
  in.pixels.width = w;
  in.pixels.height = hgt;
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> colour(-0.25f, 1.25f);  // saturated on input
  for (auto& c : in.pixels.color) {
    c.resize(size_t(w * hgt));
    for (auto& v : c) v = {colour(rng), colour(rng), colour(rng), colour(rng)};
  }
  ReferenceOutput ref = RunReference(checked->program, checked->plan, profile, in);

  if (!h.context) {
    ADD_FAILURE() << h.reason;
    return 0;
  }
  MiniMultipass engine(&h, profile, w, hgt);
  // Inputs, converted once on the CPU exactly as the reference does (docs/arithmetic.md).
  for (int i = 0; i < kMaxColors; ++i) {
    std::vector<glm::vec4> counts;
    for (const glm::vec4& v : in.pixels.color[size_t(i)]) {
      glm::vec4 k;
      for (int c = 0; c < 4; ++c) k[c] = static_cast<float>(ref::ColorValue(v[c], profile));
      counts.push_back(k);
    }
    engine.SetRegister({RegFile::kColor, i}, counts);
  }
  std::map<int, glm::vec4> constants;
  for (const Instruction& ins : checked->program.instructions) {
    if (ins.op != Opcode::kDef || !ins.dst) continue;
    glm::vec4 k;
    for (int c = 0; c < 4; ++c)
      k[c] = static_cast<float>(ref::ConstantValue(ins.def_values[size_t(c)], profile));
    constants[ins.dst->reg.index] = k;
  }

  // The engines run the program with its masks narrowed to the live channels (plan.h).
  const Program live = LiveProgram(checked->program, checked->plan);
  size_t ref_stage = 0;
  for (const Stage& stage : checked->plan.stages) {
    if (!stage.live) continue;
    std::map<int, std::vector<glm::vec4>> written;
    std::vector<glm::vec4> flags;
    if (!engine.Run(live, stage, constants, &written, &flags)) return compared;
    if (ref_stage >= ref.result.stages.size()) {
      ADD_FAILURE() << "the reference ran fewer stages";
      return compared;
    }
    const StageResult& rs = ref.result.stages[ref_stage++];
    EXPECT_EQ(rs.stage, stage.index);
    for (const RegisterImage& img : rs.written) {
      auto it = written.find(MiniMultipass::Key(img.reg));
      if (it == written.end()) {
        ADD_FAILURE() << "stage " << stage.index << " did not write " << RegisterName(img.reg);
        continue;
      }
      int mismatches = 0;
      for (size_t px = 0; px < img.values.size(); ++px)
        for (int c = 0; c < 4; ++c)
          if ((img.mask >> c & 1) && ++compared && img.values[px][c] != it->second[px][c] &&
              ++mismatches <= 5)
            ADD_FAILURE() << "stage " << stage.index << " " << RegisterName(img.reg) << " pixel "
                          << px << " channel " << c << ": reference " << img.values[px][c]
                          << ", GL " << it->second[px][c];
      EXPECT_EQ(mismatches, 0);
    }
    for (int c = 0; c < 4; ++c) {
      int64_t sat = 0, clip = 0;
      for (const glm::vec4& f : flags) {
        const int v = static_cast<int>(f[c]);
        sat += v & 1;
        clip += (v >> 1) & 1;
      }
      flagged += sat + clip;
      EXPECT_EQ(sat, rs.counts.saturated[size_t(c)]) << "stage " << stage.index << " channel " << c;
      EXPECT_EQ(clip, rs.counts.clipped[size_t(c)]) << "stage " << stage.index << " channel " << c;
    }
  }
  EXPECT_EQ(ref_stage, ref.result.stages.size());

  // The fused program: the whole shader in one pass, its r0 against the reference's.
  FusedShader fused;
  std::string why, log;
  EXPECT_TRUE(EmitFused(checked->program, checked->plan, profile, &fused, &why)) << why;
  const gl::GlProgram* program = h.cache->Get(gl::FullScreenVertexShader(), fused.fragment, &log);
  if (!program) {
    ADD_FAILURE() << log;
    return compared;
  }
  std::vector<std::unique_ptr<gl::FloatTexture>> keep;
  gl::Pass pass;
  pass.program = program;
  for (const Register& r : fused.io.textures) {
    EXPECT_EQ(r.file, RegFile::kColor);
    std::vector<glm::vec4> counts;
    for (const glm::vec4& v : in.pixels.color[size_t(r.index)]) {
      glm::vec4 k;
      for (int c = 0; c < 4; ++c) k[c] = static_cast<float>(ref::ColorValue(v[c], profile));
      counts.push_back(k);
    }
    keep.push_back(h.Texture(w, hgt, counts));
    pass.inputs.push_back({SamplerName(r), keep.back().get()});
  }
  for (const Register& r : fused.io.constants) {
    auto it = constants.find(r.index);
    pass.uniforms.push_back({UniformName(r), it == constants.end() ? glm::vec4(0) : it->second});
  }
  if (profile.IsFloat()) pass.uniforms.push_back({kFusedOneUniform, glm::vec4(1)});
  auto r0 = h.Texture(w, hgt), any = h.Texture(w, hgt);
  pass.outputs = {r0.get(), any.get()};
  EXPECT_TRUE(h.runner->Run(pass, &why)) << why;
  const auto got = r0->Read();
  int mismatches = 0;
  for (size_t px = 0; px < got.size(); ++px)
    for (int c = 0; c < 4; ++c)
      if (got[px][c] != ref.result.r0.values[px][c] && ++mismatches <= 5)
        ADD_FAILURE() << "fused r0 pixel " << px << " channel " << c << ": reference "
                      << ref.result.r0.values[px][c] << ", GL " << got[px][c];
  EXPECT_EQ(mismatches, 0);
  compared += static_cast<int64_t>(got.size()) * 4;
  if (!profile.IsFloat()) {
    EXPECT_GT(flagged, 0) << "the inputs must reach a clamp";
  }
  return compared;
}

TEST(StageEmitter, Ps11Arithmetic_StageByStage_MatchesReference_EveryProfile) {
  GlHarness h;
  for (const char* name : {"nv2x", "d3d8-min", "r200", "float"})
    EXPECT_GT(CompareWithReference(h, kPs11, *FindBuiltinProfile(name)), 10000);
}

TEST(StageEmitter, Ps14Arithmetic_StageByStage_MatchesReference_EveryProfile) {
  GlHarness h;
  for (const char* name : {"r200", "d3d8-min", "float"})
    EXPECT_GT(CompareWithReference(h, kPs14, *FindBuiltinProfile(name)), 10000);
}

TEST(StageEmitter, EveryFixtureArithmeticStage_Compiles_DefaultAndFloatProfiles) {
  GlHarness h;
  ASSERT_NE(h.context, nullptr) << h.reason;
  const std::string dir = std::string(PS1X_SOURCE_DIR) + "/fixtures/shaders";
  int stages = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".psh") continue;
    std::ifstream file(entry.path());
    std::stringstream text;
    text << file.rdbuf();
    ParseResult parsed = Parse(text.str(), entry.path().filename().string());
    ASSERT_TRUE(parsed.program) << entry.path();
    const int version = parsed.program->version.Number();
    for (const Profile* p : {&DefaultProfileFor(version), FindBuiltinProfile("float")}) {
      SCOPED_TRACE(entry.path().filename().string() + " " + p->name);
      auto checked = Check(text.str(), *p);
      if (!checked) continue;
      for (const Stage& stage : checked->plan.stages) {
        if (stage.texture || !stage.live) continue;
        StageShader s;
        std::string why, log;
        ASSERT_TRUE(EmitStage(checked->program, stage, *p, &s, &why)) << why;
        EXPECT_NE(h.cache->Get(gl::FullScreenVertexShader(), s.fragment, &log), nullptr) << log;
        ++stages;
      }
    }
  }
  EXPECT_GT(stages, 20);
}

}  // namespace
}  // namespace ps1x::codegen
