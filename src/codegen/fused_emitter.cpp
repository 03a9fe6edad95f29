#include "codegen/fused_emitter.h"

#include <fmt/format.h>

#include <algorithm>

#include "codegen/glsl_writer.h"
#include "codegen/instruction_emitter.h"
#include "codegen/names.h"
#include "gl/glsl_library.h"

namespace ps1x::codegen {

namespace {

void AddUnique(std::vector<Register>* list, const Register& reg) {
  if (std::find(list->begin(), list->end(), reg) == list->end()) list->push_back(reg);
}

}  // namespace

bool EmitFusedArithmetic(const Program& program, const Plan& plan, const Profile& profile,
                         FusedShader* out, std::string* why) {
  const int version = program.version.Number();
  const bool quantized = !profile.IsFloat();
  const char* type = quantized ? "ivec4" : "vec4";
  FusedShader fs;
  std::vector<Register> temps;  // registers some stage writes: locals, starting at 0
  for (const Stage& stage : plan.stages) {
    if (!stage.live) continue;
    if (stage.texture) {
      *why = fmt::format("stage {} is a texture stage; texture stages are not emitted yet",
                         stage.index);
      return false;
    }
    for (int i : stage.instructions) {
      const Instruction& ins = program.instructions[static_cast<size_t>(i)];
      if (!IsArithmeticOpcode(ins.op) || !ins.dst) {
        *why = fmt::format("{}: not an arithmetic instruction", ins.text);
        return false;
      }
      AddUnique(&temps, ins.dst->reg);
      if (ins.op == Opcode::kBem && std::find(fs.bump_stages.begin(), fs.bump_stages.end(),
                                              ins.dst->reg.index) == fs.bump_stages.end())
        fs.bump_stages.push_back(ins.dst->reg.index);
    }
  }
  AddUnique(&temps, Register{RegFile::kTemp, 0});
  // Every other register read is an input: a constant uniform or a register texture.
  for (const Stage& stage : plan.stages) {
    if (!stage.live) continue;
    for (int i : stage.instructions) {
      for (const Source& src : program.instructions[static_cast<size_t>(i)].srcs) {
        if (std::find(temps.begin(), temps.end(), src.reg) != temps.end()) continue;
        AddUnique(src.reg.file == RegFile::kConst ? &fs.constants : &fs.textures, src.reg);
      }
    }
  }

  GlslWriter w;
  w.Comment(fmt::format("ps1x fused program of {}", program.file));
  for (const Register& r : fs.textures) w.Line("uniform sampler2D {};", SamplerName(r));
  for (const Register& r : fs.constants) w.Line("uniform vec4 {};", UniformName(r));
  for (int b : fs.bump_stages) w.Line("uniform vec4 {};", BumpUniformName(b));
  w.Blank();
  w.Open("void main()");
  for (const Register& r : fs.textures)
    w.Line("{} {} = {}({});", type, RegisterName(r), quantized ? "ps_fetch_counts" : "ps_fetch",
           SamplerName(r));
  for (const Register& r : fs.constants)
    w.Line("{} {} = {}({});", type, RegisterName(r), type, UniformName(r));
  for (int b : fs.bump_stages)
    w.Line("{} {}_value = {}({});", type, BumpUniformName(b), type, BumpUniformName(b));
  for (const Register& r : temps) w.Line("{} {} = {}(0);", type, RegisterName(r), type);
  w.Line("ivec4 any_sat = ivec4(0);");
  w.Line("ivec4 any_clip = ivec4(0);");
  for (const Stage& stage : plan.stages) {
    if (!stage.live) continue;
    w.Comment(fmt::format("stage {}", stage.index));
    w.Open("");
    // Both halves of a pair read the registers before either writes (ps1x-reference.md 6.6):
    // the halves write `<reg>_out`, copied back after the stage.
    std::vector<Register> written;
    for (int i : stage.instructions)
      AddUnique(&written, program.instructions[static_cast<size_t>(i)].dst->reg);
    for (const Register& r : written)
      w.Line("vec4 {}_out = vec4({});", RegisterName(r), RegisterName(r));
    w.Line("ivec4 flags = ivec4(0);");
    for (int i : stage.instructions)
      EmitArithmeticInstruction(&w, program.instructions[static_cast<size_t>(i)], version, profile);
    for (const Register& r : written)
      w.Line("{} = {}({}_out);", RegisterName(r), type, RegisterName(r));
    // Per channel, did any stage saturate or clip it (0/1 each; a pair's halves write
    // disjoint channels, so flags is at most 3).
    w.Line("any_sat += (flags - 2 * (flags / 2)) * (ivec4(1) - any_sat);");
    w.Line("any_clip += (flags / 2) * (ivec4(1) - any_clip);");
    w.Close();
  }
  w.Line("gl_FragData[0] = vec4(r0);");
  w.Line("gl_FragData[1] = vec4(any_sat + 2 * any_clip);");
  w.Close();

  fs.fragment = gl::FragmentPrelude(profile) + w.text();
  *out = std::move(fs);
  return true;
}

}  // namespace ps1x::codegen
