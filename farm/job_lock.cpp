#include "farm/job_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>

#include "farm/files.h"

namespace bulbfarm::farm {

namespace {

int read_pid(int fd) {
  char text[32] = {};
  const ssize_t n = ::pread(fd, text, sizeof text - 1, 0);
  return n > 0 ? std::atoi(text) : 0;
}

}  // namespace

JobLock::JobLock(const std::string& path) {
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0)
    throw OutputError("cannot create " + path + ": " + std::strerror(errno),
                      "check that the job directory is writable");
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int holder = read_pid(fd_);
    ::close(fd_);
    fd_ = -1;
    throw bad_input(
        "another bulbfarm (pid " + std::to_string(holder) + ") is running this job (" + path + " is locked)",
        "wait for it, stop it (Ctrl-C or kill " + std::to_string(holder) + "), or use another --job DIR");
  }
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd_, 0) == 0) {
    [[maybe_unused]] ssize_t n = ::pwrite(fd_, pid.data(), pid.size(), 0);
  }
}

JobLock::~JobLock() {
  if (fd_ < 0) return;
  // The file names its holder only while it is held: a farm that has let go has nothing left to protect, so
  // a signal between here and its exit (after its handlers are gone) must not look like one that ended a
  // farm in the middle of its work (the chaos test tells the two apart by this pid).
  [[maybe_unused]] const int ignored = ::ftruncate(fd_, 0);
  ::close(fd_);  // closing drops the flock
}

int lock_holder(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return 0;
  int holder = 0;
  if (::flock(fd, LOCK_SH | LOCK_NB) != 0)
    holder = std::max(1, read_pid(fd));
  else
    ::flock(fd, LOCK_UN);
  ::close(fd);
  return holder;
}

}  // namespace bulbfarm::farm
