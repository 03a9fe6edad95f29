// Data flow (docs/hardware.md 2.3, 2.5, 5.2, 12): no r# (or 1.1-1.3 t#) channel is read before
// an instruction wrote it; r0 is written; crossing `phase` destroys the alpha of every r#
// (a warning when read without a rewrite: D3D8 accepted it, the value is undefined); a phase-2
// texld from r# needs that r#'s xyz written in phase 1; texdepth and texm3x2depth consume their
// register. A co-issued pair reads all its sources before either half writes (section 6.6).
#include <fmt/format.h>

#include <array>

#include "validate/channels.h"
#include "validate/context.h"

namespace ps1x::validate {

namespace {

constexpr int kSlots = 8;  // more than any register count, so indices never overflow

struct FlowState {
  std::array<std::array<uint8_t, kSlots>, 2> written{};  // [r or t][index] channels
  std::array<uint8_t, kSlots> phase1_written{};          // r# channels written in phase 1
  std::array<uint8_t, kSlots> alpha_lost{};              // r# whose phase-1 alpha was lost
  std::array<std::array<bool, kSlots>, 2> consumed{};    // by texdepth / texm3x2depth
};

bool Tracked(const Register& r, int version) {
  if (r.index < 0 || r.index >= kSlots) return false;
  // 1.4 t# are read-only coordinate iterators: always readable (section 2.4).
  return r.file == RegFile::kTemp || (r.file == RegFile::kTexture && version < 14);
}

int FileSlot(const Register& r) {
  return r.file == RegFile::kTemp ? 0 : 1;
}

void CheckRead(Checker& c, FlowState& st, size_t i, const Operand& op) {
  const Instruction& ins = c.At(i);
  if (!Tracked(op.reg, c.version) || op.channels == 0) return;
  int f = FileSlot(op.reg);
  if (st.consumed[f][op.reg.index]) {
    c.Report(Rule::kConsumedRegister, op.loc,
             fmt::format("expected no use of {} after {} consumed it, found a read by {}",
                         Name(op.reg), op.reg.file == RegFile::kTemp ? "texdepth" : "texm3x2depth",
                         Info(ins.op).name));
    return;
  }
  // texld from r#: the dependent-read rules V024/V050 replace the generic one.
  if (ins.op == Opcode::kTexld && op.reg.file == RegFile::kTemp && op.src_index >= 0) {
    if (c.phase_marker < 0 || c.phase_of[i] == 1) return;
    uint8_t missing = op.channels & ~st.phase1_written[op.reg.index];
    if (missing)
      c.Report(Rule::kDependentSource, op.loc,
               fmt::format("expected {}.xyz written in phase 1 for a dependent texld, found {} "
                           "missing in phase 1",
                           Name(op.reg), MaskName(missing)));
    return;
  }
  uint8_t have = st.written[f][op.reg.index];
  uint8_t missing = op.channels & ~have;
  if (missing & st.alpha_lost[op.reg.index] & kMaskA && op.reg.file == RegFile::kTemp) {
    c.Report(Rule::kAlphaAfterPhase, op.loc,
             fmt::format("expected {}.a rewritten after phase before this read, found only its "
                         "phase-1 value, which phase destroys (undefined)",
                         Name(op.reg)));
    missing &= static_cast<uint8_t>(~kMaskA);
  }
  if (missing == 0) return;
  c.Report(Rule::kReadBeforeWrite, op.loc,
           have == 0
               ? fmt::format("expected {} written before it is read, found no earlier write",
                             Name(op.reg))
               : fmt::format("expected {}{} written before it is read, found only {}{} written",
                             Name(op.reg), MaskName(missing), Name(op.reg), MaskName(have)));
}

void ApplyWrite(Checker& c, FlowState& st, const Instruction& ins, size_t i) {
  if (auto w = RegisterWrite(ins, c.version); w && Tracked(w->reg, c.version)) {
    int f = FileSlot(w->reg);
    st.written[f][w->reg.index] |= w->channels;
    if (c.phase_of[i] == 1 && w->reg.file == RegFile::kTemp)
      st.phase1_written[w->reg.index] |= w->channels;
    if (w->reg.file == RegFile::kTemp && (w->channels & kMaskA)) st.alpha_lost[w->reg.index] = 0;
  }
  if (!ins.dst || !Tracked(ins.dst->reg, c.version)) return;
  if (ins.op == Opcode::kTexdepth || ins.op == Opcode::kTexm3x2depth)
    st.consumed[FileSlot(ins.dst->reg)][ins.dst->reg.index] = true;
}

}  // namespace

void CheckDataflow(Checker& c) {
  FlowState st;
  for (size_t i = 0; i < c.size(); ++i) {
    const Instruction& ins = c.At(i);
    if (ins.op == Opcode::kPhase) {
      if (static_cast<int>(i) != c.phase_marker) continue;
      // Only rgb of r# survives the marker (section 2.5).
      for (int r = 0; r < kSlots; ++r) {
        st.alpha_lost[r] = st.written[0][r] & kMaskA;
        st.written[0][r] &= static_cast<uint8_t>(~kMaskA);
      }
      continue;
    }
    int partner = c.Partner(i);
    for (const Operand& op : RegisterReads(ins, c.version)) CheckRead(c, st, i, op);
    if (partner >= 0) {
      for (const Operand& op : RegisterReads(c.At(static_cast<size_t>(partner)), c.version))
        CheckRead(c, st, static_cast<size_t>(partner), op);
    }
    ApplyWrite(c, st, ins, i);
    if (partner >= 0) {
      ApplyWrite(c, st, c.At(static_cast<size_t>(partner)), static_cast<size_t>(partner));
      i = static_cast<size_t>(partner);
    }
  }
  if (st.written[0][0] == 0)
    c.Report(Rule::kR0NotWritten, c.program.version_loc,
             "expected the shader to write r0 (its output colour), found no write to r0");
}

}  // namespace ps1x::validate
