// The reference interpreter. Every arithmetic rule lives in fixed_point/arith, every sampling
// rule in sampling; this file sequences them per pixel and records what happened.
//
// Choices where the spec leaves a value undefined (documented here and in docs/arithmetic.md,
// and the GL engines make the same ones):
// - `phase` (docs/hardware.md 2.5): the alpha of every r# becomes 0; reading it before it is
//   written again gives warning X001.
// - texcrd's 4th channel (docs/hardware.md 5.2) is 0. _dz/_dw give (x/d, y/d, 1/d) as ATI's
//   STR_DR/STQ_DQ swizzles do; a zero divisor gives 1.0 for each divided component.
// - texm3x2pad/texm3x3pad: the float dot product stays in the pixel's addressing state for the
//   texm3x2*/texm3x3* that follows; t(m) receives it quantized like texdp3 (what the stage image
//   shows; validate/plan.h has the pads write t(m)), unclipped-counted, never read back.
// - texkill'ed pixels run the remaining stages (their stage images keep the values), then
//   receive the background colour in r0 and killed = 1.
// - texm3x2depth / texdepth: depth clamped to [0,1] (Wine, docs/hardware.md 11.3); pixels that
//   do not write depth hold 0 in RunResult::depth.
// - texbeml scales rgb only (NV OFFSET_TEXTURE_2D_SCALE, docs/hardware.md 5.1), by the
//   luminance factor clamped to [0,1], in counts: round(count * L) with the profile's rounding.
// - D3DTTFF_PROJECTED (ps.1.1-1.3 `tex` only): a zero divisor gives 1.0 for each divided
//   coordinate, as _dw does (ExecutionPlan::TexCoordinate).
#include "reference/interpreter.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "asm/printer.h"
#include "reference/arith.h"
#include "reference/fixed_point.h"
#include "reference/sampling.h"
#include "validate/channels.h"

namespace ps1x {

namespace {

using ref::Exact;
using ref::Vec4d;

constexpr int kMaxTemps = 6;

struct PixelState {
  std::array<Vec4d, kMaxTemps> r{};
  std::array<Vec4d, kMaxTextureStages> t{};
  std::array<Vec4d, kMaxColors> v{};
  std::array<glm::vec4, kMaxTextureStages> tc{};
  std::array<float, 3> dots{};  // texm3x2/texm3x3 rows computed so far (u', v', w')
  int dot_count = 0;
  bool killed = false;
  bool has_depth = false;
  float depth = 0;
};

// One instruction's result, held until every instruction of the stage has read its sources
// (docs/hardware.md 6.6: both halves of a pair read before either writes).
struct Pending {
  bool writes = false;
  Register reg;
  uint8_t mask = 0;
  Vec4d value{};
  uint8_t saturated = 0;
  uint8_t clipped = 0;
};

// Channels of an arithmetic source that the operation reads (for the phase-alpha warning).
uint8_t ArithSourceChannels(const Instruction& ins) {
  if (ins.op == Opcode::kDp3) return kMaskRgb;
  if (ins.op == Opcode::kDp4) return kMaskAll;
  if (ins.op == Opcode::kBem) return kMaskR | kMaskG;
  return ins.dst ? ins.dst->mask
                 : static_cast<uint8_t>(kMaskAll);  // per-component ops read the written channels
}

uint8_t SelectorChannels(Selector sel, uint8_t channels) {
  if (sel == Selector::kNone) return channels;
  return static_cast<uint8_t>(1u << ref::SelectedComponent(sel, 0));
}

class Interpreter {
 public:
  explicit Interpreter(const ExecutionPlan& x)
      : m_x(x),
        m_program(x.program),
        m_plan(x.plan),
        m_profile(*x.profile),
        m_color(*x.profile),
        m_options(x.requested),
        m_version(x.version),
        m_width(x.width),
        m_height(x.height) {}

  ReferenceOutput Run();

 private:
  // ---- per pixel
  void InitPixel(int x, int y, PixelState* px) const;
  void RunStage(const Stage& stage, PixelState* px, StageResult* result, size_t pixel,
                TraceStage* trace) const;
  Pending RunArith(const Instruction& ins, const PixelState& px, TraceInstruction* tr) const;
  Pending RunTexture(const Instruction& ins, PixelState* px, TraceInstruction* tr) const;
  struct TexCall;
  void Sampled(TexCall* c, const glm::vec3& coord) const;
  void Stored(TexCall* c, const std::array<double, 4>& real) const;
  glm::vec4 Source0(TexCall* c) const;
  float DotTc(TexCall* c) const;
  void RunKill(TexCall* c) const;
  void RunBem(TexCall* c) const;
  void RunMatrix(TexCall* c) const;
  glm::vec3 Reflection(TexCall* c, const glm::vec3& n) const;
  void RunPs14Coordinate(TexCall* c) const;
  void RunTexdepth(TexCall* c) const;

  // ---- helpers
  Vec4d ReadRegister(const Register& reg, const PixelState& px) const;
  float Real(double value) const;  // register value -> real
  // Source of a texture instruction as reals, with its modifiers (only _bx2 is legal).
  glm::vec4 TextureSource(const Source& src, const PixelState& px, TraceInstruction* tr) const;
  void TraceCoordinates(const Instruction& ins, const PixelState& px, int m,
                        TraceInstruction* tr) const;
  // Stores real values into register form (quantize + range clamp); sets clipped bits.
  Vec4d StoreReal(const std::array<double, 4>& real, uint8_t mask, uint8_t* clipped) const;
  Vec4d SampleStage(int stage, const glm::vec3& coord, TraceInstruction* tr) const;
  glm::vec3 ProjectedCoord(const glm::vec4& c, uint8_t mods, TraceInstruction* tr) const;
  TraceSource MakeTraceSource(const Source& src, const Vec4d& raw, const Vec4d& modified) const;
  std::vector<const Stage*> PrepareStages(RunResult* res) const;
  Vec4d RunPixel(int x, int y, const std::vector<const Stage*>& live, RunResult* res,
                 PixelTrace* trace) const;
  void FinishTrace(const Vec4d& final_r0, PixelTrace* trace) const;

  const ExecutionPlan& m_x;
  const Program& m_program;
  const Plan& m_plan;
  const Profile& m_profile;
  ref::ColorTable m_color;  // v# inputs -> register values
  const ReferenceOptions& m_options;
  int m_version;
  int m_width, m_height;
};

void Interpreter::InitPixel(int x, int y, PixelState* px) const {
  size_t idx = static_cast<size_t>(y) * static_cast<size_t>(m_width) + static_cast<size_t>(x);
  for (int i = 0; i < kMaxColors; ++i) {
    if (!m_x.reads_color[static_cast<size_t>(i)]) continue;
    glm::vec4 c = m_x.Color(i, idx);
    for (int k = 0; k < 4; ++k) px->v[i][k] = m_color(c[k]);
  }
  for (int i = 0; i < kMaxTextureStages; ++i)
    if (m_x.reads_texcoord[static_cast<size_t>(i)]) px->tc[i] = m_x.Texcoord(i, x, y);
}

Vec4d Interpreter::ReadRegister(const Register& reg, const PixelState& px) const {
  int i = reg.index;
  switch (reg.file) {
    case RegFile::kTemp: return i >= 0 && i < kMaxTemps ? px.r[i] : Vec4d{};
    case RegFile::kTexture: return i >= 0 && i < kMaxTextureStages ? px.t[i] : Vec4d{};
    case RegFile::kConst: return i >= 0 && i < kMaxConstants ? m_x.constants[i] : Vec4d{};
    case RegFile::kColor: return i >= 0 && i < kMaxColors ? px.v[i] : Vec4d{};
  }
  return {};
}

float Interpreter::Real(double value) const {
  if (m_profile.IsFloat()) return static_cast<float>(value);
  return static_cast<float>(value / m_profile.grid_denominator);
}

TraceSource Interpreter::MakeTraceSource(const Source& src, const Vec4d& raw,
                                         const Vec4d& modified) const {
  TraceSource ts;
  ts.text = SourceText(src);
  ts.raw = raw;
  ts.modified = modified;
  return ts;
}

Pending Interpreter::RunArith(const Instruction& ins, const PixelState& px,
                              TraceInstruction* tr) const {
  Pending out;
  if (!ins.dst) return out;
  out.writes = true;
  out.reg = ins.dst->reg;
  out.mask = ins.dst->mask;
  const bool quantized = !m_profile.IsFloat();
  // docs/hardware.md 4 cnd: 1.1-1.3 test r0.a for every component; 11.1: the co-issued rgb
  // cnd of 1.1-1.3 returns src1 whatever the condition (Wine's behaviour).
  const int cnd_component = m_version < 14 ? 3 : -1;
  const bool cnd_src1 = validate::CndReturnsSrc1(ins, m_version);
  std::array<Vec4d, 3> raw{};
  std::array<Vec4d, 3> modified{};
  ref::ArithArgs<Exact> ex;
  ref::ArithArgs<float> fl;
  ex.cnd_component = fl.cnd_component = cnd_component;
  ex.cnd_always_src1 = fl.cnd_always_src1 = cnd_src1;
  for (size_t i = 0; i < ins.srcs.size() && i < 3; ++i) {
    const Source& src = ins.srcs[i];
    raw[i] = ReadRegister(src.reg, px);
    for (int c = 0; c < 4; ++c) {
      double selected = raw[i][ref::SelectedComponent(src.selector, c)];  // 6.1: selector first
      if (quantized) {
        ex.src[i][c] = ref::ModifiedExact(selected, src.mods, m_profile);
        modified[i][c] = ref::ToDouble(ex.src[i][c]) * m_profile.grid_denominator;
      } else {
        fl.src[i][c] = ref::ApplySourceModifiersFloat(static_cast<float>(selected), src.mods);
        modified[i][c] = fl.src[i][c];
      }
    }
    if (tr) tr->sources.push_back(MakeTraceSource(src, raw[i], modified[i]));
  }
  if (ins.op == Opcode::kBem) {
    // The bump matrix of stage n = destination register number (section 4, bem), quantized to
    // the grid like a constant but not clamped (docs/arithmetic.md step 4).
    const StageInputs& st = m_x.stages[std::clamp(ins.dst->reg.index, 0, kMaxTextureStages - 1)];
    for (int k = 0; k < 4; ++k) {
      ex.bump[k] = {quantized ? static_cast<int64_t>(st.bem[k]) : 0,
                    quantized ? m_profile.grid_denominator : 1};
      fl.bump[k] = st.bumpenv[k];
    }
  }
  std::array<ref::Finished, 4> fin{};
  if (quantized) {
    std::array<Exact, 4> v = ref::EvalArith(ins.op, ex);
    for (int c = 0; c < 4; ++c) fin[c] = ref::FinishExact(v[c], ins.shift, ins.saturate, m_profile);
  } else {
    std::array<float, 4> v = ref::EvalArith(ins.op, fl);
    for (int c = 0; c < 4; ++c) fin[c] = ref::FinishFloat(v[c], ins.shift, ins.saturate);
  }
  for (int c = 0; c < 4; ++c) {
    uint8_t bit = static_cast<uint8_t>(1u << c);
    out.value[c] = fin[c].value;
    if (!(out.mask & bit)) continue;
    if (fin[c].saturated) out.saturated |= bit;
    if (fin[c].clipped) out.clipped |= bit;
  }
  if (tr) {
    for (int c = 0; c < 4; ++c) {
      tr->exact[c] = fin[c].exact;
      tr->result[c] = fin[c].value;
    }
  }
  return out;
}

// The coordinates a texture instruction reads, labelled with their t#: in ps.1.4 those of the t#
// source (texld r1, t2 reads t2's), none for a dependent read of r#; before, those of stage m.
void Interpreter::TraceCoordinates(const Instruction& ins, const PixelState& px, int m,
                                   TraceInstruction* tr) const {
  int k = m;
  if (m_version >= 14 && !ins.srcs.empty()) {
    if (ins.srcs[0].reg.file != RegFile::kTexture) return;
    k = ins.srcs[0].reg.index;
  }
  if (k < 0 || k >= kMaxTextureStages || !m_x.reads_texcoord[static_cast<size_t>(k)]) return;
  const glm::vec4& c = px.tc[static_cast<size_t>(k)];
  tr->address.push_back({fmt::format("tc t{}", k), {c.x, c.y, c.z, c.w}});
}

glm::vec4 Interpreter::TextureSource(const Source& src, const PixelState& px,
                                     TraceInstruction* tr) const {
  Vec4d raw = ReadRegister(src.reg, px);
  Vec4d modified{};
  glm::vec4 real;
  for (int c = 0; c < 4; ++c) {
    if (m_profile.IsFloat()) {
      real[c] = ref::ApplySourceModifiersFloat(static_cast<float>(raw[c]), src.mods);
      modified[c] = real[c];
    } else {
      Exact e = ref::ModifiedExact(raw[c], src.mods, m_profile);
      modified[c] = ref::ToDouble(e) * m_profile.grid_denominator;
      real[c] = static_cast<float>(ref::ToDouble(e));
    }
  }
  if (tr) tr->sources.push_back(MakeTraceSource(src, raw, modified));
  return real;
}

Vec4d Interpreter::StoreReal(const std::array<double, 4>& real, uint8_t mask,
                             uint8_t* clipped) const {
  Vec4d out{};
  for (int c = 0; c < 4; ++c) {
    if (m_profile.IsFloat()) {
      out[c] = static_cast<float>(real[c]);
      continue;
    }
    bool clip = false;
    out[c] = static_cast<double>(
        ref::ClampToRange(ref::RealToCount(real[c], m_profile), m_profile, &clip));
    if (clip && (mask & (1u << c))) *clipped |= static_cast<uint8_t>(1u << c);
  }
  return out;
}

Vec4d Interpreter::SampleStage(int stage, const glm::vec3& coord, TraceInstruction* tr) const {
  int s = std::clamp(stage, 0, kMaxTextureStages - 1);
  ref::SampleInfo info;
  ref::Texel8 texel = ref::Sample(m_x.inputs->stages[s], coord, &info);
  Vec4d value = ref::TexelToRegister(texel, m_profile);
  if (tr) {
    tr->address.push_back({"coord", {coord.x, coord.y, coord.z, 0}});
    tr->address.push_back({"texel_index",
                           {static_cast<double>(info.index[0]), static_cast<double>(info.index[1]),
                            static_cast<double>(info.index[2]), static_cast<double>(info.face)}});
    tr->address.push_back(
        {"fraction8",
         {static_cast<double>(info.fraction[0]), static_cast<double>(info.fraction[1]),
          static_cast<double>(info.fraction[2]), 0}});
    Vec4d k{};
    for (int c = 0; c < 4; ++c) {
      k[c] = texel.k[c];
      double full = texel.is_signed[c] ? 128.0 : 255.0;
      tr->exact[c] =
          m_profile.IsFloat() ? texel.k[c] / full : texel.k[c] * m_profile.grid_denominator / full;
    }
    tr->address.push_back({"texel8", k});
  }
  return value;
}

// ps.1.4 texld/texcrd coordinates (section 5.2): .xyz or .xyw selection was applied by the
// caller; _dz divides by the 3rd, _dw by the 4th coordinate of the source; zero gives 1.0.
glm::vec3 Interpreter::ProjectedCoord(const glm::vec4& c, uint8_t mods,
                                      TraceInstruction* tr) const {
  glm::vec3 xyz(c.x, c.y, c.z);
  if (!(mods & (kModDz | kModDw))) return xyz;
  float d = (mods & kModDz) ? c.z : c.w;
  glm::vec3 out = d == 0.0f ? glm::vec3(1.0f) : glm::vec3(c.x / d, c.y / d, 1.0f / d);
  if (tr) tr->address.push_back({"divided", {out.x, out.y, out.z, d}});
  return out;
}

// One texture instruction at one pixel while it runs: its stage m, TC(m) and its result.
struct Interpreter::TexCall {
  const Instruction& ins;
  PixelState* px;
  TraceInstruction* tr;
  int m = 0;
  glm::vec4 tc{0};
  Pending out;
};

void Interpreter::Sampled(TexCall* c, const glm::vec3& coord) const {
  c->out.value = SampleStage(c->m, coord, c->tr);
}

void Interpreter::Stored(TexCall* c, const std::array<double, 4>& real) const {
  c->out.value = StoreReal(real, c->out.mask, &c->out.clipped);
  if (c->tr)
    for (int k = 0; k < 4; ++k)
      c->tr->exact[k] = m_profile.IsFloat() ? real[k] : real[k] * m_profile.grid_denominator;
}

glm::vec4 Interpreter::Source0(TexCall* c) const {
  return c->ins.srcs.empty() ? glm::vec4(0) : TextureSource(c->ins.srcs[0], *c->px, c->tr);
}

// TC(m).xyz . t(n).rgb in float, in this order (5.1; NVTS "floating-point dot product").
float Interpreter::DotTc(TexCall* c) const {
  const glm::vec4 s = Source0(c);
  const float d = c->tc.x * s.x + c->tc.y * s.y + c->tc.z * s.z;
  if (c->tr) c->tr->address.push_back({"dot", {d, 0, 0, 0}});
  return d;
}

// texkill: discard if any of xyz < 0; the 4th is ignored (5.1, 11.6). 1.4 may test r(m).
void Interpreter::RunKill(TexCall* c) const {
  glm::vec4 tested = c->tc;
  if (m_version >= 14 && c->ins.dst->reg.file == RegFile::kTemp) {
    Vec4d r = ReadRegister(c->ins.dst->reg, *c->px);  // 1.4 tests the register's contents
    tested = glm::vec4(Real(r[0]), Real(r[1]), Real(r[2]), Real(r[3]));
  }
  const bool kill = tested.x < 0 || tested.y < 0 || tested.z < 0;
  c->px->killed = c->px->killed || kill;
  if (c->tr) {
    c->tr->address.push_back({"tested", {tested.x, tested.y, tested.z, tested.w}});
    c->tr->killed = kill;
  }
}

// texbem/texbeml: u' = TC(m).u + M00 du + M10 dv; v' = TC(m).v + M01 du + M11 dv with M of
// stage m (5.1), evaluated left to right in float; texbeml scales rgb by the luminance.
void Interpreter::RunBem(TexCall* c) const {
  const glm::vec4 s = Source0(c);
  const StageInputs& b = m_x.stages[static_cast<size_t>(c->m)];
  const float u = c->tc.x + b.bumpenv[0] * s.x + b.bumpenv[2] * s.y;
  const float v = c->tc.y + b.bumpenv[1] * s.x + b.bumpenv[3] * s.y;
  Sampled(c, glm::vec3(u, v, c->tc.z));
  if (c->ins.op != Opcode::kTexbeml) return;
  // L = clamp(t(n).b * LSCALE + LOFFSET, 0, 1) (NVTS, DXBC clamp), applied to rgb.
  const float l = std::clamp(s.z * b.luminance[0] + b.luminance[1], 0.0f, 1.0f);
  for (int k = 0; k < 3; ++k) {
    const float scaled = static_cast<float>(c->out.value[k]) * l;
    c->out.value[k] = m_profile.IsFloat()
                          ? static_cast<double>(scaled)
                          : static_cast<double>(m_profile.rounding == Rounding::kNearest
                                                    ? std::floor(scaled + 0.5f)
                                                    : std::floor(scaled));
  }
  if (c->tr) c->tr->address.push_back({"luminance", {l, 0, 0, 0}});
}

// The rows of texm3x2* / texm3x3*: the pads keep their float dot products in the pixel's
// addressing state (7.1); the final row uses them.
void Interpreter::RunMatrix(TexCall* c) const {
  PixelState* px = c->px;
  const float d = DotTc(c);
  switch (c->ins.op) {
    case Opcode::kTexm3x2pad:
    case Opcode::kTexm3x3pad: {
      // t(m) shows the dot product stored like texdp3, but that copy is never read back (the
      // pad's register is unusable afterwards) so its clipping is not counted.
      if (px->dot_count >= 2) px->dot_count = 0;
      px->dots[static_cast<size_t>(px->dot_count++)] = d;
      uint8_t ignored = 0;
      c->out.value = StoreReal({d, d, d, d}, c->out.mask, &ignored);
      return;
    }
    case Opcode::kTexm3x2tex: Sampled(c, glm::vec3(px->dots[0], d, 0.0f)); break;  // (u', v')
    case Opcode::kTexm3x2depth: {  // depth = (w == 0) ? 1 : u'/w, clamped to [0,1] (Wine)
      px->depth = std::clamp(d == 0.0f ? 1.0f : px->dots[0] / d, 0.0f, 1.0f);
      px->has_depth = true;
      if (c->tr) c->tr->address.push_back({"depth", {px->depth, 0, 0, 0}});
      break;
    }
    case Opcode::kTexm3x3tex: Sampled(c, glm::vec3(px->dots[0], px->dots[1], d)); break;
    case Opcode::kTexm3x3: Stored(c, {px->dots[0], px->dots[1], d, 1.0}); break;
    default: Sampled(c, Reflection(c, glm::vec3(px->dots[0], px->dots[1], d))); break;
  }
  px->dot_count = 0;
}

// texm3x3spec/vspec: N = (u', v', w'); E = c# (spec) or (TC(m-2).q, TC(m-1).q, TC(m).q)
// (vspec); R = 2 (N.E) / (N.N) N - E (NVTS, 9.3), in float in this order; N = 0 gives R = -E.
glm::vec3 Interpreter::Reflection(TexCall* c, const glm::vec3& n) const {
  glm::vec3 e;
  if (c->ins.op == Opcode::kTexm3x3spec) {
    Vec4d k = c->ins.srcs.size() > 1 ? ReadRegister(c->ins.srcs[1].reg, *c->px) : Vec4d{};
    e = glm::vec3(Real(k[0]), Real(k[1]), Real(k[2]));
  } else {
    e = glm::vec3(c->px->tc[static_cast<size_t>(std::max(c->m - 2, 0))].w,
                  c->px->tc[static_cast<size_t>(std::max(c->m - 1, 0))].w, c->tc.w);
  }
  const float ne = n.x * e.x + n.y * e.y + n.z * e.z;
  const float nn = n.x * n.x + n.y * n.y + n.z * n.z;
  const float scale = nn == 0.0f ? 0.0f : 2.0f * ne / nn;
  const glm::vec3 r(scale * n.x - e.x, scale * n.y - e.y, scale * n.z - e.z);
  if (c->tr) {
    c->tr->address.push_back({"N", {n.x, n.y, n.z, 0}});
    c->tr->address.push_back({"E", {e.x, e.y, e.z, 0}});
    c->tr->address.push_back({"R", {r.x, r.y, r.z, 0}});
  }
  return r;
}

// ps.1.4 texld/texcrd (5.2): r(m) from t(n) (.xyz or .xyw) or, in phase 2 (texld), r(n).xyz.
void Interpreter::RunPs14Coordinate(TexCall* c) const {
  glm::vec4 coords(0);
  uint8_t mods = 0;
  if (!c->ins.srcs.empty()) {
    const Source& src = c->ins.srcs[0];
    mods = src.mods;
    if (src.reg.file == RegFile::kTexture) {
      const glm::vec4 t = c->px->tc[static_cast<size_t>(std::clamp(src.reg.index, 0, 5))];
      coords = src.swizzle == TexSwizzle::kXyw ? glm::vec4(t.x, t.y, t.w, t.w) : t;
      if (c->tr) c->tr->address.push_back({"selected", {coords.x, coords.y, coords.z, coords.w}});
    } else {
      Vec4d r = ReadRegister(src.reg, *c->px);
      coords = glm::vec4(Real(r[0]), Real(r[1]), Real(r[2]), Real(r[3]));
      if (c->tr) c->tr->sources.push_back(MakeTraceSource(src, r, r));
    }
  }
  const glm::vec3 coord = ProjectedCoord(coords, mods, c->tr);
  if (c->ins.op == Opcode::kTexld)
    Sampled(c, coord);
  else  // texcrd: no [0,1] clamp (11.4); the 4th channel is undefined: 0
    Stored(c, {coord.x, coord.y, coord.z, 0.0});
}

// texdepth: depth = r5.r / r5.g, 1.0 when r5.g == 0 (5.2); r5.g capped at 1 and the result
// clamped to [0,1] as Wine's tests show (11.3).
void Interpreter::RunTexdepth(TexCall* c) const {
  const Vec4d r = ReadRegister(c->ins.dst->reg, *c->px);
  const float num = Real(r[0]);
  const float den = std::min(Real(r[1]), 1.0f);
  c->px->depth = std::clamp(den == 0.0f ? 1.0f : num / den, 0.0f, 1.0f);
  c->px->has_depth = true;
  if (c->tr) c->tr->address.push_back({"depth", {c->px->depth, num, den, 0}});
}

Pending Interpreter::RunTexture(const Instruction& ins, PixelState* px,
                                TraceInstruction* tr) const {
  if (!ins.dst) return {};
  TexCall c{ins, px, tr, 0, glm::vec4(0), Pending{}};
  c.m = std::clamp(ins.dst->reg.index, 0, kMaxTextureStages - 1);
  c.tc = px->tc[static_cast<size_t>(c.m)];
  c.out.reg = ins.dst->reg;
  // 1.1-1.3: no masks (5.1)
  c.out.mask = m_version >= 14 ? ins.dst->mask : static_cast<uint8_t>(kMaskAll);
  c.out.writes = WritesRegister(ins);
  if (tr) TraceCoordinates(ins, *px, c.m, tr);
  switch (ins.op) {
    case Opcode::kTex: {  // t(m) = Sample(m, TC(m)), projected when the stage says so
      const glm::vec3 coord = m_x.TexCoordinate(c.m, c.tc);
      if (tr && m_x.stages[static_cast<size_t>(c.m)].projected)
        tr->address.push_back({"projected", {coord.x, coord.y, coord.z, 0}});
      Sampled(&c, coord);
      break;
    }
    case Opcode::kTexcoord:  // t(m) = clamp((u, v, w, 1), 0, 1) (5.1, 11.4)
      Stored(&c, {std::clamp<double>(c.tc.x, 0, 1), std::clamp<double>(c.tc.y, 0, 1),
                  std::clamp<double>(c.tc.z, 0, 1), 1.0});
      break;
    case Opcode::kTexkill: RunKill(&c); break;
    case Opcode::kTexbem:
    case Opcode::kTexbeml: RunBem(&c); break;
    case Opcode::kTexreg2ar: {  // Sample(m, (t(n).a, t(n).r))
      const glm::vec4 s = Source0(&c);
      Sampled(&c, glm::vec3(s.w, s.x, 0.0f));
      break;
    }
    case Opcode::kTexreg2gb: {  // Sample(m, (t(n).g, t(n).b))
      const glm::vec4 s = Source0(&c);
      Sampled(&c, glm::vec3(s.y, s.z, 0.0f));
      break;
    }
    case Opcode::kTexreg2rgb: Sampled(&c, glm::vec3(Source0(&c))); break;  // Sample(m, t(n).rgb)
    case Opcode::kTexm3x2pad:
    case Opcode::kTexm3x3pad:
    case Opcode::kTexm3x2tex:
    case Opcode::kTexm3x2depth:
    case Opcode::kTexm3x3tex:
    case Opcode::kTexm3x3:
    case Opcode::kTexm3x3spec:
    case Opcode::kTexm3x3vspec: RunMatrix(&c); break;
    case Opcode::kTexdp3: {  // t(m).rgba = TC(m).xyz . t(n).rgb
      const double d = DotTc(&c);
      Stored(&c, {d, d, d, d});
      break;
    }
    case Opcode::kTexdp3tex:  // Sample(m, (TC(m).xyz . t(n).rgb, 0, 0)): a 1D lookup
      Sampled(&c, glm::vec3(DotTc(&c), 0.0f, 0.0f));
      break;
    case Opcode::kTexld:
    case Opcode::kTexcrd: RunPs14Coordinate(&c); break;
    case Opcode::kTexdepth: RunTexdepth(&c); break;
    case Opcode::kAdd:
    case Opcode::kSub:
    case Opcode::kMul:
    case Opcode::kMad:
    case Opcode::kLrp:
    case Opcode::kMov:
    case Opcode::kCnd:
    case Opcode::kCmp:
    case Opcode::kDp3:
    case Opcode::kDp4:
    case Opcode::kBem:
    case Opcode::kNop:
    case Opcode::kDef:
    case Opcode::kPhase: break;
  }
  if (tr) tr->result = c.out.value;
  return c.out;
}

void Interpreter::RunStage(const Stage& stage, PixelState* px, StageResult* result, size_t pixel,
                           TraceStage* trace) const {
  std::array<Pending, 2> pending{};
  size_t count = std::min<size_t>(stage.instructions.size(), 2);
  // Every instruction of the stage reads and computes before any writes (6.6).
  for (size_t k = 0; k < count; ++k) {
    int index = stage.instructions[k];
    const Instruction& ins = m_program.instructions[static_cast<size_t>(index)];
    TraceInstruction* tr = nullptr;
    if (trace) {
      trace->instructions.emplace_back();
      tr = &trace->instructions.back();
      tr->instruction = index;
      tr->text = ins.text.empty() ? InstructionText(ins) : ins.text;
    }
    switch (Info(ins.op).kind) {
      case OpKind::kArith: pending[k] = RunArith(ins, *px, tr); break;
      case OpKind::kTexture: pending[k] = RunTexture(ins, px, tr); break;
      case OpKind::kDef:
      case OpKind::kPhase:
      case OpKind::kNop: break;
    }
    if (tr && pending[k].writes) {
      tr->written = pending[k].mask;
      tr->saturated = pending[k].saturated;
      tr->clipped = pending[k].clipped;
    }
  }
  for (size_t k = 0; k < count; ++k) {
    const Pending& p = pending[k];
    if (!p.writes) continue;
    Vec4d* target = nullptr;
    int i = p.reg.index;
    switch (p.reg.file) {
      case RegFile::kTemp: target = i >= 0 && i < kMaxTemps ? &px->r[i] : nullptr; break;
      case RegFile::kTexture: target = i >= 0 && i < kMaxTextureStages ? &px->t[i] : nullptr; break;
      case RegFile::kConst:
      case RegFile::kColor: break;  // read-only: the validator rejects such writes
    }
    for (int c = 0; c < 4; ++c) {
      uint8_t bit = static_cast<uint8_t>(1u << c);
      if (!(p.mask & bit)) continue;
      if (target) (*target)[c] = p.value[c];
      if (p.saturated & bit) ++result->counts.saturated[c];
      if (p.clipped & bit) ++result->counts.clipped[c];
    }
    for (auto& image : result->written) {
      if (image.reg != p.reg) continue;
      for (int c = 0; c < 4; ++c)
        if (p.mask & (1u << c)) image.values[pixel][c] = static_cast<float>(p.value[c]);
    }
  }
}

// Each live stage's result slot, with images of the registers it writes when they were asked
// for; the live stages in order.
std::vector<const Stage*> Interpreter::PrepareStages(RunResult* res) const {
  std::vector<const Stage*> live;
  for (const auto& st : m_plan.stages) {
    if (!st.live) continue;
    live.push_back(&st);
    StageResult sr;
    sr.stage = st.index;
    sr.instructions = st.instructions;
    for (int index : st.instructions) {
      const Instruction& ins = m_program.instructions[static_cast<size_t>(index)];
      if (!m_options.keep_stage_images || !WritesRegister(ins)) continue;
      const uint8_t mask = WrittenMask(ins, m_version);
      auto it = std::find_if(sr.written.begin(), sr.written.end(),
                             [&](const RegisterImage& im) { return im.reg == ins.dst->reg; });
      if (it != sr.written.end()) {
        it->mask |= mask;
        continue;
      }
      RegisterImage im;
      im.reg = ins.dst->reg;
      im.mask = mask;
      im.width = m_width;
      im.height = m_height;
      im.values.assign(m_x.pixels, glm::vec4(0));
      sr.written.push_back(std::move(im));
    }
    res->stages.push_back(std::move(sr));
  }
  return live;
}

// Runs the live stages at one covered pixel; returns its final r0.
Vec4d Interpreter::RunPixel(int x, int y, const std::vector<const Stage*>& live, RunResult* res,
                            PixelTrace* trace) const {
  const size_t idx = static_cast<size_t>(y) * static_cast<size_t>(m_width) + static_cast<size_t>(x);
  PixelState px;
  InitPixel(x, y, &px);
  bool alpha_lost = false;
  for (size_t s = 0; s < live.size(); ++s) {
    const Stage& st = *live[s];
    if (!alpha_lost && m_x.AfterPhase(st)) {
      for (auto& r : px.r) r[3] = 0;  // docs/hardware.md 2.5: alpha lost at `phase`
      alpha_lost = true;
    }
    TraceStage* ts = nullptr;
    if (trace) {
      trace->stages.emplace_back();
      ts = &trace->stages.back();
      ts->stage = st.index;
    }
    RunStage(st, &px, &res->stages[s], idx, ts);
  }
  if (!alpha_lost && m_x.has_phase)
    for (auto& r : px.r) r[3] = 0;
  if (px.has_depth && m_x.has_depth) res->depth[idx] = px.depth;
  if (trace) trace->killed = px.killed;
  if (!px.killed) return px.r[0];
  if (m_x.has_kill) res->killed[idx] = 1;
  return m_x.background;
}

void Interpreter::FinishTrace(const Vec4d& final_r0, PixelTrace* trace) const {
  trace->final_counts = final_r0;
  for (int c = 0; c < 4; ++c) {
    trace->final_real[c] =
        m_profile.IsFloat() ? final_r0[c] : final_r0[c] / m_profile.grid_denominator;
    trace->final_8bit[c] = RegisterToUnorm8(final_r0[c], m_profile);
  }
}

ReferenceOutput Interpreter::Run() {
  ReferenceOutput output;
  RunResult& res = output.result;
  res.width = m_width;
  res.height = m_height;
  res.grid_denominator = m_profile.grid_denominator;
  CheckPhaseAlpha(m_program, &output.diagnostics);
  const std::vector<const Stage*> live = PrepareStages(&res);
  if (m_x.has_kill) res.killed.assign(m_x.pixels, 0);
  if (m_x.has_depth) res.depth.assign(m_x.pixels, 0.0f);
  res.r0.reg = Register{RegFile::kTemp, 0};
  res.r0.mask = kMaskAll;
  res.r0.width = m_width;
  res.r0.height = m_height;
  res.r0.values.assign(m_x.pixels, glm::vec4(0));

  std::optional<std::pair<int, int>> trace_at = m_options.trace_pixel;
  if (trace_at && (trace_at->first < 0 || trace_at->first >= m_width || trace_at->second < 0 ||
                   trace_at->second >= m_height))
    trace_at.reset();
  for (int y = 0; y < m_height; ++y) {
    for (int x = 0; x < m_width; ++x) {
      size_t idx = static_cast<size_t>(y) * static_cast<size_t>(m_width) + static_cast<size_t>(x);
      PixelTrace* trace = nullptr;
      if (trace_at && trace_at->first == x && trace_at->second == y) {
        output.trace.emplace();
        trace = &*output.trace;
        trace->x = x;
        trace->y = y;
        trace->covered = m_x.covered[idx] != 0;
      }
      const Vec4d final_r0 = m_x.covered[idx] ? RunPixel(x, y, live, &res, trace) : m_x.background;
      for (int c = 0; c < 4; ++c) res.r0.values[idx][c] = static_cast<float>(final_r0[c]);
      if (trace) FinishTrace(final_r0, trace);
    }
  }
  for (const auto& sr : res.stages)
    for (int c = 0; c < 4; ++c) {
      res.totals.clipped[c] += sr.counts.clipped[c];
      res.totals.saturated[c] += sr.counts.saturated[c];
    }
  return output;
}

}  // namespace

void CheckPhaseAlpha(const Program& program, Diagnostics* diags) {
  const size_t boundary = PhaseBoundary(program);
  if (boundary == program.instructions.size()) return;
  std::array<bool, kMaxTemps> alpha_lost;
  alpha_lost.fill(true);
  const auto& list = program.instructions;
  for (size_t i = boundary + 1; i < list.size(); ++i) {
    // A pair reads before it writes: collect the reads of both halves first.
    size_t end = i + 1;
    while (end < list.size() && list[end].coissue) ++end;
    for (size_t k = i; k < end; ++k) {
      const Instruction& ins = list[k];
      if (Info(ins.op).kind != OpKind::kArith) continue;
      for (const auto& src : ins.srcs) {
        if (src.reg.file != RegFile::kTemp || src.reg.index < 0 || src.reg.index >= kMaxTemps)
          continue;
        uint8_t ch = SelectorChannels(src.selector, ArithSourceChannels(ins));
        if ((ch & kMaskA) && alpha_lost[src.reg.index]) {
          diags->push_back(
              {Severity::kWarning, "X001", program.file, src.loc,
               fmt::format("expected r{0}.a to be written after `phase` before it is read, "
                           "found a read of the alpha lost at the phase marker "
                           "(docs/hardware.md 2.5); every engine reads it as 0",
                           src.reg.index)});
          alpha_lost[src.reg.index] = false;  // one warning per register
        }
      }
    }
    for (size_t k = i; k < end; ++k) {
      const Instruction& ins = list[k];
      if (ins.dst && ins.dst->reg.file == RegFile::kTemp && (ins.dst->mask & kMaskA) &&
          ins.dst->reg.index >= 0 && ins.dst->reg.index < kMaxTemps && WritesRegister(ins))
        alpha_lost[ins.dst->reg.index] = false;
    }
    i = end - 1;
  }
}

int RegisterToUnorm8(double value, const Profile& profile) {
  if (profile.IsFloat())
    return static_cast<int>(std::floor(std::clamp(value, 0.0, 1.0) * 255.0 + 0.5));
  int64_t d = profile.grid_denominator;
  auto k = std::clamp<int64_t>(std::llround(value), 0, d);
  return static_cast<int>(ref::Round(k * 255, d, Rounding::kNearest));
}

ReferenceOutput RunReference(const ExecutionPlan& plan) {
  return Interpreter(plan).Run();
}

ReferenceOutput RunReference(const Program& program, const Plan& plan, const Profile& profile,
                             const ShaderInputs& inputs, const ReferenceOptions& options) {
  return RunReference(Resolve(program, plan, profile, inputs, options));
}

}  // namespace ps1x
