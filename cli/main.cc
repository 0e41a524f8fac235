// The graspscore command: argument parsing and calls into the libraries.
#include <unistd.h>

#include <csignal>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>

#include "analyzer/error.h"
#include "cli/command.h"

namespace graspscore::cli {
namespace {

std::map<std::string, CommandAdder>& Registry() {
  static std::map<std::string, CommandAdder> registry;
  return registry;
}

}  // namespace

bool RegisterCommand(const char* name, CommandAdder adder) {
  Registry()[name] = adder;
  return true;
}

bool StderrIsTerminal() { return isatty(STDERR_FILENO) != 0; }

}  // namespace graspscore::cli

int main(int argc, char** argv) {
  using namespace graspscore;
  // A write beyond the file-size limit fails (and is reported) instead of killing the process.
  std::signal(SIGXFSZ, SIG_IGN);
  CLI::App app{
      "graspscore: stable lifting and sliding grasps for a parallel gripper, analysed with\n"
      "the thesis' torque model and checked with MuJoCo rollouts."};
  app.require_subcommand(1);
  cli::Runner run;
  for (const auto& [name, adder] : cli::Registry()) adder(app, run);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  try {
    return run ? run() : 2;
  } catch (const InputError& e) {
    std::cerr << "graspscore: error: " << e.what() << '\n';
    return 2;
  } catch (const nlohmann::json::exception& e) {
    std::cerr << "graspscore: error: bad JSON value: " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "graspscore: internal error: " << e.what() << '\n';
    return 1;
  }
}
