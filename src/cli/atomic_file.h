// Files appear whole or not at all: written to a fresh temporary beside the target
// (mkstemp: never an existing file, never through a link), synced, then renamed over it
// (rename is atomic within a file system), and the directory synced so that the rename
// survives a crash. Every failure is an IoError naming the path and errno's reason.
#pragma once

#include <string>

namespace tstune {

// Throws IoError when the file cannot be written, or when path is a symbolic link.
void WriteFileAtomically(const std::string& path, const std::string& content);

// The same, written piece by piece (a long trajectory is never one string in memory):
// Write as often as needed, then Commit; a writer destroyed uncommitted leaves nothing.
class AtomicFileWriter {
 public:
  explicit AtomicFileWriter(const std::string& path);
  ~AtomicFileWriter();
  AtomicFileWriter(const AtomicFileWriter&) = delete;
  AtomicFileWriter& operator=(const AtomicFileWriter&) = delete;
  void Write(const std::string& text);
  void Commit();

 private:
  std::string path_, temporary_;
  int fd_ = -1;
};

// Creates the directory and its parents; throws IoError on failure or when path exists
// and is not a directory.
void CreateDirectories(const std::string& path);

// Throws IoError unless a file can be written at path: it does not exist yet or is a
// regular file (a FIFO, a device, a socket or a directory is never replaced by one), is
// no symbolic link, and its directory exists and is writable. The commands call it for
// every output before any work, so that a bad path costs no simulation.
void CheckOutputFile(const std::string& path);
// The same for a directory the command creates or writes into: absent, or a directory
// (not a link to one) that is writable.
void CheckOutputDirectory(const std::string& path);

// Throws IoError when path is a symbolic link (a run directory is committed to git, and
// a planted link would make tstune or gnuplot write outside it).
void RefuseSymlink(const std::string& path);
// The same for every entry of a directory (not recursive).
void RefuseSymlinksIn(const std::string& directory);

}  // namespace tstune
