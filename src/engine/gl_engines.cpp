#include "engine/gl_engines.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cinttypes>
#include <cstdio>
#include <cstring>
#include <map>
#include <vector>

#include "codegen/fused_emitter.h"
#include "codegen/names.h"
#include "codegen/stage_emitter.h"
#include "codegen/texture_emitter.h"
#include "gl/context.h"
#include "gl/glsl_library.h"
#include "gl/pass.h"
#include "gl/program_cache.h"
#include "gl/texel_image.h"
#include "gl/texture.h"
#include "reference/fixed_point.h"

namespace ps1x::engine {

namespace {

using codegen::StageInterface;

int Key(const Register& r) {
  return static_cast<int>(r.file) * 16 + r.index;
}

// The execution plan's values in the types GL takes (float uniforms); nothing is derived here
// (reference/execution_plan.h states every input rule).
struct CpuInputs {
  const ExecutionPlan& plan;
  int width = 0, height = 0;
  std::array<glm::vec4, kMaxConstants> constants{};  // counts (reals under `float`)
  std::array<glm::vec4, kMaxTextureStages> bem{};    // bem matrices: counts, not clamped
  glm::vec4 background{};                            // r0 of uncovered / killed pixels
  const std::vector<uint8_t>& covered;               // 1 per covered pixel
};

glm::vec4 ToVec4(const ref::Vec4d& v) {
  return glm::vec4(static_cast<float>(v[0]), static_cast<float>(v[1]), static_cast<float>(v[2]),
                   static_cast<float>(v[3]));
}

CpuInputs ConvertInputs(const ExecutionPlan& x) {
  CpuInputs out{x, x.width, x.height, {}, {}, ToVec4(x.background), x.covered};
  for (size_t i = 0; i < kMaxConstants; ++i) out.constants[i] = ToVec4(x.constants[i]);
  for (size_t s = 0; s < kMaxTextureStages; ++s) out.bem[s] = ToVec4(x.stages[s].bem);
  return out;
}

// Adds the wall time of its scope to *ms.
class Stopwatch {
 public:
  explicit Stopwatch(double* ms) : m_ms(ms), m_start(std::chrono::steady_clock::now()) {}
  ~Stopwatch() {
    *m_ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - m_start)
                 .count();
  }
  Stopwatch(const Stopwatch&) = delete;
  Stopwatch& operator=(const Stopwatch&) = delete;

 private:
  double* m_ms;
  std::chrono::steady_clock::time_point m_start;
};

// Rows per band of a converted upload: a 4096-wide band is 4 MB, not a frame-sized buffer.
constexpr int kBandPixels = 1 << 18;

// v# as counts, uploaded band by band; a missing colour is the plan's (MissingColor).
// `inputs_ms` gets the conversion, `upload_ms` the uploads.
void UploadColorPlane(const ExecutionPlan& x, int index, gl::FloatTexture* t,
                      std::vector<glm::vec4>* band, GlTimes* times) {
  const PixelInputs& px = x.inputs->pixels;
  const size_t w = static_cast<size_t>(px.width);
  const auto& plane = px.color[static_cast<size_t>(index)];
  const ref::ColorTable value(*x.profile);
  const glm::vec4 missing_real = MissingColor();
  glm::vec4 missing;
  value.Convert(&missing_real.x, 4, &missing.x);
  const int rows = std::max(1, kBandPixels / px.width);
  for (int y = 0; y < px.height; y += rows) {
    const int count = std::min(rows, px.height - y);
    const size_t first = static_cast<size_t>(y) * w, size = static_cast<size_t>(count) * w;
    {
      Stopwatch sw(&times->inputs_ms);
      band->resize(size);
      const size_t given = plane.size() > first ? std::min(plane.size() - first, size) : 0;
      if (given > 0) value.Convert(&plane[first].x, 4 * given, &(*band)[0].x);
      std::fill(band->begin() + static_cast<std::ptrdiff_t>(given), band->end(), missing);
    }
    Stopwatch sw(&times->upload_ms);
    t->UploadRows(y, count, band->data());
  }
}

struct Image {
  std::unique_ptr<gl::FloatTexture> texture;
  glm::vec4 size{1}, mode{0}, is_signed{0};
};

}  // namespace

struct GlEngines::State {
  std::unique_ptr<gl::GlContext> context;
  std::unique_ptr<gl::ProgramCache> cache;
  std::unique_ptr<gl::PassRunner> runner;
  std::vector<std::unique_ptr<gl::FloatTexture>> pool;  // free register-sized textures
  // The default TC plane (u, v, 0, 1) per frame size: only ever read, so made once.
  std::map<std::pair<int, int>, std::unique_ptr<gl::FloatTexture>> default_texcoords;
  // Frame-sized buffers reused by every run (uploads, flags and state read back): a fresh 4 MB
  // vector per read costs its page faults, more than the copy.
  std::vector<glm::vec4> plane, flags, state;

  std::unique_ptr<gl::FloatTexture> Take(int w, int h, std::string* reason) {
    for (size_t i = 0; i < pool.size(); ++i) {
      if (pool[i]->width() == w && pool[i]->height() == h) {
        auto t = std::move(pool[i]);
        pool.erase(pool.begin() + static_cast<std::ptrdiff_t>(i));
        return t;
      }
    }
    return gl::FloatTexture::Create(*context, w, h, reason);
  }
  void Give(std::unique_ptr<gl::FloatTexture> t) {
    if (t && pool.size() < 64) pool.push_back(std::move(t));
  }
};

namespace {

// Everything one run binds: the register textures (current values), TC planes, images, state.
class RunTextures {
 public:
  RunTextures(GlEngines::State* s, const RunRequest& r, const CpuInputs& in, GlTimes* times)
      : m_s(s), m_r(r), m_in(in), m_times(times), m_w(in.width), m_h(in.height) {}
  ~RunTextures() {
    for (auto& [key, t] : m_registers) m_s->Give(std::move(t));
    for (auto& [key, t] : m_texcoords) m_s->Give(std::move(t));
    m_s->Give(std::move(m_state));
  }

  // The current texture of a register: v# uploaded, r#/t# zero until a stage writes them.
  gl::FloatTexture* Register(const ps1x::Register& reg, std::string* reason) {
    auto& t = m_registers[Key(reg)];
    if (!t) {
      t = m_s->Take(m_w, m_h, reason);
      if (!t) return nullptr;
      if (reg.file == RegFile::kColor) {
        UploadColorPlane(m_in.plan, reg.index, t.get(), &m_s->plane, m_times);
      } else if (!Clear(t.get(), reason)) {
        return nullptr;
      }
    }
    return t.get();
  }
  bool HasRegister(const ps1x::Register& reg) const { return m_registers.count(Key(reg)) > 0; }
  // A register no later stage reads: its texture goes back to the pool for the next outputs.
  void Release(const ps1x::Register& reg) {
    auto it = m_registers.find(Key(reg));
    if (it == m_registers.end()) return;
    m_s->Give(std::move(it->second));
    m_registers.erase(it);
  }
  void Replace(const ps1x::Register& reg, std::unique_ptr<gl::FloatTexture> t) {
    auto& slot = m_registers[Key(reg)];
    m_s->Give(std::move(slot));
    slot = std::move(t);
  }
  std::vector<ps1x::Register> Temps() const {
    std::vector<ps1x::Register> out;
    for (const auto& [key, t] : m_registers)
      if (key / 16 == static_cast<int>(RegFile::kTemp)) out.push_back({RegFile::kTemp, key % 16});
    return out;
  }

  gl::FloatTexture* Texcoord(int k, std::string* reason) {
    const auto& planes = m_r.inputs->pixels.texcoord;
    const auto& given = planes[static_cast<size_t>(k)];
    const size_t n = static_cast<size_t>(m_w) * static_cast<size_t>(m_h);
    // A set given in full and equal to one already uploaded shares its texture (callers often
    // fill every set with the same plane).
    if (given.size() == n)
      for (const auto& [j, t] : m_texcoords)
        if (planes[static_cast<size_t>(j)].size() == n &&
            std::memcmp(planes[static_cast<size_t>(j)].data(), given.data(),
                        n * sizeof(glm::vec4)) == 0)
          return t.get();
    auto& t = given.empty() ? m_s->default_texcoords[{m_w, m_h}] : m_texcoords[k];
    if (!t) {
      t = given.empty() ? gl::FloatTexture::Create(*m_s->context, m_w, m_h, reason)
                        : m_s->Take(m_w, m_h, reason);
      if (!t) return nullptr;
      if (given.size() == n) {
        Stopwatch sw(&m_times->upload_ms);
        t->Upload(given);
        return t.get();
      }
      {
        Stopwatch sw(&m_times->inputs_ms);
        m_in.plan.TexcoordPlane(k, &m_s->plane);
      }
      Stopwatch sw(&m_times->upload_ms);
      t->Upload(m_s->plane);
    }
    return t.get();
  }

  const Image* StageImage(int m, std::string* reason) {
    Image& im = m_images[m];
    if (!im.texture) {
      const StageBinding& b = m_r.inputs->stages[static_cast<size_t>(m)];
      const StageInputs& st = m_in.plan.stages[static_cast<size_t>(m)];
      int w = 1, h = 1;
      std::vector<glm::vec4> texels = gl::TexelStack(b.texture, st.sampleable, &w, &h, &im.size);
      Stopwatch sw(&m_times->upload_ms);
      im.texture = gl::FloatTexture::Create(*m_s->context, w, h, reason);
      if (!im.texture) return nullptr;
      im.texture->Upload(texels);
      if (st.sampleable) {
        im.mode = glm::vec4(st.wrap ? 1 : 0, st.linear ? 1 : 0, codegen::SamplerType(st.type), 0);
        const std::array<bool, 4> sg = gl::SignedChannels(b.texture.format);
        im.is_signed = glm::vec4(sg[0], sg[1], sg[2], sg[3]);
      }
      // Otherwise: 1x1 opaque black, unsigned, nearest (docs/hardware.md 2.4).
    }
    return &im;
  }

  gl::FloatTexture* State(std::string* reason) {
    if (!m_state) {
      m_state = m_s->Take(m_w, m_h, reason);
      if (m_state && !Clear(m_state.get(), reason)) m_state.reset();
    }
    return m_state.get();
  }
  bool HasState() const { return m_state != nullptr; }
  void ReplaceState(std::unique_ptr<gl::FloatTexture> t) {
    m_s->Give(std::move(m_state));
    m_state = std::move(t);
  }

  // Binds every input of `io` into `pass`. false and a reason when a texture cannot be made.
  bool Bind(const StageInterface& io, gl::Pass* pass, std::string* reason) {
    for (const ps1x::Register& reg : io.textures) {
      gl::FloatTexture* t = Register(reg, reason);
      if (!t) return false;
      pass->inputs.push_back({codegen::SamplerName(reg), t});
    }
    for (const ps1x::Register& reg : io.constants)
      pass->uniforms.push_back({codegen::UniformName(reg),
                                m_in.constants[static_cast<size_t>(std::clamp(reg.index, 0, 7))]});
    for (int b : io.bump_stages)
      pass->uniforms.push_back(
          {codegen::BumpUniformName(b), m_in.bem[static_cast<size_t>(std::clamp(b, 0, 5))]});
    for (int k : io.texcoords) {
      gl::FloatTexture* t = Texcoord(k, reason);
      if (!t) return false;
      pass->inputs.push_back({codegen::TexcoordSampler(k), t});
    }
    for (int m : io.images) {
      const Image* im = StageImage(m, reason);
      if (!im) return false;
      pass->inputs.push_back({codegen::ImageSampler(m), im->texture.get(), false});
      pass->uniforms.push_back({codegen::ImageUniform(m, "size"), im->size});
      pass->uniforms.push_back({codegen::ImageUniform(m, "mode"), im->mode});
      pass->uniforms.push_back({codegen::ImageUniform(m, "signed"), im->is_signed});
    }
    for (int m : io.bumpenv)
      pass->uniforms.push_back(
          {codegen::BumpEnvUniform(m), m_in.plan.stages[static_cast<size_t>(m)].bumpenv});
    for (int m : io.luminance)
      pass->uniforms.push_back(
          {codegen::LuminanceUniform(m),
           glm::vec4(m_in.plan.stages[static_cast<size_t>(m)].luminance, 0, 0)});
    if (io.state_output >= 0) {
      gl::FloatTexture* t = State(reason);
      if (!t) return false;
      pass->inputs.push_back({codegen::kStateSampler, t});
    }
    return true;
  }

 private:
  bool Clear(gl::FloatTexture* t, std::string* reason) {
    Stopwatch sw(&m_times->upload_ms);
    return m_s->runner->Clear(t, glm::vec4(0), reason);
  }

  GlEngines::State* m_s;
  const RunRequest& m_r;
  const CpuInputs& m_in;
  GlTimes* m_times;
  int m_w, m_h;
  std::map<int, std::unique_ptr<gl::FloatTexture>> m_registers;
  std::map<int, std::unique_ptr<gl::FloatTexture>> m_texcoords;
  std::map<int, Image> m_images;
  std::unique_ptr<gl::FloatTexture> m_state;
};

// The fused statistics output: per pixel and channel, saturated + 256 clipped (stage counts,
// each below 256: codegen/fused_emitter.h). Summed over the covered pixels into `counts`.
// Written without branches so that the compiler vectorizes it.
void AddPackedCounts(const std::vector<glm::vec4>& plane, const std::vector<uint8_t>& covered,
                     ChannelCounts* counts) {
  if (plane.empty()) return;
  const float* f = &plane[0][0];
  const size_t n = std::min(plane.size(), covered.size());
  for (size_t block = 0; block < n; block += 1u << 20) {  // int32 sums cannot overflow
    std::array<int32_t, 4> s{}, k{};
    const size_t end = std::min(n, block + (1u << 20));
    for (size_t i = block; i < end; ++i) {
      const int32_t keep = covered[i] != 0;
      for (size_t c = 0; c < 4; ++c) {
        const auto v = keep * static_cast<int32_t>(f[4 * i + c]);
        s[c] += v & 255;
        k[c] += v >> 8;
      }
    }
    for (size_t c = 0; c < 4; ++c) {
      counts->saturated[c] += s[c];
      counts->clipped[c] += k[c];
    }
  }
}

void AddFlags(const std::vector<glm::vec4>& flags, const std::vector<uint8_t>& covered,
              ChannelCounts* counts) {
  if (flags.empty()) return;
  const float* f = &flags[0][0];
  const size_t n = std::min(flags.size(), covered.size());
  for (size_t block = 0; block < n; block += 1u << 20) {  // int32 sums cannot overflow
    std::array<int32_t, 4> s{}, k{};
    const size_t end = std::min(n, block + (1u << 20));
    for (size_t i = block; i < end; ++i) {
      const int32_t keep = covered[i] != 0;
      for (size_t c = 0; c < 4; ++c) {
        const auto v = static_cast<int32_t>(f[4 * i + c]);
        s[c] += keep & v;
        k[c] += keep & (v >> 1);
      }
    }
    for (size_t c = 0; c < 4; ++c) {
      counts->saturated[c] += s[c];
      counts->clipped[c] += k[c];
    }
  }
}

// killed and depth from the final state; res->r0 holds the final r0 as read back and gets
// the background where uncovered or killed.
void Finish(const CpuInputs& in, const std::vector<glm::vec4>* state, bool has_kill, bool has_depth,
            RunResult* res) {
  const size_t n = in.covered.size();
  res->r0.reg = Register{RegFile::kTemp, 0};
  res->r0.mask = kMaskAll;
  res->r0.width = in.width;
  res->r0.height = in.height;
  std::vector<glm::vec4>& r0 = res->r0.values;
  if (has_kill) res->killed.assign(n, 0);
  if (has_depth) res->depth.assign(n, 0.0f);
  for (size_t i = 0; i < n; ++i) {
    if (!in.covered[i]) {
      r0[i] = in.background;
      continue;
    }
    const bool killed = state && (*state)[i].x > 0.5f;
    if (has_kill && killed) res->killed[i] = 1;
    if (has_depth && state && (*state)[i].z > 0.5f) res->depth[i] = (*state)[i].y;
    if (killed) r0[i] = in.background;
  }
}

// What the fused and multipass sequences share in one run.
struct RunContext {
  GlEngines::State& s;
  const RunRequest& r;
  const CpuInputs& in;
  RunTextures& run;
  GlTimes& times;
  RunResult& res;
  const codegen::SamplerKeys& keys;
  std::string* reason;
  bool has_kill = false;
  bool has_depth = false;  // a live stage writes depth and statistics were asked for
  std::string vertex = gl::FullScreenVertexShader();

  bool Draw(const gl::Pass& pass, double* ms = nullptr) {
    Stopwatch sw(&times.draw_ms);
    return s.runner->Run(pass, reason, ms);
  }
  const std::vector<glm::vec4>& ReadInto(const gl::FloatTexture& t,
                                         std::vector<glm::vec4>* buffer) {
    Stopwatch sw(&times.readback_ms);
    t.ReadInto(buffer);
    return *buffer;
  }
  const gl::GlProgram* Program(const std::string& fragment, const std::string& what) {
    std::string log;
    const gl::GlProgram* p = s.cache->Get(vertex, fragment, &log);
    if (!p) *reason = fmt::format("{}: {}", what, log);
    return p;
  }
  // `count` register-sized targets from the pool, appended to pass->outputs.
  bool Targets(size_t count, gl::Pass* pass, std::vector<std::unique_ptr<gl::FloatTexture>>* out) {
    for (size_t i = 0; i < count; ++i) {
      out->push_back(s.Take(in.width, in.height, reason));
      if (!out->back()) return false;
      pass->outputs.push_back(out->back().get());
    }
    return true;
  }
};

// The fused engine: one pass, then r0 (and what was asked for) read back.
bool RunFused(RunContext& c) {
  codegen::FusedShader fused;
  if (!codegen::EmitFused(*c.r.program, *c.r.plan, *c.r.profile, &fused, c.reason, &c.keys,
                          c.r.statistics))
    return false;
  gl::Pass pass;
  pass.program = c.Program(fused.fragment, "fused program");
  if (!pass.program) return false;
  c.res.fused_glsl = fused.fragment;
  pass.finish = true;
  if (!c.run.Bind(fused.io, &pass, c.reason)) return false;
  pass.uniforms.push_back({codegen::kFusedOneUniform, glm::vec4(1)});
  std::vector<std::unique_ptr<gl::FloatTexture>> outputs;
  if (!c.Targets(static_cast<size_t>(fused.outputs), &pass, &outputs) || !c.Draw(pass))
    return false;
  GlEngines::State& s = c.s;
  const auto output = [&](int index) { return outputs[static_cast<size_t>(index)].get(); };
  if (fused.counts_output >= 0) {
    const auto& counts = c.ReadInto(*output(fused.counts_output), &s.flags);
    Stopwatch sw(&c.times.counts_ms);
    AddPackedCounts(counts, c.in.covered, &c.res.totals);
  }
  if (fused.state_output >= 0) c.ReadInto(*output(fused.state_output), &s.state);
  c.ReadInto(*output(codegen::kFusedR0), &c.res.r0.values);
  Stopwatch sw(&c.times.counts_ms);
  Finish(c.in, fused.state_output >= 0 ? &s.state : nullptr, c.has_kill, c.has_depth, &c.res);
  for (auto& t : outputs) s.Give(std::move(t));
  return true;
}

// docs/hardware.md 2.5: every r#.a is 0 after `phase`: one copy pass per r# held.
bool RunPhaseCopies(RunContext& c) {
  const gl::GlProgram* p = c.Program(
      gl::FragmentPrelude(*c.r.profile) + std::string(gl::GlslFile("phase.frag")), "phase");
  if (!p) return false;
  for (const Register& reg : c.run.Temps()) {
    auto target = c.s.Take(c.in.width, c.in.height, c.reason);
    if (!target) return false;
    gl::Pass pass;
    pass.program = p;
    pass.inputs.push_back({"ps_src", c.run.Register(reg, c.reason)});
    pass.outputs.push_back(target.get());
    if (!c.Draw(pass)) return false;
    c.run.Replace(reg, std::move(target));
  }
  return true;
}

// A stage's written register as the reference shows it: the written channels of covered
// pixels, 0 elsewhere.
RegisterImage StageImage(RunContext& c, const Stage& stage, const Register& reg,
                         const gl::FloatTexture& t) {
  const Program& program = *c.r.program;
  RegisterImage im;
  im.reg = reg;
  im.mask = 0;
  for (int index : stage.instructions) {
    const Instruction& ins = program.instructions[static_cast<size_t>(index)];
    if (WritesRegister(ins) && ins.dst->reg == reg)
      im.mask |= WrittenMask(ins, program.version.Number());
  }
  im.width = c.in.width;
  im.height = c.in.height;
  {
    Stopwatch sw(&c.times.readback_ms);
    im.values = t.Read();
  }
  for (size_t px = 0; px < im.values.size(); ++px)
    for (int ch = 0; ch < 4; ++ch)
      if (!c.in.covered[px] || !(im.mask >> ch & 1)) im.values[px][ch] = 0;
  return im;
}

// One live stage of the multipass engine: its pass, its counts (with statistics), its images
// (when kept); its outputs become the registers' current textures.
bool RunStage(RunContext& c, const Stage& stage, const codegen::StageShader& shader) {
  gl::Pass pass;
  pass.program = c.Program(shader.fragment, fmt::format("stage {}", stage.index));
  if (!pass.program) return false;
  pass.finish = true;
  if (!c.run.Bind(shader.io, &pass, c.reason)) return false;
  const StageInterface& io = shader.io;
  const size_t count =
      io.outputs.size() + (io.flags_output >= 0 ? 1 : 0) + (io.state_output >= 0 ? 1 : 0);
  std::vector<std::unique_ptr<gl::FloatTexture>> outputs;
  if (!c.Targets(count, &pass, &outputs)) return false;
  StageResult sr;
  sr.stage = stage.index;
  sr.instructions = stage.instructions;
  sr.glsl = shader.fragment;
  if (!c.Draw(pass, &sr.milliseconds)) return false;
  if (io.flags_output >= 0) {
    const auto& flags = c.ReadInto(*outputs[static_cast<size_t>(io.flags_output)], &c.s.flags);
    Stopwatch sw(&c.times.counts_ms);
    AddFlags(flags, c.in.covered, &sr.counts);
    c.s.Give(std::move(outputs[static_cast<size_t>(io.flags_output)]));
  }
  for (size_t i = 0; i < io.outputs.size(); ++i) {
    if (c.r.options.keep_stage_images)
      sr.written.push_back(StageImage(c, stage, io.outputs[i], *outputs[i]));
    c.run.Replace(io.outputs[i], std::move(outputs[i]));
  }
  if (io.state_output >= 0)
    c.run.ReplaceState(std::move(outputs[static_cast<size_t>(io.state_output)]));
  for (size_t ch = 0; ch < 4; ++ch) {
    c.res.totals.saturated[ch] += sr.counts.saturated[ch];
    c.res.totals.clipped[ch] += sr.counts.clipped[ch];
  }
  c.res.stages.push_back(std::move(sr));
  return true;
}

// The multipass engine: one pass per live stage (and the phase copies), then r0 read back.
// Registers held are only those a later stage reads (and r0): each register's texture goes
// back to the pool after its last reader, so the textures alive are about those of two
// consecutive stages, not of the whole program.
bool RunMultipass(RunContext& c) {
  std::vector<const Stage*> stages;
  std::vector<codegen::StageShader> shaders;
  std::map<int, size_t> last_read;  // Key(register) -> index of its last reading stage
  for (const Stage& stage : c.r.plan->stages) {
    if (!stage.live) continue;
    shaders.emplace_back();
    if (!codegen::EmitStage(*c.r.program, stage, *c.r.profile, &shaders.back(), c.reason, &c.keys,
                            c.r.statistics))
      return false;
    for (const Register& reg : shaders.back().io.textures) last_read[Key(reg)] = stages.size();
    stages.push_back(&stage);
  }
  bool alpha_lost = false;
  for (size_t i = 0; i < stages.size(); ++i) {
    const Stage& stage = *stages[i];
    if (!alpha_lost && c.in.plan.AfterPhase(stage)) {
      alpha_lost = true;
      if (!RunPhaseCopies(c)) return false;
    }
    if (!RunStage(c, stage, shaders[i])) return false;
    for (const auto& [key, last] : last_read)
      if (last == i && key != Key({RegFile::kTemp, 0}))
        c.run.Release({static_cast<RegFile>(key / 16), key % 16});
  }
  std::vector<glm::vec4>& r0 = c.res.r0.values;
  if (c.run.HasRegister({RegFile::kTemp, 0}))
    c.ReadInto(*c.run.Register({RegFile::kTemp, 0}, c.reason), &r0);
  else
    r0.assign(c.in.covered.size(), glm::vec4(0));
  const bool state = c.run.HasState() && (c.has_kill || c.has_depth);
  if (state) c.ReadInto(*c.run.State(c.reason), &c.s.state);
  Stopwatch sw(&c.times.counts_ms);
  if (!alpha_lost && c.in.plan.has_phase)
    for (glm::vec4& v : r0) v.w = 0;
  Finish(c.in, state ? &c.s.state : nullptr, c.has_kill, c.has_depth, &c.res);
  return true;
}

}  // namespace

uint64_t EstimatedRunBytes(Engine engine, const RunRequest& r, int input_planes) {
  const uint64_t pixels = static_cast<uint64_t>(std::max(r.inputs->pixels.width, 0)) *
                          static_cast<uint64_t>(std::max(r.inputs->pixels.height, 0));
  // Frame-sized planes: the inputs, the result's r0 and one readback buffer, plus the coverage
  // bytes.
  uint64_t planes = static_cast<uint64_t>(std::max(input_planes, 0)) + 2;
  codegen::InstructionIo io;
  size_t written = 0;  // registers a live stage writes, counted once per stage
  for (const Stage& st : r.plan->stages) {
    if (!st.live) continue;
    for (int i : st.instructions) {
      codegen::CollectInstructionIo(*r.program, i, &io);
      const Instruction& ins = r.program->instructions[static_cast<size_t>(i)];
      if (ins.dst && WritesRegister(ins)) {
        ++written;
        if (std::find(io.registers.begin(), io.registers.end(), ins.dst->reg) == io.registers.end())
          io.registers.push_back(ins.dst->reg);
      }
    }
  }
  const uint64_t colors = static_cast<uint64_t>(
      std::count_if(io.registers.begin(), io.registers.end(),
                    [](const Register& reg) { return reg.file == RegFile::kColor; }));
  const uint64_t texcoords = io.texcoords.size();
  if (engine == Engine::kFused)  // registers are locals; targets r0, counts, state
    planes += colors + texcoords + 1 + (r.statistics ? 1 : 0) + (io.state ? 1 : 0);
  if (engine == Engine::kMultipass) {
    // Every register's texture, and the outputs of a stage (two registers, flags, state).
    planes += io.registers.size() + texcoords + 4;
    if (r.options.keep_stage_images) planes += written;
  }
  if (engine == Engine::kReference && r.options.keep_stage_images) planes += written;
  return kEstimatedBaseBytes + pixels * (16 * planes + 1);
}

uint64_t AvailableBytes() {
  std::FILE* f = std::fopen("/proc/meminfo", "r");
  if (!f) return 0;
  char line[256];
  uint64_t kb = 0;
  while (std::fgets(line, sizeof line, f))
    if (std::sscanf(line, "MemAvailable: %" SCNu64 " kB", &kb) == 1) break;
  std::fclose(f);
  return kb * 1024;
}

GlEngines::GlEngines(Backend backend) : m_backend(backend) {}
GlEngines::~GlEngines() {
  if (m_state) {
    // Textures and programs belong to the context: release them first.
    m_state->pool.clear();
    m_state->default_texcoords.clear();
    m_state->runner.reset();
    m_state->cache.reset();
  }
}

std::string GlEngines::RendererDescription() const {
  if (!m_state || !m_state->context) return {};
  return m_state->context->info().renderer + " " + m_state->context->info().version;
}

std::optional<RunOutput> GlEngines::Run(Engine engine, const ExecutionPlan& x,
                                        std::string* reason) {
  const RunRequest r{&x.program, &x.plan, x.profile, x.inputs, x.requested, x.statistics};
  if (!m_state) {
    auto state = std::make_unique<State>();
    state->context = gl::CreateContext(m_backend, reason);
    if (!state->context) return std::nullopt;
    state->cache = std::make_unique<gl::ProgramCache>(*state->context);
    state->runner = std::make_unique<gl::PassRunner>(*state->context, state->cache.get());
    m_state = std::move(state);
  }
  State& s = *m_state;
  std::string why_local;
  if (!s.context->MakeCurrent(&why_local)) {
    *reason = why_local;
    return std::nullopt;
  }
  const Profile& profile = *r.profile;
  if (!gl::GlArithmeticExact(profile, reason)) return std::nullopt;
  if (!profile.IsFloat() && (profile.range_max > 64 * profile.grid_denominator ||
                             profile.range_min < -64 * profile.grid_denominator)) {
    *reason =
        fmt::format("profile {}: the GL texture stages store reals exactly only inside [-64, 64]",
                    profile.name);
    return std::nullopt;
  }
  if (r.inputs->pixels.width <= 0 || r.inputs->pixels.height <= 0) {
    *reason = "the run has no pixels";
    return std::nullopt;
  }
  const gl::CompileStats before = s.cache->stats();
  RunOutput out;
  CheckPhaseAlpha(*r.program, &out.diagnostics);  // the reference's warnings, from the text
  const CpuInputs in = ConvertInputs(x);
  RunResult& res = out.result;
  res.width = in.width;
  res.height = in.height;
  res.grid_denominator = profile.grid_denominator;
  // The sampler state of every stage, baked into the texture stages' text (texture_emitter.h).
  codegen::SamplerKeys keys{};
  for (size_t m = 0; m < keys.size(); ++m) keys[m] = codegen::KeyOf(x.stages[m]);
  RunTextures run(&s, r, in, &out.gl_times);
  RunContext c{s, r, in, run, out.gl_times, res, keys, reason};
  c.has_kill = x.has_kill;
  c.has_depth = r.statistics && x.has_depth;
  if (!(engine == Engine::kFused ? RunFused(c) : RunMultipass(c))) return std::nullopt;
  const gl::CompileStats& after = s.cache->stats();
  out.programs_compiled = after.compiles - before.compiles;
  out.compile_milliseconds = after.cold_ms - before.cold_ms;
  return out;
}

}  // namespace ps1x::engine
