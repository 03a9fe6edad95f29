// Conversions between FloatImage and OIIO's ImageBuf, shared by the module's .cpp files.
#pragma once

#include <OpenImageIO/imagebuf.h>

#include <functional>
#include <string>
#include <vector>

#include "image/image_io.h"

namespace ps1x::image_detail {

// A float ImageBuf holding a copy of img (same channel order, top row first).
OIIO::ImageBuf ToImageBuf(const FloatImage& img);

// The float pixels of buf's full data window.
FloatImage FromImageBuf(const OIIO::ImageBuf& buf);

// WriteImageWithNames, with `adjust` called on the output spec before the file is opened (to add
// metadata attributes). Atomic; returns "" or a one-line reason.
std::string WriteImageWithSpec(const std::string& path, const FloatImage& img, PixelType type,
                               const std::vector<std::string>& channel_names,
                               const std::function<void(OIIO::ImageSpec&)>& adjust);

// Encodes img into the file `tmp` (not atomic: the caller's temporary file); messages name `path`.
std::string EncodeImage(const std::string& tmp, const std::string& path, const FloatImage& img,
                        PixelType type, const std::vector<std::string>& channel_names,
                        const std::function<void(OIIO::ImageSpec&)>& adjust);

}  // namespace ps1x::image_detail
