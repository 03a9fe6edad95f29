#include "codegen/fused_emitter.h"

#include <fmt/format.h>

#include <algorithm>

#include "codegen/glsl_writer.h"
#include "codegen/instruction_emitter.h"
#include "codegen/names.h"
#include "codegen/texture_emitter.h"
#include "gl/glsl_library.h"

namespace ps1x::codegen {

namespace {

template <typename T>
void AddUnique(std::vector<T>* list, const T& value) {
  if (std::find(list->begin(), list->end(), value) == list->end()) list->push_back(value);
}

}  // namespace

bool EmitFused(const Program& program, const Plan& plan, const Profile& profile, FusedShader* out,
               std::string* why, const SamplerKeys* keys, bool statistics) {
  const int version = program.version.Number();
  const bool quantized = !profile.IsFloat();
  const char* type = quantized ? "ivec4" : "vec4";
  FusedShader fs;
  std::vector<Register> temps;  // registers some live stage writes: locals, starting at 0
  InstructionIo reads;
  bool kills = false, depth = false;
  for (const Stage& stage : plan.stages) {
    if (!stage.live) continue;
    for (int i : stage.instructions) {
      const Instruction& ins = program.instructions[static_cast<size_t>(i)];
      if (!(IsArithmeticOpcode(ins.op) || IsTextureOpcode(ins.op)) || !ins.dst) {
        *why = fmt::format("{}: not an instruction a stage can run", ins.text);
        return false;
      }
      CollectInstructionIo(program, i, &reads);
      if (WritesRegister(ins)) AddUnique(&temps, ins.dst->reg);
      kills = kills || ins.op == Opcode::kTexkill;
      depth = depth || ins.op == Opcode::kTexdepth || ins.op == Opcode::kTexm3x2depth;
    }
  }
  AddUnique(&temps, Register{RegFile::kTemp, 0});
  // Every other register read is an input: v# from its texture; an r#/t# no live stage writes
  // reads as 0 (a local), as the multipass engine's zero texture does.
  std::vector<Register> zeros;
  for (const Register& r : reads.registers) {
    if (std::find(temps.begin(), temps.end(), r) != temps.end()) continue;
    AddUnique(r.file == RegFile::kColor ? &fs.io.textures : &zeros, r);
  }
  fs.io.constants = reads.constants;
  fs.io.bump_stages = reads.bem;
  fs.io.texcoords = reads.texcoords;
  fs.io.images = reads.images;
  fs.io.bumpenv = reads.bumpenv;
  fs.io.luminance = reads.luminance;

  GlslWriter w;
  w.Comment("ps1x fused program");
  DeclareInputs(&w, fs.io);
  if (!quantized) w.Line("uniform vec4 {};", kFusedOneUniform);
  w.Blank();
  w.Open("void main()");
  ReadInputs(&w, fs.io, profile);
  for (const Register& r : temps) w.Line("{} {} = {}(0);", type, RegisterName(r), type);
  for (const Register& r : zeros) w.Line("{} {} = {}(0);", type, RegisterName(r), type);
  w.Line("vec4 state = vec4(0.0);");
  if (statistics) {
    fs.counts_output = fs.outputs++;
    w.Line("ivec4 sat_count = ivec4(0);");
    w.Line("ivec4 clip_count = ivec4(0);");
  }
  // Depth is reported with statistics only, but a program whose depth is its only use of an
  // input must still read it: the engine binds every input of io (docs/design.md decision 4).
  if (kills || depth) fs.state_output = fs.outputs++;
  const size_t boundary = PhaseBoundary(program);
  bool alpha_lost = false;
  auto lose_alpha = [&]() {
    // docs/hardware.md 2.5: every r#.a is 0 after `phase` (docs/arithmetic.md).
    w.Comment("phase: the alpha of every r# is lost");
    for (const Register& r : temps)
      if (r.file == RegFile::kTemp)
        w.Line("{}.a = {}(0);", RegisterName(r), quantized ? "int" : "float");
    alpha_lost = true;
  };
  for (const Stage& stage : plan.stages) {
    if (!stage.live) continue;
    if (!alpha_lost && !stage.instructions.empty() &&
        static_cast<size_t>(stage.instructions[0]) > boundary)
      lose_alpha();
    w.Comment(fmt::format("stage {}", stage.index));
    w.Open("");
    // Both halves of a pair read the registers before either writes (docs/hardware.md 6.6):
    // the halves write `<reg>_out`, copied back after the stage.
    std::vector<Register> written;
    for (int i : stage.instructions) {
      const Instruction& ins = program.instructions[static_cast<size_t>(i)];
      if (WritesRegister(ins)) AddUnique(&written, ins.dst->reg);
    }
    for (const Register& r : written)
      w.Line("vec4 {}_out = vec4({});", RegisterName(r), RegisterName(r));
    w.Line("ivec4 flags = ivec4(0);");
    for (int i : stage.instructions) {
      const Instruction& ins = program.instructions[static_cast<size_t>(i)];
      if (IsArithmeticOpcode(ins.op))
        EmitArithmeticInstruction(&w, ins, version, profile);
      else
        EmitTextureInstruction(&w, program, i, profile, keys);
    }
    for (const Register& r : written) {
      w.Line("{} = {}({}_out);", RegisterName(r), type, RegisterName(r));
      // Under `float` a register is rounded to float at every stage, as multipass stores it:
      // the product with a uniform 1.0 (exact, -0.0 kept) keeps the compiler from contracting
      // or reassociating arithmetic across stages (docs/design.md pitfall 3).
      if (!quantized) w.Line("{} = {} * {};", RegisterName(r), RegisterName(r), kFusedOneUniform);
    }
    // flags is 1 saturated + 2 clipped per written channel (a pair's halves write disjoint
    // channels), so each stage adds at most 1 to each count.
    if (statistics) {
      w.Line("sat_count += flags - 2 * (flags / 2);");
      w.Line("clip_count += flags / 2;");
    }
    w.Close();
  }
  if (!alpha_lost && boundary < program.instructions.size()) lose_alpha();
  w.Line("gl_FragData[{}] = vec4(r0);", kFusedR0);
  if (statistics) w.Line("gl_FragData[{}] = vec4(sat_count + 256 * clip_count);", fs.counts_output);
  if (fs.state_output >= 0) w.Line("gl_FragData[{}] = state;", fs.state_output);
  w.Close();
  fs.fragment = gl::FragmentPrelude(profile) + w.text();
  *out = std::move(fs);
  return true;
}

}  // namespace ps1x::codegen
