#include "validate/limits.h"

namespace ps1x::validate {

const VersionLimits* LimitsFor(int version) {
  for (const auto& row : kVersionLimits)
    if (row.version == version) return &row;
  return nullptr;
}

int RegisterCount(const VersionLimits& l, RegFile file) {
  switch (file) {
    case RegFile::kTemp: return l.temps;
    case RegFile::kTexture: return l.textures;
    case RegFile::kConst: return l.constants;
    case RegFile::kColor: return l.colors;
  }
  return 0;
}

int ReadPorts(const VersionLimits& l, RegFile file) {
  switch (file) {
    case RegFile::kTemp: return l.ports_temp;
    case RegFile::kTexture: return l.ports_texture;
    case RegFile::kConst: return l.ports_const;
    case RegFile::kColor: return l.ports_color;
  }
  return 0;
}

}  // namespace ps1x::validate
