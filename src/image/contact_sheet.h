// A contact sheet (`--dump`): several labelled images side by side in one PNG, for a
// quick look at every stage of a dump.
#pragma once

#include <string>
#include <vector>

#include "image/image_io.h"

namespace ps1x {

struct SheetTile {
  std::string label;  // drawn above the image ("stage 3: mad r0, r1, c0"); may be empty
  FloatImage image;   // 1 (grey), 3 (RGB) or 4 (RGBA, alpha ignored) channels, values in [0,1]
};

struct SheetOptions {
  int columns = 8;     // tiles per row before wrapping
  int min_tile = 128;  // images smaller than this (largest side) are enlarged by a whole factor
  int padding = 6;     // pixels between tiles and around the sheet
  int font_size = 13;  // label height in pixels
  bool system_font = true;  // false: always the built-in bitmap font (deterministic bytes)
};

struct ContactSheet {
  FloatImage image;          // RGB, values in [0,1]
  bool labels_drawn = true;  // false when no font could be used (labels left out, not an error)
};

// Lays the tiles out in rows on a dark grey background, each image enlarged by an integer factor
// (nearest, so pixels stay pixels) when small, with its label above it. Labels use OIIO's
// render_text with the first TrueType font found among common system fonts (DejaVu Sans Mono,
// Liberation Mono, ...); without one, a built-in 3x5 bitmap font (upper case, digits,
// punctuation) drawn at font_size / 6 scale. Never fails on a label; one too wide is cut with '~'.
ContactSheet MakeContactSheet(const std::vector<SheetTile>& tiles, const SheetOptions& options);

// MakeContactSheet, written atomically as an 8-bit file (PNG by extension). Returns "" or a reason.
std::string WriteContactSheet(const std::string& path, const std::vector<SheetTile>& tiles,
                              const SheetOptions& options);

}  // namespace ps1x
