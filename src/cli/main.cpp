// ps1x: the command-line entry point. Exit codes: 0 success, 1 check failed, 2 usage/input error.
#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <exception>
#include <new>

#include "cli/commands.h"
#include "common/heap.h"

namespace ps1x::cli {

namespace {

// CLI11's message as one line; "A subcommand is required" names what was given and what exists.
std::string ParseErrorLine(CLI::App& app, const CLI::ParseError& e) {
  std::string what = e.what();
  CLI::App* cur = &app;
  while (!cur->get_subcommands().empty()) cur = cur->get_subcommands().front();
  if (what.rfind("A subcommand is required", 0) == 0) {
    std::string names;
    for (CLI::App* sub : cur->get_subcommands([](CLI::App*) { return true; }))
      names += (names.empty() ? "" : ", ") + sub->get_name();
    std::vector<std::string> rest = cur->remaining();
    what = rest.empty() ? fmt::format("{}: expected a subcommand ({})", cur->get_name(), names)
                        : fmt::format("{}: unknown subcommand '{}'; expected one of: {}",
                                      cur->get_name(), rest.front(), names);
  }
  std::replace(what.begin(), what.end(), '\n', ' ');
  while (!what.empty() && what.back() == ' ') what.pop_back();
  return what + " (see --help)";
}

}  // namespace

int UsageError(const std::string& reason) {
  fmt::print(stderr, "ps1x: error: {}\n", reason);
  return kExitUsage;
}

}  // namespace ps1x::cli

int main(int argc, char** argv) {
  using namespace ps1x::cli;
  ps1x::KeepLargeBuffersInHeap();
  CLI::App app{
      "ps1x: DirectX 8 pixel shaders (ps.1.1-1.4) run the way 2001 hardware ran them:\n"
      "fixed-point registers, clamping at every stage, on an offscreen OpenGL stack."};
  app.set_version_flag("--version", std::string("ps1x ") + PS1X_VERSION);
  app.require_subcommand(1);
  app.fallthrough(false);
  CliState state;
  state.argv.assign(argv, argv + argc);
#define PS1X_COMMAND(fn) fn(app, state);
#include "cli/commands.def"
#undef PS1X_COMMAND
  int code;
  try {
    app.parse(argc, argv);
    code = state.exit_code;
  } catch (const CLI::CallForHelp& e) {
    code = app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    code = app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    code = app.exit(e);
  } catch (const CLI::ParseError& e) {
    code = UsageError(ParseErrorLine(app, e));
  } catch (const std::bad_alloc&) {
    code = UsageError(
        "out of memory: the frame, texture or table asked for is too large for this machine "
        "(try a smaller --size)");
  } catch (const std::exception& e) {
    fmt::print(stderr, "ps1x: internal error: {}\n", e.what());
    code = ps1x::kExitUsage;
  }
  // Output that never reached its file or pipe (a full disk, a closed pipe, /dev/full) is an
  // error, not a success.
  if (std::fflush(stdout) != 0 || std::ferror(stdout)) {
    std::fprintf(stderr, "ps1x: error: cannot write the output to stdout: %s\n",
                 std::strerror(errno));
    return ps1x::kExitUsage;
  }
  return code;
}
