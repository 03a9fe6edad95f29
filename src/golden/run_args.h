// The RunArgsParser that makes a golden case's "run.args" mean exactly what `ps1x run` flags
// mean: the same CLI11 options (run::AddRunFlags) and the same checks (run::ParseRunFlags) of
// the run contract library (run/run_options.h).
//
// Differences from the command line, each because the case owns it:
//   - the shader is "run.shader", not an argument;
//   - --engine, --backend (the case's "engine", `ps1x golden --backend`), -o, --dump, --trace,
//     --json and --force are rejected: a golden case renders, it writes nothing;
//   - relative --texture files and --profile .json files are resolved against the case folder.
#pragma once

#include <string>
#include <vector>

#include "golden/case.h"

namespace ps1x::golden {

[[nodiscard]] std::string ParseRunArgs(const std::string& shader,
                                       const std::vector<std::string>& args,
                                       const std::string& base_dir, RunSetup* out);

}  // namespace ps1x::golden
