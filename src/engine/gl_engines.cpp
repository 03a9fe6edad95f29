#include "engine/gl_engines.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <chrono>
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

// v# as counts: the given plane converted, the rest the plan's missing colour.
void ColorPlane(const ExecutionPlan& x, int index, std::vector<glm::vec4>* out) {
  const auto& plane = x.inputs->pixels.color[static_cast<size_t>(index)];
  const ref::ColorTable value(*x.profile);
  out->resize(x.pixels);
  const size_t given = std::min(plane.size(), x.pixels);
  if (given > 0) value.Convert(&plane[0].x, 4 * given, &(*out)[0].x);
  const glm::vec4 missing = MissingColor();
  glm::vec4 converted;
  value.Convert(&missing.x, 4, &converted.x);
  std::fill(out->begin() + static_cast<std::ptrdiff_t>(given), out->end(), converted);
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
  std::vector<glm::vec4> plane, flags, saturated, clipped, state;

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
        {
          Stopwatch sw(&m_times->inputs_ms);
          ColorPlane(m_in.plan, reg.index, &m_s->plane);
        }
        Stopwatch sw(&m_times->upload_ms);
        t->Upload(m_s->plane);
      } else if (!Clear(t.get(), reason)) {
        return nullptr;
      }
    }
    return t.get();
  }
  bool HasRegister(const ps1x::Register& reg) const { return m_registers.count(Key(reg)) > 0; }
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
    const auto& given = m_r.inputs->pixels.texcoord[static_cast<size_t>(k)];
    auto& t = given.empty() ? m_s->default_texcoords[{m_w, m_h}] : m_texcoords[k];
    if (!t) {
      t = given.empty() ? gl::FloatTexture::Create(*m_s->context, m_w, m_h, reason)
                        : m_s->Take(m_w, m_h, reason);
      if (!t) return nullptr;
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
      // Otherwise: 1x1 opaque black, unsigned, nearest (ps1x-reference.md 2.4).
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

// Per channel, over the covered pixels: flags 1 = saturated, 2 = clipped (a stage's flags
// output).
// Written without branches so that the compiler vectorizes it: it runs once per stage.
// counts[c] += the sum of per-pixel counts (small integers held as floats) over covered pixels.
void SumCounts(const std::vector<glm::vec4>& plane, const std::vector<uint8_t>& covered,
               std::array<int64_t, 4>* counts) {
  if (plane.empty()) return;
  const float* f = &plane[0][0];
  const size_t n = std::min(plane.size(), covered.size());
  for (size_t block = 0; block < n; block += 1u << 20) {  // int32 sums cannot overflow
    std::array<int32_t, 4> s{};
    const size_t end = std::min(n, block + (1u << 20));
    for (size_t i = block; i < end; ++i) {
      const int32_t keep = covered[i] != 0;
      for (size_t c = 0; c < 4; ++c) s[c] += keep * static_cast<int32_t>(f[4 * i + c]);
    }
    for (size_t c = 0; c < 4; ++c) (*counts)[c] += s[c];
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

// r0, killed and depth from the final images: the background where uncovered or killed.
void Finish(const CpuInputs& in, const std::vector<glm::vec4>& r0,
            const std::vector<glm::vec4>* state, bool has_kill, bool has_depth, RunResult* res) {
  const size_t n = in.covered.size();
  res->r0.reg = Register{RegFile::kTemp, 0};
  res->r0.mask = kMaskAll;
  res->r0.width = in.width;
  res->r0.height = in.height;
  res->r0.values.assign(n, in.background);
  if (has_kill) res->killed.assign(n, 0);
  if (has_depth) res->depth.assign(n, 0.0f);
  for (size_t i = 0; i < n; ++i) {
    if (!in.covered[i]) continue;
    const bool killed = state && (*state)[i].x > 0.5f;
    if (has_kill && killed) res->killed[i] = 1;
    if (has_depth && state && (*state)[i].z > 0.5f) res->depth[i] = (*state)[i].y;
    if (!killed) res->r0.values[i] = r0[i];
  }
}

}  // namespace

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
  const RunRequest r{&x.program, &x.plan, x.profile, x.inputs, x.requested};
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
  GlTimes& times = out.gl_times;
  const CpuInputs in = ConvertInputs(x);
  const Program& program = *r.program;
  const Plan& plan = *r.plan;
  const int version = program.version.Number();
  const bool has_kill = x.has_kill;
  const bool has_depth = x.has_depth;
  const std::string vertex = gl::FullScreenVertexShader();
  RunResult& res = out.result;
  res.width = in.width;
  res.height = in.height;
  res.grid_denominator = profile.grid_denominator;
  RunTextures run(&s, r, in, &times);
  auto draw = [&](const gl::Pass& pass, double* ms = nullptr) {
    Stopwatch sw(&times.draw_ms);
    return s.runner->Run(pass, reason, ms);
  };
  auto read = [&](const gl::FloatTexture& t) {
    Stopwatch sw(&times.readback_ms);
    return t.Read();
  };
  auto read_into = [&](const gl::FloatTexture& t,
                       std::vector<glm::vec4>* buffer) -> const std::vector<glm::vec4>& {
    Stopwatch sw(&times.readback_ms);
    t.ReadInto(buffer);
    return *buffer;
  };
  // The sampler state of every stage, baked into the texture stages' text (texture_emitter.h).
  codegen::SamplerKeys keys{};
  for (size_t m = 0; m < keys.size(); ++m) keys[m] = codegen::KeyOf(x.stages[m]);

  auto program_for = [&](const std::string& fragment,
                         const std::string& what) -> const gl::GlProgram* {
    std::string log;
    const gl::GlProgram* p = s.cache->Get(vertex, fragment, &log);
    if (!p) *reason = fmt::format("{}: {}", what, log);
    return p;
  };

  if (engine == Engine::kFused) {
    codegen::FusedShader fused;
    if (!codegen::EmitFused(program, plan, profile, &fused, reason, &keys)) return std::nullopt;
    const gl::GlProgram* p = program_for(fused.fragment, "fused program");
    if (!p) return std::nullopt;
    res.fused_glsl = fused.fragment;
    gl::Pass pass;
    pass.program = p;
    pass.finish = true;
    if (!run.Bind(fused.io, &pass, reason)) return std::nullopt;
    pass.uniforms.push_back({codegen::kFusedOneUniform, glm::vec4(1)});
    std::array<std::unique_ptr<gl::FloatTexture>, codegen::kFusedOutputs> outputs;
    for (auto& t : outputs) {
      t = s.Take(in.width, in.height, reason);
      if (!t) return std::nullopt;
      pass.outputs.push_back(t.get());
    }
    if (!draw(pass)) return std::nullopt;
    const auto& sat = read_into(*outputs[codegen::kFusedSaturated], &s.saturated);
    const auto& clip = read_into(*outputs[codegen::kFusedClipped], &s.clipped);
    const auto& state = read_into(*outputs[codegen::kFusedState], &s.state);
    const auto& r0 = read_into(*outputs[codegen::kFusedR0], &s.plane);
    Stopwatch sw(&times.counts_ms);
    SumCounts(sat, in.covered, &res.totals.saturated);
    SumCounts(clip, in.covered, &res.totals.clipped);
    Finish(in, r0, &state, has_kill, has_depth, &res);
    for (auto& t : outputs) s.Give(std::move(t));
  } else {
    bool alpha_lost = false;
    for (const Stage& stage : plan.stages) {
      if (!stage.live) continue;
      if (!alpha_lost && x.AfterPhase(stage)) {
        // ps1x-reference.md 2.5: every r#.a is 0 after `phase`: one copy pass per r# held.
        alpha_lost = true;
        const gl::GlProgram* p = program_for(
            gl::FragmentPrelude(profile) + std::string(gl::GlslFile("phase.frag")), "phase");
        if (!p) return std::nullopt;
        for (const Register& reg : run.Temps()) {
          auto target = s.Take(in.width, in.height, reason);
          if (!target) return std::nullopt;
          gl::Pass pass;
          pass.program = p;
          pass.inputs.push_back({"ps_src", run.Register(reg, reason)});
          pass.outputs.push_back(target.get());
          if (!draw(pass)) return std::nullopt;
          run.Replace(reg, std::move(target));
        }
      }
      codegen::StageShader shader;
      if (!codegen::EmitStage(program, stage, profile, &shader, reason, &keys)) return std::nullopt;
      const gl::GlProgram* p = program_for(shader.fragment, fmt::format("stage {}", stage.index));
      if (!p) return std::nullopt;
      gl::Pass pass;
      pass.program = p;
      pass.finish = true;
      if (!run.Bind(shader.io, &pass, reason)) return std::nullopt;
      const size_t count = shader.io.outputs.size() + 1 + (shader.io.state_output >= 0 ? 1 : 0);
      std::vector<std::unique_ptr<gl::FloatTexture>> outputs;
      for (size_t i = 0; i < count; ++i) {
        outputs.push_back(s.Take(in.width, in.height, reason));
        if (!outputs.back()) return std::nullopt;
        pass.outputs.push_back(outputs.back().get());
      }
      StageResult sr;
      sr.stage = stage.index;
      sr.instructions = stage.instructions;
      sr.glsl = shader.fragment;
      if (!draw(pass, &sr.milliseconds)) return std::nullopt;
      const auto& flags =
          read_into(*outputs[static_cast<size_t>(shader.io.flags_output)], &s.flags);
      {
        Stopwatch sw(&times.counts_ms);
        AddFlags(flags, in.covered, &sr.counts);
      }
      for (size_t i = 0; i < shader.io.outputs.size(); ++i) {
        const Register& reg = shader.io.outputs[i];
        if (r.options.keep_stage_images) {
          uint8_t mask = 0;
          for (int index : stage.instructions) {
            const Instruction& ins = program.instructions[static_cast<size_t>(index)];
            if (WritesRegister(ins) && ins.dst->reg == reg) mask |= WrittenMask(ins, version);
          }
          RegisterImage im;
          im.reg = reg;
          im.mask = mask;
          im.width = in.width;
          im.height = in.height;
          im.values = read(*outputs[i]);
          // The reference's images hold the written channels of covered pixels, 0 elsewhere.
          for (size_t px = 0; px < im.values.size(); ++px)
            for (int c = 0; c < 4; ++c)
              if (!in.covered[px] || !(mask >> c & 1)) im.values[px][c] = 0;
          sr.written.push_back(std::move(im));
        }
        run.Replace(reg, std::move(outputs[i]));
      }
      if (shader.io.state_output >= 0)
        run.ReplaceState(std::move(outputs[static_cast<size_t>(shader.io.state_output)]));
      s.Give(std::move(outputs[static_cast<size_t>(shader.io.flags_output)]));
      for (size_t c = 0; c < 4; ++c) {
        res.totals.saturated[c] += sr.counts.saturated[c];
        res.totals.clipped[c] += sr.counts.clipped[c];
      }
      res.stages.push_back(std::move(sr));
    }
    std::vector<glm::vec4>& r0 = s.plane;
    if (run.HasRegister({RegFile::kTemp, 0}))
      read_into(*run.Register({RegFile::kTemp, 0}, reason), &r0);
    else
      r0.assign(in.covered.size(), glm::vec4(0));
    if (run.HasState()) read_into(*run.State(reason), &s.state);
    Stopwatch sw(&times.counts_ms);
    if (!alpha_lost && x.has_phase)
      for (glm::vec4& v : r0) v.w = 0;
    Finish(in, r0, run.HasState() ? &s.state : nullptr, has_kill, has_depth, &res);
  }
  const gl::CompileStats& after = s.cache->stats();
  out.programs_compiled = after.compiles - before.compiles;
  out.compile_milliseconds = after.cold_ms - before.cold_ms;
  return out;
}

}  // namespace ps1x::engine
