#include "gl/program_cache.h"

#include <fmt/format.h>

#include <chrono>
#include <sstream>
#include <vector>

namespace ps1x::gl {

namespace {

double MsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}

std::string InfoLog(const GladGLContext& gl, GLuint object, bool is_program) {
  GLint length = 0;
  if (is_program)
    gl.GetProgramiv(object, GL_INFO_LOG_LENGTH, &length);
  else
    gl.GetShaderiv(object, GL_INFO_LOG_LENGTH, &length);
  std::vector<char> text(static_cast<size_t>(length > 0 ? length : 1), '\0');
  if (is_program)
    gl.GetProgramInfoLog(object, static_cast<GLsizei>(text.size()), nullptr, text.data());
  else
    gl.GetShaderInfoLog(object, static_cast<GLsizei>(text.size()), nullptr, text.data());
  return text.data();
}

// The source with line numbers, so that "0:57(12): error" can be read against it.
std::string Numbered(const std::string& source) {
  std::istringstream in(source);
  std::string line, out;
  for (int n = 1; std::getline(in, line); ++n) out += fmt::format("{:4} | {}\n", n, line);
  return out;
}

GLuint CompileShader(const GladGLContext& gl, GLenum type, const std::string& source,
                     std::string* log) {
  GLuint shader = gl.CreateShader(type);
  const char* text = source.c_str();
  gl.ShaderSource(shader, 1, &text, nullptr);
  gl.CompileShader(shader);
  GLint ok = GL_FALSE;
  gl.GetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    *log = fmt::format("{} shader does not compile:\n{}\n{}",
                       type == GL_VERTEX_SHADER ? "vertex" : "fragment", InfoLog(gl, shader, false),
                       Numbered(source));
    gl.DeleteShader(shader);
    return 0;
  }
  return shader;
}

}  // namespace

GlProgram::~GlProgram() {
  m_gl->DeleteProgram(m_id);
}

GLint GlProgram::UniformLocation(const std::string& name) const {
  auto it = m_uniforms.find(name);
  if (it == m_uniforms.end())
    it = m_uniforms.emplace(name, m_gl->GetUniformLocation(m_id, name.c_str())).first;
  return it->second;
}

const GlProgram* ProgramCache::Get(const std::string& vertex, const std::string& fragment,
                                   std::string* log, const std::string& options) {
  const auto start = std::chrono::steady_clock::now();
  // The full text is the key: two stages share a program only when they are the same shader.
  std::string key = options;
  key += '\0';
  key += vertex;
  key += '\0';
  key += fragment;
  if (auto it = m_programs.find(key); it != m_programs.end()) {
    ++m_stats.hits;
    m_stats.warm_ms += MsSince(start);
    if (!it->second.program) *log = it->second.log;
    return it->second.program.get();
  }

  ++m_stats.compiles;
  const GladGLContext& gl = *m_gl;
  Entry entry;
  GLuint vs = CompileShader(gl, GL_VERTEX_SHADER, vertex, &entry.log);
  GLuint fs = vs ? CompileShader(gl, GL_FRAGMENT_SHADER, fragment, &entry.log) : 0;
  if (vs && fs) {
    GLuint program = gl.CreateProgram();
    gl.AttachShader(program, vs);
    gl.AttachShader(program, fs);
    gl.BindAttribLocation(program, 0, kPositionAttribute);
    gl.LinkProgram(program);
    GLint ok = GL_FALSE;
    gl.GetProgramiv(program, GL_LINK_STATUS, &ok);
    if (ok) {
      entry.program = std::make_unique<GlProgram>(gl, program);
    } else {
      entry.log = "program does not link:\n" + InfoLog(gl, program, true);
      gl.DeleteProgram(program);
    }
  }
  if (vs) gl.DeleteShader(vs);
  if (fs) gl.DeleteShader(fs);

  const double ms = MsSince(start);
  m_stats.cold_ms += ms;
  if (entry.program) {
    entry.program->link_ms = ms;
  } else {
    ++m_stats.failures;
    *log = entry.log;
  }
  return m_programs.emplace(std::move(key), std::move(entry)).first->second.program.get();
}

}  // namespace ps1x::gl
