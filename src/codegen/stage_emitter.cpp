#include "codegen/stage_emitter.h"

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

void DeclareInputs(GlslWriter* w, const StageInterface& io) {
  for (const Register& r : io.textures) w->Line("uniform sampler2D {};", SamplerName(r));
  for (const Register& r : io.constants) w->Line("uniform vec4 {};", UniformName(r));
  for (int b : io.bump_stages) w->Line("uniform vec4 {};", BumpUniformName(b));
  for (int k : io.texcoords) w->Line("uniform sampler2D {};", TexcoordSampler(k));
  for (int m : io.images) {
    w->Line("uniform sampler2D {};", ImageSampler(m));
    for (const char* what : {"size", "mode", "signed"})
      w->Line("uniform vec4 {};", ImageUniform(m, what));
  }
  for (int m : io.bumpenv) w->Line("uniform vec4 {};", BumpEnvUniform(m));
  for (int m : io.luminance) w->Line("uniform vec4 {};", LuminanceUniform(m));
  if (io.state_output >= 0) w->Line("uniform sampler2D {};", kStateSampler);
}

void ReadInputs(GlslWriter* w, const StageInterface& io, const Profile& profile) {
  const bool quantized = !profile.IsFloat();
  const char* type = quantized ? "ivec4" : "vec4";
  for (const Register& r : io.textures)
    w->Line("{} {} = {}({});", type, RegisterName(r), quantized ? "ps_fetch_counts" : "ps_fetch",
            SamplerName(r));
  for (const Register& r : io.constants)
    w->Line("{} {} = {}({});", type, RegisterName(r), type, UniformName(r));
  for (int b : io.bump_stages)
    w->Line("{} {}_value = {}({});", type, BumpUniformName(b), type, BumpUniformName(b));
  for (int k : io.texcoords)
    w->Line("vec4 {} = ps_fetch({});", TexcoordName(k), TexcoordSampler(k));
  if (io.state_output >= 0) w->Line("vec4 state = ps_fetch({});", kStateSampler);
}

bool EmitStage(const Program& program, const Stage& stage, const Profile& profile, StageShader* out,
               std::string* why, const SamplerKeys* keys, bool statistics) {
  const int version = program.version.Number();
  StageInterface io;
  InstructionIo reads;
  std::vector<uint8_t> written;  // channels written, per entry of io.outputs
  for (int i : stage.instructions) {
    const Instruction& in = program.instructions[static_cast<size_t>(i)];
    if (!(IsArithmeticOpcode(in.op) || IsTextureOpcode(in.op)) || !in.dst) {
      *why = fmt::format("{}: not an instruction a stage can run", in.text);
      return false;
    }
    CollectInstructionIo(program, i, &reads);
    if (!WritesRegister(in)) continue;
    const auto pos = static_cast<size_t>(
        std::find(io.outputs.begin(), io.outputs.end(), in.dst->reg) - io.outputs.begin());
    if (pos == io.outputs.size()) {
      io.outputs.push_back(in.dst->reg);
      written.push_back(0);
    }
    written[pos] |= WrittenMask(in, version);
  }
  io.textures = reads.registers;
  io.constants = reads.constants;
  io.bump_stages = reads.bem;
  io.texcoords = reads.texcoords;
  io.images = reads.images;
  io.bumpenv = reads.bumpenv;
  io.luminance = reads.luminance;
  // A register whose channels are not all written keeps the rest: read its old value.
  for (size_t i = 0; i < io.outputs.size(); ++i)
    if (written[i] != kMaskAll) AddUnique(&io.textures, io.outputs[i]);
  int next = static_cast<int>(io.outputs.size());
  if (statistics) io.flags_output = next++;
  if (reads.state) io.state_output = next;

  const bool quantized = !profile.IsFloat();
  GlslWriter w;
  // No stage number or file name here: the text is the program cache's key (docs/design.md
  // decision 5), and identical stages must share one program.
  w.Comment("ps1x stage");
  DeclareInputs(&w, io);
  w.Blank();
  w.Open("void main()");
  w.Comment("Every source is read before either half of a pair writes (docs/hardware.md 6.6).");
  ReadInputs(&w, io, profile);
  for (size_t i = 0; i < io.outputs.size(); ++i) {
    const Register& r = io.outputs[i];
    const bool keeps = written[i] != kMaskAll;
    w.Line("vec4 {}_out = {};", RegisterName(r),
           keeps ? (quantized ? fmt::format("vec4({})", RegisterName(r)) : RegisterName(r))
                 : std::string("vec4(0.0)"));
  }
  w.Line("ivec4 flags = ivec4(0);");
  for (int i : stage.instructions) {
    const Instruction& in = program.instructions[static_cast<size_t>(i)];
    if (IsArithmeticOpcode(in.op))
      EmitArithmeticInstruction(&w, in, version, profile);
    else
      EmitTextureInstruction(&w, program, i, profile, keys);
  }
  for (size_t i = 0; i < io.outputs.size(); ++i)
    w.Line("gl_FragData[{}] = {}_out;", i, RegisterName(io.outputs[i]));
  if (io.flags_output >= 0) w.Line("gl_FragData[{}] = vec4(flags);", io.flags_output);
  if (io.state_output >= 0) w.Line("gl_FragData[{}] = state;", io.state_output);
  w.Close();
  out->fragment = gl::FragmentPrelude(profile) + w.text();
  out->io = std::move(io);
  return true;
}

}  // namespace ps1x::codegen
