#include "image/contact_sheet.h"

#include <OpenImageIO/imagebufalgo.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <filesystem>
#include <string_view>

#include "image/oiio_util.h"

namespace ps1x {

namespace {

constexpr float kBackground = 0.15f;
constexpr float kTextColour = 0.92f;

// Fonts tried in order; the first that OIIO (FreeType) can measure is used. Monospace, so that a
// label's width is predictable for truncation.
constexpr const char* kFontCandidates[] = {
    "/usr/share/fonts/truetype/dejavu/DejaVuSansMono.ttf",  // Debian/Ubuntu fonts-dejavu
    "/usr/share/fonts/dejavu/DejaVuSansMono.ttf",           // Fedora
    "/usr/share/fonts/TTF/DejaVuSansMono.ttf",              // Arch
    "/usr/share/fonts/truetype/liberation/LiberationMono-Regular.ttf",
    "/usr/share/fonts/truetype/freefont/FreeMono.ttf",
};

// Built-in 3x5 glyphs for when no font file exists: five rows of three cells ('#' = ink) per
// character. Lower case draws as upper case; anything else as '?'.
struct Glyph {
  char ch;
  const char* rows[5];
};
constexpr Glyph kGlyphs[] = {
    {' ', {"...", "...", "...", "...", "..."}},  {'0', {"###", "#.#", "#.#", "#.#", "###"}},
    {'1', {".#.", "##.", ".#.", ".#.", "###"}},  {'2', {"###", "..#", "###", "#..", "###"}},
    {'3', {"###", "..#", ".##", "..#", "###"}},  {'4', {"#.#", "#.#", "###", "..#", "..#"}},
    {'5', {"###", "#..", "###", "..#", "###"}},  {'6', {"###", "#..", "###", "#.#", "###"}},
    {'7', {"###", "..#", "..#", ".#.", ".#."}},  {'8', {"###", "#.#", "###", "#.#", "###"}},
    {'9', {"###", "#.#", "###", "..#", "###"}},  {'A', {".#.", "#.#", "###", "#.#", "#.#"}},
    {'B', {"##.", "#.#", "##.", "#.#", "##."}},  {'C', {".##", "#..", "#..", "#..", ".##"}},
    {'D', {"##.", "#.#", "#.#", "#.#", "##."}},  {'E', {"###", "#..", "##.", "#..", "###"}},
    {'F', {"###", "#..", "##.", "#..", "#.."}},  {'G', {".##", "#..", "#.#", "#.#", ".##"}},
    {'H', {"#.#", "#.#", "###", "#.#", "#.#"}},  {'I', {"###", ".#.", ".#.", ".#.", "###"}},
    {'J', {"..#", "..#", "..#", "#.#", ".#."}},  {'K', {"#.#", "#.#", "##.", "#.#", "#.#"}},
    {'L', {"#..", "#..", "#..", "#..", "###"}},  {'M', {"#.#", "###", "#.#", "#.#", "#.#"}},
    {'N', {"##.", "#.#", "#.#", "#.#", "#.#"}},  {'O', {".#.", "#.#", "#.#", "#.#", ".#."}},
    {'P', {"##.", "#.#", "##.", "#..", "#.."}},  {'Q', {".#.", "#.#", "#.#", "##.", ".##"}},
    {'R', {"##.", "#.#", "##.", "#.#", "#.#"}},  {'S', {".##", "#..", ".#.", "..#", "##."}},
    {'T', {"###", ".#.", ".#.", ".#.", ".#."}},  {'U', {"#.#", "#.#", "#.#", "#.#", "###"}},
    {'V', {"#.#", "#.#", "#.#", "#.#", ".#."}},  {'W', {"#.#", "#.#", "#.#", "###", "#.#"}},
    {'X', {"#.#", "#.#", ".#.", "#.#", "#.#"}},  {'Y', {"#.#", "#.#", ".#.", ".#.", ".#."}},
    {'Z', {"###", "..#", ".#.", "#..", "###"}},  {'.', {"...", "...", "...", "...", ".#."}},
    {',', {"...", "...", "...", ".#.", "#.."}},  {':', {"...", ".#.", "...", ".#.", "..."}},
    {';', {"...", ".#.", "...", ".#.", "#.."}},  {'-', {"...", "...", "###", "...", "..."}},
    {'_', {"...", "...", "...", "...", "###"}},  {'+', {"...", ".#.", "###", ".#.", "..."}},
    {'=', {"...", "###", "...", "###", "..."}},  {'/', {"..#", "..#", ".#.", "#..", "#.."}},
    {'(', {".#.", "#..", "#..", "#..", ".#."}},  {')', {".#.", "..#", "..#", "..#", ".#."}},
    {'[', {"##.", "#..", "#..", "#..", "##."}},  {']', {".##", "..#", "..#", "..#", ".##"}},
    {'#', {"#.#", "###", "#.#", "###", "#.#"}},  {'*', {"...", "#.#", ".#.", "#.#", "..."}},
    {'!', {".#.", ".#.", ".#.", "...", ".#."}},  {'?', {"###", "..#", ".#.", "...", ".#."}},
    {'<', {"..#", ".#.", "#..", ".#.", "..#"}},  {'>', {"#..", ".#.", "..#", ".#.", "#.."}},
    {'%', {"#..", "..#", ".#.", "#..", "..#"}},  {'~', {"...", "...", ".##", "##.", "..."}},
    {'\'', {".#.", ".#.", "...", "...", "..."}}, {'"', {"#.#", "#.#", "...", "...", "..."}},
};

constexpr int kGlyphW = 3, kGlyphH = 5, kGlyphAdvance = 4;

const char* const* GlyphRows(char ch) {
  for (const Glyph& g : kGlyphs) {
    if (g.ch == ch) return g.rows;
  }
  char up = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
  for (const Glyph& g : kGlyphs) {
    if (g.ch == up) return g.rows;
  }
  return GlyphRows('?');
}

// How labels are drawn: a TrueType font through OIIO, or the built-in glyphs at an integer scale.
struct LabelFont {
  std::string file;  // empty: built-in
  int size = 13;     // TrueType pixel size
  int scale = 2;     // built-in glyph scale
  int LineHeight() const { return file.empty() ? (kGlyphH + 2) * scale : size + 4; }
};

LabelFont ChooseFont(const SheetOptions& o) {
  LabelFont f;
  f.size = std::max(6, o.font_size);
  f.scale = std::max(1, o.font_size / 6);
  if (!o.system_font) return f;
  for (const char* path : kFontCandidates) {
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) continue;
    if (OIIO::ImageBufAlgo::text_size("Ag", f.size, path).defined()) {
      f.file = path;
      break;
    }
    OIIO::geterror();
  }
  return f;
}

int TextWidth(const LabelFont& f, std::string_view text) {
  if (f.file.empty()) return static_cast<int>(text.size()) * kGlyphAdvance * f.scale;
  if (text.empty()) return 0;
  OIIO::ROI r = OIIO::ImageBufAlgo::text_size(text, f.size, f.file);
  return r.defined() ? r.width() : 0;
}

// The longest prefix of `line` that fits in `width` pixels (a trailing "~" marks the cut).
std::string FitLine(const LabelFont& f, const std::string& line, int width) {
  if (TextWidth(f, line) <= width) return line;
  std::string s = line;
  while (!s.empty() && TextWidth(f, s + "~") > width) s.pop_back();
  return s.empty() ? s : s + "~";
}

std::vector<std::string> SplitLines(const std::string& s) {
  std::vector<std::string> lines;
  size_t pos = 0;
  while (true) {
    size_t nl = s.find('\n', pos);
    lines.push_back(s.substr(pos, nl == std::string::npos ? std::string::npos : nl - pos));
    if (nl == std::string::npos) break;
    pos = nl + 1;
  }
  return lines;
}

void DrawBuiltin(FloatImage& img, int x0, int y0, int scale, const std::string& text) {
  for (size_t k = 0; k < text.size(); ++k) {
    const char* const* rows = GlyphRows(text[k]);
    for (int gy = 0; gy < kGlyphH; ++gy) {
      for (int gx = 0; gx < kGlyphW; ++gx) {
        if (rows[gy][gx] != '#') continue;
        for (int sy = 0; sy < scale; ++sy) {
          for (int sx = 0; sx < scale; ++sx) {
            int x = x0 + (static_cast<int>(k) * kGlyphAdvance + gx) * scale + sx;
            int y = y0 + gy * scale + sy;
            if (x < 0 || y < 0 || x >= img.width || y >= img.height) continue;
            float* p = &img.pixels[(static_cast<size_t>(y) * img.width + x) * img.channels];
            std::fill(p, p + img.channels, kTextColour);
          }
        }
      }
    }
  }
}

// Draws one label line with its top-left at (x, y). Returns false if the TrueType path failed.
bool DrawLine(OIIO::ImageBuf& buf, FloatImage& img, const LabelFont& f, int x, int y,
              const std::string& text) {
  if (text.empty()) return true;
  if (f.file.empty()) {
    DrawBuiltin(img, x, y + f.scale, f.scale, text);
    return true;
  }
  const float colour[3] = {kTextColour, kTextColour, kTextColour};
  bool ok = OIIO::ImageBufAlgo::render_text(buf, x, y + 1, text, f.size, f.file, colour,
                                            OIIO::ImageBufAlgo::TextAlignX::Left,
                                            OIIO::ImageBufAlgo::TextAlignY::Top);
  if (!ok) buf.geterror();
  return ok;
}

// Sample of the tile image as RGB at (x, y), grey replicated, alpha ignored.
void TileRgb(const FloatImage& t, int x, int y, float out[3]) {
  const float* p = &t.pixels[(static_cast<size_t>(y) * t.width + x) * t.channels];
  for (int c = 0; c < 3; ++c) out[c] = t.channels >= 3 ? p[c] : p[0];
}

bool UsableTile(const FloatImage& t) {
  return t.width > 0 && t.height > 0 && t.channels > 0 &&
         t.pixels.size() == static_cast<size_t>(t.width) * t.height * t.channels;
}

}  // namespace

ContactSheet MakeContactSheet(const std::vector<SheetTile>& tiles, const SheetOptions& options) {
  ContactSheet sheet;
  const int pad = std::max(0, options.padding);
  const int columns = std::max(1, options.columns);
  const LabelFont font = ChooseFont(options);

  // Every cell has the size of the largest enlarged image; label bands are as tall as the most
  // lines any label has.
  std::vector<int> scale(tiles.size(), 1);
  int cell_w = 1, cell_h = 1;
  size_t max_lines = 0;
  for (size_t i = 0; i < tiles.size(); ++i) {
    const FloatImage& t = tiles[i].image;
    if (UsableTile(t)) {
      scale[i] = std::max(1, options.min_tile / std::max(t.width, t.height));
      cell_w = std::max(cell_w, t.width * scale[i]);
      cell_h = std::max(cell_h, t.height * scale[i]);
    }
    if (!tiles[i].label.empty()) max_lines = std::max(max_lines, SplitLines(tiles[i].label).size());
  }
  const int band = static_cast<int>(max_lines) * font.LineHeight();
  const int n = static_cast<int>(tiles.size());
  const int cols = std::max(1, std::min(columns, n));
  const int rows = std::max(1, (n + cols - 1) / cols);
  FloatImage& img = sheet.image;
  img.width = pad + cols * (cell_w + pad);
  img.height = pad + rows * (band + cell_h + pad);
  img.channels = 3;
  img.pixels.assign(static_cast<size_t>(img.width) * img.height * 3, kBackground);

  for (int i = 0; i < n; ++i) {
    const FloatImage& t = tiles[i].image;
    const int x0 = pad + (i % cols) * (cell_w + pad);
    const int y0 = pad + (i / cols) * (band + cell_h + pad) + band;
    if (!UsableTile(t)) continue;
    const int s = scale[i];
    for (int y = 0; y < t.height * s; ++y) {
      for (int x = 0; x < t.width * s; ++x) {
        float rgb[3];
        TileRgb(t, x / s, y / s, rgb);
        float* p = &img.pixels[(static_cast<size_t>(y0 + y) * img.width + x0 + x) * 3];
        std::copy(rgb, rgb + 3, p);
      }
    }
  }

  // Labels last; TrueType text goes through an ImageBuf over the finished pixels.
  OIIO::ImageBuf buf = image_detail::ToImageBuf(img);
  bool used_buf = false;
  for (int i = 0; i < n; ++i) {
    if (tiles[i].label.empty()) continue;
    const int x0 = pad + (i % cols) * (cell_w + pad);
    const int y0 = pad + (i / cols) * (band + cell_h + pad);
    std::vector<std::string> lines = SplitLines(tiles[i].label);
    for (size_t l = 0; l < lines.size(); ++l) {
      std::string text = FitLine(font, lines[l], cell_w);
      int y = y0 + static_cast<int>(l) * font.LineHeight();
      if (!DrawLine(buf, img, font, x0, y, text)) sheet.labels_drawn = false;
      used_buf = used_buf || !font.file.empty();
    }
  }
  if (used_buf) img = image_detail::FromImageBuf(buf);
  return sheet;
}

std::string WriteContactSheet(const std::string& path, const std::vector<SheetTile>& tiles,
                              const SheetOptions& options) {
  return WriteImage(path, MakeContactSheet(tiles, options).image, PixelType::kUint8);
}

}  // namespace ps1x
