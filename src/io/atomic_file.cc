#include "io/atomic_file.h"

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

}  // namespace

void RefuseSymlink(const std::string& path) {
  struct stat info;
  if (::lstat(path.c_str(), &info) == 0 && S_ISLNK(info.st_mode)) {
    throw IoError(path + ": is a symbolic link; tstune writes only real files inside its output directories");
  }
}

void WriteFileAtomically(const std::string& path, const std::string& content) {
  RefuseSymlink(path);
  // mkstemp creates a new file with O_EXCL: it never opens an existing file or follows a
  // link planted under the temporary's name.
  std::string temporary = path + ".tmp.XXXXXX";
  const int fd = ::mkstemp(temporary.data());
  if (fd < 0) Fail(path, "cannot create a file beside it", errno);
  const bool written = WriteAll(fd, content) && ::fchmod(fd, 0644) == 0 && ::fsync(fd) == 0;
  const int write_error = errno;
  const bool closed = ::close(fd) == 0;
  if (!(written && closed)) {
    std::remove(temporary.c_str());
    Fail(path, "cannot write", written ? errno : write_error);
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    const int error = errno;
    std::remove(temporary.c_str());
    Fail(path, "cannot write", error);
  }
  // Make the rename itself durable: it lives in the directory. Best effort: some file
  // systems cannot sync a directory, and the file is complete either way.
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  const int directory = ::open(parent.empty() ? "." : parent.c_str(), O_RDONLY | O_DIRECTORY);
  if (directory >= 0) {
    ::fsync(directory);
    ::close(directory);
  }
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
