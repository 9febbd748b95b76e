// Files appear whole or not at all: written to a fresh temporary beside the target
// (mkstemp: never an existing file, never through a link), synced, then renamed over it
// (rename is atomic within a file system), and the directory synced so that the rename
// survives a crash. Every failure is an IoError naming the path and errno's reason.
#pragma once

#include <string>

namespace tstune {

// Throws IoError when the file cannot be written, or when path is a symbolic link.
void WriteFileAtomically(const std::string& path, const std::string& content);

// Creates the directory and its parents; throws IoError on failure or when path exists
// and is not a directory.
void CreateDirectories(const std::string& path);

// Throws IoError when path is a symbolic link (a run directory is committed to git, and
// a planted link would make tstune or gnuplot write outside it).
void RefuseSymlink(const std::string& path);
// The same for every entry of a directory (not recursive).
void RefuseSymlinksIn(const std::string& directory);

}  // namespace tstune
