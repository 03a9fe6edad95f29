#include "codegen/stage_emitter.h"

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

bool EmitArithmeticStage(const Program& program, const Stage& stage, const Profile& profile,
                         StageShader* out, std::string* why) {
  if (stage.texture) {
    *why =
        fmt::format("stage {} is a texture stage; texture stages are not emitted yet", stage.index);
    return false;
  }
  const int version = program.version.Number();
  std::vector<const Instruction*> ins;
  for (int i : stage.instructions) {
    const Instruction& in = program.instructions[static_cast<size_t>(i)];
    if (!IsArithmeticOpcode(in.op) || !in.dst) {
      *why = fmt::format("{}: not an arithmetic instruction", in.text);
      return false;
    }
    ins.push_back(&in);
  }
  StageInterface io;
  std::vector<uint8_t> written;  // channels written, per entry of io.outputs
  for (const Instruction* in : ins) {
    for (size_t s = 0; s < std::min<size_t>(in->srcs.size(), 3); ++s) {
      const Register& r = in->srcs[s].reg;
      if (r.file == RegFile::kConst)
        AddUnique(&io.constants, r);
      else
        AddUnique(&io.textures, r);
    }
    if (in->op == Opcode::kBem && std::find(io.bump_stages.begin(), io.bump_stages.end(),
                                            in->dst->reg.index) == io.bump_stages.end())
      io.bump_stages.push_back(in->dst->reg.index);
    const auto pos = static_cast<size_t>(
        std::find(io.outputs.begin(), io.outputs.end(), in->dst->reg) - io.outputs.begin());
    if (pos == io.outputs.size()) {
      io.outputs.push_back(in->dst->reg);
      written.push_back(0);
    }
    written[pos] |= in->dst->mask;
  }
  // A register whose channels are not all written keeps the rest: read its old value.
  for (size_t i = 0; i < io.outputs.size(); ++i)
    if (written[i] != kMaskAll) AddUnique(&io.textures, io.outputs[i]);
  io.flags_output = static_cast<int>(io.outputs.size());

  const bool quantized = !profile.IsFloat();
  GlslWriter w;
  w.Comment(fmt::format("ps1x stage {} of {}", stage.index, program.file));
  for (const Register& r : io.textures) w.Line("uniform sampler2D {};", SamplerName(r));
  for (const Register& r : io.constants) w.Line("uniform vec4 {};", UniformName(r));
  for (int b : io.bump_stages) w.Line("uniform vec4 {};", BumpUniformName(b));
  w.Blank();
  w.Open("void main()");
  w.Comment("Every source is read before either half of a pair writes (ps1x-reference.md 6.6).");
  for (const Register& r : io.textures)
    w.Line("{} {} = {}({});", quantized ? "ivec4" : "vec4", RegisterName(r),
           quantized ? "ps_fetch_counts" : "ps_fetch", SamplerName(r));
  for (const Register& r : io.constants)
    w.Line("{} {} = {}({});", quantized ? "ivec4" : "vec4", RegisterName(r),
           quantized ? "ivec4" : "vec4", UniformName(r));
  for (int b : io.bump_stages)
    w.Line("{} {}_value = {}({});", quantized ? "ivec4" : "vec4", BumpUniformName(b),
           quantized ? "ivec4" : "vec4", BumpUniformName(b));
  for (size_t i = 0; i < io.outputs.size(); ++i) {
    const Register& r = io.outputs[i];
    const bool keeps = written[i] != kMaskAll;
    w.Line("vec4 {}_out = {};", RegisterName(r),
           keeps ? (quantized ? fmt::format("vec4({})", RegisterName(r)) : RegisterName(r))
                 : std::string("vec4(0.0)"));
  }
  w.Line("ivec4 flags = ivec4(0);");
  for (const Instruction* in : ins) EmitArithmeticInstruction(&w, *in, version, profile);
  for (size_t i = 0; i < io.outputs.size(); ++i)
    w.Line("gl_FragData[{}] = {}_out;", i, RegisterName(io.outputs[i]));
  w.Line("gl_FragData[{}] = vec4(flags);", io.flags_output);
  w.Close();

  out->fragment = gl::FragmentPrelude(profile) + w.text();
  out->io = std::move(io);
  return true;
}

}  // namespace ps1x::codegen
