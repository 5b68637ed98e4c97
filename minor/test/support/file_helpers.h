// Reading files back, and writing them as if the disk were full.
#pragma once

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <fstream>
#include <sstream>
#include <string>

inline std::string readFile(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

/// Runs `body` in a child whose files may grow to `limit` bytes at most (a full
/// disk, as far as the writer can tell); returns the child's exit status.
template <typename F>
int withFileSizeLimit(rlim_t limit, F body) {
  const pid_t pid = fork();
  if (pid == 0) {
    std::signal(SIGXFSZ, SIG_IGN);  // a failed write, not a killed process
    struct rlimit rl = {limit, limit};
    setrlimit(RLIMIT_FSIZE, &rl);
    _exit(body() ? 0 : 1);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// Writes `text` to `path`; returns the path.
inline std::string writeTextFile(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
  return path;
}
