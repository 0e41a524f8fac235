// Runs the graspscore command for the command-line tests.
#pragma once

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace graspscore::testing {

// What a run of the command gave.
struct Result {
  int code;
  std::string output;  // stdout and stderr together
};

// Runs the graspscore command with `args` (after the shell commands `before`, e.g. a ulimit).
inline Result RunCli(const std::string& args, const std::string& before = "") {
  const std::string cmd = before + std::string(GRASPSCORE_EXE) + " " + args + " 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (pipe != nullptr && fgets(buf.data(), buf.size(), pipe) != nullptr) out += buf.data();
  const int status = pipe != nullptr ? pclose(pipe) : -1;
  return {WEXITSTATUS(status), out};
}

}  // namespace graspscore::testing
