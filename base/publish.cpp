#include "base/publish.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "base/error.h"
#include "base/temp_path.h"

namespace bulbfarm {
namespace fs = std::filesystem;
namespace {

// Where writing `path` must land: through symbolic links to the file they name (renaming onto a link would
// replace the link itself with a regular file), at most 40 links deep, as the kernel allows.
std::string through_links(std::string path) {
  for (int depth = 0; depth < 40; ++depth) {
    std::error_code ec;
    if (!fs::is_symlink(path, ec)) return path;
    const fs::path target = fs::read_symlink(path, ec);
    if (ec) return path;
    path = (target.is_absolute() ? target : fs::path(path).parent_path() / target).string();
  }
  throw bad_input("cannot write " + path + ": too many levels of symbolic links");
}

Error write_error(const std::string& path, int err) {
  return failure("cannot write " + path + ": " + std::strerror(err),
                 "check that the directory exists and is writable and that the disk is not full");
}

void fsync_path(const std::string& path, int flags, const std::string& name) {
  const int fd = ::open(path.c_str(), flags | O_CLOEXEC);
  if (fd < 0) throw write_error(name, errno);
  const int rc = ::fsync(fd);
  const int err = errno;
  ::close(fd);
  if (rc != 0) throw write_error(name, err);
}

}  // namespace

void publish_with(const std::string& requested, const std::function<void(const std::string&)>& write,
                  Durability durability) {
  if (fs::path(requested).filename().empty())
    throw bad_input("output path '" + requested + "' has no file name");
  const std::string path = through_links(requested);
  const std::string temp = temp_path_for(path);
  try {
    write(temp);
    if (durability == Durability::kSynced) fsync_path(temp, O_RDONLY, path);
    if (::rename(temp.c_str(), path.c_str()) != 0) {
      const int err = errno;
      if (err == EISDIR) throw failure("cannot write " + path + ": it is a directory");
      throw write_error(path, err);
    }
  } catch (...) {
    ::unlink(temp.c_str());
    throw;
  }
  if (durability == Durability::kSynced) {
    // Best effort: the rename has happened, and a directory that cannot be opened cannot be synced.
    const std::string dir = fs::path(path).parent_path().string();
    const int fd = ::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd >= 0) {
      ::fsync(fd);
      ::close(fd);
    }
  }
}

void publish_bytes(const std::string& path, const std::string& contents, Durability durability) {
  publish_with(
      path,
      [&](const std::string& temp) {
        const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
        if (fd < 0) throw write_error(path, errno);
        size_t done = 0;
        while (done < contents.size()) {
          const ssize_t n = ::write(fd, contents.data() + done, contents.size() - done);
          if (n < 0 && errno == EINTR) continue;
          if (n < 0) {
            const int err = errno;
            ::close(fd);
            throw write_error(path, err);
          }
          done += static_cast<size_t>(n);
        }
        if (::close(fd) != 0) throw write_error(path, errno);
      },
      durability);
}

}  // namespace bulbfarm
