#include "cli/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <system_error>

#include "tstune/errors.h"

namespace tstune {
namespace {

[[noreturn]] void Fail(const std::string& path, const std::string& what, int error) {
  throw IoError(path + ": " + what + " (" + std::strerror(error) + ")");
}

bool WriteAll(int fd, const std::string& content) {
  size_t done = 0;
  while (done < content.size()) {
    const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    done += static_cast<size_t>(n);
  }
  return true;
}

// "a FIFO", "a device", ...: what a path is when it is no regular file.
const char* KindOf(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode) || S_ISBLK(mode)) return "a device";
  if (S_ISSOCK(mode)) return "a socket";
  if (S_ISREG(mode)) return "a file";
  return "not a regular file";
}

// The directory a path's entry lives in: "." for a bare name.
std::string DirectoryOf(const std::string& path) {
  const std::string parent = std::filesystem::path(path).parent_path().string();
  return parent.empty() ? "." : parent;
}

void CheckDirectoryWritable(const std::string& directory, const std::string& path) {
  struct stat info;
  if (::stat(directory.c_str(), &info) != 0)
    Fail(path, "cannot be written: its directory " + directory + " is missing", errno);
  if (!S_ISDIR(info.st_mode)) throw IoError(path + ": cannot be written: " + directory + " is not a directory");
  if (::access(directory.c_str(), W_OK) != 0) Fail(path, "cannot be written in " + directory, errno);
}

}  // namespace

void RefuseSymlink(const std::string& path) {
  struct stat info;
  if (::lstat(path.c_str(), &info) == 0 && S_ISLNK(info.st_mode)) {
    throw IoError(path + ": is a symbolic link; tstune writes only real files inside its output directories");
  }
}

void CheckOutputFile(const std::string& path) {
  RefuseSymlink(path);
  struct stat info;
  if (::lstat(path.c_str(), &info) == 0 && !S_ISREG(info.st_mode)) {
    throw IoError(path + ": is " + std::string(KindOf(info.st_mode)) +
                  "; tstune writes only regular files (or a path that does not exist yet)");
  }
  CheckDirectoryWritable(DirectoryOf(path), path);
}

void CheckOutputDirectory(const std::string& path) {
  RefuseSymlink(path);
  struct stat info;
  if (::lstat(path.c_str(), &info) == 0) {
    if (!S_ISDIR(info.st_mode)) throw IoError(path + ": is " + std::string(KindOf(info.st_mode)) + ", not a directory");
    if (::access(path.c_str(), W_OK) != 0) Fail(path, "cannot be written", errno);
    return;
  }
  // Created with its parents: the nearest one that exists must take it.
  std::filesystem::path existing = std::filesystem::path(path).parent_path();
  while (!existing.empty() && ::lstat(existing.c_str(), &info) != 0) existing = existing.parent_path();
  CheckDirectoryWritable(existing.empty() ? "." : existing.string(), path);
}

AtomicFileWriter::AtomicFileWriter(const std::string& path) : path_(path), temporary_(path + ".tmp.XXXXXX") {
  CheckOutputFile(path);
  // mkstemp creates a new file with O_EXCL: it never opens an existing file or follows a
  // link planted under the temporary's name.
  fd_ = ::mkstemp(temporary_.data());
  if (fd_ < 0) Fail(path, "cannot create a file beside it", errno);
}

AtomicFileWriter::~AtomicFileWriter() {
  if (fd_ >= 0) {
    ::close(fd_);
    std::remove(temporary_.c_str());
  }
}

void AtomicFileWriter::Write(const std::string& text) {
  if (!WriteAll(fd_, text)) {
    const int error = errno;
    ::close(fd_);
    fd_ = -1;
    std::remove(temporary_.c_str());
    Fail(path_, "cannot write", error);
  }
}

void AtomicFileWriter::Commit() {
  const bool synced = ::fchmod(fd_, 0644) == 0 && ::fsync(fd_) == 0;
  const int sync_error = errno;
  const bool closed = ::close(fd_) == 0;
  fd_ = -1;
  if (!(synced && closed)) {
    std::remove(temporary_.c_str());
    Fail(path_, "cannot write", synced ? errno : sync_error);
  }
  if (std::rename(temporary_.c_str(), path_.c_str()) != 0) {
    const int error = errno;
    std::remove(temporary_.c_str());
    Fail(path_, "cannot write", error);
  }
  // Make the rename itself durable: it lives in the directory. Best effort: some file
  // systems cannot sync a directory, and the file is complete either way.
  const std::filesystem::path parent = std::filesystem::path(path_).parent_path();
  const int directory = ::open(parent.empty() ? "." : parent.c_str(), O_RDONLY | O_DIRECTORY);
  if (directory >= 0) {
    ::fsync(directory);
    ::close(directory);
  }
}

void WriteFileAtomically(const std::string& path, const std::string& content) {
  AtomicFileWriter file(path);
  file.Write(content);
  file.Commit();
}

void CreateDirectories(const std::string& path) {
  std::error_code error;
  std::filesystem::create_directories(path, error);
  if (error) throw IoError(path + ": cannot create directory (" + error.message() + ")");
  if (!std::filesystem::is_directory(path, error)) throw IoError(path + ": exists and is not a directory");
}

void RefuseSymlinksIn(const std::string& directory) {
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator(directory, error)) {
    if (entry.is_symlink(error)) RefuseSymlink(entry.path().string());
  }
}

}  // namespace tstune
