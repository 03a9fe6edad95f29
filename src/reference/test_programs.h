// Test helpers for src/reference/*_test.cpp: build Programs by hand (no parser needed) and a
// straightforward plan (one stage per instruction, `+` joins the one before, all live).
#pragma once

#include <vector>

#include "asm/program.h"
#include "common/inputs.h"
#include "profile/profile.h"
#include "reference/interpreter.h"
#include "validate/plan.h"

namespace ps1x::testing {

inline Register Reg(RegFile f, int i) {
  return Register{f, i};
}
inline Source Src(RegFile f, int i, uint8_t mods = 0, Selector sel = Selector::kNone) {
  Source s;
  s.reg = Reg(f, i);
  s.mods = mods;
  s.selector = sel;
  return s;
}
inline Source R(int i, uint8_t mods = 0, Selector sel = Selector::kNone) {
  return Src(RegFile::kTemp, i, mods, sel);
}
inline Source T(int i, uint8_t mods = 0, Selector sel = Selector::kNone) {
  return Src(RegFile::kTexture, i, mods, sel);
}
inline Source C(int i, uint8_t mods = 0, Selector sel = Selector::kNone) {
  return Src(RegFile::kConst, i, mods, sel);
}
inline Source V(int i, uint8_t mods = 0, Selector sel = Selector::kNone) {
  return Src(RegFile::kColor, i, mods, sel);
}

inline Dest Dst(RegFile f, int i, uint8_t mask = kMaskAll) {
  Dest d;
  d.reg = Reg(f, i);
  d.mask = mask;
  return d;
}
inline Dest DR(int i, uint8_t mask = kMaskAll) {
  return Dst(RegFile::kTemp, i, mask);
}
inline Dest DT(int i, uint8_t mask = kMaskAll) {
  return Dst(RegFile::kTexture, i, mask);
}

struct Mods {
  int shift = 0;
  bool sat = false;
  bool coissue = false;
};

inline Instruction Ins(Opcode op, Dest d, std::vector<Source> srcs, Mods m = {}) {
  Instruction ins;
  ins.op = op;
  ins.dst = d;
  ins.srcs = std::move(srcs);
  ins.shift = m.shift;
  ins.saturate = m.sat;
  ins.coissue = m.coissue;
  return ins;
}
inline Instruction Def(int c, float x, float y, float z, float w) {
  Instruction ins;
  ins.op = Opcode::kDef;
  ins.dst = Dst(RegFile::kConst, c);
  ins.def_values = {x, y, z, w};
  return ins;
}
inline Instruction PhaseIns() {
  Instruction ins;
  ins.op = Opcode::kPhase;
  return ins;
}

inline Program MakeProgram(int version, std::vector<Instruction> list) {
  Program p;
  p.file = "test.psh";
  p.version = Version{version / 10, version % 10};
  p.instructions = std::move(list);
  return p;
}

// One stage per instruction (def/phase/nop none), co-issued halves joined, all live.
inline Plan SimplePlan(const Program& p) {
  Plan plan;
  bool after_phase = true;
  for (const auto& ins : p.instructions)
    if (ins.op == Opcode::kPhase) after_phase = false;
  for (size_t i = 0; i < p.instructions.size(); ++i) {
    const Instruction& ins = p.instructions[i];
    OpKind kind = Info(ins.op).kind;
    if (kind == OpKind::kPhase) {
      after_phase = true;
      continue;
    }
    if (kind == OpKind::kDef || kind == OpKind::kNop) continue;
    if (ins.coissue && !plan.stages.empty()) {
      plan.stages.back().instructions.push_back(static_cast<int>(i));
      continue;
    }
    Stage st;
    st.index = static_cast<int>(plan.stages.size());
    st.instructions = {static_cast<int>(i)};
    st.texture = kind == OpKind::kTexture;
    st.phase = (p.version.Number() >= 14 && !after_phase) ? 1 : 2;
    plan.stages.push_back(st);
  }
  // No read analysis here: every colour and texture-coordinate plane counts as read.
  for (int i = 0; i < kMaxColors; ++i) plan.inputs.push_back({{RegFile::kColor, i}, kMaskAll});
  for (int i = 0; i < kMaxTextureStages; ++i)
    plan.inputs.push_back({{RegFile::kTexture, i}, kMaskAll});
  return plan;
}

// A w x h frame with default inputs (tN = (u, v, 0, 1), v# white).
inline ShaderInputs Frame(int w, int h) {
  ShaderInputs in;
  in.pixels.width = w;
  in.pixels.height = h;
  return in;
}

inline void SetConst(ShaderInputs* in, int c, float x, float y, float z, float w) {
  in->constants[c] = glm::vec4(x, y, z, w);
  in->constant_set[c] = true;
}

// A bound 2D rgba8 texture from rows of texels (r, g, b, a bytes).
inline StageBinding Texture2D(int w, int h, std::vector<uint8_t> texels,
                              Filter f = Filter::kNearest, Wrap wrap = Wrap::kWrap,
                              TexelFormat format = TexelFormat::kRgba8) {
  StageBinding b;
  b.bound = true;
  b.texture.type = TextureType::k2D;
  b.texture.format = format;
  b.texture.width = w;
  b.texture.height = h;
  b.texture.texels = std::move(texels);
  b.sampler.filter = f;
  b.sampler.wrap = wrap;
  return b;
}

// Runs a program on a frame and returns r0 at pixel (0, 0) (counts, or reals for float).
inline std::array<double, 4> RunPixel(const Program& p, const Profile& profile,
                                      const ShaderInputs& in, int x = 0, int y = 0) {
  ReferenceOutput out = RunReference(p, SimplePlan(p), profile, in);
  const glm::vec4& v = out.result.r0.values[static_cast<size_t>(y * in.pixels.width + x)];
  return {v.x, v.y, v.z, v.w};
}

inline const Profile& Prof(const char* name) {
  return *FindBuiltinProfile(name);
}

}  // namespace ps1x::testing
