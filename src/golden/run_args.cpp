#include "golden/run_args.h"

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <filesystem>

#include "image/procedural.h"
#include "profile/profile.h"
#include "run/run_options.h"

namespace ps1x::golden {

std::string ParseRunArgs(const std::string& shader, const std::vector<std::string>& args,
                         const std::string& base_dir, RunSetup* out) {
  namespace fs = std::filesystem;
  CLI::App app{"golden case run.args"};
  run::RunFlags flags;
  run::AddRunFlags(&app, &flags);
  // CLI11 takes a vector in reverse order; the positional shader goes first.
  std::vector<std::string> argv = {shader};
  argv.insert(argv.end(), args.begin(), args.end());
  std::reverse(argv.begin(), argv.end());
  try {
    app.parse(argv);
  } catch (const CLI::ParseError& e) {
    return e.what();
  }
  for (const char* owned :
       {"--engine", "--backend", "--output", "--dump", "--trace", "--json", "--force"})
    if (app.count(owned) > 0)
      return fmt::format(
          "{} is not allowed in a golden case (the case sets the engine; "
          "`ps1x golden` writes the outputs)",
          owned);
  auto resolve = [&](const std::string& p) {
    return fs::path(p).is_absolute() ? p : (fs::path(base_dir) / p).lexically_normal().string();
  };
  for (std::string& t : flags.textures) {
    const size_t eq = t.find('=');
    if (eq == std::string::npos) continue;  // ParseRunFlags names the problem
    const std::string value = t.substr(eq + 1);
    if (!value.empty() && !IsProceduralSpec(value)) t = t.substr(0, eq + 1) + resolve(value);
  }
  if (!flags.profile.empty() && FindBuiltinProfile(flags.profile) == nullptr) {
    flags.profile = resolve(flags.profile);
    out->files.push_back({"profile", flags.profile});
  }
  for (const std::string& t : flags.textures) {
    const size_t eq = t.find('=');
    if (eq != std::string::npos && !IsProceduralSpec(t.substr(eq + 1)))
      out->files.push_back({"texture", t.substr(eq + 1)});
  }
  run::RunOptions o;
  if (std::string why = run::ParseRunFlags(flags, &o); !why.empty()) return why;
  out->shader = o.shader;
  out->profile = o.profile;
  out->width = o.width;
  out->height = o.height;
  out->inputs = std::move(o.inputs);
  o.inputs = ShaderInputs{};  // the planes' recipe (colors, texcoords, size) is all the fill needs
  out->fill_pixels = [o](unsigned colors, unsigned texcoords, PixelInputs* pixels) {
    run::FillPixelInputs(o, colors, texcoords, pixels);
  };
  return {};
}

}  // namespace ps1x::golden
