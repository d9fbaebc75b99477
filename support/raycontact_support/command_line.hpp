#pragma once
// The programs' command lines (apps/, the harness) are parsed by CLI11: one way to finish a parse.
#include <cstdio>
#include <string>

#include <CLI/CLI.hpp>

namespace raycontact::support {

/// Parses argv into `app`. Returns -1 to go on; otherwise the exit status to return from main:
/// 0 after --help or --version (printed by CLI11), 2 after a usage error (printed to stderr as
/// "PROGRAM: what (see --help)").
inline int parse_command_line(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);
    std::fprintf(stderr, "%s: %s (see --help)\n", app.get_name().c_str(), e.what());
    return 2;
  }
  return -1;
}

}  // namespace raycontact::support
