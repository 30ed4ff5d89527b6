#include "farm/journal.h"

#include <algorithm>
#include <filesystem>

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <sstream>

#include "farm/files.h"

namespace bulbfarm::farm {

void Journal::append(const std::string& event, Json fields) const {
  Json line;
  line["time"] = utc_timestamp();
  line["event"] = event;
  for (auto& [key, value] : fields.items()) line[key] = value;
  // Paths and worker messages are bytes from outside, not necessarily UTF-8: replace what is invalid
  // (U+FFFD) rather than throw, which would end the scheduler's loop in the middle of a job.
  const std::string text = line.dump(-1, ' ', false, Json::error_handler_t::replace) + "\n";
  const auto fail = [&](int err) {
    return OutputError("cannot append to the journal " + path_ + ": " + std::strerror(err),
                       "check that the job directory is writable and the disk is not full");
  };
  const int fd = ::open(path_.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) throw fail(errno);
  ssize_t n;
  do n = ::write(fd, text.data(), text.size());
  while (n < 0 && errno == EINTR);
  const int write_err = errno;
  if (n != static_cast<ssize_t>(text.size())) {
    ::close(fd);
    throw fail(n < 0 ? write_err : ENOSPC);
  }
  ::fsync(fd);
  ::close(fd);
}

std::vector<Json> read_journal(const std::string& path) {
  std::vector<Json> events;
  if (!file_exists(path)) return events;
  std::istringstream in(read_file(path));
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    try {
      events.push_back(Json::parse(line));
    } catch (const Json::exception&) {
      // a torn line from a crash: skip it
    }
  }
  return events;
}

std::vector<Json> read_job_journals(const std::string& job_dir) {
  std::vector<Json> events = read_journal(job_dir + "/journal.jsonl");
  std::vector<std::string> tasks;
  std::error_code ec;
  for (std::filesystem::directory_iterator it(job_dir + "/slurm", ec), end; !ec && it != end;
       it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.rfind("journal-", 0) == 0) tasks.push_back(it->path().string());
  }
  std::sort(tasks.begin(), tasks.end());
  for (const std::string& t : tasks)
    for (Json& e : read_journal(t)) events.push_back(std::move(e));
  // ISO 8601 UTC times sort as strings.
  std::stable_sort(events.begin(), events.end(),
                   [](const Json& a, const Json& b) { return a.value("time", "") < b.value("time", ""); });
  return events;
}

}  // namespace bulbfarm::farm
