#include "codegen/texture_emitter.h"

#include <fmt/format.h>

#include <algorithm>
#include <string>

#include "codegen/instruction_emitter.h"
#include "codegen/names.h"
#include "validate/channels.h"

namespace ps1x::codegen {

namespace {

// What a texture opcode touches (src/reference/interpreter.cpp RunTexture), one row per opcode:
// whether it reads TC(m), samples stage m, reads t(n) as its source, and whether it is the
// final row of a texm3x2/texm3x3 matrix (which needs the pads' dot products).
struct TexRow {
  Opcode op;
  bool tc;       // reads TC(m), m = destination register number
  bool samples;  // samples stage m
  bool source;   // src0 is a register read through TextureSource
  int pads;      // pad rows before it (texm3x2: 1, texm3x3: 2)
};
constexpr TexRow kTexOps[] = {
    {Opcode::kTex, true, true, false, 0},           // t(m) = Sample(m, TC(m))
    {Opcode::kTexcoord, true, false, false, 0},     // t(m) = clamp(TC(m).xyz, 0, 1), 1
    {Opcode::kTexkill, true, false, false, 0},      // discard if TC(m).xyz < 0 (1.4: r(m))
    {Opcode::kTexbem, true, true, true, 0},         // Sample(m, TC(m).uv + M t(n).rg)
    {Opcode::kTexbeml, true, true, true, 0},        // texbem, rgb times the luminance
    {Opcode::kTexreg2ar, false, true, true, 0},     // Sample(m, t(n).ar)
    {Opcode::kTexreg2gb, false, true, true, 0},     // Sample(m, t(n).gb)
    {Opcode::kTexreg2rgb, false, true, true, 0},    // Sample(m, t(n).rgb)
    {Opcode::kTexm3x2pad, true, false, true, 0},    // u' = TC(m).xyz . t(n).rgb
    {Opcode::kTexm3x2tex, true, true, true, 1},     // Sample(m, (u', v'))
    {Opcode::kTexm3x2depth, true, false, true, 1},  // depth = u' / w'
    {Opcode::kTexm3x3pad, true, false, true, 0},    // one row of the 3x3 matrix
    {Opcode::kTexm3x3tex, true, true, true, 2},     // Sample(m, (u', v', w'))
    {Opcode::kTexm3x3, true, false, true, 2},       // t(m) = (u', v', w', 1)
    {Opcode::kTexm3x3spec, true, true, true, 2},    // Sample(m, reflect(E = c#))
    {Opcode::kTexm3x3vspec, true, true, true, 2},   // Sample(m, reflect(E = TC.q))
    {Opcode::kTexdp3, true, false, true, 0},        // t(m) = TC(m).xyz . t(n).rgb
    {Opcode::kTexdp3tex, true, true, true, 0},      // Sample(m, (dot, 0, 0))
    {Opcode::kTexld, false, true, false, 0},        // ps.1.4: Sample(m, t(n) or r(n))
    {Opcode::kTexcrd, false, false, false, 0},      // ps.1.4: r(m) = t(n).xyz
    {Opcode::kTexdepth, false, false, false, 0},    // ps.1.4: depth = r5.r / r5.g
};

const TexRow* FindRow(Opcode op) {
  for (const TexRow& row : kTexOps)
    if (row.op == op) return &row;
  return nullptr;
}

template <typename T>
void AddUnique(std::vector<T>* list, const T& value) {
  if (std::find(list->begin(), list->end(), value) == list->end()) list->push_back(value);
}

int StageOf(const Instruction& ins) {
  return std::clamp(ins.dst ? ins.dst->reg.index : 0, 0, 5);
}

// The pad rows before a final matrix row, in program order (the validator checks the sequence).
std::vector<int> PadsOf(const Program& program, int index, int count) {
  std::vector<int> pads;
  for (int i = index - 1; i >= 0 && static_cast<int>(pads.size()) < count; --i) {
    Opcode op = program.instructions[static_cast<size_t>(i)].op;
    if (op == Opcode::kTexm3x2pad || op == Opcode::kTexm3x3pad) pads.insert(pads.begin(), i);
  }
  return pads;
}

const char* Bool(bool b) {
  return b ? "true" : "false";
}

std::string MaskLiteral(uint8_t mask) {
  return fmt::format("bvec4({}, {}, {}, {})", Bool(mask & kMaskR), Bool(mask & kMaskG),
                     Bool(mask & kMaskB), Bool(mask & kMaskA));
}

// TextureSource of the reference: the register with its modifiers, as reals.
std::string SourceReal(const Source& src) {
  return fmt::format("ps_tex_source({}, {}, {}, {}, {}, {})", RegisterName(src.reg),
                     Bool(src.mods & kModInvert), Bool(src.mods & kModBias),
                     Bool(src.mods & kModBx2), Bool(src.mods & kModX2),
                     Bool(src.mods & kModNegate));
}

// The float dot product TC(k).xyz . s.rgb, left to right (5.1; NVTS "floating-point dot").
std::string DotTc(int k, const std::string& s) {
  const std::string tc = TexcoordName(k);
  return fmt::format("{0}.x * {1}.x + {0}.y * {1}.y + {0}.z * {1}.z", tc, s);
}

// ExecutionPlan::TexCoordinate in GLSL: the first count-1 coordinates divided by the last.
std::string ProjectedCoordinate(const std::string& tc, int count) {
  const char* names = "xyzw";
  std::string divided, ones;
  for (int c = 0; c < 3; ++c) {
    const bool d = c < count - 1;
    divided +=
        fmt::format("{}{}", c ? ", " : "", d ? fmt::format("{}.{} / q", tc, names[c]) : "0.0");
    ones += fmt::format("{}{}", c ? ", " : "", d ? "1.0" : "0.0");
  }
  return fmt::format("q == 0.0 ? vec3({}) : vec3({})", ones, divided);
}

// Emits one texture instruction (a TexRow opcode): the statements of the reference's
// Interpreter::RunTexture on the glsl/ helpers.
class TextureEmitter {
 public:
  TextureEmitter(GlslWriter* w, const Program& program, int index, const Profile& profile,
                 const SamplerKeys* keys)
      : m_w(w),
        m_program(program),
        m_index(index),
        m_ins(program.instructions[static_cast<size_t>(index)]),
        m_row(*FindRow(m_ins.op)),
        m_version(program.version.Number()),
        m_quantized(!profile.IsFloat()),
        m_m(StageOf(m_ins)),
        m_tc(TexcoordName(m_m)),
        m_out(RegisterName(m_ins.dst->reg) + "_out"),
        m_mask(MaskLiteral(WrittenMask(m_ins, m_version))),
        m_key(keys ? (*keys)[static_cast<size_t>(m_m)] : SamplerKey{}),
        m_mode(keys ? fmt::format("vec4({}.0, {}.0, {}.0, 0.0)", m_key.wrap ? 1 : 0,
                                  m_key.linear ? 1 : 0, m_key.type)
                    : ImageUniform(m_m, "mode")) {}

  void Emit() {
    m_w->Comment(m_ins.text);
    m_w->Open("");
    if (m_row.source && !m_ins.srcs.empty())
      m_w->Line("PS_PRECISE vec4 s = {};", SourceReal(m_ins.srcs[0]));
    EmitPads();
    const Opcode op = m_ins.op;
    if (m_row.pads > 0 || op == Opcode::kTexm3x2pad || op == Opcode::kTexm3x3pad)
      EmitMatrix();
    else if (op == Opcode::kTexld || op == Opcode::kTexcrd || op == Opcode::kTexdepth)
      EmitPs14();
    else
      EmitAddressing();
    m_w->Close();
  }

 private:
  // The pads' float dot products, recomputed from their own TC and source (the reference keeps
  // them in the pixel's addressing state; the pads' registers hold only quantized copies).
  void EmitPads() {
    const std::vector<int> pads = PadsOf(m_program, m_index, m_row.pads);
    for (size_t p = 0; p < pads.size(); ++p) {
      const Instruction& pad = m_program.instructions[static_cast<size_t>(pads[p])];
      m_w->Comment(fmt::format("row {} again: {}", p, pad.text));
      m_w->Line("PS_PRECISE vec4 s_pad{} = {};", p, SourceReal(pad.srcs[0]));
      m_w->Line("PS_PRECISE float dot{} = {};", p, DotTc(StageOf(pad), fmt::format("s_pad{}", p)));
    }
  }
  void Sample(const std::string& coord) {
    m_w->Line(
        "PS_PRECISE vec4 v = vec4(ps_texel_to_register(ps_sample({}, {}, {}, {}), greaterThan({}, "
        "vec4(0.5))));",
        ImageSampler(m_m), ImageUniform(m_m, "size"), m_mode, coord, ImageUniform(m_m, "signed"));
  }
  void Write(const std::string& value) {
    m_w->Line("{} = ps_write_mask({}, {}, {});", m_out, m_out, value, m_mask);
  }
  void Store(const std::string& real) {
    m_w->Line("{} = ps_write_mask({}, ps_store_real({}, {}, flags), {});", m_out, m_out, real,
              m_mask, m_mask);
  }
  static std::string RealOf(const Register& r) {
    return fmt::format("ps_real({})", RegisterName(r));
  }

  // ps.1.1-1.3 addressing that is not a matrix row, and texkill.
  void EmitAddressing() {
    switch (m_ins.op) {
      case Opcode::kTex: {
        const int projected = m_key.projected;
        if (projected == 0) {
          Sample(m_tc + ".xyz");
        } else {  // D3DTTFF_PROJECTED (ps.1.1-1.3)
          m_w->Line("PS_PRECISE float q = {}.{};", m_tc, "xyzw"[projected - 1]);
          m_w->Line("PS_PRECISE vec3 coord = {};", ProjectedCoordinate(m_tc, projected));
          Sample("coord");
        }
        Write("v");
        break;
      }
      case Opcode::kTexcoord: Store(fmt::format("vec4(ps_clamp01({}.xyz), 1.0)", m_tc)); break;
      case Opcode::kTexkill: {
        // Any of xyz < 0 discards; the 4th is ignored (5.1, 11.6). 1.4 may test r(m) itself.
        const bool reg = m_version >= 14 && m_ins.dst->reg.file == RegFile::kTemp;
        m_w->Line("PS_PRECISE vec4 tested = {};", reg ? RealOf(m_ins.dst->reg) : m_tc);
        m_w->Line("if (any(lessThan(tested.xyz, vec3(0.0)))) state.x = 1.0;");
        break;
      }
      case Opcode::kTexbem:
      case Opcode::kTexbeml: {
        const std::string b = BumpEnvUniform(m_m);
        m_w->Line("PS_PRECISE float u = {0}.x + {1}.x * s.x + {1}.z * s.y;", m_tc, b);
        m_w->Line("PS_PRECISE float v_ = {0}.y + {1}.y * s.x + {1}.w * s.y;", m_tc, b);
        Sample(fmt::format("vec3(u, v_, {}.z)", m_tc));
        if (m_ins.op == Opcode::kTexbeml) {
          const std::string l = LuminanceUniform(m_m);
          m_w->Line("PS_PRECISE float l = ps_clamp01(s.z * {0}.x + {0}.y);", l);
          m_w->Line("v = vec4(ps_luminance({}(v), l));", m_quantized ? "ivec4" : "vec4");
        }
        Write("v");
        break;
      }
      case Opcode::kTexreg2ar:
        Sample("vec3(s.w, s.x, 0.0)");
        Write("v");
        break;
      case Opcode::kTexreg2gb:
        Sample("vec3(s.y, s.z, 0.0)");
        Write("v");
        break;
      case Opcode::kTexreg2rgb:
        Sample("s.xyz");
        Write("v");
        break;
      case Opcode::kTexdp3:
        m_w->Line("PS_PRECISE float d = {};", DotTc(m_m, "s"));
        Store("vec4(d)");
        break;
      case Opcode::kTexdp3tex:
        m_w->Line("PS_PRECISE float d = {};", DotTc(m_m, "s"));
        Sample("vec3(d, 0.0, 0.0)");
        Write("v");
        break;
      default: break;
    }
  }

  // The rows of texm3x2* / texm3x3*.
  void EmitMatrix() {
    switch (m_ins.op) {
      case Opcode::kTexm3x2pad:
      case Opcode::kTexm3x3pad:
        // t(m) shows the dot product stored like texdp3; it is never read back, so its clipping
        // is not counted (docs/arithmetic.md).
        m_w->Line("PS_PRECISE float d = {};", DotTc(m_m, "s"));
        m_w->Line("ivec4 ignored = ivec4(0);");
        m_w->Line("{} = ps_write_mask({}, ps_store_real(vec4(d), {}, ignored), {});", m_out, m_out,
                  m_mask, m_mask);
        break;
      case Opcode::kTexm3x2tex:
        m_w->Line("PS_PRECISE float d = {};", DotTc(m_m, "s"));
        Sample("vec3(dot0, d, 0.0)");
        Write("v");
        break;
      case Opcode::kTexm3x2depth:
        // depth = (w == 0) ? 1 : u' / w, clamped to [0, 1] (Wine, docs/hardware.md 11.3).
        m_w->Line("PS_PRECISE float d = {};", DotTc(m_m, "s"));
        m_w->Line("PS_PRECISE float depth = d == 0.0 ? 1.0 : dot0 / d;");
        m_w->Line("state.yz = vec2(ps_clamp01(depth), 1.0);");
        break;
      case Opcode::kTexm3x3tex:
        m_w->Line("PS_PRECISE float d = {};", DotTc(m_m, "s"));
        Sample("vec3(dot0, dot1, d)");
        Write("v");
        break;
      case Opcode::kTexm3x3:
        m_w->Line("PS_PRECISE float d = {};", DotTc(m_m, "s"));
        Store("vec4(dot0, dot1, d, 1.0)");
        break;
      case Opcode::kTexm3x3spec:
      case Opcode::kTexm3x3vspec: {
        // R = 2 (N.E) / (N.N) N - E in float in this order (NVTS, 9.3); N = 0 gives R = -E.
        m_w->Line("PS_PRECISE float d = {};", DotTc(m_m, "s"));
        m_w->Line("PS_PRECISE vec3 n = vec3(dot0, dot1, d);");
        if (m_ins.op == Opcode::kTexm3x3spec)
          m_w->Line("PS_PRECISE vec3 e = {}.xyz;",
                    m_ins.srcs.size() > 1 ? RealOf(m_ins.srcs[1].reg) : "vec4(0.0)");
        else
          m_w->Line("PS_PRECISE vec3 e = vec3({}.w, {}.w, {}.w);",
                    TexcoordName(std::max(m_m - 2, 0)), TexcoordName(std::max(m_m - 1, 0)), m_tc);
        m_w->Line("PS_PRECISE float ne = n.x * e.x + n.y * e.y + n.z * e.z;");
        m_w->Line("PS_PRECISE float nn = n.x * n.x + n.y * n.y + n.z * n.z;");
        m_w->Line("PS_PRECISE float scale = nn == 0.0 ? 0.0 : 2.0 * ne / nn;");
        m_w->Line(
            "PS_PRECISE vec3 r = vec3(scale * n.x - e.x, scale * n.y - e.y, scale * n.z - e.z);");
        Sample("r");
        Write("v");
        break;
      }
      default: break;
    }
  }

  // ps.1.4 texld / texcrd / texdepth (texkill, shared with ps.1.1-1.3, is in EmitAddressing).
  void EmitPs14() {
    switch (m_ins.op) {
      case Opcode::kTexld:
      case Opcode::kTexcrd: {
        // ps.1.4 (5.2): t(n) is TC(n) (.xyz or .xyw); r(n) is read as reals; _dz/_dw divide by
        // the 3rd/4th coordinate giving (x/d, y/d, 1/d), a zero divisor 1.0 for each.
        const Source* src = m_ins.srcs.empty() ? nullptr : &m_ins.srcs[0];
        if (!src) {
          m_w->Line("PS_PRECISE vec4 c = vec4(0.0);");
        } else if (src->reg.file == RegFile::kTexture) {
          const std::string t = TexcoordName(std::clamp(src->reg.index, 0, 5));
          if (src->swizzle == TexSwizzle::kXyw)
            m_w->Line("PS_PRECISE vec4 c = vec4({0}.x, {0}.y, {0}.w, {0}.w);", t);
          else
            m_w->Line("PS_PRECISE vec4 c = {};", t);
        } else {
          m_w->Line("PS_PRECISE vec4 c = {};", RealOf(src->reg));
        }
        const uint8_t mods = src ? src->mods : 0;
        m_w->Line("PS_PRECISE vec3 coord = c.xyz;");
        if (mods & (kModDz | kModDw)) {
          m_w->Line("PS_PRECISE float dd = c.{};", (mods & kModDz) ? "z" : "w");
          m_w->Line("coord = dd == 0.0 ? vec3(1.0) : vec3(c.x / dd, c.y / dd, 1.0 / dd);");
        }
        if (m_ins.op == Opcode::kTexld) {
          Sample("coord");
          Write("v");
        } else {  // texcrd: no [0,1] clamp (11.4); the 4th channel is undefined: 0
          Store("vec4(coord, 0.0)");
        }
        break;
      }
      case Opcode::kTexdepth:
        // depth = r5.r / r5.g, 1.0 when r5.g == 0 (5.2); r5.g capped at 1, the result clamped
        // to [0, 1] (11.3).
        m_w->Line("PS_PRECISE vec4 rv = {};", RealOf(m_ins.dst->reg));
        m_w->Line("PS_PRECISE float den = min(rv.y, 1.0);");
        m_w->Line("PS_PRECISE float depth = den == 0.0 ? 1.0 : rv.x / den;");
        m_w->Line("state.yz = vec2(ps_clamp01(depth), 1.0);");
        break;
      default: break;
    }
  }

  GlslWriter* m_w;
  const Program& m_program;
  int m_index;
  const Instruction& m_ins;
  const TexRow& m_row;
  int m_version;
  bool m_quantized;
  int m_m;
  std::string m_tc, m_out, m_mask;
  SamplerKey m_key;
  std::string m_mode;
};

}  // namespace

int SamplerType(TextureType type) {
  switch (type) {
    case TextureType::k2D: return 0;
    case TextureType::kCube: return 1;
    case TextureType::kVolume: return 2;
  }
  return 0;
}

SamplerKey KeyOf(const StageInputs& stage) {
  SamplerKey k;
  k.projected = stage.projected;
  if (!stage.sampleable) return k;  // opaque black: 1x1, nearest
  k.wrap = stage.wrap;
  k.linear = stage.linear;
  k.type = SamplerType(stage.type);
  return k;
}

bool IsTextureOpcode(Opcode op) {
  return FindRow(op) != nullptr;
}

void CollectInstructionIo(const Program& program, int index, InstructionIo* io) {
  const Instruction& ins = program.instructions[static_cast<size_t>(index)];
  const int version = program.version.Number();
  auto add_register = [&](const Register& r) {
    AddUnique(r.file == RegFile::kConst ? &io->constants : &io->registers, r);
  };
  if (IsArithmeticOpcode(ins.op)) {
    // A cnd that returns src1 does not read its condition (validate/channels.h).
    for (size_t s = validate::CndReturnsSrc1(ins, version) ? 1 : 0;
         s < std::min<size_t>(ins.srcs.size(), 3); ++s)
      add_register(ins.srcs[s].reg);
    if (ins.op == Opcode::kBem && ins.dst) AddUnique(&io->bem, ins.dst->reg.index);
    return;
  }
  const TexRow* row = FindRow(ins.op);
  if (!row || !ins.dst) return;
  const int m = StageOf(ins);
  const bool tests_register =
      ins.op == Opcode::kTexdepth ||
      (ins.op == Opcode::kTexkill && version >= 14 && ins.dst->reg.file == RegFile::kTemp);
  if (row->tc && !tests_register) AddUnique(&io->texcoords, m);
  if (tests_register) add_register(ins.dst->reg);
  if (row->samples) AddUnique(&io->images, m);
  if (row->source && !ins.srcs.empty()) add_register(ins.srcs[0].reg);
  if (ins.op == Opcode::kTexbem || ins.op == Opcode::kTexbeml) AddUnique(&io->bumpenv, m);
  if (ins.op == Opcode::kTexbeml) AddUnique(&io->luminance, m);
  if (ins.op == Opcode::kTexm3x3spec && ins.srcs.size() > 1) add_register(ins.srcs[1].reg);
  if (ins.op == Opcode::kTexm3x3vspec) {
    AddUnique(&io->texcoords, std::max(m - 2, 0));
    AddUnique(&io->texcoords, std::max(m - 1, 0));
  }
  if ((ins.op == Opcode::kTexld || ins.op == Opcode::kTexcrd) && !ins.srcs.empty()) {
    const Register& r = ins.srcs[0].reg;
    if (r.file == RegFile::kTexture)
      AddUnique(&io->texcoords, std::clamp(r.index, 0, 5));
    else
      add_register(r);
  }
  for (int pad : PadsOf(program, index, row->pads)) CollectInstructionIo(program, pad, io);
  if (IsKillOp(ins.op) || IsDepthOp(ins.op)) io->state = true;
}

void EmitTextureInstruction(GlslWriter* w, const Program& program, int index,
                            const Profile& profile, const SamplerKeys* keys) {
  const Instruction& ins = program.instructions[static_cast<size_t>(index)];
  if (!FindRow(ins.op) || !ins.dst) return;
  TextureEmitter(w, program, index, profile, keys).Emit();
}

}  // namespace ps1x::codegen
