#include "asm/opcode.h"

#include <cctype>

namespace ps1x {

namespace {
constexpr OpcodeInfo kTable[] = {
#define PS1X_OPCODE_ROW(e, name, kind, nsrc, dst, vmin, vmax, effect) \
  {Opcode::e, name, OpKind::kind, nsrc, dst, vmin, vmax, OpEffect::effect},
    PS1X_OPCODES(PS1X_OPCODE_ROW)
#undef PS1X_OPCODE_ROW
};
constexpr int kCount = static_cast<int>(sizeof(kTable) / sizeof(kTable[0]));

bool EqualNoCase(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(a[i])) != b[i]) return false;
  return true;
}
}  // namespace

const OpcodeInfo& Info(Opcode op) {
  return kTable[static_cast<int>(op)];
}

std::optional<Opcode> LookupOpcode(std::string_view mnemonic) {
  for (const auto& row : kTable)
    if (EqualNoCase(mnemonic, row.name)) return row.op;
  return std::nullopt;
}

const OpcodeInfo* OpcodeTable(int* count) {
  *count = kCount;
  return kTable;
}

}  // namespace ps1x
