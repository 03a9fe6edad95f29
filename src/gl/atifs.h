// A peer engine for ps.1.4: the validated Program translated into GL_ATI_fragment_shader, the GL
// twin of ps.1.4 (docs/hardware.md section 10), and run by Mesa (st_atifs_to_nir on llvmpipe).
// It is not bit-exact emulation: it is an independent implementation of the same semantics that
// the `float` profile of the reference is compared against (a peer check;
// docs/atifs-peer.md lists every difference and why).
//
// Two steps, as in Mesa's own ATI_fs path: TranslateToAtifs turns the Program into a list of
// ATI_fs calls in its own types (no GL types in the translator, so it is testable without a
// context and printable), and AtifsRenderer replays the list inside Begin/EndFragmentShaderATI
// and draws.
#pragma once

#include <array>
#include <cstdint>
#include <glm/vec4.hpp>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "asm/program.h"
#include "common/inputs.h"
#include "gl/context.h"
#include "reference/execution_plan.h"

namespace ps1x::gl {

// ATI_fs operations (ATIFS table 3.x); ps.1.4 opcodes map onto them one to one except bem,
// texkill and texdepth, which have no ATI_fs equivalent.
enum class AtiOp { kMov, kAdd, kSub, kMul, kMad, kLerp, kCnd, kCnd0, kDot3, kDot4 };

// Argument sources of a fragment op.
enum class AtiSourceKind { kReg, kConst, kPrimaryColor, kSecondaryColor, kZero, kOne };

// Coordinate sources of a routing op: an interpolated texture coordinate set or (pass 2) a
// register from pass 1.
enum class AtiCoordKind { kTexCoord, kReg };

// argRep (docs/hardware.md 6.4 replicate selectors).
enum class AtiRep { kNone, kRed, kGreen, kBlue, kAlpha };

// SWIZZLE_STR/STQ/STR_DR/STQ_DQ (docs/hardware.md 10: .xyz, .xyw, _dz, _dw).
enum class AtiSwizzle { kStr, kStq, kStrDr, kStqDq };

// argMod bits; Mesa and the spec apply them COMP -> BIAS -> 2X -> NEGATE, D3D's order (6.1).
enum : uint8_t { kAtiComp = 1, kAtiBias = 2, kAtiX2 = 4, kAtiNegate = 8 };

struct AtiArg {
  AtiSourceKind kind = AtiSourceKind::kZero;
  int index = 0;  // REG_n / CON_n
  AtiRep rep = AtiRep::kNone;
  uint8_t mods = 0;
};

enum class AtiCallKind {
  kPassTexCoord,  // PassTexCoordATI(REG_dst, coord, swizzle)
  kSampleMap,     // SampleMapATI(REG_dst, coord, swizzle): samples texture unit dst
  kColorOp,       // ColorFragmentOp{1,2,3}ATI
  kAlphaOp,       // AlphaFragmentOp{1,2,3}ATI
};

struct AtiCall {
  AtiCallKind kind = AtiCallKind::kColorOp;
  int dst = 0;  // REG_dst
  // Routing ops.
  AtiCoordKind coord_kind = AtiCoordKind::kTexCoord;
  int coord_index = 0;
  AtiSwizzle swizzle = AtiSwizzle::kStr;
  // Fragment ops.
  AtiOp op = AtiOp::kMov;
  uint8_t dst_mask = 0;  // colour ops: kMaskR|G|B bits, 0 = NONE (all three)
  int shift = 0;         // dstMod 2X/4X/8X (1..3) or HALF/QUARTER/EIGHTH (-1..-3)
  bool saturate = false;
  std::vector<AtiArg> args;
  int instruction = -1;  // the Program::instructions index it came from (-1: inserted)
};

// How constants outside ATI_fs's [0,1] are set (docs/hardware.md 10: "GL values must be in
// [0,1]"; D3D allows [-1,1]).
enum class AtiConstantEncoding {
  // A constant with a negative component is stored as (c + 1) / 2 and every read adds BIAS|2X,
  // giving 2 ((c + 1) / 2 - 0.5) = c; conformant, costs one float rounding of c + 1. ps.1.4 puts
  // no source modifier on constants (V034), so the argMod bits are free.
  kBiasedX2,
  // The value as is: outside the spec, but Mesa neither clamps nor checks it.
  kRaw,
};

struct AtifsOptions {
  AtiConstantEncoding constants = AtiConstantEncoding::kBiasedX2;
  // Mesa evaluates the colour op of a pair before the alpha op (st_atifs_to_nir.c
  // compile_instruction), so an alpha half reading a channel its colour half writes sees the new
  // value, where the spec (and D3D) read both halves' sources first (6.6). true: such a pair is
  // split so that the alpha half runs first; false: emitted as one pair (to show the difference).
  bool split_pair_hazards = true;
};

struct AtifsProgram {
  std::vector<AtiCall> calls;  // in Begin/EndFragmentShaderATI order
  int passes = 1;
  // Final constant values to set with SetFragmentShaderConstantATI, after D3D's [-1,1] clamp
  // (2.1) and the encoding.
  std::array<glm::vec4, kMaxConstants> constants{};
  std::vector<int> samplers;       // texture units sampled, ascending
  std::vector<std::string> notes;  // adaptations the translation made, one line each
};

struct AtifsTranslation {
  std::optional<AtifsProgram> program;
  std::string unsupported;  // why the Program has no ATI_fs form (empty when program is set)
};

// The constant values a run uses: the plan's merged constants (def, then API value), clamped to
// [-1,1] as ps.1.x hardware does (2.1, 7).
std::array<glm::vec4, kMaxConstants> EffectiveConstants(const ExecutionPlan& plan);

// Expects a ps.1.4 Program the validator accepted.
[[nodiscard]] AtifsTranslation TranslateToAtifs(
    const Program& program, const std::array<glm::vec4, kMaxConstants>& constants,
    const AtifsOptions& options = {});

// The calls as C, one a line ("ColorFragmentOp2ATI(GL_MUL_ATI, GL_REG_0_ATI, GL_NONE, ...)"),
// for docs, failure messages and debugging.
std::string AtifsText(const AtifsProgram& program);
// One call in that spelling, and the GL enums of its operation, argRep and swizzle (one table
// row per instruction: {op, GL enum, name}).
std::string AtifsCallText(const AtiCall& call);
GLenum AtiOpGlEnum(AtiOp op);
GLenum AtiRepGlEnum(AtiRep rep);
GLenum AtiSwizzleGlEnum(AtiSwizzle swizzle);

// How texels reach the sampler (docs/atifs-peer.md "Texels").
enum class AtiTexels {
  // GL_RGBA8, as an application would bind them; the driver converts k to a float (llvmpipe's
  // conversion is sometimes 1 ulp above the correctly rounded k/255 the reference uses).
  kRgba8,
  // Each texel uploaded as the RGBA32F value k/255 (the reference's texel value, correctly
  // rounded), so sampling returns the reference's input bit for bit and only the shader
  // arithmetic is compared. Nearest filtering only means the same thing both ways.
  kExactFloat,
};

class AtifsRenderer {
 public:
  // nullptr and a reason naming what is missing: the extension, or an entry point the loader
  // could not resolve (docs/design.md pitfall 1).
  static std::unique_ptr<AtifsRenderer> Create(const GlContext& ctx, std::string* reason);
  ~AtifsRenderer();
  AtifsRenderer(const AtifsRenderer&) = delete;
  AtifsRenderer& operator=(const AtifsRenderer&) = delete;

  // Draws one point per covered pixel of the plan into an RGBA32F target and returns r0,
  // row-major from input row 0 (the reference's layout). Each point carries that pixel's inputs
  // exactly as the plan gives them (v0, v1 rgb, the TC sets read, defaults included), so nothing
  // is interpolated. program == nullptr draws with fixed-function fragment processing (the
  // primary colour), the no-op a silently unbound ATI_fs would give.
  [[nodiscard]] bool Render(const AtifsProgram* program, const ExecutionPlan& plan,
                            std::vector<glm::vec4>* r0, std::string* reason,
                            AtiTexels texels = AtiTexels::kRgba8);

 private:
  explicit AtifsRenderer(const GlContext& ctx) : m_gl(&ctx.gl()) {}
  const GladGLContext* m_gl;
  GLuint m_fbo = 0;
};

}  // namespace ps1x::gl
