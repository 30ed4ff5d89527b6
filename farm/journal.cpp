#include "farm/journal.h"

#include <algorithm>
#include <filesystem>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <sstream>

#include "farm/files.h"
#include "farm/json_text.h"
#include "renderer/scene/limits.h"

namespace bulbfarm::farm {
namespace {

struct EventName {
  JournalEvent event;
  const char* name;
};
constexpr EventName kEventNames[] = {
    {JournalEvent::kJobStarted, "job_started"},
    {JournalEvent::kJobResumed, "job_resumed"},
    {JournalEvent::kWorkerStarted, "worker_started"},
    {JournalEvent::kWorkerReplaced, "worker_replaced"},
    {JournalEvent::kFrameStarted, "frame_started"},
    {JournalEvent::kFrameDone, "frame_done"},
    {JournalEvent::kAttemptFailed, "attempt_failed"},
    {JournalEvent::kAttemptInterrupted, "attempt_interrupted"},
    {JournalEvent::kFrameRetried, "frame_retried"},
    {JournalEvent::kFrameFailed, "frame_failed"},
    {JournalEvent::kJobInterrupted, "job_interrupted"},
    {JournalEvent::kJobStopped, "job_stopped"},
    {JournalEvent::kJobFinished, "job_finished"},
    {JournalEvent::kVideoWritten, "video_written"},
    {JournalEvent::kVideoFailed, "video_failed"},
    {JournalEvent::kSlurmSubmitted, "slurm_submitted"},
    {JournalEvent::kSlurmCancelled, "slurm_cancelled"},
    {JournalEvent::kSlurmFinished, "slurm_finished"},
    {JournalEvent::kTaskStarted, "task_started"},
    {JournalEvent::kTaskFinished, "task_finished"},
};

}  // namespace

const char* journal_event_name(JournalEvent event) {
  for (const EventName& e : kEventNames)
    if (e.event == event) return e.name;
  return "unknown";  // unreachable: every enumerator is in the table
}

std::optional<JournalEvent> journal_event_of(const Json& line) {
  const auto it = line.find("event");
  if (it == line.end() || !it->is_string()) return std::nullopt;
  const std::string& name = it->get_ref<const std::string&>();
  for (const EventName& e : kEventNames)
    if (name == e.name) return e.event;
  return std::nullopt;
}

void Journal::append(JournalEvent event, Json fields) const {
  Json line;
  line["time"] = utc_timestamp();
  line["event"] = journal_event_name(event);
  for (auto& [key, value] : fields.items()) line[key] = value;
  // Paths and worker messages are bytes from outside, not necessarily UTF-8: replace what is invalid
  // (U+FFFD) rather than throw, which would end the scheduler's loop in the middle of a job.
  std::string text = line.dump(-1, ' ', false, Json::error_handler_t::replace) + "\n";
  const auto fail = [&](int err) {
    return OutputError("cannot append to the journal " + path_ + ": " + std::strerror(err),
                       "check that the job directory is writable and the disk is not full");
  };
  const int fd = ::open(path_.c_str(), O_RDWR | O_APPEND | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) throw fail(errno);
  // A crash mid-write leaves a torn last line without its newline: start on a fresh line, or this event
  // would be glued to the torn one and lost with it.
  struct stat st;
  char last = '\n';
  if (::fstat(fd, &st) == 0 && st.st_size > 0 && ::pread(fd, &last, 1, st.st_size - 1) == 1 && last != '\n')
    text.insert(text.begin(), '\n');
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

namespace {

// What is wrong with a parsed journal line, or "" if it is an event: an object with a string "event" and
// "time" (the merge sorts by it) and, where it names a frame, a frame number status can use.
std::string event_problem(const Json& e) {
  if (!e.is_object()) return "not a JSON object";
  for (const char* key : {"event", "time"})
    if (!e.contains(key) || !e.at(key).is_string()) return std::string("no string \"") + key + "\"";
  if (e.contains("frame")) {
    const Json& f = e.at("frame");
    if (!f.is_number_integer() || f.get<int64_t>() < 0 || f.get<int64_t>() > kMaxFrameNumber)
      return "\"frame\" is not a frame number";
  }
  return {};
}

}  // namespace

std::vector<Json> read_journal(const std::string& path, std::vector<std::string>* problems) {
  std::vector<Json> events;
  if (!file_exists(path)) return events;
  std::istringstream in(read_file(path));
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (line.empty()) continue;
    std::string problem;
    try {
      Json e = Json::parse(line);
      problem = event_problem(e);
      if (problem.empty()) {
        events.push_back(std::move(e));
        continue;
      }
    } catch (const Json::parse_error& e) {
      // An object only cut short (the parser ran out of input) is what a crash leaves mid-write; after a
      // resume it is no longer the last line. Nothing to warn about.
      if (line[0] == '{' && e.byte > line.size()) continue;
      problem = "not JSON (" + json_error_text(e) + ")";
    } catch (const Json::exception& e) {  // out_of_range: a number like 1e400 that no double holds
      problem = "not JSON (" + json_error_text(e) + ")";
    }
    if (problems)
      problems->push_back(path + ":" + std::to_string(number) + ": " + problem + "; line skipped");
  }
  return events;
}

std::vector<Json> read_job_journals(const std::string& job_dir, std::vector<std::string>* problems) {
  std::vector<Json> events = read_journal(job_dir + "/journal.jsonl", problems);
  std::vector<std::string> tasks;
  std::error_code ec;
  for (std::filesystem::directory_iterator it(job_dir + "/slurm", ec), end; !ec && it != end;
       it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.rfind("journal-", 0) == 0) tasks.push_back(it->path().string());
  }
  std::sort(tasks.begin(), tasks.end());
  for (const std::string& t : tasks)
    for (Json& e : read_journal(t, problems)) events.push_back(std::move(e));
  // ISO 8601 UTC times sort as strings.
  std::stable_sort(events.begin(), events.end(), [](const Json& a, const Json& b) {
    return a.at("time").get_ref<const std::string&>() < b.at("time").get_ref<const std::string&>();
  });
  return events;
}

}  // namespace bulbfarm::farm
