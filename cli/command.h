// Subcommand registry of the graspscore command line. Each cli/cmd_<name>.cc registers
// itself with GRASPSCORE_COMMAND; main.cc parses and runs the chosen one.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <string>

namespace graspscore::cli {

// What a subcommand does once its arguments are parsed; returns the exit code.
using Runner = std::function<int()>;

// Adds a subcommand to `app` and sets `run` to its action when it is selected.
using CommandAdder = void (*)(CLI::App& app, Runner& run);

// Registers a subcommand adder under a name (for ordering in --help).
bool RegisterCommand(const char* name, CommandAdder adder);

// True when stderr is a terminal (progress is shown only then).
bool StderrIsTerminal();

}  // namespace graspscore::cli

#define GRASPSCORE_COMMAND(name, adder) \
  [[maybe_unused]] static const bool graspscore_registered_##adder = \
      ::graspscore::cli::RegisterCommand(name, adder)
