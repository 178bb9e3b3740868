// curv: robust curvature estimation on discretized surfaces (Kalogerakis et al. 2007) and the
// tools built on it. One executable, one subcommand per job.
#include "command_line.h"
#include "process_memory.h"

#include "curv/core/error.h"
#include "curv/io/atomic_file.h"

#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <iostream>
#include <new>

namespace {

// Ctrl-C or SIGTERM: remove temporary output files, so no partial file is ever left behind.
extern "C" void on_signal(int sig) {
  const char* paths[64];
  const int n = curv::pending_temp_files(paths, 64);
  for (int i = 0; i < n; ++i) ::unlink(paths[i]);
  ::_exit(128 + sig);
}

}  // namespace

int main(int argc, char** argv) {
  curv::process_memory::use_policy();
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::signal(SIGHUP, on_signal);

  using namespace curv::app;
  CommandLine cli;
  CLI::App& app = cli.app();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kOk : kUsage;
  }
  try {
    return cli.job().run ? cli.job().run() : kUsage;
  } catch (const curv::UsageError& e) {
    std::cerr << "curv: error: " << e.what() << "\n";
    return kUsage;
  } catch (const curv::InputError& e) {
    std::cerr << "curv: error: " << e.what() << "\n";
    return kBadInput;
  } catch (const curv::OutputError& e) {
    std::cerr << "curv: error: " << e.what() << "\n";
    return kBadInput;
  } catch (const std::bad_alloc&) {
    std::cerr << "curv: error: out of memory (the input is too large for this machine)\n";
    return kBadInput;
  } catch (const std::exception& e) {
    std::cerr << "curv: internal error: " << e.what() << "\n";
    return kInternal;
  }
}
