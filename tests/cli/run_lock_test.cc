// A run directory is held by one tstune at a time: a second lock is refused with the
// holder's pid, and the lock goes with its holder.
#include "cli/run_lock.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <memory>

#include "support/temp_dir.h"
#include "tstune/errors.h"

namespace tstune {
namespace {

TEST(RunLock, ASecondHolderIsRefusedNamingTheFirst) {
  test::TempDir dir;
  auto first = std::make_unique<RunLock>(dir.path().string());
  try {
    RunLock second(dir.path().string());
    FAIL() << "two locks on one run directory";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("in use by another tstune (pid " + std::to_string(::getpid()) + ")"));
  }
  first.reset();
  EXPECT_NO_THROW(RunLock again(dir.path().string()));
}

TEST(RunLock, APlantedLinkIsNotFollowed) {
  test::TempDir dir;
  std::filesystem::create_symlink(dir.path() / "elsewhere", dir.path() / ".lock");
  EXPECT_THROW(RunLock lock(dir.path().string()), IoError);
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "elsewhere"));
}

}  // namespace
}  // namespace tstune
