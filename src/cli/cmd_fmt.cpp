// `ps1x fmt FILE [-o OUT] [--check]`: the canonical text of a shader (asm/printer.h).
// Exit 0 ok; 1 with --check when FILE is not already canonical; 2 on a parse error or an
// unreadable file or output.
#include <fmt/format.h>

#include <cstdio>
#include <memory>
#include <string>

#include "asm/parser.h"
#include "asm/printer.h"
#include "cli/commands.h"
#include "common/atomic_file.h"

namespace ps1x::cli {

namespace {

struct FmtOptions {
  std::string input;
  std::string output;
  bool check = false;
};

int RunFmt(const FmtOptions& o) {
  std::string text, reason;
  // The reason names the file and, for an oversized one, the limit (the parser's P000 cap).
  if (!ReadFileLimited(o.input, kMaxShaderBytes, &text, &reason)) return UsageError(reason);
  const ParseResult parsed = Parse(text, o.input);
  for (const auto& d : parsed.diagnostics) fmt::print(stderr, "{}\n", FormatDiagnostic(d, text));
  if (!parsed.program) return kExitCheckFailed;  // an invalid shader, as `ps1x check` says
  const std::string canonical = Print(*parsed.program);
  if (o.check) {
    if (canonical == text) return kExitOk;
    fmt::print(stderr, "ps1x: '{}' is not in canonical form (run `ps1x fmt` to see it)\n", o.input);
    return kExitCheckFailed;
  }
  if (o.output.empty() || o.output == "-") {
    fmt::print("{}", canonical);
    return kExitOk;
  }
  const std::string error = WriteFileAtomic(o.output, canonical);
  if (!error.empty()) return UsageError(error);  // names the file
  return kExitOk;
}

}  // namespace

void RegisterFmtCommand(CLI::App& app, CliState& state) {
  auto* cmd = app.add_subcommand("fmt", "Print a ps.1.x shader in canonical form");
  auto o = std::make_shared<FmtOptions>();
  cmd->add_option("FILE", o->input, "Shader source (.psh)")->required();
  cmd->add_option("-o,--output", o->output, "Write the canonical text here (atomically)");
  cmd->add_flag("--check", o->check,
                "Print nothing; exit 1 if FILE is not already in canonical form");
  cmd->callback([&state, o] { state.exit_code = RunFmt(*o); });
}

}  // namespace ps1x::cli
