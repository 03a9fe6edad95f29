#include "codegen/names.h"

#include <fmt/format.h>

namespace ps1x::codegen {

namespace {

struct FileRow {
  RegFile file;
  const char* prefix;
};
constexpr FileRow kFiles[] = {
    {RegFile::kTemp, "r"},     // temporaries
    {RegFile::kTexture, "t"},  // texture registers / coordinates
    {RegFile::kConst, "c"},    // constants
    {RegFile::kColor, "v"},    // colours
};

}  // namespace

std::string RegisterName(const Register& reg) {
  for (const FileRow& row : kFiles)
    if (row.file == reg.file) return fmt::format("{}{}", row.prefix, reg.index);
  return "unknown";
}

std::string SamplerName(const Register& reg) {
  return "ps_" + RegisterName(reg);
}
std::string UniformName(const Register& reg) {
  return "ps_" + RegisterName(reg);
}
std::string BumpUniformName(int stage) {
  return fmt::format("ps_bem{}", stage);
}
std::string TexcoordName(int k) {
  return fmt::format("tc{}", k);
}
std::string TexcoordSampler(int k) {
  return fmt::format("ps_tc{}", k);
}
std::string ImageSampler(int m) {
  return fmt::format("ps_image{}", m);
}
std::string ImageUniform(int m, const char* what) {
  return fmt::format("ps_image{}_{}", m, what);
}
std::string BumpEnvUniform(int m) {
  return fmt::format("ps_bumpenv{}", m);
}
std::string LuminanceUniform(int m) {
  return fmt::format("ps_lum{}", m);
}

}  // namespace ps1x::codegen
