// An exclusive lock on a run directory for as long as a tune works in it: a second
// tstune into the same directory is refused at once, naming the holder's pid, instead of
// interleaving its history lines with the first one's. The lock is flock(2) on DIR/.lock
// (released by the kernel when the holder exits, however it exits); the file holds the
// holder's pid for the message and stays behind (ignored by git).
#pragma once

#include <string>

namespace tstune {

class RunLock {
 public:
  // Throws ConfigError when another process holds the directory, IoError when the lock
  // file cannot be created.
  explicit RunLock(const std::string& directory);
  ~RunLock();
  RunLock(const RunLock&) = delete;
  RunLock& operator=(const RunLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace tstune
