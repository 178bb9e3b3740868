#pragma once
// The worker processes of `curv batch`: each item runs as a child process of the same `curv`
// executable with the task's own command line, so a crash or an out-of-memory kill ends that
// item only, its peak memory is the child's (wait4), and its outputs are those of the single
// command by construction.
#include <sys/types.h>

#include <string>
#include <vector>

namespace curv::app::batch {

//! A running item: its process and the memory file that collects its standard error.
struct Child {
  pid_t pid = -1;
  int stderr_fd = -1;
};

//! Starts /proc/self/exe with `argv` (argv[0] included): standard input and output /dev/null,
//! standard error an anonymous memory file, the signal mask empty. \throw OutputError when the
//! process cannot be started.
Child spawn_child(const std::vector<std::string>& argv);

//! How a child ended.
struct Ended {
  pid_t pid = -1;
  int exit_code = 0;           //!< its exit code, or 128 + N when killed by signal N
  long long peak_rss_kib = 0;  //!< ru_maxrss
};

//! Reaps one child that has ended, without waiting; false when none has.
bool reap_child(Ended& ended);
//! Waits for one child to end; false when there is none.
bool wait_child(Ended& ended);

//! The message of a child that failed: the last line of its standard error (without the
//! "curv: error: " prefix), or what ended it. Closes `stderr_fd`.
std::string failure_message(int stderr_fd, int exit_code);
//! Closes a child's standard error file unread.
void close_stderr(int stderr_fd);

//! The name of signal `sig` ("SIGKILL").
std::string signal_name(int sig);

}  // namespace curv::app::batch
