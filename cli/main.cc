// The graspscore command: argument parsing and calls into the libraries.
#include <unistd.h>

#include <csignal>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>

#include "analyzer/command_files.h"
#include "analyzer/error.h"
#include "cli/command.h"
#include "validator/mpi_batch.h"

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

namespace {

// Runs the parsed command; every error is reported and becomes the exit code (on every rank of
// an MPI run: one failing rank ends them all, so none waits forever for it).
int RunCommand(const graspscore::cli::Runner& run) {
  using namespace graspscore;
  int code = 0;
  try {
    code = run ? run() : 2;
  } catch (const InputError& e) {
    std::cerr << "graspscore: error: " << e.what() << '\n';
    code = 2;
  } catch (const nlohmann::json::exception& e) {
    std::cerr << "graspscore: error: bad JSON value: " << e.what() << '\n';
    code = 2;
  } catch (const std::exception& e) {
    std::cerr << "graspscore: internal error: " << e.what() << '\n';
    code = 1;
  }
  if (code != 0) MpiSession::AbortAll(code);
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace graspscore;
  MpiSession mpi(&argc, &argv);  // MPI only when started by mpirun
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
  const CommandFiles files;  // the command's inputs, which no output may overwrite
  return RunCommand(run);
}
