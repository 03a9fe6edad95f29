// ps1x: the command-line entry point. Exit codes: 0 success, 1 check failed, 2 usage/input error.
#include <fmt/format.h>

#include <cstdio>
#include <exception>

#include "cli/commands.h"
#include "common/heap.h"

namespace ps1x::cli {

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
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);  // prints CLI11's message
    return ps1x::kExitUsage;
  } catch (const std::exception& e) {
    fmt::print(stderr, "ps1x: internal error: {}\n", e.what());
    return ps1x::kExitUsage;
  }
  return state.exit_code;
}
