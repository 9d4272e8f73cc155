// Runs one of the project's command-line tools as a process from a test and captures its
// exit code, standard output and standard error. Not RT.
#pragma once

#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace concerto::test {

struct ToolRun {
  int exit_code = -1;  // -1 when the tool did not exit normally or could not start
  std::string out;
  std::string err;
};

inline std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// Runs `tool` with `args` through the shell; stderr goes to a file named after the
// current test so parallel tests do not share it.
inline ToolRun run_tool(const std::string& tool, const std::vector<std::string>& args) {
  // Strings are appended piecewise: GCC 12 -Wrestrict misfires on "literal" + std::string.
  std::string err_name = std::filesystem::path(tool).filename().string();
  err_name += '_';
  err_name += ::testing::UnitTest::GetInstance()->current_test_info()->name();
  err_name += ".err";
  const std::filesystem::path err_file = std::filesystem::path(::testing::TempDir()) / err_name;
  std::string command = shell_quote(tool);
  for (const std::string& a : args) {
    command += ' ';
    command += shell_quote(a);
  }
  command += " 2>";
  command += shell_quote(err_file.string());
  ToolRun r;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return r;
  char buffer[4096];
  std::size_t n = 0;
  while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) r.out.append(buffer, n);
  const int status = pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream err(err_file);
  r.err.assign(std::istreambuf_iterator<char>(err), std::istreambuf_iterator<char>());
  std::filesystem::remove(err_file);
  return r;
}

}  // namespace concerto::test
