#include "reference/execution_plan.h"

#include <algorithm>

#include "reference/sampling.h"

namespace ps1x {

namespace {

// def, then the API value (D3D8 turns each def into a constant set at bind time, so a later API
// set wins; the last duplicate def wins: docs/hardware.md 2.1 and section 4, def).
std::array<glm::vec4, kMaxConstants> MergedConstants(const Program& program,
                                                     const ShaderInputs& inputs) {
  std::array<glm::vec4, kMaxConstants> values{};
  for (const Instruction& ins : program.instructions)
    if (ins.op == Opcode::kDef && ins.dst && ins.dst->reg.index >= 0 &&
        ins.dst->reg.index < kMaxConstants)
      values[static_cast<size_t>(ins.dst->reg.index)] = {ins.def_values[0], ins.def_values[1],
                                                         ins.def_values[2], ins.def_values[3]};
  for (size_t i = 0; i < kMaxConstants; ++i)
    if (inputs.constant_set[i]) values[i] = inputs.constants[i];
  return values;
}

double GridValue(float real, const Profile& profile) {
  return profile.IsFloat() ? static_cast<double>(real)
                           : static_cast<double>(ref::RealToCount(real, profile));
}

StageInputs ResolveStage(const StageBinding& b, const Profile& profile, int version) {
  StageInputs s;
  s.sampleable = ref::Sampleable(b);
  if (s.sampleable) {
    s.type = b.texture.type;
    s.wrap = b.sampler.wrap == Wrap::kWrap;
    s.linear = b.sampler.filter == Filter::kLinear;
  }
  const BumpEnv& e = b.bumpenv;
  s.bumpenv = {e.m00, e.m01, e.m10, e.m11};
  s.luminance = {e.lscale, e.loffset};
  for (int k = 0; k < 4; ++k) s.bem[static_cast<size_t>(k)] = GridValue(s.bumpenv[k], profile);
  // D3DTTFF_PROJECTED: ps.1.1-1.3 only; ps.1.4 ignores it (docs/hardware.md 5.2).
  s.projected = version < 14 && b.projected >= 2 && b.projected <= 4 ? b.projected : 0;
  return s;
}

}  // namespace

glm::vec4 MissingColor() {
  return glm::vec4(1, 1, 1, 1);
}

float PixelCentre(int i, int n) {
  return (static_cast<float>(i) + 0.5f) / static_cast<float>(n);
}

glm::vec4 ExecutionPlan::Color(int i, size_t pixel) const {
  const auto& plane = inputs->pixels.color[static_cast<size_t>(i)];
  return plane.size() > pixel ? plane[pixel] : MissingColor();
}

glm::vec4 ExecutionPlan::Texcoord(int k, int x, int y) const {
  const auto& plane = inputs->pixels.texcoord[static_cast<size_t>(k)];
  const size_t i = static_cast<size_t>(y) * static_cast<size_t>(width) + static_cast<size_t>(x);
  return plane.size() > i ? plane[i]
                          : glm::vec4(PixelCentre(x, width), PixelCentre(y, height), 0, 1);
}

void ExecutionPlan::TexcoordPlane(int k, std::vector<glm::vec4>* out) const {
  const auto& plane = inputs->pixels.texcoord[static_cast<size_t>(k)];
  std::vector<float> us(static_cast<size_t>(width)), vs(static_cast<size_t>(height));
  for (int x = 0; x < width; ++x) us[static_cast<size_t>(x)] = PixelCentre(x, width);
  for (int y = 0; y < height; ++y) vs[static_cast<size_t>(y)] = PixelCentre(y, height);
  out->resize(pixels);
  for (size_t y = 0, i = 0; y < vs.size(); ++y)
    for (size_t x = 0; x < us.size(); ++x, ++i)
      (*out)[i] = plane.size() > i ? plane[i] : glm::vec4(us[x], vs[y], 0, 1);
}

bool ExecutionPlan::AfterPhase(const Stage& stage) const {
  return !stage.instructions.empty() && static_cast<size_t>(stage.instructions[0]) > phase_boundary;
}

glm::vec3 ExecutionPlan::TexCoordinate(int m, const glm::vec4& tc) const {
  const int count = stages[static_cast<size_t>(m)].projected;
  if (count == 0) return glm::vec3(tc);
  const float d = tc[count - 1];
  glm::vec3 out(0.0f);
  for (int c = 0; c < count - 1; ++c) out[c] = d == 0.0f ? 1.0f : tc[c] / d;
  return out;
}

ExecutionPlan Resolve(const Program& program, const Plan& plan, const Profile& profile,
                      const ShaderInputs& inputs, const ReferenceOptions& requested) {
  ExecutionPlan x;
  x.program = LiveProgram(program, plan);
  x.plan = plan;
  x.profile = &profile;
  x.inputs = &inputs;
  x.version = program.version.Number();
  x.width = std::max(inputs.pixels.width, 0);
  x.height = std::max(inputs.pixels.height, 0);
  x.pixels = static_cast<size_t>(x.width) * static_cast<size_t>(x.height);
  x.requested = requested;
  x.constant_reals = MergedConstants(program, inputs);
  for (size_t i = 0; i < kMaxConstants; ++i)
    for (int c = 0; c < 4; ++c)
      x.constants[i][static_cast<size_t>(c)] = ref::ConstantValue(x.constant_reals[i][c], profile);
  for (int c = 0; c < 4; ++c)
    x.background[static_cast<size_t>(c)] = GridValue(inputs.pixels.background[c], profile);
  const auto& coverage = inputs.pixels.coverage;
  x.covered.assign(x.pixels, 1);
  if (!coverage.empty())
    for (size_t i = 0; i < x.pixels; ++i) x.covered[i] = i < coverage.size() && coverage[i] != 0;
  for (const RegisterUse& use : plan.inputs) {
    const int i = use.reg.index;
    if (use.reg.file == RegFile::kColor && i >= 0 && i < kMaxColors)
      x.reads_color[static_cast<size_t>(i)] = true;
    if (use.reg.file == RegFile::kTexture && i >= 0 && i < kMaxTextureStages)
      x.reads_texcoord[static_cast<size_t>(i)] = true;
  }
  for (size_t m = 0; m < kMaxTextureStages; ++m)
    x.stages[m] = ResolveStage(inputs.stages[m], profile, x.version);
  x.phase_boundary = PhaseBoundary(program);
  x.has_phase = x.phase_boundary < program.instructions.size();
  for (const Stage& st : plan.stages) {
    if (!st.live) continue;
    for (int i : st.instructions) {
      const Opcode op = program.instructions[static_cast<size_t>(i)].op;
      x.has_kill = x.has_kill || IsKillOp(op);
      x.has_depth = x.has_depth || IsDepthOp(op);
    }
  }
  return x;
}

}  // namespace ps1x
