// The reference interpreter. Every arithmetic rule lives in fixed_point/arith, every sampling
// rule in sampling; this file sequences them per pixel and records what happened.
//
// Choices where the spec leaves a value undefined (documented here and in docs/arithmetic.md,
// and the GL engines make the same ones):
// - `phase` (ps1x-reference.md 2.5): the alpha of every r# becomes 0; reading it before it is
//   written again gives warning X001.
// - texcrd's 4th channel (ps1x-reference.md 5.2) is 0. _dz/_dw give (x/d, y/d, 1/d) as ATI's
//   STR_DR/STQ_DQ swizzles do; a zero divisor gives 1.0 for each divided component.
// - texm3x2pad/texm3x3pad: the float dot product stays in the pixel's addressing state for the
//   texm3x2*/texm3x3* that follows; t(m) receives it quantized like texdp3 (what the stage image
//   shows; validate/plan.h has the pads write t(m)), unclipped-counted, never read back.
// - texkill'ed pixels run the remaining stages (their stage images keep the values), then
//   receive the background colour in r0 and killed = 1.
// - texm3x2depth / texdepth: depth clamped to [0,1] (Wine, ps1x-reference.md 11.3); pixels that
//   do not write depth hold 0 in RunResult::depth.
// - texbeml scales rgb only (NV OFFSET_TEXTURE_2D_SCALE, ps1x-reference.md 5.1), by the
//   luminance factor clamped to [0,1], in counts: round(count * L) with the profile's rounding.
// - D3DTTFF_PROJECTED is not modelled (ShaderInputs has no such state).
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
// (ps1x-reference.md 6.6: both halves of a pair read before either writes).
struct Pending {
  bool writes = false;
  Register reg;
  uint8_t mask = 0;
  Vec4d value{};
  uint8_t saturated = 0;
  uint8_t clipped = 0;
};

bool IsTexDepthOp(Opcode op) {
  return op == Opcode::kTexdepth || op == Opcode::kTexm3x2depth;
}

// Register and channels a stage image shows for one instruction, if any.
bool WritesRegister(const Instruction& ins) {
  if (!ins.dst) return false;
  switch (Info(ins.op).kind) {
    case OpKind::kArith: return true;
    case OpKind::kTexture: return ins.op != Opcode::kTexkill && !IsTexDepthOp(ins.op);
    case OpKind::kDef:
    case OpKind::kPhase:
    case OpKind::kNop: return false;
  }
  return false;
}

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
  Interpreter(const Program& program, const Plan& plan, const Profile& profile,
              const ShaderInputs& inputs, const ReferenceOptions& options)
      : m_program(program),
        m_plan(plan),
        m_profile(profile),
        m_color(profile),
        m_inputs(inputs),
        m_options(options),
        m_version(program.version.Number()),
        m_width(inputs.pixels.width),
        m_height(inputs.pixels.height) {}

  ReferenceOutput Run();

 private:
  // ---- setup
  void LoadConstants();

  // ---- per pixel
  void InitPixel(int x, int y, PixelState* px) const;
  void RunStage(const Stage& stage, PixelState* px, StageResult* result, size_t pixel,
                TraceStage* trace) const;
  Pending RunArith(const Instruction& ins, const PixelState& px, TraceInstruction* tr) const;
  Pending RunTexture(const Instruction& ins, PixelState* px, TraceInstruction* tr) const;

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
  Vec4d BackgroundRegister() const;

  const Program& m_program;
  const Plan& m_plan;
  const Profile& m_profile;
  ref::ColorTable m_color;  // v# inputs -> register values
  const ShaderInputs& m_inputs;
  const ReferenceOptions& m_options;
  int m_version;
  int m_width, m_height;
  std::array<Vec4d, kMaxConstants> m_constants{};
};

void Interpreter::LoadConstants() {
  std::array<glm::vec4, kMaxConstants> values{};
  // D3D8 turns each def into a constant set at bind time, so a later API set wins (2.1); the last
  // duplicate def wins (section 4, def).
  for (const auto& ins : m_program.instructions)
    if (ins.op == Opcode::kDef && ins.dst && ins.dst->reg.index >= 0 &&
        ins.dst->reg.index < kMaxConstants)
      values[ins.dst->reg.index] = {ins.def_values[0], ins.def_values[1], ins.def_values[2],
                                    ins.def_values[3]};
  for (int i = 0; i < kMaxConstants; ++i) {
    if (m_inputs.constant_set[i]) values[i] = m_inputs.constants[i];
    for (int c = 0; c < 4; ++c) m_constants[i][c] = ref::ConstantValue(values[i][c], m_profile);
  }
}

void Interpreter::InitPixel(int x, int y, PixelState* px) const {
  size_t idx = static_cast<size_t>(y) * static_cast<size_t>(m_width) + static_cast<size_t>(x);
  const PixelInputs& in = m_inputs.pixels;
  for (int i = 0; i < kMaxColors; ++i) {
    // A missing colour is D3D's missing diffuse colour, white (issue 3 run contract).
    glm::vec4 c = in.color[i].size() > idx ? in.color[i][idx] : glm::vec4(1, 1, 1, 1);
    for (int k = 0; k < 4; ++k) px->v[i][k] = m_color(c[k]);
  }
  float u = (static_cast<float>(x) + 0.5f) / static_cast<float>(m_width);
  float v = (static_cast<float>(y) + 0.5f) / static_cast<float>(m_height);
  for (int i = 0; i < kMaxTextureStages; ++i)
    px->tc[i] = in.texcoord[i].size() > idx ? in.texcoord[i][idx] : glm::vec4(u, v, 0, 1);
}

Vec4d Interpreter::ReadRegister(const Register& reg, const PixelState& px) const {
  int i = reg.index;
  switch (reg.file) {
    case RegFile::kTemp: return i >= 0 && i < kMaxTemps ? px.r[i] : Vec4d{};
    case RegFile::kTexture: return i >= 0 && i < kMaxTextureStages ? px.t[i] : Vec4d{};
    case RegFile::kConst: return i >= 0 && i < kMaxConstants ? m_constants[i] : Vec4d{};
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
  // ps1x-reference.md 4 cnd: 1.1-1.3 test r0.a for every component; 11.1: the co-issued rgb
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
    int stage = std::clamp(ins.dst->reg.index, 0, kMaxTextureStages - 1);
    const BumpEnv& b = m_inputs.stages[stage].bumpenv;
    std::array<float, 4> m{b.m00, b.m01, b.m10, b.m11};
    for (int k = 0; k < 4; ++k) {
      ex.bump[k] = {quantized ? ref::RealToCount(m[k], m_profile) : 0,
                    quantized ? m_profile.grid_denominator : 1};
      fl.bump[k] = m[k];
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
  ref::Texel8 texel = ref::Sample(m_inputs.stages[s], coord, &info);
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

Pending Interpreter::RunTexture(const Instruction& ins, PixelState* px,
                                TraceInstruction* tr) const {
  Pending out;
  if (!ins.dst) return out;
  const int m = std::clamp(ins.dst->reg.index, 0, kMaxTextureStages - 1);
  const glm::vec4 tc = px->tc[m];
  out.reg = ins.dst->reg;
  out.mask =
      m_version >= 14 ? ins.dst->mask : static_cast<uint8_t>(kMaskAll);  // 1.1-1.3: no masks (5.1)
  out.writes = WritesRegister(ins);
  auto sampled = [&](const glm::vec3& coord) { out.value = SampleStage(m, coord, tr); };
  auto stored = [&](const std::array<double, 4>& real) {
    out.value = StoreReal(real, out.mask, &out.clipped);
    if (tr)
      for (int c = 0; c < 4; ++c)
        tr->exact[c] = m_profile.IsFloat() ? real[c] : real[c] * m_profile.grid_denominator;
  };
  auto src0 = [&]() {
    return ins.srcs.empty() ? glm::vec4(0) : TextureSource(ins.srcs[0], *px, tr);
  };
  auto dot_tc = [&](const glm::vec4& s) {
    // TC(m).xyz . t(n).rgb in float, in this order (5.1; NVTS "floating-point dot product").
    float d = tc.x * s.x + tc.y * s.y + tc.z * s.z;
    if (tr) tr->address.push_back({"dot", {d, 0, 0, 0}});
    return d;
  };
  if (tr) TraceCoordinates(ins, *px, m, tr);

  switch (ins.op) {
    case Opcode::kTex:  // t(m) = Sample(m, TC(m))
      sampled(glm::vec3(tc));
      break;
    case Opcode::kTexcoord:  // t(m) = clamp((u, v, w, 1), 0, 1) (5.1, 11.4)
      stored({std::clamp<double>(tc.x, 0, 1), std::clamp<double>(tc.y, 0, 1),
              std::clamp<double>(tc.z, 0, 1), 1.0});
      break;
    case Opcode::kTexkill: {  // discard if any of xyz < 0; the 4th is ignored (5.1, 11.6)
      glm::vec4 tested = tc;
      if (m_version >= 14 && ins.dst->reg.file == RegFile::kTemp) {
        Vec4d r = ReadRegister(ins.dst->reg, *px);  // 1.4 tests the register's contents
        tested = glm::vec4(Real(r[0]), Real(r[1]), Real(r[2]), Real(r[3]));
      }
      bool kill = tested.x < 0 || tested.y < 0 || tested.z < 0;
      px->killed = px->killed || kill;
      if (tr) {
        tr->address.push_back({"tested", {tested.x, tested.y, tested.z, tested.w}});
        tr->killed = kill;
      }
      break;
    }
    case Opcode::kTexbem:
    case Opcode::kTexbeml: {
      // u' = TC(m).u + M00 du + M10 dv; v' = TC(m).v + M01 du + M11 dv with M of stage m (5.1),
      // evaluated left to right in float.
      glm::vec4 s = src0();
      const BumpEnv& b = m_inputs.stages[m].bumpenv;
      float u = tc.x + b.m00 * s.x + b.m10 * s.y;
      float v = tc.y + b.m01 * s.x + b.m11 * s.y;
      sampled(glm::vec3(u, v, tc.z));
      if (ins.op == Opcode::kTexbeml) {
        // L = clamp(t(n).b * LSCALE + LOFFSET, 0, 1) (NVTS, DXBC clamp), applied to rgb.
        float l = std::clamp(s.z * b.lscale + b.loffset, 0.0f, 1.0f);
        for (int c = 0; c < 3; ++c) {
          float scaled = static_cast<float>(out.value[c]) * l;
          out.value[c] = m_profile.IsFloat()
                             ? static_cast<double>(scaled)
                             : static_cast<double>(m_profile.rounding == Rounding::kNearest
                                                       ? std::floor(scaled + 0.5f)
                                                       : std::floor(scaled));
        }
        if (tr) tr->address.push_back({"luminance", {l, 0, 0, 0}});
      }
      break;
    }
    case Opcode::kTexreg2ar: {  // Sample(m, (t(n).a, t(n).r))
      glm::vec4 s = src0();
      sampled(glm::vec3(s.w, s.x, 0.0f));
      break;
    }
    case Opcode::kTexreg2gb: {  // Sample(m, (t(n).g, t(n).b))
      glm::vec4 s = src0();
      sampled(glm::vec3(s.y, s.z, 0.0f));
      break;
    }
    case Opcode::kTexreg2rgb: {  // Sample(m, t(n).rgb)
      glm::vec4 s = src0();
      sampled(glm::vec3(s));
      break;
    }
    case Opcode::kTexm3x2pad:
    case Opcode::kTexm3x3pad: {
      // One row of the matrix. The float dot product feeds the final row (addressing maths in
      // float, 7.1); t(m) shows it stored like texdp3, but that copy is never read back (the
      // pad's register is unusable afterwards) so its clipping is not counted.
      float d = dot_tc(src0());
      if (px->dot_count >= 2) px->dot_count = 0;
      px->dots[px->dot_count++] = d;
      uint8_t ignored = 0;
      out.value = StoreReal({d, d, d, d}, out.mask, &ignored);
      break;
    }
    case Opcode::kTexm3x2tex: {  // Sample(m+1, (u', v'))
      float d = dot_tc(src0());
      sampled(glm::vec3(px->dots[0], d, 0.0f));
      px->dot_count = 0;
      break;
    }
    case Opcode::kTexm3x2depth: {  // depth = (w == 0) ? 1 : u'/w, clamped to [0,1] (Wine)
      float w = dot_tc(src0());
      float depth = w == 0.0f ? 1.0f : px->dots[0] / w;
      px->depth = std::clamp(depth, 0.0f, 1.0f);
      px->has_depth = true;
      px->dot_count = 0;
      if (tr) tr->address.push_back({"depth", {px->depth, 0, 0, 0}});
      break;
    }
    case Opcode::kTexm3x3tex: {  // Sample(m+2, (u', v', w'))
      float d = dot_tc(src0());
      sampled(glm::vec3(px->dots[0], px->dots[1], d));
      px->dot_count = 0;
      break;
    }
    case Opcode::kTexm3x3: {  // t(m+2) = (u', v', w', 1)
      float d = dot_tc(src0());
      stored({px->dots[0], px->dots[1], d, 1.0});
      px->dot_count = 0;
      break;
    }
    case Opcode::kTexm3x3spec:
    case Opcode::kTexm3x3vspec: {
      // N = (u', v', w'); E = c# (spec) or (TC(m).q, TC(m+1).q, TC(m+2).q) (vspec);
      // R = 2 (N.E) / (N.N) N - E (NVTS, 9.3), in float in this order; N = 0 gives R = -E.
      float d = dot_tc(src0());
      glm::vec3 n(px->dots[0], px->dots[1], d);
      glm::vec3 e;
      if (ins.op == Opcode::kTexm3x3spec) {
        Vec4d c = ins.srcs.size() > 1 ? ReadRegister(ins.srcs[1].reg, *px) : Vec4d{};
        e = glm::vec3(Real(c[0]), Real(c[1]), Real(c[2]));
      } else {
        e = glm::vec3(px->tc[std::max(m - 2, 0)].w, px->tc[std::max(m - 1, 0)].w, tc.w);
      }
      float ne = n.x * e.x + n.y * e.y + n.z * e.z;
      float nn = n.x * n.x + n.y * n.y + n.z * n.z;
      float scale = nn == 0.0f ? 0.0f : 2.0f * ne / nn;
      glm::vec3 r(scale * n.x - e.x, scale * n.y - e.y, scale * n.z - e.z);
      if (tr) {
        tr->address.push_back({"N", {n.x, n.y, n.z, 0}});
        tr->address.push_back({"E", {e.x, e.y, e.z, 0}});
        tr->address.push_back({"R", {r.x, r.y, r.z, 0}});
      }
      sampled(r);
      px->dot_count = 0;
      break;
    }
    case Opcode::kTexdp3: {  // t(m).rgba = TC(m).xyz . t(n).rgb
      double d = dot_tc(src0());
      stored({d, d, d, d});
      break;
    }
    case Opcode::kTexdp3tex: {  // Sample(m, (TC(m).xyz . t(n).rgb, 0, 0)): a 1D lookup
      float d = dot_tc(src0());
      sampled(glm::vec3(d, 0.0f, 0.0f));
      break;
    }
    case Opcode::kTexld:
    case Opcode::kTexcrd: {
      // ps.1.4 (5.2): r(m) from t(n) (.xyz or .xyw) or, in phase 2 (texld), r(n).xyz.
      glm::vec4 c(0);
      uint8_t mods = 0;
      if (!ins.srcs.empty()) {
        const Source& src = ins.srcs[0];
        mods = src.mods;
        if (src.reg.file == RegFile::kTexture) {
          glm::vec4 t = px->tc[std::clamp(src.reg.index, 0, kMaxTextureStages - 1)];
          c = src.swizzle == TexSwizzle::kXyw ? glm::vec4(t.x, t.y, t.w, t.w) : t;
          if (tr) tr->address.push_back({"selected", {c.x, c.y, c.z, c.w}});
        } else {
          Vec4d r = ReadRegister(src.reg, *px);
          c = glm::vec4(Real(r[0]), Real(r[1]), Real(r[2]), Real(r[3]));
          if (tr) tr->sources.push_back(MakeTraceSource(src, r, r));
        }
      }
      glm::vec3 coord = ProjectedCoord(c, mods, tr);
      if (ins.op == Opcode::kTexld)
        sampled(coord);
      else  // texcrd: no [0,1] clamp (11.4); the 4th channel is undefined: 0
        stored({coord.x, coord.y, coord.z, 0.0});
      break;
    }
    case Opcode::kTexdepth: {
      // depth = r5.r / r5.g, 1.0 when r5.g == 0 (5.2); r5.g capped at 1 and the result clamped
      // to [0,1] as Wine's tests show (11.3).
      Vec4d r = ReadRegister(ins.dst->reg, *px);
      float num = Real(r[0]);
      float den = std::min(Real(r[1]), 1.0f);
      float depth = den == 0.0f ? 1.0f : num / den;
      px->depth = std::clamp(depth, 0.0f, 1.0f);
      px->has_depth = true;
      if (tr) tr->address.push_back({"depth", {px->depth, num, den, 0}});
      break;
    }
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
  if (tr) tr->result = out.value;
  return out;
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

Vec4d Interpreter::BackgroundRegister() const {
  Vec4d out{};
  for (int c = 0; c < 4; ++c) {
    double b = m_inputs.pixels.background[c];
    out[c] = m_profile.IsFloat() ? static_cast<double>(static_cast<float>(b))
                                 : static_cast<double>(ref::RealToCount(b, m_profile));
  }
  return out;
}

ReferenceOutput Interpreter::Run() {
  ReferenceOutput output;
  RunResult& res = output.result;
  res.width = m_width;
  res.height = m_height;
  res.grid_denominator = m_profile.grid_denominator;
  const size_t pixels =
      static_cast<size_t>(std::max(m_width, 0)) * static_cast<size_t>(std::max(m_height, 0));
  LoadConstants();
  CheckPhaseAlpha(m_program, &output.diagnostics);

  // Live stages in order, each with its stage-result slot and images of the registers written.
  const size_t boundary = PhaseBoundary(m_program);
  std::vector<const Stage*> live;
  for (const auto& st : m_plan.stages) {
    if (!st.live) continue;
    live.push_back(&st);
    StageResult sr;
    sr.stage = st.index;
    sr.instructions = st.instructions;
    if (m_options.keep_stage_images) {
      for (int index : st.instructions) {
        const Instruction& ins = m_program.instructions[static_cast<size_t>(index)];
        if (!WritesRegister(ins)) continue;
        uint8_t mask = m_version >= 14 || Info(ins.op).kind == OpKind::kArith
                           ? ins.dst->mask
                           : static_cast<uint8_t>(kMaskAll);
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
        im.values.assign(pixels, glm::vec4(0));
        sr.written.push_back(std::move(im));
      }
    }
    res.stages.push_back(std::move(sr));
  }
  bool has_kill = false, has_depth = false;
  for (const Stage* st : live)
    for (int index : st->instructions) {
      Opcode op = m_program.instructions[static_cast<size_t>(index)].op;
      has_kill = has_kill || op == Opcode::kTexkill;
      has_depth = has_depth || IsTexDepthOp(op);
    }
  if (has_kill) res.killed.assign(pixels, 0);
  if (has_depth) res.depth.assign(pixels, 0.0f);
  res.r0.reg = Register{RegFile::kTemp, 0};
  res.r0.mask = kMaskAll;
  res.r0.width = m_width;
  res.r0.height = m_height;
  res.r0.values.assign(pixels, glm::vec4(0));

  const Vec4d background = BackgroundRegister();
  std::optional<std::pair<int, int>> trace_at = m_options.trace_pixel;
  if (trace_at && (trace_at->first < 0 || trace_at->first >= m_width || trace_at->second < 0 ||
                   trace_at->second >= m_height))
    trace_at.reset();

  for (int y = 0; y < m_height; ++y) {
    for (int x = 0; x < m_width; ++x) {
      size_t idx = static_cast<size_t>(y) * static_cast<size_t>(m_width) + static_cast<size_t>(x);
      bool traced = trace_at && trace_at->first == x && trace_at->second == y;
      PixelTrace* trace = nullptr;
      if (traced) {
        output.trace.emplace();
        trace = &*output.trace;
        trace->x = x;
        trace->y = y;
      }
      bool covered = m_inputs.pixels.coverage.empty() ||
                     (idx < m_inputs.pixels.coverage.size() && m_inputs.pixels.coverage[idx] != 0);
      Vec4d final_r0 = background;
      if (covered) {
        PixelState px;
        InitPixel(x, y, &px);
        bool alpha_lost = false;
        for (size_t s = 0; s < live.size(); ++s) {
          const Stage& st = *live[s];
          if (!alpha_lost && !st.instructions.empty() &&
              static_cast<size_t>(st.instructions[0]) > boundary) {
            for (auto& r : px.r) r[3] = 0;  // ps1x-reference.md 2.5: alpha lost at `phase`
            alpha_lost = true;
          }
          TraceStage* ts = nullptr;
          if (trace) {
            trace->stages.emplace_back();
            ts = &trace->stages.back();
            ts->stage = st.index;
          }
          RunStage(st, &px, &res.stages[s], idx, ts);
        }
        if (!alpha_lost && boundary < m_program.instructions.size())
          for (auto& r : px.r) r[3] = 0;
        if (px.has_depth && has_depth) res.depth[idx] = px.depth;
        if (px.killed) {
          if (has_kill) res.killed[idx] = 1;
        } else {
          final_r0 = px.r[0];
        }
        if (trace) trace->killed = px.killed;
      } else if (trace) {
        trace->covered = false;
      }
      for (int c = 0; c < 4; ++c) res.r0.values[idx][c] = static_cast<float>(final_r0[c]);
      if (trace) {
        trace->final_counts = final_r0;
        for (int c = 0; c < 4; ++c) {
          trace->final_real[c] =
              m_profile.IsFloat() ? final_r0[c] : final_r0[c] / m_profile.grid_denominator;
          trace->final_8bit[c] = RegisterToUnorm8(final_r0[c], m_profile);
        }
      }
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
                           "(ps1x-reference.md 2.5); every engine reads it as 0",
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

ReferenceOutput RunReference(const Program& program, const Plan& plan, const Profile& profile,
                             const ShaderInputs& inputs, const ReferenceOptions& options) {
  const Program live = LiveProgram(program, plan);  // only the channels used (plan.h)
  return Interpreter(live, plan, profile, inputs, options).Run();
}

}  // namespace ps1x
