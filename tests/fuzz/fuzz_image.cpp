// libFuzzer target: any bytes as an image file -> ReadImage and ReadTexture (every texel format)
// through OpenImageIO. The first byte picks the extension (.png .exr .tif .tga .bmp .hdr), so each
// decoder sees the rest. A bad file is a one-line reason, never a crash or a huge allocation
// (dimensions are checked from the header, image/image_io.h).
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "fuzz_util.h"
#include "image/image_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace ps1x;
  if (size < 1) return 0;
  static const char* kExt[] = {".png", ".exr", ".tif", ".tga", ".bmp", ".hdr"};
  const std::string path =
      fuzz::WriteInput(data + 1, size - 1, std::string("image") + kExt[data[0] % 6]);
  std::string reason;
  auto img = ReadImage(path, &reason);
  if (img && img->pixels.size() != static_cast<size_t>(img->width) * img->height * img->channels)
    std::abort();
  if (!img && reason.find('\n') != std::string::npos) std::abort();
  for (TexelFormat f : {TexelFormat::kRgba8, TexelFormat::kV8U8, TexelFormat::kQ8W8V8U8}) {
    auto tex = ReadTexture(path, f, &reason);
    if (tex && tex->texels.size() != static_cast<size_t>(tex->width) * tex->height * 4)
      std::abort();
  }
  return 0;
}
