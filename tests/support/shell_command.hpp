#pragma once
// Running a command line through the shell as a user would type it, its output (standard
// output and error, when the command redirects 2>&1) captured whole.
#include <sys/wait.h>

#include <cstdio>
#include <string>

namespace hexplorer::test {

/// The command's wait status (WIFEXITED/WEXITSTATUS), its output in `out`; -1 when the
/// shell could not be started.
inline int run_shell(const std::string& cmd, std::string& out) {
  out.clear();
  FILE* p = ::popen(cmd.c_str(), "r");
  if (p == nullptr) return -1;
  char buf[512];
  while (std::fgets(buf, sizeof buf, p)) out += buf;
  return ::pclose(p);
}

}  // namespace hexplorer::test
