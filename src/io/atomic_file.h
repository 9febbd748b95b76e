// Files appear whole or not at all: written to a temporary beside the target, flushed,
// synced, then renamed over it (rename is atomic within a file system), and the directory
// synced so that the rename survives a crash.
#pragma once

#include <string>

namespace tstune {

// Throws std::runtime_error naming the path when the file cannot be written.
void WriteFileAtomically(const std::string& path, const std::string& content);

// Creates the directory and its parents; throws std::runtime_error on failure.
void CreateDirectories(const std::string& path);

}  // namespace tstune
