// `ps1x profiles [--json]`: the built-in hardware profiles and what each assumes.
#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "profile/profile.h"

namespace ps1x::cli {

void RegisterProfilesCommand(CLI::App& app, CliState& state) {
  auto* cmd =
      app.add_subcommand("profiles", "List the built-in hardware profiles and their assumptions");
  auto json_out = std::make_shared<bool>(false);
  auto file = std::make_shared<std::string>();
  cmd->add_flag("--json", *json_out, "Print machine-readable JSON");
  cmd->add_option("--file", *file, "Also load and show a custom profile from this JSON file");
  cmd->callback([&state, json_out, file] {
    std::vector<Profile> list = BuiltinProfiles();
    if (!file->empty()) {
      Diagnostics d;
      auto p = LoadProfileFile(*file, &d);
      if (!p) {
        for (const auto& x : d) fmt::print(stderr, "{}\n", FormatDiagnostic(x));
        state.exit_code = kExitUsage;
        return;
      }
      list.push_back(*p);
    }
    if (*json_out) {
      nlohmann::json arr = nlohmann::json::array();
      for (const auto& p : list) arr.push_back(ProfileToJson(p));
      fmt::print("{}\n", arr.dump(2));
      return;
    }
    for (const auto& p : list) {
      std::string versions;
      for (int v : p.versions)
        versions += fmt::format("{}ps.{}.{}", versions.empty() ? "" : " ", v / 10, v % 10);
      fmt::print("{}\n  {}\n  versions: {}\n", p.name, p.summary, versions);
      if (p.IsFloat())
        fmt::print("  grid: none (32-bit float), range: unclamped\n");
      else
        fmt::print("  grid: 1/{}, range: [{}/{}, {}/{}] = [{:.6g}, {:.6g}], rounding: {}\n",
                   p.grid_denominator, p.range_min, p.grid_denominator, p.range_max,
                   p.grid_denominator, double(p.range_min) / p.grid_denominator,
                   double(p.range_max) / p.grid_denominator,
                   p.rounding == Rounding::kNearest ? "nearest (ties up)" : "truncate (floor)");
      fmt::print("  unsigned input mappings clamp negatives: {}\n  assumptions: {}\n\n",
                 p.unsigned_mapping_clamps ? "yes" : "no", p.assumptions);
    }
  });
}

}  // namespace ps1x::cli
