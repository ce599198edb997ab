// What the command-line tests share: running a shell command or the turnlab binary
// (TURNLAB_CLI, defined by tests/app/CMakeLists.txt) and reading a file back.
#pragma once

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace turnlab::testing {

struct Result {
  int exit_code = -1;
  std::string output;  // stdout and stderr
};

/// Runs `cmd` in the shell, stderr folded into stdout; exit_code -1 when it did not exit.
inline Result Shell(const std::string& cmd) {
  Result r;
  FILE* pipe = popen((cmd + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return r;
  std::array<char, 4096> buf;
  std::size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), pipe)) > 0) r.output.append(buf.data(), n);
  const int status = pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

/// Runs the turnlab binary with `args`.
inline Result Cli(const std::string& args) { return Shell(std::string(TURNLAB_CLI) + " " + args); }

/// The whole content of the file at `p` ("" when it cannot be read).
inline std::string Slurp(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

}  // namespace turnlab::testing
