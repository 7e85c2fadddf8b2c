#pragma once
// One campaign process per output folder: `grancal calibrate` holds an exclusive flock(2) on
// DIR/campaign.lock while it runs, so that a second one on the same folder (a --resume
// started while the first still runs, in another terminal or session) is refused before it
// runs anything, instead of running the same runs twice into the same run folders. The
// kernel releases the lock when the holder exits, however it ends (a kill -9 included), so a
// stale lock file never blocks a resume. The file holds the holder's pid and start time, for
// the refusal's message. The descriptor is close-on-exec: the runs a campaign starts do not
// hold its lock.
#include <filesystem>

namespace grancal::campaign {

class OutLock {
 public:
  // Takes the lock of the existing folder DIR, or throws grancal::Error naming DIR and the
  // process that holds it.
  static OutLock acquire(const std::filesystem::path& dir);
  OutLock(OutLock&& other) noexcept;
  OutLock& operator=(OutLock&& other) noexcept;
  OutLock(const OutLock&) = delete;
  OutLock& operator=(const OutLock&) = delete;
  ~OutLock();

 private:
  explicit OutLock(int fd) : fd_(fd) {}
  int fd_ = -1;
};

}  // namespace grancal::campaign
