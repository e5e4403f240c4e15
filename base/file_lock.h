// File: base/file_lock.h
//
// An exclusive advisory lock on a file (flock), held for the lifetime of the object, so that
// two processes never write one run's state or one results directory at once. The kernel
// drops the lock when the holder dies, however it dies (kill -9 included): a stale lock file
// never blocks a restart.
//
//   CTXRL_ASSIGN_OR_RETURN(FileLock lock, FileLock::Acquire(dir + "/.lock", "the sweep"));
#ifndef CTXRL_BASE_FILE_LOCK_H_
#define CTXRL_BASE_FILE_LOCK_H_

#include <string>

#include "absl/status/statusor.h"

namespace ctxrl {

class FileLock {
 public:
  // Takes the lock on `path` (created if missing) without waiting, and writes this process's
  // pid into it. FailedPrecondition naming `what`, the path and the holder's pid when another
  // process holds it; errno-based errors naming the path otherwise.
  static absl::StatusOr<FileLock> Acquire(const std::string& path, const std::string& what);

  FileLock(FileLock&& other) noexcept;
  FileLock& operator=(FileLock&& other) noexcept;
  FileLock(const FileLock&) = delete;
  FileLock& operator=(const FileLock&) = delete;
  ~FileLock();  // releases the lock (the file stays)

 private:
  explicit FileLock(int fd) : fd_(fd) {}
  int fd_ = -1;
};

}  // namespace ctxrl

#endif  // CTXRL_BASE_FILE_LOCK_H_
