#pragma once
// Running a command through the shell, as a user types it, and capturing what it prints.
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace adaptsph::testing {

/// `s` as one shell word, whatever characters it holds.
inline std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

struct ShellResult {
  int status = -1;     ///< the exit code; -1 when the command could not start or ended by a signal
  std::string output;  ///< what it wrote to stdout (and stderr, with 2>&1 in the command)
};

/// Runs `command` with /bin/sh and waits for it.
inline ShellResult run_shell(const std::string& command) {
  ShellResult r;
  FILE* p = popen(command.c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf;
  while (std::size_t n = fread(buf.data(), 1, buf.size(), p)) r.output.append(buf.data(), n);
  int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

}  // namespace adaptsph::testing
