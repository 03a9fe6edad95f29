// Every validation rule of docs/hardware.md section 12 (plus the per-version rules of sections
// 1-6 it summarises) has its own diagnostic code: one row per rule (CONTRIBUTING.md style rule 3).
// Codes are stable; README documents them. Warnings are what D3D8 accepted but left undefined.
#pragma once

#include <string_view>

#include "common/diagnostic.h"

namespace ps1x::validate {

// X(enum, code, severity, one-line description)
#define PS1X_VALIDATION_RULES(X)                                                                   \
  /* structure, availability, registers (sections 1, 3, 4, 5) */                                   \
  X(kProfileVersion, "V001", kError, "the profile must run the shader's version")                  \
  X(kOpVersion, "V002", kError, "the instruction must exist in the shader's version")              \
  X(kDefPosition, "V003", kError, "def must come before every other instruction")                  \
  X(kTempRange, "V004", kError, "temporary register r# within the version's count")                \
  X(kTextureRange, "V005", kError, "texture register t# within the version's count")               \
  X(kConstRange, "V006", kError, "constant register c# within c0..c7")                             \
  X(kColorRange, "V007", kError, "colour register v# within v0..v1")                               \
  X(kOperandFile, "V008", kError, "operand register type allowed for this instruction")            \
  X(kTextureAfterArith, "V009", kError, "texture instructions before arithmetic (per phase)")      \
  X(kPhaseTwice, "V010", kError, "at most one phase marker")                                       \
  X(kCoissueStart, "V011", kError, "'+' must join an arithmetic instruction to the one before")    \
  X(kCoissueMasks, "V012", kError, "co-issued halves write .rgb (vector) and .a (scalar)")         \
  X(kNoCoissue, "V013", kError, "dp4 and bem cannot be co-issued")                                 \
  X(kDp3ScalarHalf, "V014", kError, "dp3 cannot be the alpha-only half of a pair")                 \
  /* instruction counting (section 3) */                                                           \
  X(kArithSlots, "V015", kError, "arithmetic slots within the limit (8, per phase in 1.4)")        \
  X(kTextureSlots, "V016", kError, "texture slots within the limit (4; 6 per phase in 1.4)")       \
  X(kCmpCount, "V017", kError, "at most 3 cmp per shader in ps.1.2/1.3")                           \
  X(kDp4Count, "V018", kError, "at most 4 dp4 per shader in ps.1.2/1.3")                           \
  /* read ports (section 1) */                                                                     \
  X(kReadPorts, "V019", kError, "distinct registers of one type per instruction within the ports") \
  X(kPairReadPorts, "V020", kError, "at most 3 distinct registers of one type per co-issued pair") \
  /* data flow (sections 2.3, 2.5, 5.2) */                                                         \
  X(kReadBeforeWrite, "V021", kError, "registers (and channels) written before they are read")     \
  X(kR0NotWritten, "V022", kError, "the shader must write r0 (its output)")                        \
  X(kAlphaAfterPhase, "V023", kWarning, "r#.a read after phase without a rewrite is undefined")    \
  X(kDependentSource, "V024", kError, "texld r# source needs its xyz written in phase 1")          \
  X(kConsumedRegister, "V025", kError,                                                             \
    "no read after texdepth/texm3x2depth consumed the register")                                   \
  /* masks and selectors (sections 6.4, 6.5) */                                                    \
  X(kWriteMask, "V026", kError, "write mask allowed in the version (1.1-1.3 cnd too)")             \
  X(kSelector, "V027", kError, "source selector allowed in the version and instruction")           \
  X(kBlueSelector, "V028", kError, "ps.1.1-1.3 .b selector only when writing .a alone")            \
  X(kDp3Mask, "V029", kError, "ps.1.1-1.3 dp3 writes .rgb or .rgba")                               \
  /* modifiers (sections 6.2, 6.3) */                                                              \
  X(kInstructionModifier, "V030", kError, "instruction modifier available in the version")         \
  X(kInvertAlone, "V031", kError, "invert 1-x combines with no other source modifier")             \
  X(kScaleConflict, "V032", kError, "at most one of _bias, _bx2, _x2 on a source")                 \
  X(kSourceX2, "V033", kError, "source _x2 is ps.1.4 only")                                        \
  X(kConstModifier14, "V034", kError, "ps.1.4: no source modifiers on constants")                  \
  X(kConstModifier, "V035", kWarning, "ps.1.1-1.3: source modifiers on constants are undefined")   \
  X(kDivideModifier, "V036", kError, "_dz/_dw only on ps.1.4 texld/texcrd sources")                \
  /* texture instructions (section 5) */                                                           \
  X(kTextureMask, "V037", kError, "texture instructions take no write mask (but texld/texcrd)")    \
  X(kTextureInstrModifier, "V038", kError, "texture instructions take no instruction modifier")    \
  X(kTextureSourceModifier, "V039", kError, "texture sources take no modifier but allowed _bx2")   \
  X(kTextureOrder, "V040", kError, "ps.1.1-1.3 texture source register lower than destination")    \
  X(kMatrixSequence, "V041", kError, "texm3x2/texm3x3: pads then final op, consecutive, same src") \
  X(kBemReuse, "V042", kError, "a t# read by texbem/texbeml is read again only by texbem/texbeml") \
  /* arithmetic instruction rules (section 4) */                                                   \
  X(kCndSource, "V043", kError, "ps.1.1-1.3 cnd condition must be r0.a")                           \
  X(kCmpDest, "V044", kError, "ps.1.2/1.3 cmp destination differs from its sources")               \
  X(kBemMask, "V045", kError, "bem writes .rg")                                                    \
  X(kBemPhase, "V046", kError, "bem only in phase 1 (before the phase marker)")                    \
  X(kBemTwice, "V047", kError, "bem at most once per shader")                                      \
  /* ps.1.4 phase and texture rules (sections 2.5, 5.2) */                                         \
  X(kColorPhase1, "V048", kError, "ps.1.4 v# readable in phase 2 only")                            \
  X(kArithTexture14, "V049", kError, "ps.1.4 arithmetic neither reads nor writes t#")              \
  X(kDependentPhase, "V050", kError, "ps.1.4 texld from an r# only in phase 2")                    \
  X(kDzCount, "V051", kError, "_dz/_db at most twice per shader")                                  \
  X(kDivideSource, "V052", kError, "_dz on an r# texld source, _dw on a t#.xyw source")            \
  X(kCoordSelection, "V053", kError, "each t# read with one of .xyz or .xyw throughout")           \
  X(kTexdepthRegister, "V054", kError, "texdepth writes r5 only")                                  \
  X(kTexdepthPhase, "V055", kError, "texdepth needs the phase marker and comes after it")          \
  X(kTextureDestTwice, "V056", kError, "one r# is the destination of one texture op per phase")    \
  /* def (sections 2.1, 4) */                                                                      \
  X(kDefRange, "V057", kWarning, "def values lie in [-1,1]; others are clamped")

enum class Rule {
#define PS1X_RULE_ENUM(e, code, sev, text) e,
  PS1X_VALIDATION_RULES(PS1X_RULE_ENUM)
#undef PS1X_RULE_ENUM
};

struct RuleInfo {
  Rule rule;
  std::string_view code;
  Severity severity;
  std::string_view description;
};

inline constexpr RuleInfo kRules[] = {
#define PS1X_RULE_ROW(e, code, sev, text) {Rule::e, code, Severity::sev, text},
    PS1X_VALIDATION_RULES(PS1X_RULE_ROW)
#undef PS1X_RULE_ROW
};

constexpr const RuleInfo& Info(Rule r) {
  return kRules[static_cast<int>(r)];
}

}  // namespace ps1x::validate
