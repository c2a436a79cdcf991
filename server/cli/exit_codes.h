// How every sam main ends (docs/ERRORS.md): 0 done, 2 for bad flags, configs or model files (what the
// user can fix by changing the command line), 1 for anything else; sam_learner 130 when interrupted.
// CLI11's own codes for a bad flag (105, 106, 109, ...) are folded into 2 here.
#pragma once

#include <CLI/CLI.hpp>

#include <exception>
#include <optional>
#include <stdexcept>

namespace sam::cli {

inline constexpr int kExitSuccess = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitBadInput = 2;
inline constexpr int kExitInterrupted = 130;

// Parses the command line. Returns the code to exit with when the program should stop here: 0 after
// --help, kExitBadInput after a bad flag (CLI11's message printed); std::nullopt to go on.
inline std::optional<int> ParseFlags(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    return app.exit(error) == 0 ? kExitSuccess : kExitBadInput;
  }
  return std::nullopt;
}

// The exit code for an exception that reached main: bad input (every library's input errors derive
// from std::invalid_argument: sim::ConfigError, LearnerConfigError, ...) is kExitBadInput.
inline int ExitCodeFor(const std::exception& error) {
  return dynamic_cast<const std::invalid_argument*>(&error) != nullptr ? kExitBadInput : kExitFailure;
}

}  // namespace sam::cli
