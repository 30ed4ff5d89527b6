// One farm per job directory: `run`/`resume` hold an exclusive flock() on DIR/job.lock for their lifetime
// (the kernel drops it when the process dies, so a crash never leaves a stale lock). The file holds the pid.
#pragma once

#include <string>

namespace bulbfarm::farm {

class JobLock {
 public:
  // Throws Error(kBadInput) naming the pid that holds it, or OutputError if the file cannot be created.
  explicit JobLock(const std::string& path);
  ~JobLock();
  JobLock(const JobLock&) = delete;
  JobLock& operator=(const JobLock&) = delete;

 private:
  int fd_ = -1;
};

// The pid of the farm that holds the lock, or 0 if none does.
int lock_holder(const std::string& path);

}  // namespace bulbfarm::farm
