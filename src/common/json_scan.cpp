#include "common/json_scan.h"

#include <fmt/format.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <vector>

namespace ps1x {

namespace {

struct Frame {
  bool array = false;
  size_t index = 0;  // array: the element being read
  std::string key;   // object: the key being read
};

std::string PathOf(const std::vector<Frame>& stack) {
  std::string path;
  for (const Frame& f : stack) {
    if (f.array)
      path += fmt::format("[{}]", f.index);
    else if (!f.key.empty())
      path += (path.empty() ? "" : ".") + f.key;
  }
  return path.empty() ? "(top level)" : Excerpt(path, 60);
}

// The end of the string starting at text[i] == '"', and its raw contents (escapes kept).
size_t SkipString(std::string_view text, size_t i, std::string* raw) {
  size_t j = i + 1;
  while (j < text.size() && text[j] != '"') j += text[j] == '\\' ? 2 : 1;
  if (raw) *raw = std::string(text.substr(i + 1, std::min(j, text.size()) - i - 1));
  return j + 1;
}

}  // namespace

std::string PrescanJson(std::string_view text, int max_depth) {
  std::vector<Frame> stack;
  bool expect_key = false;  // in an object, after '{' or ','
  for (size_t i = 0; i < text.size();) {
    const char c = text[i];
    if (c == '{' || c == '[') {
      if (static_cast<int>(stack.size()) >= max_depth)
        return fmt::format("{}: nested more than {} levels deep", PathOf(stack), max_depth);
      stack.push_back(Frame{c == '[', 0, {}});
      expect_key = c == '{';
      ++i;
    } else if (c == '}' || c == ']') {
      if (!stack.empty()) stack.pop_back();
      expect_key = false;
      ++i;
    } else if (c == ',') {
      if (!stack.empty() && stack.back().array) ++stack.back().index;
      expect_key = !stack.empty() && !stack.back().array;
      ++i;
    } else if (c == '"') {
      std::string raw;
      i = SkipString(text, i, expect_key ? &raw : nullptr);
      if (expect_key) stack.back().key = raw;
      expect_key = false;
    } else if (c == '-' || (c >= '0' && c <= '9')) {
      size_t j = i;
      while (j < text.size() &&
             (std::isdigit(static_cast<unsigned char>(text[j])) || text[j] == '-' ||
              text[j] == '+' || text[j] == '.' || text[j] == 'e' || text[j] == 'E'))
        ++j;
      std::string number(text.substr(i, j - i));
      errno = 0;
      double v = std::strtod(number.c_str(), nullptr);
      if (!std::isfinite(v) || (errno == ERANGE && std::fabs(v) > 1))
        return fmt::format("{}: the number {} is out of range (at most about 1.8e308)",
                           PathOf(stack), Excerpt(number, 40));
      i = j;
    } else {
      ++i;
    }
  }
  return {};
}

std::string Excerpt(std::string_view dumped, size_t max_chars) {
  // One line of printable text: control bytes (a key may hold a line break) become '?'.
  std::string out(dumped.substr(0, dumped.size() <= max_chars ? dumped.size()
                                   : max_chars > 3            ? max_chars - 3
                                                              : 0));
  for (char& c : out)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7F) c = '?';
  return dumped.size() <= max_chars ? out : out + "...";
}

}  // namespace ps1x
