#include "farm/files.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "base/publish.h"
#include "base/sha1.h"

namespace bulbfarm::farm {

namespace fs = std::filesystem;

namespace {

const char* const kWritableHint =
    "check that the directory exists and is writable and that the disk is not full; the job can be resumed "
    "with "
    "'bulbfarm resume DIR' once it is";

std::string errno_text(int err) { return std::strerror(err); }

}  // namespace

void publish_file(const std::string& path, const std::string& contents) {
  try {
    publish_bytes(path, contents, Durability::kSynced);
  } catch (const Error& e) {
    if (e.code() != ExitCode::kFailure) throw;
    throw OutputError(e.what(), kWritableHint);
  }
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw failure("cannot read " + path + ": " + errno_text(errno));
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw failure("cannot read " + path);
  return ss.str();
}

bool file_exists(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

void ensure_directory(const std::string& path) {
  std::error_code ec;
  fs::create_directories(path, ec);
  if (ec) throw OutputError("cannot create directory " + path + ": " + ec.message(), kWritableHint);
  if (!fs::is_directory(path, ec)) throw OutputError(path + " exists and is not a directory", kWritableHint);
}

void check_writable(const std::string& dir, uint64_t bytes_needed) {
  if (::access(dir.c_str(), W_OK | X_OK) != 0)
    throw OutputError("cannot write to " + dir + ": " + errno_text(errno), kWritableHint);
  struct statvfs vfs;
  if (::statvfs(dir.c_str(), &vfs) != 0) return;  // no figure to check against; the writes will tell
  const uint64_t available = static_cast<uint64_t>(vfs.f_bavail) * vfs.f_frsize;
  if (available < bytes_needed)
    throw OutputError("not enough space in " + dir + ": " + std::to_string(available / 1024) +
                          " KiB free, a frame needs about " + std::to_string(bytes_needed / 1024) + " KiB",
                      kWritableHint);
}

namespace {

// pid 0: the temporary files of every process.
std::vector<std::string> sweep(const std::string& dir, int pid) {
  std::vector<std::string> removed;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (pid == 0 ? !is_temp_name(name) : !is_temp_name_of(name, pid)) continue;
    std::error_code rm;
    if (fs::remove(it->path(), rm)) removed.push_back(name);
  }
  return removed;
}

}  // namespace

std::vector<std::string> sweep_temp_files(const std::string& dir) { return sweep(dir, 0); }

std::vector<std::string> sweep_temp_files_of(const std::string& dir, int pid) { return sweep(dir, pid); }

// Records keep SHA-1s in lower-case hex.
std::string sha1_hex(const std::string& bytes) { return sha1_digest(bytes, HexCase::kLower); }

std::string file_sha1(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw failure("cannot read " + path + ": " + errno_text(errno));
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};  // also when SHA-1 throws
  Sha1 sha;
  unsigned char buffer[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw failure("cannot read " + path + ": " + errno_text(errno));
    if (n == 0) break;
    sha.update(buffer, static_cast<size_t>(n));
  }
  return sha.finish(HexCase::kLower);
}

std::string utc_timestamp() {
  const auto now = std::chrono::system_clock::now();
  const std::time_t seconds = std::chrono::system_clock::to_time_t(now);
  const auto millis =
      std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() % 1000;
  std::tm tm{};
  gmtime_r(&seconds, &tm);
  char text[40];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%S", &tm);
  char out[48];
  std::snprintf(out, sizeof out, "%s.%03dZ", text, static_cast<int>(millis));
  return out;
}

}  // namespace bulbfarm::farm
