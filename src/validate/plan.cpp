// MakePlan: stages (one instruction or a co-issued pair), per-channel reads and writes, and a
// backward liveness pass from r0 (docs/design.md decision 4: a stage whose results are never read
// is not run). texkill, texdepth and texm3x2depth have effects outside the registers, so they are
// always live. Crossing ps.1.4's `phase` destroys r#.a (docs/hardware.md 2.5), so no phase-1
// write of an alpha channel survives to a phase-2 read.
#include "validate/plan.h"

#include <algorithm>
#include <array>

#include "validate/channels.h"

namespace ps1x {

namespace {

using validate::RegisterReads;
using validate::RegisterWrite;

void Merge(std::vector<RegisterUse>* list, const Register& reg, uint8_t channels) {
  if (channels == 0) return;
  for (auto& u : *list)
    if (u.reg == reg) {
      u.channels |= channels;
      return;
    }
  list->push_back({reg, channels});
}

bool IsMatrixFinal(Opcode op) {
  return op == Opcode::kTexm3x2tex || op == Opcode::kTexm3x2depth || op == Opcode::kTexm3x3tex ||
         op == Opcode::kTexm3x3 || op == Opcode::kTexm3x3spec || op == Opcode::kTexm3x3vspec;
}

// Texture instructions that sample their destination's stage (sections 5.1, 5.2).
bool Samples(Opcode op) {
  static constexpr Opcode kSampling[] = {
      Opcode::kTex,         Opcode::kTexbem,       Opcode::kTexbeml,    Opcode::kTexreg2ar,
      Opcode::kTexreg2gb,   Opcode::kTexreg2rgb,   Opcode::kTexm3x2tex, Opcode::kTexm3x3tex,
      Opcode::kTexm3x3spec, Opcode::kTexm3x3vspec, Opcode::kTexdp3tex,  Opcode::kTexld};
  return std::find(std::begin(kSampling), std::end(kSampling), op) != std::end(kSampling);
}

// Registers a liveness pass tracks: r#, and t# in 1.1-1.3 where they are read/write temporaries.
bool Tracked(const Register& r, int version) {
  if (r.index < 0 || r.index >= 8) return false;
  return r.file == RegFile::kTemp || (r.file == RegFile::kTexture && version < 14);
}

// The instruction as a live stage runs it: an arithmetic destination narrowed to `mask`.
Instruction Narrowed(Instruction ins, uint8_t mask) {
  if (Info(ins.op).kind == OpKind::kArith && ins.dst) ins.dst->mask = mask;
  return ins;
}

void AddInstruction(Stage* st, const Instruction& ins, int version) {
  for (const auto& op : RegisterReads(ins, version))
    // The condition of a cnd that returns src1 is not consumed (the validator still checks it).
    if (!(op.src_index == 0 && validate::CndReturnsSrc1(ins, version)))
      Merge(&st->reads, op.reg, op.channels);
  if (version < 14 && IsMatrixFinal(ins.op) && ins.dst) {
    // The pads' dot products (see plan.h).
    int rows = (ins.op == Opcode::kTexm3x2tex || ins.op == Opcode::kTexm3x2depth) ? 1 : 2;
    for (int k = 1; k <= rows; ++k)
      Merge(&st->reads, Register{RegFile::kTexture, ins.dst->reg.index - k}, kMaskAll);
  }
  if (auto w = RegisterWrite(ins, version)) Merge(&st->writes, w->reg, w->channels);
}

// Inputs of one instruction: constants, colours, 1.4 coordinate iterators t#, and the 1.1-1.3
// coordinate sets TC(m) that texture instructions consume.
void AddInputs(Plan* plan, const Instruction& ins, int version) {
  for (const auto& op : RegisterReads(ins, version))
    if (op.reg.file == RegFile::kConst || op.reg.file == RegFile::kColor ||
        (op.reg.file == RegFile::kTexture && version >= 14))
      Merge(&plan->inputs, op.reg, op.channels);
  if (Info(ins.op).kind == OpKind::kTexture && ins.dst) {
    if (version < 14) {
      Merge(&plan->inputs, ins.dst->reg, kMaskAll);
      if (ins.op == Opcode::kTexm3x3vspec)  // the eye vector is the q of all three rows
        for (int k = 1; k <= 2; ++k)
          Merge(&plan->inputs, Register{RegFile::kTexture, ins.dst->reg.index - k}, kMaskA);
    }
    if (Samples(ins.op) && std::find(plan->samplers.begin(), plan->samplers.end(),
                                     ins.dst->reg.index) == plan->samplers.end())
      plan->samplers.push_back(ins.dst->reg.index);
  }
}

}  // namespace

int Plan::live_stage_count() const {
  return static_cast<int>(
      std::count_if(stages.begin(), stages.end(), [](const Stage& s) { return s.live; }));
}

Plan MakePlan(const Program& p) {
  Plan plan;
  int version = p.version.Number();
  int phase = 2;
  bool has_marker = std::any_of(p.instructions.begin(), p.instructions.end(),
                                [](const Instruction& i) { return i.op == Opcode::kPhase; });
  if (has_marker) phase = 1;
  for (size_t i = 0; i < p.instructions.size(); ++i) {
    const Instruction& ins = p.instructions[i];
    OpKind kind = Info(ins.op).kind;
    if (kind == OpKind::kPhase) {
      phase = 2;
      continue;
    }
    if (kind != OpKind::kArith && kind != OpKind::kTexture) continue;
    bool joins = ins.coissue && kind == OpKind::kArith && !plan.stages.empty() &&
                 plan.stages.back().instructions.size() == 1 &&
                 plan.stages.back().instructions.back() == static_cast<int>(i) - 1 &&
                 !plan.stages.back().texture;
    if (!joins) {
      Stage st;
      st.index = static_cast<int>(plan.stages.size());
      st.texture = kind == OpKind::kTexture;
      st.phase = phase;
      plan.stages.push_back(st);
    }
    plan.stages.back().instructions.push_back(static_cast<int>(i));
    AddInstruction(&plan.stages.back(), ins, version);
  }
  // Backward liveness, per register channel: r0 is the output (all channels).
  std::array<std::array<uint8_t, 8>, 2> live{};
  live[0][0] = kMaskAll;
  int current_phase = 2;
  for (auto it = plan.stages.rbegin(); it != plan.stages.rend(); ++it) {
    Stage& st = *it;
    if (st.phase == 1 && current_phase == 2) {
      for (auto& ch : live[0]) ch &= static_cast<uint8_t>(~kMaskA);
      current_phase = 1;
    }
    auto slot = [&](const Register& r) -> uint8_t& {
      return live[r.file == RegFile::kTemp ? 0 : 1][static_cast<size_t>(r.index)];
    };
    bool needed = false;
    for (int idx : st.instructions)
      needed = needed || validate::HasSideEffect(p.instructions[idx].op);
    for (const auto& w : st.writes)
      if (Tracked(w.reg, version)) needed = needed || (slot(w.reg) & w.channels);
    st.live = needed;
    if (!needed) continue;
    // The channels each instruction must write: those read after the stage. A pair reads
    // before it writes, so both halves see the same live-after set.
    std::vector<int> kept;
    std::vector<uint8_t> masks;
    for (int idx : st.instructions) {
      const Instruction& ins = p.instructions[static_cast<size_t>(idx)];
      const auto w = RegisterWrite(ins, version);
      uint8_t mask = w ? w->channels : 0;
      const bool arith = Info(ins.op).kind == OpKind::kArith;
      if (arith && w && Tracked(w->reg, version)) {
        mask &= slot(w->reg);
        if (mask == 0) continue;  // nothing it writes is read: the dead half of a pair
      }
      kept.push_back(idx);
      masks.push_back(mask);
    }
    // Every channel a write covers is dead before it, narrowed or not.
    for (const auto& w : st.writes)
      if (Tracked(w.reg, version)) slot(w.reg) &= static_cast<uint8_t>(~w.channels);
    st.instructions = kept;
    st.masks = masks;
    st.reads.clear();
    st.writes.clear();
    for (size_t k = 0; k < kept.size(); ++k)
      AddInstruction(&st, Narrowed(p.instructions[static_cast<size_t>(kept[k])], masks[k]),
                     version);
    for (const auto& r : st.reads)
      if (Tracked(r.reg, version)) slot(r.reg) |= r.channels;
  }
  for (Stage& st : plan.stages) {
    if (!st.live) {  // not run; its masks say what it would write
      for (int idx : st.instructions) {
        const auto w = RegisterWrite(p.instructions[static_cast<size_t>(idx)], version);
        st.masks.push_back(w ? w->channels : 0);
      }
      continue;
    }
    for (size_t k = 0; k < st.instructions.size(); ++k)
      AddInputs(&plan,
                Narrowed(p.instructions[static_cast<size_t>(st.instructions[k])], st.masks[k]),
                version);
  }
  std::sort(plan.samplers.begin(), plan.samplers.end());
  std::sort(plan.inputs.begin(), plan.inputs.end(), [](const RegisterUse& a, const RegisterUse& b) {
    return std::make_pair(static_cast<int>(a.reg.file), a.reg.index) <
           std::make_pair(static_cast<int>(b.reg.file), b.reg.index);
  });
  return plan;
}

Program LiveProgram(const Program& p, const Plan& plan) {
  Program out = p;
  for (const Stage& st : plan.stages) {
    if (!st.live) continue;
    for (size_t k = 0; k < st.instructions.size() && k < st.masks.size(); ++k) {
      Instruction& ins = out.instructions[static_cast<size_t>(st.instructions[k])];
      ins = Narrowed(ins, st.masks[k]);
    }
  }
  return out;
}

}  // namespace ps1x
