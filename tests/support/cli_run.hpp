#pragma once
// Runs the built graspbench program with arguments (through the shell, stderr folded into stdout), or any
// command line, and returns its exit code and output; shared by the tests that check the command line end to end.
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace graspbench_test {

struct CliResult {
  int code = -1;  ///< exit status; -1 when it could not run or died of a signal
  std::string output;
};

/// Runs a shell command line; its stdout (and stderr, with `2>&1` in the line) is the output.
inline CliResult runCommand(const std::string& command) {
  CliResult r;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buf;
  while (size_t n = fread(buf.data(), 1, buf.size(), pipe)) r.output.append(buf.data(), n);
  const int status = pclose(pipe);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

inline CliResult runGraspbench(const std::string& args) {
  return runCommand(std::string(GRASPBENCH_BINARY_DIR) + "/graspbench " + args + " 2>&1");
}

}  // namespace graspbench_test
