// A small string builder for generated GLSL (the Dolphin ShaderGen habit): indented lines,
// comments that carry the asm line a statement came from (CONTRIBUTING.md style rule 6).
#pragma once

#include <fmt/format.h>

#include <string>
#include <string_view>

namespace ps1x::codegen {

class GlslWriter {
 public:
  template <typename... Args>
  void Line(fmt::format_string<Args...> format, Args&&... args) {
    m_text.append(static_cast<size_t>(2 * m_depth), ' ');
    m_text += fmt::format(format, std::forward<Args>(args)...);
    m_text += '\n';
  }
  void Comment(std::string_view text) { Line("// {}", text); }
  void Blank() { m_text += '\n'; }
  // "{" and one more level of indentation; Close undoes it.
  void Open(std::string_view head) {
    Line("{}{}{{", head, head.empty() ? "" : " ");
    ++m_depth;
  }
  void Close() {
    --m_depth;
    Line("}}");
  }
  const std::string& text() const { return m_text; }

 private:
  std::string m_text;
  int m_depth = 0;
};

}  // namespace ps1x::codegen
