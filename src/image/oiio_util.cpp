#include "image/oiio_util.h"

namespace ps1x::image_detail {

OIIO::ImageBuf ToImageBuf(const FloatImage& img) {
  OIIO::ImageBuf buf(OIIO::ImageSpec(img.width, img.height, img.channels, OIIO::TypeDesc::FLOAT));
  if (!img.pixels.empty()) buf.set_pixels(buf.roi(), OIIO::TypeDesc::FLOAT, img.pixels.data());
  return buf;
}

FloatImage FromImageBuf(const OIIO::ImageBuf& buf) {
  const OIIO::ImageSpec& s = buf.spec();
  FloatImage img;
  img.width = s.width;
  img.height = s.height;
  img.channels = s.nchannels;
  img.pixels.resize(static_cast<size_t>(s.width) * s.height * s.nchannels);
  if (!img.pixels.empty()) buf.get_pixels(buf.roi(), OIIO::TypeDesc::FLOAT, img.pixels.data());
  return img;
}

}  // namespace ps1x::image_detail
