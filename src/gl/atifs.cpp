#include "gl/atifs.h"

#include <fmt/format.h>

#include <algorithm>

#include "asm/printer.h"
#include "gl/texture.h"

namespace ps1x::gl {

namespace {

constexpr int kMaxTemps = 6;         // r0..r5 = REG_0..REG_5_ATI (docs/hardware.md 10)
constexpr int kMaxPairsPerPass = 8;  // "8 instruction pairs per pass" (10)

// --- ps.1.4 -> ATI_fs tables (docs/hardware.md 10) -------------------------------------------

// One row per instruction: the ps.1.4 opcode, its ATI_fs operation, the GL enum and its name.
struct OpRow {
  Opcode op;
  AtiOp ati;
  // ATI argument i takes D3D source order[i]: CND/CND0 put the condition last, so
  // cnd d, s0, s1, s2 = CND_ATI(s1, s2, s0) ((a3 > 0.5) ? a1 : a2) and cmp likewise with CND0
  // ((a3 >= 0) ? a1 : a2); lrp d, f, a, b = LERP_ATI(f, a, b) (a1 a2 + (1 - a1) a3).
  std::array<int, 3> order;
  GLenum gl;
  const char* name;
};
constexpr OpRow kOps[] = {
    {Opcode::kAdd, AtiOp::kAdd, {0, 1, 2}, GL_ADD_ATI, "GL_ADD_ATI"},
    {Opcode::kSub, AtiOp::kSub, {0, 1, 2}, GL_SUB_ATI, "GL_SUB_ATI"},
    {Opcode::kMul, AtiOp::kMul, {0, 1, 2}, GL_MUL_ATI, "GL_MUL_ATI"},
    {Opcode::kMad, AtiOp::kMad, {0, 1, 2}, GL_MAD_ATI, "GL_MAD_ATI"},     // a1 a2 + a3
    {Opcode::kLrp, AtiOp::kLerp, {0, 1, 2}, GL_LERP_ATI, "GL_LERP_ATI"},  // factor first
    {Opcode::kMov, AtiOp::kMov, {0, 1, 2}, GL_MOV_ATI, "GL_MOV_ATI"},
    {Opcode::kCnd, AtiOp::kCnd, {1, 2, 0}, GL_CND_ATI, "GL_CND_ATI"},     // condition last
    {Opcode::kCmp, AtiOp::kCnd0, {1, 2, 0}, GL_CND0_ATI, "GL_CND0_ATI"},  // condition last
    {Opcode::kDp3, AtiOp::kDot3, {0, 1, 2}, GL_DOT3_ATI, "GL_DOT3_ATI"},
    {Opcode::kDp4, AtiOp::kDot4, {0, 1, 2}, GL_DOT4_ATI, "GL_DOT4_ATI"},
};

const OpRow* FindOp(Opcode op) {
  for (const auto& row : kOps)
    if (row.op == op) return &row;
  return nullptr;
}
const OpRow& RowOf(AtiOp op) {
  for (const auto& row : kOps)
    if (row.ati == op) return row;
  return kOps[5];  // MOV
}

// argRep and the coordinate swizzles: {value, GL enum, name}, indexed by the enum.
struct EnumRow {
  GLenum gl;
  const char* name;
};
constexpr EnumRow kReps[] = {{GL_NONE, "GL_NONE"},
                             {GL_RED, "GL_RED"},
                             {GL_GREEN, "GL_GREEN"},
                             {GL_BLUE, "GL_BLUE"},
                             {GL_ALPHA, "GL_ALPHA"}};
constexpr EnumRow kSwizzles[] = {{GL_SWIZZLE_STR_ATI, "GL_SWIZZLE_STR_ATI"},
                                 {GL_SWIZZLE_STQ_ATI, "GL_SWIZZLE_STQ_ATI"},
                                 {GL_SWIZZLE_STR_DR_ATI, "GL_SWIZZLE_STR_DR_ATI"},
                                 {GL_SWIZZLE_STQ_DQ_ATI, "GL_SWIZZLE_STQ_DQ_ATI"}};

AtiRep RepOf(Selector s) {
  switch (s) {
    case Selector::kNone: return AtiRep::kNone;
    case Selector::kR: return AtiRep::kRed;
    case Selector::kG: return AtiRep::kGreen;
    case Selector::kB: return AtiRep::kBlue;
    case Selector::kA: return AtiRep::kAlpha;
  }
  return AtiRep::kNone;
}

// Source modifier bits -> argMod (6.3 and 10): -x NEGATE, 1-x COMP, _bias BIAS, _x2 2X,
// _bx2 BIAS|2X.
struct ModRow {
  uint8_t d3d;
  uint8_t ati;
};
constexpr ModRow kMods[] = {
    {kModNegate, kAtiNegate},     {kModInvert, kAtiComp}, {kModBias, kAtiBias},
    {kModBx2, kAtiBias | kAtiX2}, {kModX2, kAtiX2},
};

uint8_t AtiMods(uint8_t d3d) {
  uint8_t out = 0;
  for (const auto& row : kMods)
    if (d3d & row.d3d) out |= row.ati;
  return out;
}

int RepChannel(AtiRep rep, int otherwise) {
  switch (rep) {
    case AtiRep::kNone: return otherwise;
    case AtiRep::kRed: return 0;
    case AtiRep::kGreen: return 1;
    case AtiRep::kBlue: return 2;
    case AtiRep::kAlpha: return 3;
  }
  return otherwise;
}

uint8_t ColorWrites(const AtiCall& call) {
  return call.dst_mask ? call.dst_mask : uint8_t{kMaskRgb};
}

// Mask bits of register `reg` that the fragment op `call` reads (for pair hazards).
uint8_t ChannelsRead(const AtiCall& call, int reg) {
  uint8_t bits = 0;
  const bool alpha = call.kind == AtiCallKind::kAlphaOp;
  for (const AtiArg& a : call.args) {
    if (a.kind != AtiSourceKind::kReg || a.index != reg) continue;
    if (call.op == AtiOp::kDot3 || call.op == AtiOp::kDot4) {
      // A dot product reads rgb (and a for DOT4) whichever half it is (Mesa computes the alpha
      // half's DOT from its own arguments).
      if (a.rep != AtiRep::kNone) {
        bits |= static_cast<uint8_t>(1 << RepChannel(a.rep, 0));
      } else {
        bits |= call.op == AtiOp::kDot4 ? uint8_t{kMaskAll} : uint8_t{kMaskRgb};
      }
    } else if (a.rep != AtiRep::kNone) {
      bits |= static_cast<uint8_t>(1 << RepChannel(a.rep, 0));
    } else {
      bits |= alpha ? uint8_t{kMaskA} : ColorWrites(call);
    }
  }
  return bits;
}

struct Translator {
  const Program& program;
  const AtifsOptions& options;
  AtifsProgram out;
  std::string unsupported;
  std::array<bool, kMaxConstants> biased{};  // constant stored as (c + 1) / 2
  int pass_pairs = 0;
  bool last_was_color = false;  // the last call opened a pair that an alpha op would join

  bool Fail(const Instruction* ins, const std::string& why) {
    if (unsupported.empty())
      unsupported = ins ? fmt::format("{}:{}: {}: {}", program.file, ins->loc.line,
                                      ins->text.empty() ? InstructionText(*ins) : ins->text, why)
                        : why;
    return false;
  }
  void Note(const Instruction* ins, const std::string& what) {
    out.notes.push_back(ins ? fmt::format("line {}: {}", ins->loc.line, what) : what);
  }

  void StartPass() {
    pass_pairs = 0;
    last_was_color = false;
  }

  bool EmitRouting(AtiCall call) {
    out.calls.push_back(std::move(call));
    last_was_color = false;
    return true;
  }

  // A colour op always starts a pair (Mesa _mesa_FragmentOpXATI "All color instructions are
  // new"); an alpha op joins an open colour op, else starts its own.
  bool EmitFragment(AtiCall call, const Instruction* ins) {
    bool starts = call.kind == AtiCallKind::kColorOp || !last_was_color;
    if (starts && ++pass_pairs > kMaxPairsPerPass)
      return Fail(ins, "more than 8 ATI_fs instruction pairs in this pass after translation");
    last_was_color = call.kind == AtiCallKind::kColorOp;
    out.calls.push_back(std::move(call));
    return true;
  }

  // An alpha op that must run after the open colour op, not beside it: if it reads what that
  // colour op writes, the pair is first closed with MOV REG_d.a, REG_d.a (a no-op half), since
  // the two halves of a pair read before either writes (6.6).
  bool EmitSequentialAlpha(AtiCall call, const Instruction* ins) {
    if (last_was_color) {
      const AtiCall& open = out.calls.back();
      if (ChannelsRead(call, open.dst) & ColorWrites(open)) {
        AtiCall filler;
        filler.kind = AtiCallKind::kAlphaOp;
        filler.op = AtiOp::kMov;
        filler.dst = open.dst;
        filler.args = {AtiArg{AtiSourceKind::kReg, open.dst, AtiRep::kNone, 0}};
        if (!EmitFragment(filler, nullptr)) return false;
      }
    }
    return EmitFragment(std::move(call), ins);
  }

  bool Arg(const Source& s, bool alpha_half, const Instruction& ins, AtiArg* a) {
    a->rep = RepOf(s.selector);
    a->mods = AtiMods(s.mods);
    a->index = s.reg.index;
    switch (s.reg.file) {
      case RegFile::kTemp: a->kind = AtiSourceKind::kReg; break;
      case RegFile::kConst:
        a->kind = AtiSourceKind::kConst;
        if (s.reg.index >= 0 && s.reg.index < kMaxConstants && biased[s.reg.index])
          a->mods |= kAtiBias | kAtiX2;  // 2 ((c + 1) / 2 - 0.5) = c
        break;
      case RegFile::kColor:
        a->kind = s.reg.index == 0 ? AtiSourceKind::kPrimaryColor : AtiSourceKind::kSecondaryColor;
        // ATIFS: the secondary colour's alpha cannot be read (GL error).
        if (s.reg.index == 1 &&
            (a->rep == AtiRep::kAlpha || (alpha_half && a->rep == AtiRep::kNone)))
          return Fail(&ins, "reads v1.a; ATI_fragment_shader cannot read the secondary alpha");
        break;
      case RegFile::kTexture: return Fail(&ins, "arithmetic reads a t# register (not ps.1.4)");
    }
    return true;
  }

  bool Half(const Instruction& ins, int index, bool alpha_half, AtiCall* call) {
    const OpRow* row = FindOp(ins.op);
    if (!row) return Fail(&ins, "has no ATI_fragment_shader operation");
    call->kind = alpha_half ? AtiCallKind::kAlphaOp : AtiCallKind::kColorOp;
    call->op = row->ati;
    call->dst = ins.dst->reg.index;
    call->dst_mask = alpha_half ? 0 : static_cast<uint8_t>(ins.dst->mask & kMaskRgb);
    if (call->dst_mask == kMaskRgb) call->dst_mask = 0;  // NONE: all three
    call->shift = ins.shift;
    call->saturate = ins.saturate;
    call->instruction = index;
    call->args.clear();
    for (size_t i = 0; i < ins.srcs.size(); ++i) {
      AtiArg a;
      if (!Arg(ins.srcs[static_cast<size_t>(row->order[i])], alpha_half, ins, &a)) return false;
      call->args.push_back(a);
    }
    return true;
  }

  // One D3D stage: an instruction, or a co-issued pair (6.6).
  bool Stage(const std::vector<int>& members) {
    const Instruction* color_ins = nullptr;
    const Instruction* alpha_ins = nullptr;
    int color_index = -1, alpha_index = -1;
    for (int i : members) {
      const Instruction& ins = program.instructions[static_cast<size_t>(i)];
      if (!ins.dst || ins.dst->reg.file != RegFile::kTemp || ins.dst->reg.index >= kMaxTemps)
        return Fail(&ins, "writes no r# register");
      if (ins.op == Opcode::kBem) return Fail(&ins, "bem has no ATI_fragment_shader operation");
      if (ins.dst->mask & kMaskRgb) {
        color_ins = &ins;
        color_index = i;
      }
      if (ins.dst->mask & kMaskA) {
        if (alpha_ins) return Fail(&ins, "both halves write alpha");
        alpha_ins = &ins;
        alpha_index = i;
      }
    }
    const bool dot = color_ins && (color_ins->op == Opcode::kDp3 || color_ins->op == Opcode::kDp4);
    if (!color_ins) {  // alpha only
      if (alpha_ins->op == Opcode::kDp3 || alpha_ins->op == Opcode::kDp4)
        return Fail(alpha_ins,
                    "a dot product writing only alpha needs a DOT colour op that would "
                    "overwrite rgb");
      AtiCall a;
      return Half(*alpha_ins, alpha_index, true, &a) && EmitSequentialAlpha(a, alpha_ins);
    }
    AtiCall c;
    if (!Half(*color_ins, color_index, false, &c)) return false;
    if (color_ins->op == Opcode::kDp4) {
      // A DOT4 colour op must be paired with a DOT4 alpha op (ATIFS; Mesa checks it), so dp4
      // always writes alpha too.
      if (alpha_ins != color_ins)
        return Fail(color_ins,
                    "dp4 without .a in its mask: the paired DOT4 alpha op would "
                    "overwrite alpha");
      for (const AtiArg& arg : c.args)
        if (arg.kind == AtiSourceKind::kSecondaryColor)
          return Fail(color_ins, "DOT4 cannot read the secondary colour (ATIFS error)");
      AtiCall a = c;
      a.kind = AtiCallKind::kAlphaOp;
      a.dst_mask = 0;
      if (ChannelsRead(a, c.dst) & ColorWrites(c))
        return Fail(color_ins,
                    "dp4 reads its own destination: Mesa's alpha DOT4 would see the "
                    "new rgb");
      return EmitFragment(c, color_ins) && EmitFragment(a, color_ins);
    }
    if (!alpha_ins) return EmitSequentialColor(c, color_ins);
    if (dot && alpha_ins == color_ins) {
      // "The result reaches alpha only if the paired alpha op is also DOT3" (10). Mesa computes
      // the alpha DOT3 from the alpha op's own arguments, so they repeat the colour op's; where
      // that is not possible (v1 cannot be an alpha-op argument; or the arguments read what the
      // colour op writes) alpha is copied from the result in the next pair instead.
      AtiCall a = c;
      a.kind = AtiCallKind::kAlphaOp;
      a.dst_mask = 0;
      bool reads_v1 = false;
      for (const AtiArg& arg : a.args)
        reads_v1 = reads_v1 || arg.kind == AtiSourceKind::kSecondaryColor;
      if (!reads_v1 && !(ChannelsRead(a, c.dst) & ColorWrites(c)))
        return EmitFragment(c, color_ins) && EmitFragment(a, color_ins);
      Note(color_ins, reads_v1 ? "dp3 alpha copied from the rgb result with MOV in the next pair "
                                 "(v1 cannot be an alpha-op argument)"
                               : "dp3 alpha copied from the rgb result with MOV in the next pair "
                                 "(the sources overlap the destination)");
      int channel = 0;
      while (!(ColorWrites(c) & (1 << channel))) ++channel;
      AtiCall mov;
      mov.kind = AtiCallKind::kAlphaOp;
      mov.op = AtiOp::kMov;
      mov.dst = c.dst;
      mov.instruction = color_index;
      mov.args = {AtiArg{AtiSourceKind::kReg, c.dst,
                         static_cast<AtiRep>(static_cast<int>(AtiRep::kRed) + channel), 0}};
      return EmitSequentialColor(c, color_ins) && EmitSequentialAlpha(mov, color_ins);
    }
    AtiCall a;
    if (!Half(*alpha_ins, alpha_index, true, &a)) return false;
    const bool alpha_reads_color = (ChannelsRead(a, c.dst) & ColorWrites(c)) != 0;
    if (!alpha_reads_color || !options.split_pair_hazards)
      return EmitSequentialColor(c, color_ins) && EmitFragment(a, alpha_ins);
    // Mesa runs the colour op first and the alpha op would see its result; D3D reads both
    // halves' sources first (6.6). Run the alpha half first, as its own pair, which is exact
    // unless the colour half also reads what the alpha half writes.
    if (ChannelsRead(c, a.dst) & kMaskA)
      return Fail(color_ins,
                  "each half of the pair reads what the other writes; ATI_fs on Mesa "
                  "evaluates colour before alpha");
    Note(color_ins,
         "pair split: the alpha half reads what the colour half writes, so it runs "
         "first in its own pair (Mesa evaluates a pair colour-then-alpha)");
    return EmitSequentialAlpha(a, alpha_ins) && EmitSequentialColor(c, color_ins);
  }

  bool EmitSequentialColor(const AtiCall& c, const Instruction* ins) {
    return EmitFragment(c, ins);
  }

  // texld / texcrd (5.2) -> SampleMapATI / PassTexCoordATI (10).
  bool Routing(const Instruction& ins, int index, int pass) {
    if (ins.op != Opcode::kTexld && ins.op != Opcode::kTexcrd)
      return Fail(&ins, "has no ATI_fragment_shader routing operation");
    if (!ins.dst || ins.dst->reg.index >= kMaxTemps || ins.srcs.empty())
      return Fail(&ins, "malformed texture instruction");
    const Source& s = ins.srcs[0];
    AtiCall call;
    call.kind = ins.op == Opcode::kTexld ? AtiCallKind::kSampleMap : AtiCallKind::kPassTexCoord;
    call.dst = ins.dst->reg.index;
    call.instruction = index;
    call.coord_index = s.reg.index;
    if (s.reg.file == RegFile::kTexture) {
      call.coord_kind = AtiCoordKind::kTexCoord;
      const bool xyw = s.swizzle == TexSwizzle::kXyw;
      call.swizzle = (s.mods & kModDw) != 0   ? AtiSwizzle::kStqDq
                     : (s.mods & kModDz) != 0 ? AtiSwizzle::kStrDr
                     : xyw                    ? AtiSwizzle::kStq
                                              : AtiSwizzle::kStr;
    } else if (s.reg.file == RegFile::kTemp && pass == 2) {
      call.coord_kind = AtiCoordKind::kReg;
      call.swizzle = (s.mods & kModDz) != 0 ? AtiSwizzle::kStrDr : AtiSwizzle::kStr;
    } else {
      return Fail(&ins, "texture coordinates from a register outside phase 2");
    }
    if (ins.op == Opcode::kTexld) {
      out.samplers.push_back(call.dst);
    } else if (!(ins.dst->mask & kMaskA)) {
      Note(&ins, fmt::format("texcrd r{}: PassTexCoordATI writes all four channels; the 4th is "
                             "the coordinate's {} (the reference: unwritten / 0)",
                             call.dst, call.swizzle == AtiSwizzle::kStr ? "q" : "3rd selected"));
    }
    if (ins.dst->mask != kMaskAll && ins.op == Opcode::kTexld)
      Note(&ins, "texld with a write mask: SampleMapATI writes all four channels");
    return EmitRouting(call);
  }

  bool Run(const std::array<glm::vec4, kMaxConstants>& constants) {
    if (program.version.Number() != 14)
      return Fail(nullptr, "ATI_fragment_shader runs ps.1.4 only");
    for (int i = 0; i < kMaxConstants; ++i) {
      glm::vec4 c = constants[static_cast<size_t>(i)];
      bool negative = c.x < 0 || c.y < 0 || c.z < 0 || c.w < 0;
      if (negative && options.constants == AtiConstantEncoding::kBiasedX2) {
        biased[static_cast<size_t>(i)] = true;
        for (int k = 0; k < 4; ++k) c[k] = (c[k] + 1.0f) * 0.5f;
        Note(nullptr, fmt::format("c{}: a negative component; stored as (c + 1) / 2 and read "
                                  "with BIAS|2X (ATI_fs constants are [0,1])",
                                  i));
      }
      out.constants[static_cast<size_t>(i)] = c;
    }
    // Split into phases (2.5): instructions before `phase` are pass 1.
    const size_t marker = PhaseBoundary(program);
    const bool two = marker < program.instructions.size();
    out.passes = two ? 2 : 1;
    std::array<bool, kMaxTemps> written_in_1{};
    if (two) {
      if (!Pass(0, marker, 1, &written_in_1)) return false;
    }
    if (!Pass(two ? marker + 1 : 0, program.instructions.size(), 2, &written_in_1)) return false;
    std::sort(out.samplers.begin(), out.samplers.end());
    out.samplers.erase(std::unique(out.samplers.begin(), out.samplers.end()), out.samplers.end());
    return true;
  }

  bool Pass(size_t begin, size_t end, int phase, std::array<bool, kMaxTemps>* written_in_1) {
    StartPass();
    std::array<bool, kMaxTemps> routed{};
    size_t first_arith = end;
    for (size_t i = begin; i < end; ++i) {
      const Instruction& ins = program.instructions[i];
      if (Info(ins.op).kind == OpKind::kArith) {
        first_arith = i;
        break;
      }
    }
    const size_t routing_start = out.calls.size();
    for (size_t i = begin; i < first_arith; ++i) {
      const Instruction& ins = program.instructions[i];
      if (Info(ins.op).kind != OpKind::kTexture) continue;
      if (!Routing(ins, static_cast<int>(i), phase)) return false;
      if (routed[static_cast<size_t>(out.calls.back().dst)])
        return Fail(&ins, "a register may be a routing destination once per pass (ATIFS)");
      routed[static_cast<size_t>(out.calls.back().dst)] = true;
      if (phase == 1) (*written_in_1)[static_cast<size_t>(out.calls.back().dst)] = true;
    }
    if (phase == 2 && out.passes == 2) {
      // Registers reach pass 2 only through an explicit PassTexCoordATI(REG_x, REG_x, STR) (10);
      // D3D keeps every r#'s rgb across `phase` (2.5), so each one pass 1 wrote is routed.
      for (int r = 0; r < kMaxTemps; ++r) {
        if (!(*written_in_1)[static_cast<size_t>(r)] || routed[static_cast<size_t>(r)]) continue;
        AtiCall loop;
        loop.kind = AtiCallKind::kPassTexCoord;
        loop.dst = r;
        loop.coord_kind = AtiCoordKind::kReg;
        loop.coord_index = r;
        EmitRouting(loop);
      }
      // Mesa compiles a pass's routing ops in register order, not call order
      // (st_atifs_to_nir.c: SetupInst[pass][r] for r = 0..5), so a routing op reading REG_m
      // after a lower-numbered REG_m was re-routed from elsewhere would see the new value.
      for (size_t k = routing_start; k < out.calls.size(); ++k) {
        const AtiCall& c = out.calls[k];
        if (c.coord_kind != AtiCoordKind::kReg || c.coord_index >= c.dst) continue;
        for (size_t j = routing_start; j < out.calls.size(); ++j) {
          const AtiCall& other = out.calls[j];
          bool loopback = other.coord_kind == AtiCoordKind::kReg && other.coord_index == other.dst;
          if (other.dst == c.coord_index && !loopback)
            return Fail(&program.instructions[static_cast<size_t>(c.instruction)],
                        fmt::format("reads r{} from phase 1 while r{} is re-routed in phase 2; "
                                    "Mesa routes in register order and would read the new value",
                                    c.coord_index, c.coord_index));
        }
      }
      if (out.calls.size() == routing_start)
        return Fail(nullptr, "phase 1 writes no register, so pass 2 would have no routing op");
      Note(nullptr,
           "phase: every r# written in phase 1 is routed into pass 2 with "
           "PassTexCoordATI(REG_x, REG_x, SWIZZLE_STR_ATI)");
    }
    bool any_arith = false;
    for (size_t i = first_arith; i < end; ++i) {
      const Instruction& ins = program.instructions[i];
      OpKind kind = Info(ins.op).kind;
      if (kind == OpKind::kTexture)
        return Fail(&ins, "texture instruction after arithmetic (not ps.1.4)");
      if (kind != OpKind::kArith) continue;
      std::vector<int> members = {static_cast<int>(i)};
      if (i + 1 < end && program.instructions[i + 1].coissue)
        members.push_back(static_cast<int>(++i));
      if (!Stage(members)) return false;
      any_arith = true;
      for (int m : members) {
        const Instruction& w = program.instructions[static_cast<size_t>(m)];
        if (phase == 1) (*written_in_1)[static_cast<size_t>(w.dst->reg.index)] = true;
      }
    }
    if (!any_arith) {
      // A pass ends at its first fragment op (Mesa: routing after routing stays in the same
      // pass), so a phase 1 without arithmetic gets an identity MOV of a routed register.
      int r = 0;
      while (r < kMaxTemps && !routed[static_cast<size_t>(r)]) ++r;
      if (r == kMaxTemps) return Fail(nullptr, "a pass with neither routing nor arithmetic");
      AtiCall mov;
      mov.kind = AtiCallKind::kColorOp;
      mov.op = AtiOp::kMov;
      mov.dst = r;
      mov.args = {AtiArg{AtiSourceKind::kReg, r, AtiRep::kNone, 0}};
      if (!EmitFragment(mov, nullptr)) return false;
      Note(nullptr, fmt::format("pass {} has no arithmetic: identity MOV REG_{} added", phase, r));
    }
    return true;
  }
};

// --- names, for AtifsText (GL spelling) --------------------------------------------------------

std::string ArgName(const AtiArg& a) {
  switch (a.kind) {
    case AtiSourceKind::kReg: return fmt::format("GL_REG_{}_ATI", a.index);
    case AtiSourceKind::kConst: return fmt::format("GL_CON_{}_ATI", a.index);
    case AtiSourceKind::kPrimaryColor: return "GL_PRIMARY_COLOR_ARB";
    case AtiSourceKind::kSecondaryColor: return "GL_SECONDARY_INTERPOLATOR_ATI";
    case AtiSourceKind::kZero: return "GL_ZERO";
    case AtiSourceKind::kOne: return "GL_ONE";
  }
  return "?";
}

std::string BitsName(uint8_t bits, const std::array<std::pair<uint8_t, const char*>, 4>& names) {
  std::string s;
  for (const auto& [bit, name] : names)
    if (bits & bit) s += (s.empty() ? "" : "|") + std::string(name);
  return s.empty() ? "GL_NONE" : s;
}

std::string ModName(uint8_t mods) {
  return BitsName(mods, {{{kAtiComp, "GL_COMP_BIT_ATI"},
                          {kAtiBias, "GL_BIAS_BIT_ATI"},
                          {kAtiX2, "GL_2X_BIT_ATI"},
                          {kAtiNegate, "GL_NEGATE_BIT_ATI"}}});
}

std::string MaskName(uint8_t mask) {
  return BitsName(mask, {{{kMaskR, "GL_RED_BIT_ATI"},
                          {kMaskG, "GL_GREEN_BIT_ATI"},
                          {kMaskB, "GL_BLUE_BIT_ATI"},
                          {0, ""}}});
}

std::string DstModName(int shift, bool sat) {
  constexpr const char* kShift[] = {
      "GL_EIGHTH_BIT_ATI", "GL_QUARTER_BIT_ATI", "GL_HALF_BIT_ATI", "",
      "GL_2X_BIT_ATI",     "GL_4X_BIT_ATI",      "GL_8X_BIT_ATI"};
  std::string s = kShift[std::clamp(shift, -3, 3) + 3];
  if (sat) s += s.empty() ? "GL_SATURATE_BIT_ATI" : "|GL_SATURATE_BIT_ATI";
  return s.empty() ? "GL_NONE" : s;
}

}  // namespace

std::string AtifsCallText(const AtiCall& c) {
  const std::string dst = fmt::format("GL_REG_{}_ATI", c.dst);
  std::string args;
  for (const AtiArg& a : c.args)
    args += fmt::format(", {}, {}, {}", ArgName(a), kReps[static_cast<int>(a.rep)].name,
                        ModName(a.mods));
  const char* op = RowOf(c.op).name;
  switch (c.kind) {
    case AtiCallKind::kPassTexCoord:
    case AtiCallKind::kSampleMap:
      return fmt::format(
          "{}({}, {}, {})", c.kind == AtiCallKind::kSampleMap ? "SampleMapATI" : "PassTexCoordATI",
          dst,
          c.coord_kind == AtiCoordKind::kReg ? fmt::format("GL_REG_{}_ATI", c.coord_index)
                                             : fmt::format("GL_TEXTURE{}_ARB", c.coord_index),
          kSwizzles[static_cast<int>(c.swizzle)].name);
    case AtiCallKind::kColorOp:
      return fmt::format("ColorFragmentOp{}ATI({}, {}, {}, {}{})", c.args.size(), op, dst,
                         MaskName(c.dst_mask), DstModName(c.shift, c.saturate), args);
    case AtiCallKind::kAlphaOp:
      return fmt::format("AlphaFragmentOp{}ATI({}, {}, {}{})", c.args.size(), op, dst,
                         DstModName(c.shift, c.saturate), args);
  }
  return "?";
}

std::array<glm::vec4, kMaxConstants> EffectiveConstants(const ExecutionPlan& plan) {
  std::array<glm::vec4, kMaxConstants> c = plan.constant_reals;
  for (glm::vec4& v : c)
    for (int k = 0; k < 4; ++k) v[k] = std::clamp(v[k], -1.0f, 1.0f);
  return c;
}

AtifsTranslation TranslateToAtifs(const Program& program,
                                  const std::array<glm::vec4, kMaxConstants>& constants,
                                  const AtifsOptions& options) {
  Translator t{program, options, {}, {}, {}, 0, false};
  AtifsTranslation result;
  if (t.Run(constants))
    result.program = std::move(t.out);
  else
    result.unsupported = t.unsupported;
  return result;
}

std::string AtifsText(const AtifsProgram& program) {
  std::string s;
  for (int i = 0; i < kMaxConstants; ++i) {
    const glm::vec4& c = program.constants[static_cast<size_t>(i)];
    s += fmt::format("SetFragmentShaderConstantATI(GL_CON_{}_ATI, {{{}, {}, {}, {}}})\n", i, c.x,
                     c.y, c.z, c.w);
  }
  for (const AtiCall& c : program.calls) s += AtifsCallText(c) + "\n";
  return s;
}

GLenum AtiOpGlEnum(AtiOp op) {
  return RowOf(op).gl;
}
GLenum AtiRepGlEnum(AtiRep rep) {
  return kReps[static_cast<int>(rep)].gl;
}
GLenum AtiSwizzleGlEnum(AtiSwizzle swizzle) {
  return kSwizzles[static_cast<int>(swizzle)].gl;
}

}  // namespace ps1x::gl
