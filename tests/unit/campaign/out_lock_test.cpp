#include "grancal/campaign/out_lock.hpp"

#include <gtest/gtest.h>

#include <optional>
#include <string>

#include "grancal/core/error.hpp"
#include "test_util.hpp"

namespace grancal::campaign {
namespace {

// flock(2) locks belong to an open file description, so a second acquire conflicts with the
// first even in one process, as a second `grancal calibrate` on the folder would.
TEST(OutLock, ASecondHolderIsRefusedWithTheFirstOnesPidUntilItLetsGo) {
  test::ScratchDir dir("out-lock");
  std::optional<OutLock> first(OutLock::acquire(dir.path()));
  try {
    OutLock::acquire(dir.path());
    FAIL() << "a second lock on one folder was granted";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(dir.path().string()), std::string::npos) << what;
    EXPECT_NE(what.find("in use by another grancal calibrate (pid "), std::string::npos) << what;
    EXPECT_NE(what.find("--resume"), std::string::npos) << what;
  }
  first.reset();  // the holder ends: the folder is free again, the stale file does not block
  EXPECT_NO_THROW(OutLock::acquire(dir.path()));
  OutLock moved = OutLock::acquire(dir.path());
  OutLock owner = std::move(moved);  // a moved lock is still held
  EXPECT_THROW(OutLock::acquire(dir.path()), Error);
}

TEST(OutLock, AMissingFolderIsAnError) {
  test::ScratchDir dir("out-lock-missing");
  EXPECT_THROW(OutLock::acquire(dir.path() / "nowhere"), Error);
}

}  // namespace
}  // namespace grancal::campaign
