// Shared plumbing of the ps1x subcommands. Library code returns diagnostics; only this layer
// prints them and chooses the exit code (docs/design.md decision 6).
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "common/exit_code.h"

namespace ps1x::cli {

struct CliState {
  int exit_code = kExitOk;
  std::vector<std::string> argv;  // the command line as typed (golden provenance records it)
};

// Each subcommand file defines one registrar that adds its CLI::App subcommand and sets a
// callback that stores its exit code in `state`.
#define PS1X_COMMAND(fn) void fn(CLI::App& app, CliState& state);
#include "cli/commands.def"
#undef PS1X_COMMAND

// Prints "ps1x: error: <reason>" to stderr and returns kExitUsage.
int UsageError(const std::string& reason);

}  // namespace ps1x::cli
