#include "engine/dump.h"

#include <fmt/format.h>

#include <filesystem>

#include "asm/printer.h"
#include "common/atomic_file.h"
#include "image/contact_sheet.h"
#include "image/register_dump.h"

namespace ps1x::engine {

namespace fs = std::filesystem;
using nlohmann::json;

std::string MaskLetters(uint8_t mask) {
  static constexpr char kLetters[] = "rgba";
  std::string s;
  for (int c = 0; c < 4; ++c)
    if (mask & (1u << c)) s += kLetters[c];
  return s;
}

json CountsJson(const ChannelCounts& c) {
  return json{{"clipped", c.clipped}, {"saturated", c.saturated}};
}

namespace {

struct Written {
  json entry;
  SheetTile tile;
};

std::string DumpRegister(const std::string& dir, const RegisterImage& ri, int denominator,
                         const std::string& stem, const std::string& label, Written* out) {
  RegisterPlane plane =
      MakeRegisterPlane(RegisterName(ri.reg), ri.width, ri.height, ri.mask, denominator, ri.values);
  PreviewMapping mapping = ChoosePreviewMapping(plane);
  const std::string exr = stem + ".exr", png = stem + ".png";
  std::string why = WriteRegisterExr((fs::path(dir) / exr).string(), plane, denominator > 0);
  if (why.empty()) why = WritePreviewPng((fs::path(dir) / png).string(), plane, mapping);
  if (!why.empty()) return why;
  json lo = json::array(), hi = json::array();
  for (int c = 0; c < 4; ++c) {
    if (!(ri.mask & (1u << c)) || ri.values.empty()) {
      lo.push_back(nullptr);
      hi.push_back(nullptr);
      continue;
    }
    double mn = RealValue(plane, 0, c), mx = mn;
    for (size_t i = 1; i < ri.values.size(); ++i) {
      double v = RealValue(plane, i, c);
      mn = std::min(mn, v);
      mx = std::max(mx, v);
    }
    lo.push_back(mn);
    hi.push_back(mx);
  }
  out->entry = json{{"register", RegisterName(ri.reg)},
                    {"mask", MaskLetters(ri.mask)},
                    {"exr", exr},
                    {"png", png},
                    {"preview", PreviewMappingJson(mapping)},
                    {"min", lo},
                    {"max", hi}};
  out->tile = SheetTile{label, PreviewImage(plane, mapping)};
  return {};
}

}  // namespace

std::string WriteDump(const std::string& dir, const DumpRequest& r, json* manifest_out) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return fmt::format("cannot create '{}': {}", dir, ec.message());
  const RunResult& run = *r.run;
  json stages = json::array();
  std::vector<SheetTile> tiles;
  for (const StageResult& s : run.stages) {
    json files = json::array(), text = json::array();
    std::string asm_text;
    for (int i : s.instructions) {
      const std::string& t = r.program->instructions[static_cast<size_t>(i)].text;
      text.push_back(t);
      asm_text += (asm_text.empty() ? "" : " ") + t;
    }
    for (const RegisterImage& ri : s.written) {
      Written w;
      std::string why =
          DumpRegister(dir, ri, run.grid_denominator,
                       fmt::format("stage{:02d}_{}", s.stage, RegisterName(ri.reg)),
                       fmt::format("{}: {} ({})", s.stage, asm_text, RegisterName(ri.reg)), &w);
      if (!why.empty()) return why;
      files.push_back(w.entry);
      tiles.push_back(std::move(w.tile));
    }
    json row{{"stage", s.stage},
             {"instructions", s.instructions},
             {"text", text},
             {"registers", files},
             {"milliseconds", s.milliseconds}};
    if (!s.glsl.empty()) {
      const std::string name = fmt::format("stage{:02d}.frag", s.stage);
      if (std::string why = WriteFileAtomic((fs::path(dir) / name).string(), s.glsl); !why.empty())
        return why;
      row["glsl"] = name;
    }
    row.update(CountsJson(s.counts));
    stages.push_back(row);
  }
  Written final_r0;
  std::string why =
      DumpRegister(dir, run.r0, run.grid_denominator, "final_r0", "final r0", &final_r0);
  if (!why.empty()) return why;
  tiles.push_back(std::move(final_r0.tile));
  why = WriteContactSheet((fs::path(dir) / "contact_sheet.png").string(), tiles, SheetOptions{});
  if (!why.empty()) return why;
  json manifest{
      {"version", fmt::format("ps.{}.{}", r.program->version.major, r.program->version.minor)},
      {"profile", r.profile->name},
      {"grid_denominator", run.grid_denominator},
      {"width", run.width},
      {"height", run.height},
      {"preview_note",
       "PNG previews map [lo, hi] of each register's real values to "
       "0..255; see each register's \"preview\""},
      {"stages", stages},
      {"final", final_r0.entry},
      {"contact_sheet", "contact_sheet.png"},
      {"totals", CountsJson(run.totals)}};
  if (!run.fused_glsl.empty()) {
    why = WriteFileAtomic((fs::path(dir) / "fused.frag").string(), run.fused_glsl);
    if (!why.empty()) return why;
    manifest["glsl"] = "fused.frag";
  }
  manifest.update(r.extra);
  why = WriteFileAtomic((fs::path(dir) / "manifest.json").string(), manifest.dump(2) + "\n");
  if (!why.empty()) return why;
  if (manifest_out) *manifest_out = manifest;
  return {};
}

}  // namespace ps1x::engine
