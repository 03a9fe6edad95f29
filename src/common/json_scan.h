// A first look at JSON text from a user (scene, profile, golden case and index) before a parser
// builds values from it: nlohmann::json parses and prints nested values recursively, so 100000
// nested '[' would overflow the stack, and a number beyond double range throws without saying
// where it is. The scan is iterative and names the key path of what it refuses.
#pragma once

#include <string>
#include <string_view>

namespace ps1x {

// Deepest nesting of arrays and objects accepted in any JSON input (README "Limits").
constexpr int kMaxJsonDepth = 64;

// "" if the text nests at most max_depth deep and every number is a finite double; else a
// one-line reason with the key path: "objects[0].material.n: the number 1e400 is out of range".
// Syntax errors are left to the parser (its messages name the byte).
std::string PrescanJson(std::string_view text, int max_depth = kMaxJsonDepth);

// A JSON value's text for a message: one line, at most `max_chars` characters ("[1,2,3,...");
// control characters are shown as '?'.
std::string Excerpt(std::string_view dumped, size_t max_chars = 60);

}  // namespace ps1x
