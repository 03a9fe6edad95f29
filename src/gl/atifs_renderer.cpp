// The ATI_fragment_shader renderer (atifs.h AtifsRenderer): replays a translated program inside
// Begin/EndFragmentShaderATI and draws one point per covered pixel of the execution plan.
#include <fmt/format.h>

#include <algorithm>

#include "gl/atifs.h"
#include "gl/texture.h"

namespace ps1x::gl {

namespace {

// AtiCall -> GL enums.

GLuint GlArg(const AtiArg& a) {
  switch (a.kind) {
    case AtiSourceKind::kReg: return GL_REG_0_ATI + static_cast<GLuint>(a.index);
    case AtiSourceKind::kConst: return GL_CON_0_ATI + static_cast<GLuint>(a.index);
    case AtiSourceKind::kPrimaryColor: return GL_PRIMARY_COLOR;  // = PRIMARY_COLOR_ARB
    case AtiSourceKind::kSecondaryColor: return GL_SECONDARY_INTERPOLATOR_ATI;
    case AtiSourceKind::kZero: return GL_ZERO;
    case AtiSourceKind::kOne: return GL_ONE;
  }
  return GL_ZERO;
}

GLuint GlMods(uint8_t mods) {
  constexpr std::pair<uint8_t, GLuint> kRows[] = {{kAtiComp, GL_COMP_BIT_ATI},
                                                  {kAtiBias, GL_BIAS_BIT_ATI},
                                                  {kAtiX2, GL_2X_BIT_ATI},
                                                  {kAtiNegate, GL_NEGATE_BIT_ATI}};
  GLuint out = 0;
  for (const auto& [bit, gl] : kRows)
    if (mods & bit) out |= gl;
  return out;
}

GLuint GlDstMod(int shift, bool sat) {
  constexpr GLuint kShift[] = {GL_EIGHTH_BIT_ATI, GL_QUARTER_BIT_ATI, GL_HALF_BIT_ATI, GL_NONE,
                               GL_2X_BIT_ATI,     GL_4X_BIT_ATI,      GL_8X_BIT_ATI};
  return kShift[std::clamp(shift, -3, 3) + 3] | (sat ? GL_SATURATE_BIT_ATI : 0u);
}

GLuint GlCoord(const AtiCall& c) {
  return c.coord_kind == AtiCoordKind::kReg ? GL_REG_0_ATI + static_cast<GLuint>(c.coord_index)
                                            : GL_TEXTURE0 + static_cast<GLuint>(c.coord_index);
}

void Replay(const GladGLContext& gl, const AtiCall& c) {
  const GLuint dst = GL_REG_0_ATI + static_cast<GLuint>(c.dst);
  std::array<GLuint, 9> a{};  // (arg, rep, mod) x 3
  for (size_t i = 0; i < c.args.size() && i < 3; ++i) {
    a[3 * i] = GlArg(c.args[i]);
    a[3 * i + 1] = AtiRepGlEnum(c.args[i].rep);
    a[3 * i + 2] = GlMods(c.args[i].mods);
  }
  const GLenum op = AtiOpGlEnum(c.op);
  const GLuint mod = GlDstMod(c.shift, c.saturate);
  const GLuint mask = c.dst_mask ? c.dst_mask : GL_NONE;  // kMaskR/G/B = RED/GREEN/BLUE_BIT_ATI
  switch (c.kind) {
    case AtiCallKind::kPassTexCoord:
      gl.PassTexCoordATI(dst, GlCoord(c), AtiSwizzleGlEnum(c.swizzle));
      break;
    case AtiCallKind::kSampleMap:
      gl.SampleMapATI(dst, GlCoord(c), AtiSwizzleGlEnum(c.swizzle));
      break;
    case AtiCallKind::kColorOp:
      if (c.args.size() == 1) gl.ColorFragmentOp1ATI(op, dst, mask, mod, a[0], a[1], a[2]);
      if (c.args.size() == 2)
        gl.ColorFragmentOp2ATI(op, dst, mask, mod, a[0], a[1], a[2], a[3], a[4], a[5]);
      if (c.args.size() == 3)
        gl.ColorFragmentOp3ATI(op, dst, mask, mod, a[0], a[1], a[2], a[3], a[4], a[5], a[6], a[7],
                               a[8]);
      break;
    case AtiCallKind::kAlphaOp:
      if (c.args.size() == 1) gl.AlphaFragmentOp1ATI(op, dst, mod, a[0], a[1], a[2]);
      if (c.args.size() == 2)
        gl.AlphaFragmentOp2ATI(op, dst, mod, a[0], a[1], a[2], a[3], a[4], a[5]);
      if (c.args.size() == 3)
        gl.AlphaFragmentOp3ATI(op, dst, mod, a[0], a[1], a[2], a[3], a[4], a[5], a[6], a[7], a[8]);
      break;
  }
}

}  // namespace

std::unique_ptr<AtifsRenderer> AtifsRenderer::Create(const GlContext& ctx, std::string* reason) {
  if (!ctx.HasExtension("GL_ATI_fragment_shader")) {
    *reason = fmt::format("{} ({}): GL_ATI_fragment_shader is not exposed", ctx.info().platform,
                          ctx.info().renderer);
    return nullptr;
  }
  const GladGLContext& gl = ctx.gl();
  // docs/design.md pitfall 1: libOSMesa does not export these; they must come from the backend's
  // GetProcAddress (glad), or the calls would silently reach a dispatcher that does nothing.
  const std::pair<const char*, const void*> kEntryPoints[] = {
      {"glGenFragmentShadersATI", reinterpret_cast<const void*>(gl.GenFragmentShadersATI)},
      {"glBindFragmentShaderATI", reinterpret_cast<const void*>(gl.BindFragmentShaderATI)},
      {"glDeleteFragmentShaderATI", reinterpret_cast<const void*>(gl.DeleteFragmentShaderATI)},
      {"glBeginFragmentShaderATI", reinterpret_cast<const void*>(gl.BeginFragmentShaderATI)},
      {"glEndFragmentShaderATI", reinterpret_cast<const void*>(gl.EndFragmentShaderATI)},
      {"glPassTexCoordATI", reinterpret_cast<const void*>(gl.PassTexCoordATI)},
      {"glSampleMapATI", reinterpret_cast<const void*>(gl.SampleMapATI)},
      {"glColorFragmentOp1ATI", reinterpret_cast<const void*>(gl.ColorFragmentOp1ATI)},
      {"glColorFragmentOp2ATI", reinterpret_cast<const void*>(gl.ColorFragmentOp2ATI)},
      {"glColorFragmentOp3ATI", reinterpret_cast<const void*>(gl.ColorFragmentOp3ATI)},
      {"glAlphaFragmentOp1ATI", reinterpret_cast<const void*>(gl.AlphaFragmentOp1ATI)},
      {"glAlphaFragmentOp2ATI", reinterpret_cast<const void*>(gl.AlphaFragmentOp2ATI)},
      {"glAlphaFragmentOp3ATI", reinterpret_cast<const void*>(gl.AlphaFragmentOp3ATI)},
      {"glSetFragmentShaderConstantATI",
       reinterpret_cast<const void*>(gl.SetFragmentShaderConstantATI)},
      {"glSecondaryColor3f", reinterpret_cast<const void*>(gl.SecondaryColor3f)},
      {"glMultiTexCoord4f", reinterpret_cast<const void*>(gl.MultiTexCoord4f)},
      {"glGenFramebuffers", reinterpret_cast<const void*>(gl.GenFramebuffers)},
  };
  for (const auto& [name, fn] : kEntryPoints) {
    if (!fn) {
      *reason = fmt::format("{}: {} was not loaded through the context's GetProcAddress",
                            ctx.info().platform, name);
      return nullptr;
    }
  }
  std::unique_ptr<AtifsRenderer> r(new AtifsRenderer(ctx));
  gl.GenFramebuffers(1, &r->m_fbo);
  return r;
}

AtifsRenderer::~AtifsRenderer() {
  if (m_fbo) m_gl->DeleteFramebuffers(1, &m_fbo);
}

namespace {

// Everything one Render creates, released when it goes out of scope on every path.
struct RenderResources {
  explicit RenderResources(const GladGLContext& table) : gl(table) {}
  ~RenderResources() {
    if (shader_enabled) gl.Disable(GL_FRAGMENT_SHADER_ATI);
    for (int unit : units) {
      gl.ActiveTexture(GL_TEXTURE0 + static_cast<GLenum>(unit));
      gl.Disable(GL_TEXTURE_2D);
      gl.BindTexture(GL_TEXTURE_2D, 0);
    }
    gl.ActiveTexture(GL_TEXTURE0);
    if (!textures.empty())
      gl.DeleteTextures(static_cast<GLsizei>(textures.size()), textures.data());
    if (shader) {
      gl.BindFragmentShaderATI(0);
      gl.DeleteFragmentShaderATI(shader);
    }
    gl.BindFramebuffer(GL_FRAMEBUFFER, 0);
    if (target) gl.DeleteTextures(1, &target);
  }
  RenderResources(const RenderResources&) = delete;
  RenderResources& operator=(const RenderResources&) = delete;

  const GladGLContext& gl;
  GLuint target = 0;
  GLuint shader = 0;
  std::vector<GLuint> textures;
  std::vector<int> units;
  bool shader_enabled = false;
};

// The target: RGBA32F, written unclamped (the context turns colour clamping off, docs/design.md
// pitfall 5), cleared to the background.
bool MakeTarget(const ExecutionPlan& plan, GLuint fbo, RenderResources* res, std::string* reason) {
  const GladGLContext& gl = res->gl;
  const int w = plan.width, h = plan.height;
  gl.GenTextures(1, &res->target);
  gl.BindTexture(GL_TEXTURE_2D, res->target);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, 0);
  gl.TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F_ARB, w, h, 0, GL_RGBA, GL_FLOAT, nullptr);
  gl.BindFramebuffer(GL_FRAMEBUFFER, fbo);
  gl.FramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, res->target, 0);
  if (gl.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
    *reason = fmt::format("RGBA32F target {}x{} is not framebuffer-complete", w, h);
    return false;
  }
  const glm::vec4 bg = plan.inputs->pixels.background;
  gl.Viewport(0, 0, w, h);
  gl.ClearColor(bg.x, bg.y, bg.z, bg.w);
  gl.Clear(GL_COLOR_BUFFER_BIT);
  gl.UseProgram(0);  // a bound GLSL program would take precedence over ATI_fs
  gl.MatrixMode(GL_PROJECTION);
  gl.LoadIdentity();
  gl.MatrixMode(GL_MODELVIEW);
  gl.LoadIdentity();
  return true;
}

// Ordinary RGBA8 (or exact RGBA32F) textures on the units SampleMapATI names (its dst register).
bool BindTextures(const AtifsProgram& program, const ExecutionPlan& plan, AtiTexels texels,
                  RenderResources* res, std::string* reason) {
  const GladGLContext& gl = res->gl;
  for (int unit : program.samplers) {
    const StageBinding& b = plan.inputs->stages[static_cast<size_t>(unit)];
    const std::vector<uint8_t> black = {0, 0, 0, 255};  // an unbound stage samples (0,0,0,1)
    const bool bound = plan.stages[static_cast<size_t>(unit)].sampleable;
    if (bound && (b.texture.type != TextureType::k2D || b.texture.format != TexelFormat::kRgba8)) {
      *reason = fmt::format("stage {}: only 2D rgba8 textures are bound for ATI_fs", unit);
      return false;
    }
    GLuint tex = 0;
    gl.GenTextures(1, &tex);
    res->textures.push_back(tex);
    res->units.push_back(unit);
    gl.ActiveTexture(GL_TEXTURE0 + static_cast<GLenum>(unit));
    gl.BindTexture(GL_TEXTURE_2D, tex);
    const GLint filter = bound && b.sampler.filter == Filter::kLinear ? GL_LINEAR : GL_NEAREST;
    const GLint wrap = bound && b.sampler.wrap == Wrap::kClamp ? GL_CLAMP_TO_EDGE : GL_REPEAT;
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, filter);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, filter);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, wrap);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, wrap);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, 0);
    // Row 0 of the texels is texture row 0 (t = 0), as the reference's v = 0 is its top row.
    const std::vector<uint8_t>& bytes = bound ? b.texture.texels : black;
    const int tw = bound ? b.texture.width : 1, th = bound ? b.texture.height : 1;
    if (texels == AtiTexels::kExactFloat) {
      std::vector<float> values(bytes.size());
      for (size_t k = 0; k < bytes.size(); ++k)
        values[k] = static_cast<float>(bytes[k]) / 255.0f;  // fixed_point TexelValue
      gl.TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F_ARB, tw, th, 0, GL_RGBA, GL_FLOAT, values.data());
    } else {
      gl.TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, tw, th, 0, GL_RGBA, GL_UNSIGNED_BYTE, bytes.data());
    }
    gl.Enable(GL_TEXTURE_2D);
  }
  gl.ActiveTexture(GL_TEXTURE0);
  return true;
}

// Constants as global state (set outside Begin/End), so Mesa reads them as uniforms and does
// not fold them into the arithmetic; then the calls replayed inside Begin/End.
bool CompileShader(const AtifsProgram& program, RenderResources* res, std::string* reason) {
  const GladGLContext& gl = res->gl;
  for (int i = 0; i < kMaxConstants; ++i)
    gl.SetFragmentShaderConstantATI(GL_CON_0_ATI + static_cast<GLuint>(i),
                                    &program.constants[static_cast<size_t>(i)].x);
  res->shader = gl.GenFragmentShadersATI(1);
  gl.BindFragmentShaderATI(res->shader);
  gl.BeginFragmentShaderATI();
  for (size_t i = 0; i < program.calls.size(); ++i) {
    Replay(gl, program.calls[i]);
    if (GLenum err = gl.GetError(); err != GL_NO_ERROR) {
      gl.EndFragmentShaderATI();
      *reason = fmt::format("ATI_fs call {} {}: GL error 0x{:04x}", i,
                            AtifsCallText(program.calls[i]), err);
      return false;
    }
  }
  gl.EndFragmentShaderATI();
  if (GLenum err = gl.GetError(); err != GL_NO_ERROR) {
    *reason = fmt::format("glEndFragmentShaderATI: GL error 0x{:04x}", err);
    return false;
  }
  gl.Enable(GL_FRAGMENT_SHADER_ATI);
  res->shader_enabled = true;
  return true;
}

// One point per covered pixel, at its centre, carrying that pixel's inputs: ATI_fs uses
// fixed-function vertex processing, so inputs are per-vertex colours and texture coordinates,
// and a 1-pixel point makes them exact instead of interpolated.
void DrawPoints(const GladGLContext& gl, const ExecutionPlan& plan) {
  const int w = plan.width, h = plan.height;
  gl.PointSize(1.0f);
  gl.Begin(GL_POINTS);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const size_t idx = static_cast<size_t>(y) * static_cast<size_t>(w) + static_cast<size_t>(x);
      if (!plan.covered[idx]) continue;
      const glm::vec4 c0 = plan.Color(0, idx);
      const glm::vec4 c1 = plan.Color(1, idx);
      gl.Color4f(c0.x, c0.y, c0.z, c0.w);
      gl.SecondaryColor3f(c1.x, c1.y, c1.z);
      for (int s = 0; s < kMaxTextureStages; ++s) {
        const glm::vec4 tc = plan.Texcoord(s, x, y);
        gl.MultiTexCoord4f(GL_TEXTURE0 + static_cast<GLenum>(s), tc.x, tc.y, tc.z, tc.w);
      }
      gl.Vertex2f(2.0f * PixelCentre(x, w) - 1.0f, 2.0f * PixelCentre(y, h) - 1.0f);
    }
  }
  gl.End();
}

}  // namespace

bool AtifsRenderer::Render(const AtifsProgram* program, const ExecutionPlan& plan,
                           std::vector<glm::vec4>* r0, std::string* reason, AtiTexels texels) {
  const GladGLContext& gl = *m_gl;
  while (gl.GetError() != GL_NO_ERROR) {
  }
  RenderResources res(gl);
  if (!MakeTarget(plan, m_fbo, &res, reason)) return false;
  if (program && (!BindTextures(*program, plan, texels, &res, reason) ||
                  !CompileShader(*program, &res, reason)))
    return false;
  DrawPoints(gl, plan);
  if (GLenum err = gl.GetError(); err != GL_NO_ERROR) {
    *reason = fmt::format("draw: GL error 0x{:04x}", err);
    return false;
  }
  r0->assign(plan.pixels, glm::vec4(0));
  gl.BindTexture(GL_TEXTURE_2D, res.target);
  gl.GetTexImage(GL_TEXTURE_2D, 0, GL_RGBA, GL_FLOAT, r0->data());
  gl.BindTexture(GL_TEXTURE_2D, 0);
  return true;
}

}  // namespace ps1x::gl