#pragma once
/// \file ready_fd.hpp
/// Readiness notification (the convention of s6's notification-fd): given `--ready-fd N`, a
/// process writes "ready\n" to descriptor N and closes it once it is on the bus — its CAN
/// sockets bound and filtered, so every frame sent from then on reaches it.  A test reads
/// that line instead of sleeping for a guessed start-up time; a process that dies first
/// closes the descriptor unwritten, and the reader sees end-of-file.  Set-up code only.
#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <string>

namespace hexplorer::apps {

/// At start-up, for `--ready-fd fd`: it must be open for writing.  Marked close-on-exec, so
/// nothing the process starts holds it open.
inline bool check_ready_fd(int fd, std::string& why) {
  const int flags = ::fcntl(fd, F_GETFL);
  if (flags < 0) {
    why = "--ready-fd " + std::to_string(fd) + ": " + std::strerror(errno) + " (give the process that descriptor, e.g. " +
          std::to_string(fd) + ">FIFO)";
    return false;
  }
  if ((flags & O_ACCMODE) == O_RDONLY) {
    why = "--ready-fd " + std::to_string(fd) + ": open for reading only (it must be open for writing)";
    return false;
  }
  ::fcntl(fd, F_SETFD, FD_CLOEXEC);
  return true;
}

/// Writes "ready\n" to `fd` and closes it (nothing for fd < 0).  A reader that went away is
/// no error of the process: SIGPIPE is ignored for the write.
inline void notify_ready(int fd) {
  if (fd < 0) return;
  struct sigaction ignore {}, old {};
  ignore.sa_handler = SIG_IGN;
  sigemptyset(&ignore.sa_mask);
  sigaction(SIGPIPE, &ignore, &old);
  static constexpr char kLine[] = "ready\n";
  ssize_t n = 0;
  do n = ::write(fd, kLine, sizeof kLine - 1);
  while (n < 0 && errno == EINTR);
  sigaction(SIGPIPE, &old, nullptr);
  ::close(fd);
}

}  // namespace hexplorer::apps
