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

bool IsDepthOp(Opcode op) {
  return op == Opcode::kTexdepth || op == Opcode::kTexm3x2depth;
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

}  // namespace

bool IsTextureOpcode(Opcode op) {
  return FindRow(op) != nullptr;
}

bool WritesRegister(const Instruction& ins) {
  if (!ins.dst) return false;
  switch (Info(ins.op).kind) {
    case OpKind::kArith: return true;
    case OpKind::kTexture: return ins.op != Opcode::kTexkill && !IsDepthOp(ins.op);
    case OpKind::kDef:
    case OpKind::kPhase:
    case OpKind::kNop: return false;
  }
  return false;
}

uint8_t WrittenMask(const Instruction& ins, int version) {
  if (!ins.dst) return 0;
  return version >= 14 || Info(ins.op).kind == OpKind::kArith ? ins.dst->mask
                                                              : static_cast<uint8_t>(kMaskAll);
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
  if (ins.op == Opcode::kTexkill || IsDepthOp(ins.op)) io->state = true;
}

void EmitTextureInstruction(GlslWriter* w, const Program& program, int index,
                            const Profile& profile, const SamplerKeys* keys) {
  const Instruction& ins = program.instructions[static_cast<size_t>(index)];
  const TexRow* row = FindRow(ins.op);
  if (!row || !ins.dst) return;
  const int version = program.version.Number();
  const bool quantized = !profile.IsFloat();
  const int m = StageOf(ins);
  const std::string tc = TexcoordName(m);
  const std::string out = RegisterName(ins.dst->reg) + "_out";
  const std::string mask = MaskLiteral(WrittenMask(ins, version));
  w->Comment(ins.text);
  w->Open("");
  if (row->source && !ins.srcs.empty()) w->Line("PS_PRECISE vec4 s = {};", SourceReal(ins.srcs[0]));
  // The pads' float dot products, recomputed from their own TC and source (the reference keeps
  // them in the pixel's addressing state; the pads' registers hold only quantized copies).
  const std::vector<int> pads = PadsOf(program, index, row->pads);
  for (size_t p = 0; p < pads.size(); ++p) {
    const Instruction& pad = program.instructions[static_cast<size_t>(pads[p])];
    w->Comment(fmt::format("row {} again: {}", p, pad.text));
    w->Line("PS_PRECISE vec4 s_pad{} = {};", p, SourceReal(pad.srcs[0]));
    w->Line("PS_PRECISE float dot{} = {};", p, DotTc(StageOf(pad), fmt::format("s_pad{}", p)));
  }
  std::string mode = ImageUniform(m, "mode");
  if (keys) {
    const SamplerKey& k = (*keys)[static_cast<size_t>(m)];
    mode = fmt::format("vec4({}.0, {}.0, {}.0, 0.0)", k.wrap ? 1 : 0, k.linear ? 1 : 0, k.type);
  }
  auto sample = [&](const std::string& coord) {
    w->Line(
        "PS_PRECISE vec4 v = vec4(ps_texel_to_register(ps_sample({}, {}, {}, {}), greaterThan({}, "
        "vec4(0.5))));",
        ImageSampler(m), ImageUniform(m, "size"), mode, coord, ImageUniform(m, "signed"));
  };
  auto write = [&](const std::string& value) {
    w->Line("{} = ps_write_mask({}, {}, {});", out, out, value, mask);
  };
  auto store = [&](const std::string& real) {
    w->Line("{} = ps_write_mask({}, ps_store_real({}, {}, flags), {});", out, out, real, mask,
            mask);
  };
  auto real_of = [&](const Register& r) { return fmt::format("ps_real({})", RegisterName(r)); };
  switch (ins.op) {
    case Opcode::kTex:
      sample(tc + ".xyz");
      write("v");
      break;
    case Opcode::kTexcoord: store(fmt::format("vec4(ps_clamp01({}.xyz), 1.0)", tc)); break;
    case Opcode::kTexkill: {
      // Any of xyz < 0 discards; the 4th is ignored (5.1, 11.6). 1.4 may test r(m) itself.
      const bool reg = version >= 14 && ins.dst->reg.file == RegFile::kTemp;
      w->Line("PS_PRECISE vec4 tested = {};", reg ? real_of(ins.dst->reg) : tc);
      w->Line("if (any(lessThan(tested.xyz, vec3(0.0)))) state.x = 1.0;");
      break;
    }
    case Opcode::kTexbem:
    case Opcode::kTexbeml: {
      const std::string b = BumpEnvUniform(m);
      w->Line("PS_PRECISE float u = {0}.x + {1}.x * s.x + {1}.z * s.y;", tc, b);
      w->Line("PS_PRECISE float v_ = {0}.y + {1}.y * s.x + {1}.w * s.y;", tc, b);
      sample(fmt::format("vec3(u, v_, {}.z)", tc));
      if (ins.op == Opcode::kTexbeml) {
        const std::string l = LuminanceUniform(m);
        w->Line("PS_PRECISE float l = ps_clamp01(s.z * {0}.x + {0}.y);", l);
        w->Line("v = vec4(ps_luminance({}(v), l));", quantized ? "ivec4" : "vec4");
      }
      write("v");
      break;
    }
    case Opcode::kTexreg2ar:
      sample("vec3(s.w, s.x, 0.0)");
      write("v");
      break;
    case Opcode::kTexreg2gb:
      sample("vec3(s.y, s.z, 0.0)");
      write("v");
      break;
    case Opcode::kTexreg2rgb:
      sample("s.xyz");
      write("v");
      break;
    case Opcode::kTexm3x2pad:
    case Opcode::kTexm3x3pad:
      // t(m) shows the dot product stored like texdp3; it is never read back, so its clipping
      // is not counted (docs/arithmetic.md).
      w->Line("PS_PRECISE float d = {};", DotTc(m, "s"));
      w->Line("ivec4 ignored = ivec4(0);");
      w->Line("{} = ps_write_mask({}, ps_store_real(vec4(d), {}, ignored), {});", out, out, mask,
              mask);
      break;
    case Opcode::kTexm3x2tex:
      w->Line("PS_PRECISE float d = {};", DotTc(m, "s"));
      sample("vec3(dot0, d, 0.0)");
      write("v");
      break;
    case Opcode::kTexm3x2depth:
      // depth = (w == 0) ? 1 : u' / w, clamped to [0, 1] (Wine, ps1x-reference.md 11.3).
      w->Line("PS_PRECISE float d = {};", DotTc(m, "s"));
      w->Line("PS_PRECISE float depth = d == 0.0 ? 1.0 : dot0 / d;");
      w->Line("state.yz = vec2(ps_clamp01(depth), 1.0);");
      break;
    case Opcode::kTexm3x3tex:
      w->Line("PS_PRECISE float d = {};", DotTc(m, "s"));
      sample("vec3(dot0, dot1, d)");
      write("v");
      break;
    case Opcode::kTexm3x3:
      w->Line("PS_PRECISE float d = {};", DotTc(m, "s"));
      store("vec4(dot0, dot1, d, 1.0)");
      break;
    case Opcode::kTexm3x3spec:
    case Opcode::kTexm3x3vspec: {
      // R = 2 (N.E) / (N.N) N - E in float in this order (NVTS, 9.3); N = 0 gives R = -E.
      w->Line("PS_PRECISE float d = {};", DotTc(m, "s"));
      w->Line("PS_PRECISE vec3 n = vec3(dot0, dot1, d);");
      if (ins.op == Opcode::kTexm3x3spec)
        w->Line("PS_PRECISE vec3 e = {}.xyz;",
                ins.srcs.size() > 1 ? real_of(ins.srcs[1].reg) : "vec4(0.0)");
      else
        w->Line("PS_PRECISE vec3 e = vec3({}.w, {}.w, {}.w);", TexcoordName(std::max(m - 2, 0)),
                TexcoordName(std::max(m - 1, 0)), tc);
      w->Line("PS_PRECISE float ne = n.x * e.x + n.y * e.y + n.z * e.z;");
      w->Line("PS_PRECISE float nn = n.x * n.x + n.y * n.y + n.z * n.z;");
      w->Line("PS_PRECISE float scale = nn == 0.0 ? 0.0 : 2.0 * ne / nn;");
      w->Line("PS_PRECISE vec3 r = vec3(scale * n.x - e.x, scale * n.y - e.y, scale * n.z - e.z);");
      sample("r");
      write("v");
      break;
    }
    case Opcode::kTexdp3:
      w->Line("PS_PRECISE float d = {};", DotTc(m, "s"));
      store("vec4(d)");
      break;
    case Opcode::kTexdp3tex:
      w->Line("PS_PRECISE float d = {};", DotTc(m, "s"));
      sample("vec3(d, 0.0, 0.0)");
      write("v");
      break;
    case Opcode::kTexld:
    case Opcode::kTexcrd: {
      // ps.1.4 (5.2): t(n) is TC(n) (.xyz or .xyw); r(n) is read as reals; _dz/_dw divide by
      // the 3rd/4th coordinate giving (x/d, y/d, 1/d), a zero divisor 1.0 for each.
      const Source* src = ins.srcs.empty() ? nullptr : &ins.srcs[0];
      if (!src) {
        w->Line("PS_PRECISE vec4 c = vec4(0.0);");
      } else if (src->reg.file == RegFile::kTexture) {
        const std::string t = TexcoordName(std::clamp(src->reg.index, 0, 5));
        if (src->swizzle == TexSwizzle::kXyw)
          w->Line("PS_PRECISE vec4 c = vec4({0}.x, {0}.y, {0}.w, {0}.w);", t);
        else
          w->Line("PS_PRECISE vec4 c = {};", t);
      } else {
        w->Line("PS_PRECISE vec4 c = {};", real_of(src->reg));
      }
      const uint8_t mods = src ? src->mods : 0;
      w->Line("PS_PRECISE vec3 coord = c.xyz;");
      if (mods & (kModDz | kModDw)) {
        w->Line("PS_PRECISE float dd = c.{};", (mods & kModDz) ? "z" : "w");
        w->Line("coord = dd == 0.0 ? vec3(1.0) : vec3(c.x / dd, c.y / dd, 1.0 / dd);");
      }
      if (ins.op == Opcode::kTexld) {
        sample("coord");
        write("v");
      } else {  // texcrd: no [0,1] clamp (11.4); the 4th channel is undefined: 0
        store("vec4(coord, 0.0)");
      }
      break;
    }
    case Opcode::kTexdepth:
      // depth = r5.r / r5.g, 1.0 when r5.g == 0 (5.2); r5.g capped at 1, the result clamped
      // to [0, 1] (11.3).
      w->Line("PS_PRECISE vec4 rv = {};", real_of(ins.dst->reg));
      w->Line("PS_PRECISE float den = min(rv.y, 1.0);");
      w->Line("PS_PRECISE float depth = den == 0.0 ? 1.0 : rv.x / den;");
      w->Line("state.yz = vec2(ps_clamp01(depth), 1.0);");
      break;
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
  w->Close();
}

}  // namespace ps1x::codegen
