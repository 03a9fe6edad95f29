#include "validate/channels.h"

namespace ps1x::validate {

namespace {

uint8_t SelectorChannel(Selector s) {
  switch (s) {
    case Selector::kNone: return 0;
    case Selector::kR: return kMaskR;
    case Selector::kG: return kMaskG;
    case Selector::kB: return kMaskB;
    case Selector::kA: return kMaskA;
  }
  return 0;
}

// Channels a 1.1-1.3 texture instruction consumes from its sources (section 5.1); one row per
// opcode that has sources. texm3x3spec's second source is the eye vector c#.rgb.
struct TextureChannelsRow {
  Opcode op;
  uint8_t channels;
};
constexpr TextureChannelsRow kTextureSourceChannels[] = {
    {Opcode::kTexbem, kMaskR | kMaskG},            // du, dv
    {Opcode::kTexbeml, kMaskR | kMaskG | kMaskB},  // du, dv, luminance
    {Opcode::kTexreg2ar, kMaskA | kMaskR},
    {Opcode::kTexreg2gb, kMaskG | kMaskB},
    {Opcode::kTexreg2rgb, kMaskRgb},
    {Opcode::kTexm3x2pad, kMaskRgb},
    {Opcode::kTexm3x2tex, kMaskRgb},
    {Opcode::kTexm3x2depth, kMaskRgb},
    {Opcode::kTexm3x3pad, kMaskRgb},
    {Opcode::kTexm3x3tex, kMaskRgb},
    {Opcode::kTexm3x3, kMaskRgb},
    {Opcode::kTexm3x3spec, kMaskRgb},
    {Opcode::kTexm3x3vspec, kMaskRgb},
    {Opcode::kTexdp3, kMaskRgb},
    {Opcode::kTexdp3tex, kMaskRgb},
};

uint8_t TextureSourceChannels(Opcode op) {
  for (const auto& row : kTextureSourceChannels)
    if (row.op == op) return row.channels;
  return kMaskAll;
}

// ps.1.4 texld/texcrd coordinates: .xyz by default, .xyw = x, y and w (section 5.2).
uint8_t CoordinateChannels(const Source& s) {
  if (s.reg.file == RegFile::kTemp) return kMaskRgb;
  return s.swizzle == TexSwizzle::kXyw ? uint8_t(kMaskR | kMaskG | kMaskA) : uint8_t(kMaskRgb);
}

}  // namespace

int ChannelCount(uint8_t mask) {
  int n = 0;
  for (int c = 0; c < 4; ++c) n += (mask >> c) & 1;
  return n;
}

bool CndReturnsSrc1(const Instruction& ins, int version) {
  return ins.op == Opcode::kCnd && version < 14 && ins.coissue && ins.dst &&
         ins.dst->mask != kMaskA;
}

uint8_t SourceChannels(const Instruction& ins, size_t i, int version) {
  const Source& s = ins.srcs[i];
  const OpcodeInfo& info = Info(ins.op);
  uint8_t base = 0;
  if (info.kind == OpKind::kTexture) {
    if (ins.op == Opcode::kTexld || ins.op == Opcode::kTexcrd) return CoordinateChannels(s);
    return TextureSourceChannels(ins.op);
  }
  uint8_t written = ins.dst ? ins.dst->mask : uint8_t(kMaskAll);
  if (ins.op == Opcode::kDp3) {
    base = kMaskRgb;
  } else if (ins.op == Opcode::kDp4) {
    base = kMaskAll;
  } else if (ins.op == Opcode::kBem) {
    base = kMaskR | kMaskG;
  } else if (ins.op == Opcode::kCnd && i == 0 && version < 14) {
    base = kMaskA;  // 1.1-1.3: the condition is the scalar r0.a (section 4)
  } else {
    base = written;  // per-component operations read the channels they write
  }
  uint8_t sel = SelectorChannel(s.selector);
  if (sel != 0 && base != 0) return sel;
  return base;
}

std::vector<Operand> RegisterReads(const Instruction& ins, int version) {
  std::vector<Operand> out;
  const OpcodeInfo& info = Info(ins.op);
  if (info.kind == OpKind::kDef || info.kind == OpKind::kPhase || info.kind == OpKind::kNop)
    return out;
  for (size_t i = 0; i < ins.srcs.size(); ++i)
    out.push_back({ins.srcs[i].reg, SourceChannels(ins, i, version), ins.srcs[i].loc, int(i)});
  if (ins.dst) {
    // 1.4 texkill tests the register's contents; 1.1-1.3 texkill tests TC(m) (section 5.1).
    if (ins.op == Opcode::kTexkill && version >= 14)
      out.push_back({ins.dst->reg, kMaskRgb, ins.dst->loc, -1});
    // texdepth: depth = r5.r / r5.g (section 5.2).
    if (ins.op == Opcode::kTexdepth)
      out.push_back({ins.dst->reg, kMaskR | kMaskG, ins.dst->loc, -1});
  }
  return out;
}

bool HasSideEffect(Opcode op) {
  return IsKillOp(op) || IsDepthOp(op);
}

std::optional<Operand> RegisterWrite(const Instruction& ins, int version) {
  const OpcodeInfo& info = Info(ins.op);
  if (!ins.dst || info.kind == OpKind::kDef || info.kind == OpKind::kPhase ||
      info.kind == OpKind::kNop || HasSideEffect(ins.op))
    return std::nullopt;
  // 1.1-1.3 texture instructions always write all of t(m) (section 5.1).
  uint8_t mask =
      (info.kind == OpKind::kTexture && version < 14) ? uint8_t(kMaskAll) : ins.dst->mask;
  return Operand{ins.dst->reg, mask, ins.dst->loc, -1};
}

}  // namespace ps1x::validate
