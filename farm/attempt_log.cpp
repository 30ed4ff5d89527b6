#include "farm/attempt_log.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "farm/files.h"
#include "farm/job.h"

namespace bulbfarm::farm {

std::string partial_log_path(const std::string& log_path) { return log_path + ".part"; }

void finish_attempt_log(const std::string& log_path, std::string_view closing_line) {
  const std::string partial = partial_log_path(log_path);
  if (!closing_line.empty()) {
    const std::string target = file_exists(partial) ? partial : log_path;
    if (std::FILE* f = std::fopen(target.c_str(), "a")) {
      std::fprintf(f, "[%s] %.*s\n", utc_timestamp().c_str(), static_cast<int>(closing_line.size()),
                   closing_line.data());
      std::fclose(f);
    }
  }
  if (file_exists(partial)) ::rename(partial.c_str(), log_path.c_str());
}

namespace {

// The log's last line, without its "[timestamp] " and newline; empty if there is none.
std::string outcome_of(const std::string& log_path) {
  std::string text;
  try {
    text = read_file(log_path);
  } catch (const std::exception&) {
    return {};
  }
  while (!text.empty() && text.back() == '\n') text.pop_back();
  std::string line = text.substr(text.rfind('\n') == std::string::npos ? 0 : text.rfind('\n') + 1);
  if (line.size() > 2 && line[0] == '[' && line.find("] ") != std::string::npos)
    line.erase(0, line.find("] ") + 2);
  return line;
}

}  // namespace

int failed_attempts_before(const Job& job, int frame, int attempt) {
  int failed = 0;
  for (int k = 1; k < attempt; ++k) {
    const std::string log = job.log_path(frame, k);
    if (!file_exists(log)) continue;  // a number skipped, or a log deleted: nothing to count
    const std::string outcome = outcome_of(log);
    if (outcome.starts_with(kAttemptFailed) || outcome.starts_with(kSchedulerFailed)) ++failed;
  }
  return failed;
}

}  // namespace bulbfarm::farm
