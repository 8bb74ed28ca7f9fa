#pragma once
// One writer per run directory: `run`, `restart` and `run --overwrite` hold an exclusive flock(2)
// on RUN/run.lock for as long as they write, and the file names the holder ("host pid"), so that
// a second writer is refused with a message naming it. The kernel drops the lock when its
// process dies, however it dies; a lock file that still names a holder then is stale, and the
// next writer takes it over with a note.
#include <filesystem>
#include <string>

namespace sandflow::io {

class RunLock {
 public:
  /// Locks `dir`/run.lock (created if missing; `dir` must exist). InputError naming the holder's
  /// host and pid when another process holds it.
  explicit RunLock(const std::filesystem::path& dir);
  /// Clears the holder and releases the lock (the file stays: removing it would let a later
  /// writer lock a new file while an earlier one still holds the old one).
  ~RunLock();
  RunLock(RunLock&& other) noexcept;
  RunLock& operator=(RunLock&&) = delete;
  RunLock(const RunLock&) = delete;
  RunLock& operator=(const RunLock&) = delete;

  static std::filesystem::path file_of(const std::filesystem::path& dir) {
    return dir / "run.lock";
  }
  /// The note on a stale lock that was taken over ("" when the lock was free and clean).
  const std::string& takeover_note() const { return note_; }

 private:
  int fd_ = -1;
  std::string note_;
};

/// This machine's host name.
std::string host_name();

}  // namespace sandflow::io
