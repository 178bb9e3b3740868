#include "batch_run.h"

#include "curv/core/error.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

extern char** environ;

namespace curv::app::batch {

Child spawn_child(const std::vector<std::string>& argv) {
  Child c;
  c.stderr_fd = ::memfd_create("curv-batch-stderr", MFD_CLOEXEC);
  if (c.stderr_fd < 0)
    throw OutputError(std::string("cannot create a task's error log: ") + std::strerror(errno));
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_adddup2(&fa, c.stderr_fd, 2);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t none;
  sigemptyset(&none);
  posix_spawnattr_setsigmask(&attr, &none);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK);
  const int rc = ::posix_spawn(&c.pid, "/proc/self/exe", &fa, &attr, args.data(), environ);
  posix_spawnattr_destroy(&attr);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) {
    ::close(c.stderr_fd);
    throw OutputError(std::string("cannot start a task process: ") + std::strerror(rc));
  }
  return c;
}

namespace {
bool reap(Ended& ended, int flags) {
  int status = 0;
  rusage ru{};
  pid_t pid;
  do {
    pid = ::wait4(-1, &status, flags, &ru);
  } while (pid < 0 && errno == EINTR && !(flags & WNOHANG));
  if (pid <= 0) return false;
  ended.pid = pid;
  ended.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  ended.peak_rss_kib = ru.ru_maxrss;
  return true;
}
}  // namespace

bool reap_child(Ended& ended) { return reap(ended, WNOHANG); }
bool wait_child(Ended& ended) { return reap(ended, 0); }

std::string signal_name(int sig) {
  const char* abbrev = ::sigabbrev_np(sig);
  return abbrev ? std::string("SIG") + abbrev : "signal " + std::to_string(sig);
}

void close_stderr(int stderr_fd) {
  if (stderr_fd >= 0) ::close(stderr_fd);
}

std::string failure_message(int stderr_fd, int exit_code) {
  std::string text;
  const off_t size = ::lseek(stderr_fd, 0, SEEK_END);
  if (size > 0) {
    const off_t from = std::max<off_t>(0, size - 8192);
    text.resize(static_cast<size_t>(size - from));
    const ssize_t n = ::pread(stderr_fd, text.data(), text.size(), from);
    text.resize(n > 0 ? static_cast<size_t>(n) : 0);
  }
  close_stderr(stderr_fd);
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r' || text.back() == ' '))
    text.pop_back();
  const size_t nl = text.find_last_of("\r\n");
  std::string line = nl == std::string::npos ? text : text.substr(nl + 1);
  for (const char* prefix : {"curv: error: ", "curv: "})
    if (line.rfind(prefix, 0) == 0) {
      line = line.substr(std::strlen(prefix));
      break;
    }
  if (exit_code > 128) {
    const int sig = exit_code - 128;
    std::string why = "killed by " + signal_name(sig);
    if (sig == SIGKILL) why += " (out of memory?)";
    return line.empty() ? why : why + ": " + line;
  }
  return line.empty() ? "exit code " + std::to_string(exit_code) : line;
}

}  // namespace curv::app::batch
