#include "farm/process.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <thread>

#include "base/error.h"
#include "farm/interrupt.h"

namespace bulbfarm::farm {

namespace fs = std::filesystem;

pid_t spawn_child(const ChildSpec& spec, const std::string& what) {
  std::vector<std::string> args = spec.argv;
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) throw failure("cannot start " + what + ": " + std::strerror(errno));
  if (pid > 0) return pid;
  // The child: only async-signal-safe calls from here to exec.
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (::getppid() != parent) _exit(127);  // the parent died before prctl took hold
  if (spec.own_process_group) ::setpgid(0, 0);
  if (spec.nice) ::setpriority(PRIO_PROCESS, 0, spec.nice);
  const int null_fd = ::open("/dev/null", O_RDWR);
  const int streams[3] = {spec.in, spec.out, spec.err};
  for (int fd = 0; fd < 3; ++fd) {
    if (streams[fd] == kInherit) continue;
    const int from = streams[fd] == kDevNull ? null_fd : streams[fd];
    if (from >= 0) ::dup2(from, fd);
  }
  for (const int sig : {SIGINT, SIGTERM, SIGPIPE}) ::signal(sig, SIG_DFL);
  sigset_t none;
  sigemptyset(&none);
  ::sigprocmask(SIG_SETMASK, &none, nullptr);
  ::execv(argv[0], argv.data());
  _exit(127);
}

// Runs `program args...` with stdout captured and stderr appended to `log_path`. Honours SIGINT/SIGTERM
// (the child is killed and Error(kInterrupted) thrown).
ProcessResult run_tool(const std::string& program, const std::vector<std::string>& args,
                       const std::string& log_path_or_empty) {
  // Without a log, stderr goes to an unlinked temporary file and comes back as `err` (a second pipe would
  // need poll() to never block the child on a full stderr).
  std::string log_path = log_path_or_empty;
  int err_fd = -1;
  if (log_path.empty()) {
    char name[] = "/tmp/bulbfarm-stderr-XXXXXX";
    err_fd = ::mkostemp(name, O_CLOEXEC);
    if (err_fd < 0) throw failure(std::string("cannot create a temporary file: ") + std::strerror(errno));
    ::unlink(name);
    log_path = "/proc/self/fd/" + std::to_string(err_fd);
  }
  int out_pipe[2];
  if (::pipe2(out_pipe, O_CLOEXEC) != 0)
    throw failure(std::string("cannot create a pipe: ") + std::strerror(errno));
  const int log_fd = ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  std::vector<std::string> all = {program};
  all.insert(all.end(), args.begin(), args.end());
  if (log_fd >= 0 && err_fd < 0) {  // a log says what ran; captured stderr is the tool's own words only
    std::string command = "$";
    for (const std::string& a : all) command += " " + a;
    command += "\n";
    [[maybe_unused]] ssize_t n = ::write(log_fd, command.data(), command.size());
  }
  ChildSpec spec;
  spec.argv = all;
  spec.out = out_pipe[1];
  spec.err = log_fd >= 0 ? log_fd : kDevNull;
  pid_t pid = -1;
  try {
    // A tool is killed when bulbfarm is interrupted (below); when bulbfarm is killed, the kernel does it.
    // Otherwise an ffmpeg outlives a killed farm and goes on writing into the job directory.
    pid = spawn_child(spec, program);
  } catch (const Error&) {
    ::close(out_pipe[0]);
    ::close(out_pipe[1]);
    if (log_fd >= 0) ::close(log_fd);
    if (err_fd >= 0) ::close(err_fd);
    throw;
  }
  ::close(out_pipe[1]);
  if (log_fd >= 0) ::close(log_fd);
  ProcessResult result;
  char buffer[4096];
  for (;;) {
    const ssize_t n = ::read(out_pipe[0], buffer, sizeof buffer);
    if (n > 0) {
      result.out.append(buffer, static_cast<size_t>(n));
      continue;
    }
    if (n < 0 && errno == EINTR && !InterruptGuard::interrupted()) continue;
    break;
  }
  ::close(out_pipe[0]);
  for (;;) {
    if (InterruptGuard::interrupted()) ::kill(pid, SIGKILL);
    const pid_t r = ::waitpid(pid, &result.status, InterruptGuard::interrupted() ? 0 : WNOHANG);
    if (r == pid) break;
    if (r < 0 && errno != EINTR) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (err_fd >= 0) {
    char buffer[4096];
    ssize_t n;
    ::lseek(err_fd, 0, SEEK_SET);
    while ((n = ::read(err_fd, buffer, sizeof buffer)) > 0) result.err.append(buffer, static_cast<size_t>(n));
    ::close(err_fd);
  }
  if (InterruptGuard::interrupted())
    throw Error(ExitCode::kInterrupted,
                "interrupted while " + fs::path(program).filename().string() + " was running",
                "the frames are kept; run 'bulbfarm resume DIR' to make the video");
  return result;
}

int exit_code_of(int status) {
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return -1;
}

namespace {
std::string& tools_dir() {
  static std::string dir;
  return dir;
}
}  // namespace

void set_tools_dir(const std::string& dir) { tools_dir() = dir; }

std::string executable_beside_this(const std::string& name) {
  if (!tools_dir().empty()) return tools_dir() + "/" + name;
  std::vector<char> buf(4096);
  const ssize_t n = ::readlink("/proc/self/exe", buf.data(), buf.size() - 1);
  if (n <= 0) throw failure(std::string("cannot find this executable's directory: ") + std::strerror(errno));
  const std::string self(buf.data(), static_cast<size_t>(n));
  return self.substr(0, self.rfind('/') + 1) + name;
}

}  // namespace bulbfarm::farm
