// curv batch: one task (estimate, segment, render, compare) over a corpus into an output tree
// that mirrors the inputs; resumable from its results table, items in parallel child processes.
#include "app.h"
#include "batch_items.h"
#include "batch_results.h"
#include "batch_run.h"
#include "command_line.h"

#include "curv/core/error.h"

#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <deque>
#include <filesystem>
#include <map>
#include <set>
#include <thread>

namespace curv::app {

namespace {

namespace fs = std::filesystem;
using namespace batch;

struct BatchArgs {
  std::vector<std::string> sources;
  std::string out_dir, task, outputs;
  int jobs = 1;
  bool force = false, dry_run = false, plan = false, rewrite_results = false;
};

struct BatchPlan {
  ItemDefaults defaults;
  fs::path out_dir;
  int jobs = 1;
};

//! The task's command line for `item` (argv[0] "curv"): the input, the outputs the batch names,
//! the item's options, then --threads (when `threads` > 0) and --quiet (when `quiet`).
std::vector<std::string> item_argv(const Item& item, const fs::path& out_dir, int threads,
                                   bool quiet) {
  std::vector<std::string> argv{"curv", item.task, item.input};
  const Task& task = find_task(item.task);
  for (const OutputKind& k : task.outputs)
    if (std::find(item.outputs.begin(), item.outputs.end(), k.name) != item.outputs.end()) {
      std::string path = (out_dir / (item.item + k.suffix)).string();
      if (path.back() == '/') path.pop_back();
      argv.push_back(k.flag);
      argv.push_back(path);
    }
  argv.insert(argv.end(), item.options.begin(), item.options.end());
  if (threads > 0) {
    argv.push_back("--threads");
    argv.push_back(std::to_string(threads));
  }
  if (quiet) argv.push_back("--quiet");
  return argv;
}

//! What the options of an item give, found by parsing its command line with the task's own
//! parser and running the task's option checks (nothing is read or written).
struct OptionFacts {
  bool threads = false;  //!< the options give --threads
  bool quiet = false;    //!< ... or --quiet
};

OptionFacts check_item_options(const Item& item, const fs::path& out_dir) {
  const std::string where =
      (item.origin.empty() ? "" : item.origin + ": ") + item.task + " options";
  // The outputs are the batch's to name: an output flag among the options is a mistake.
  {
    CommandLine probe;
    CLI::App* sub = probe.app().get_subcommand(item.task);
    for (const OutputKind& k : find_task(item.task).outputs) {
      const CLI::Option* opt = sub->get_option(k.flag);
      std::vector<std::string> names;
      for (const auto& n : opt->get_lnames()) names.push_back("--" + n);
      for (const auto& n : opt->get_snames()) names.push_back("-" + n);
      for (const std::string& w : item.options)
        for (const std::string& n : names)
          if (w == n || w.rfind(n + "=", 0) == 0 || (n.size() == 2 && w.rfind(n, 0) == 0))
            throw UsageError(where + ": " + w + " names an output, which the batch names: use " +
                             "--outputs " + k.name + " (written as <item>" + k.suffix + ")");
    }
  }
  const std::vector<std::string> words = item_argv(item, out_dir, 0, false);
  std::vector<const char*> argv;
  for (const std::string& w : words) argv.push_back(w.c_str());
  CommandLine cli;
  try {
    cli.app().parse(static_cast<int>(argv.size()), argv.data());
  } catch (const CLI::CallForHelp&) {
    throw UsageError(where + ": --help is not a task option (see curv " + item.task + " --help)");
  } catch (const CLI::CallForAllHelp&) {
    throw UsageError(where + ": --help-all is not a task option");
  } catch (const CLI::ParseError& e) {
    std::string what = e.what();
    std::replace(what.begin(), what.end(), '\n', ' ');
    throw UsageError(where + ": " + what);
  }
  try {
    cli.job().check();
  } catch (const UsageError& e) {
    throw UsageError(where + ": " + e.what());
  }
  const CLI::App* sub = cli.app().get_subcommand(item.task);
  return {sub->get_option("--threads")->count() > 0, sub->get_option("--quiet")->count() > 0};
}

BatchPlan plan_batch(const BatchArgs& a, const Globals& g) {
  BatchPlan p;
  if (a.jobs < 1 || a.jobs > 1024) throw UsageError("--jobs: expected 1 to 1024 worker processes");
  p.jobs = a.jobs;
  p.out_dir = a.out_dir;
  p.defaults.task = a.task;
  p.defaults.options = g.task_words;
  if (!a.outputs.empty()) p.defaults.outputs = split_list(a.outputs);
  if (a.task.empty()) return p;  // manifest rows name their tasks: checked with the items
  // The task's options once, before anything is read: a typo is a usage error up front.
  Item probe;
  probe.item = "ITEM";
  probe.task = find_task(a.task).name;
  probe.input = "INPUT.off";
  probe.options = p.defaults.options;

  // Outputs checked and ordered as list_items does for a folder's items.
  const Task& task = find_task(a.task);
  for (const std::string& n : p.defaults.outputs)
    if (std::none_of(task.outputs.begin(), task.outputs.end(),
                     [&](const OutputKind& k) { return k.name == n; })) {
      std::string list;
      for (const OutputKind& k : task.outputs)
        list += (list.empty() ? "" : ", ") + std::string(k.name);
      throw UsageError("--outputs: '" + n + "' is not an output of " + a.task +
                       " (its outputs: " + list + ")");
    }
  for (const OutputKind& k : task.outputs)
    if (p.defaults.outputs.empty() ? &k == &task.outputs.front()
                                   : std::find(p.defaults.outputs.begin(), p.defaults.outputs.end(),
                                               k.name) != p.defaults.outputs.end())
      probe.outputs.push_back(k.name);
  check_item_options(probe, p.out_dir);
  return p;
}

//! Why `item` is to be done, given the record of its last run: empty when that run did it as it
//! would be done now and its outputs are there.
std::string why_to_do(const Item& item, const Record* r, const fs::path& out_dir) {
  if (!r) return "new";
  if (r->status != "ok") return "failed before";
  if (r->input != item.input) return "another input";
  if (r->options != item.options) return "options changed";
  if (r->outputs != output_paths(item)) return "outputs changed";
  if (r->stamp.bytes < 0 || !(r->stamp == stamp_of(item.input))) return "input changed";
  std::error_code ec;
  for (const std::string& out : r->outputs) {
    const fs::path p = out_dir / out;
    if (out.back() == '/' ? !fs::is_regular_file(p / "index.html", ec)
                          : !fs::is_regular_file(p, ec))
      return "output missing: " + out;
  }
  return "";
}

// The signal handlers' side: a flag and a pipe that wakes the loop (SIGCHLD writes to it too).
volatile sig_atomic_t g_stop_signal = 0;
int g_wake_fd = -1;

extern "C" void on_batch_signal(int sig) {
  const int saved = errno;
  if (sig != SIGCHLD && g_stop_signal == 0) g_stop_signal = sig;
  if (g_wake_fd >= 0) {
    const char c = 1;
    [[maybe_unused]] const ssize_t n = ::write(g_wake_fd, &c, 1);
  }
  errno = saved;
}

std::string clock_text(double seconds) {
  const long s = std::lround(std::max(0.0, seconds));
  char buf[32];
  std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", s / 3600, s / 60 % 60, s % 60);
  return buf;
}

//! Progress on stderr: a live line on a terminal, a line per finished item otherwise.
class BatchProgress {
 public:
  BatchProgress(bool quiet, int total) : quiet_(quiet), tty_(::isatty(2) != 0), total_(total) {}

  void finished(const Record& r, int done, int failed, int running) {
    done_ = done;
    failed_ = failed;
    running_ = running;
    const bool ok = r.status == "ok";
    if (!quiet_ && !tty_) {  // a log: a line per item
      std::fprintf(stderr, "[%*d/%d] %s %s (%s) %.1f s, %lld MB%s%s | %s\n", width(), done, total_,
                   ok ? "ok" : "FAILED", r.item.c_str(), r.task.c_str(), r.seconds,
                   r.peak_rss_kib / 1024, ok ? "" : ": ", r.message.c_str(), rate_text().c_str());
    } else if (!ok) {  // failures are printed even with --quiet
      clear();
      std::fprintf(stderr, "batch: failed: %s (%s): %s\n", r.item.c_str(), r.task.c_str(),
                   r.message.c_str());
    }
    tick(true);
  }

  void running(int n) { running_ = n; }

  void tick(bool force = false) {
    if (quiet_ || !tty_ || total_ == 0) return;
    const auto now = std::chrono::steady_clock::now();
    if (!force && now - last_ < std::chrono::milliseconds(500)) return;
    last_ = now;
    std::fprintf(stderr, "\r[%*d/%d] %3.0f%% | %s | %d running, %d failed\033[K", width(), done_,
                 total_, 100.0 * done_ / total_, rate_text().c_str(), running_, failed_);
    std::fflush(stderr);
    shown_ = true;
  }

  void clear() {
    if (shown_) std::fprintf(stderr, "\r\033[K");
    shown_ = false;
  }

  double elapsed() const { return seconds_since(start_); }

 private:
  int width() const { return static_cast<int>(std::to_string(total_).size()); }
  std::string rate_text() const {
    const double t = elapsed();
    if (done_ == 0 || t <= 0) return "ETA ?";
    const double per_min = 60.0 * done_ / t;
    char buf[96];
    std::snprintf(buf, sizeof buf, "%.1f items/min, ETA %s", per_min,
                  clock_text((total_ - done_) * t / done_).c_str());
    return buf;
  }

  bool quiet_, tty_;
  int total_, done_ = 0, failed_ = 0, running_ = 0;
  bool shown_ = false;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now(), last_{};
};

int run_batch(const BatchArgs& a, const Globals& g) {
  const BatchPlan plan = plan_batch(a, g);
  if (a.rewrite_results) {  // what a run does at its end, for a run another program drove
    std::error_code ec;
    if (!fs::is_directory(plan.out_dir, ec))
      throw OutputError(plan.out_dir.string() + ": not a folder");
    const TreeLock lock(plan.out_dir);
    write_results(plan.out_dir, read_results(plan.out_dir));
    return kOk;
  }
  const std::vector<Item> items = list_items(a.sources, plan.defaults, plan.out_dir);
  // Every item's options checked before any runs (manifest rows may give their own), and before
  // anything is written.
  std::map<std::vector<std::string>, OptionFacts> facts;  // by task, outputs, "--", options
  const auto facts_key = [](const Item& it) {
    std::vector<std::string> key{it.task};
    key.insert(key.end(), it.outputs.begin(), it.outputs.end());
    key.push_back("--");
    key.insert(key.end(), it.options.begin(), it.options.end());
    return key;
  };
  for (const Item& it : items)
    if (!facts.count(facts_key(it))) facts[facts_key(it)] = check_item_options(it, plan.out_dir);

  // Why an item is to be done ("" when it was done before): --dry-run and --plan say it.
  const auto reason = [&](const Item& it, const std::map<Key, Record>& records) {
    const auto r = records.find({it.item, it.task});
    return a.force ? std::string("--force")
                   : why_to_do(it, r == records.end() ? nullptr : &r->second, plan.out_dir);
  };
  if (a.dry_run) {  // what a run would do, and why; nothing written
    const std::map<Key, Record> records = read_results(plan.out_dir);
    for (const Item& it : items) {
      const std::string why = reason(it, records);
      std::printf("%s\t%s\t%s\t%s\n", why.empty() ? "skip" : "run", it.item.c_str(),
                  it.task.c_str(), why.empty() ? "done before" : why.c_str());
    }
    return std::fflush(stdout) == 0 ? kOk : kBadInput;
  }
  if (a.plan) {  // the same decisions as JSON lines, with each item's outputs and command line
    const std::map<Key, Record> records = read_results(plan.out_dir);
    for (const Item& it : items) {
      const std::string why = reason(it, records);
      const OptionFacts& f = facts.at(facts_key(it));
      std::vector<std::string> argv = item_argv(it, plan.out_dir, 0, !f.quiet);
      argv.erase(argv.begin());
      nlohmann::ordered_json j;
      j["action"] = why.empty() ? "skip" : "run";
      j["reason"] = why.empty() ? "done before" : why;
      j["item"] = it.item;
      j["task"] = it.task;
      j["input"] = it.input;
      j["options"] = it.options;
      j["outputs"] = output_paths(it);
      j["argv"] = argv;
      j["threads"] = !f.threads;
      std::printf("%s\n",
                  j.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace).c_str());
    }
    return std::fflush(stdout) == 0 ? kOk : kBadInput;
  }

  std::error_code ec;
  fs::create_directories(plan.out_dir, ec);
  if (ec || !fs::is_directory(plan.out_dir))
    throw OutputError(plan.out_dir.string() + ": cannot create the output folder: " +
                      (ec ? ec.message() : std::string("not a folder")));
  const TreeLock lock(plan.out_dir);

  std::map<Key, Record> records = read_results(plan.out_dir);
  std::deque<size_t> todo;
  for (size_t i = 0; i < items.size(); ++i) {
    const auto r = records.find({items[i].item, items[i].task});
    if (a.force ||
        !why_to_do(items[i], r == records.end() ? nullptr : &r->second, plan.out_dir).empty())
      todo.push_back(i);
  }
  const int skipped = static_cast<int>(items.size() - todo.size());
  write_results(plan.out_dir, records);  // the lines a crash cut are dropped before appending
  Journal journal(plan.out_dir);

  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int threads = std::max(1, cores / plan.jobs);
  info(g, "batch: " + std::to_string(items.size()) + " items, " + std::to_string(todo.size()) +
              " to do (" + std::to_string(skipped) + " done before), " + std::to_string(plan.jobs) +
              (plan.jobs == 1 ? " job" : " jobs") + " of " + std::to_string(threads) +
              (threads == 1 ? " thread" : " threads") + " -> " + plan.out_dir.string());

  // Signals: Ctrl-C (the terminal sends it to the children too), SIGTERM, SIGHUP and SIGQUIT
  // stop the batch once the running items have ended; SIGCHLD wakes the loop.
  int wake[2];
  if (::pipe2(wake, O_CLOEXEC | O_NONBLOCK) != 0)
    throw OutputError(std::string("cannot create a pipe: ") + std::strerror(errno));
  g_wake_fd = wake[1];
  struct sigaction sa {};
  sa.sa_handler = on_batch_signal;
  sa.sa_flags = SA_RESTART | SA_NOCLDSTOP;  // poll() still returns at once; file writes restart
  sigemptyset(&sa.sa_mask);
  for (int sig : {SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGCHLD}) ::sigaction(sig, &sa, nullptr);

  struct Running {
    size_t index;
    Child child;
    std::chrono::steady_clock::time_point start;
    Stamp stamp;  // the input's when the task started: a later change is seen by the next run
  };
  std::map<pid_t, Running> running;
  BatchProgress progress(g.quiet, static_cast<int>(todo.size()));
  int done = 0, failed = 0;
  std::string fatal;  // why the batch stopped before its end (its results cannot be kept)

  const auto finish = [&](const Ended& e) {
    const auto it = running.find(e.pid);
    if (it == running.end()) return;
    const Running r = it->second;
    running.erase(it);
    const Item& item = items[r.index];
    // An item a signal ended while the batch stops is left to do, not failed.
    if (g_stop_signal != 0 && e.exit_code != 0) {
      close_stderr(r.child.stderr_fd);
      return;
    }
    Record rec;
    rec.item = item.item;
    rec.task = item.task;
    rec.input = item.input;
    rec.options = item.options;
    rec.outputs = output_paths(item);
    rec.stamp = r.stamp;
    rec.exit_code = e.exit_code;
    rec.status = e.exit_code == 0 ? "ok" : "failed";
    if (e.exit_code == 0)
      close_stderr(r.child.stderr_fd);
    else
      rec.message = failure_message(r.child.stderr_fd, e.exit_code);
    rec.seconds = seconds_since(r.start);
    rec.peak_rss_kib = e.peak_rss_kib;
    rec.finished = utc_now();
    ++done;
    failed += rec.status != "ok";
    records[{rec.item, rec.task}] = rec;
    if (fatal.empty()) {
      try {
        journal.append(rec);
      } catch (const OutputError& err) {
        fatal = err.what();
      }
    }
    progress.finished(rec, done, failed, static_cast<int>(running.size()));
  };

  while (true) {
    while (g_stop_signal == 0 && fatal.empty() && !todo.empty() &&
           static_cast<int>(running.size()) < plan.jobs) {
      const size_t i = todo.front();
      todo.pop_front();
      const Item& item = items[i];
      const OptionFacts& f = facts.at(facts_key(item));
      try {
        for (const std::string& out : output_paths(item)) {
          const fs::path dir = (plan.out_dir / out).parent_path();
          std::error_code mk;
          fs::create_directories(dir, mk);
          if (mk) throw OutputError(dir.string() + ": cannot create the folder: " + mk.message());
        }
        const Stamp stamp = stamp_of(item.input);
        const Child c =
            spawn_child(item_argv(item, plan.out_dir, f.threads ? 0 : threads, !f.quiet));
        running[c.pid] = {i, c, std::chrono::steady_clock::now(), stamp};
      } catch (const OutputError& err) {
        fatal = err.what();
      }
      progress.running(static_cast<int>(running.size()));
    }
    if (running.empty()) break;
    if (g_stop_signal != 0 || !fatal.empty()) {
      // Stopping: the running items are ended (their outputs are never partial) and left to do.
      for (const auto& [pid, r] : running)
        ::kill(pid, g_stop_signal != 0 ? g_stop_signal : SIGTERM);
      if (g_stop_signal == 0) g_stop_signal = SIGTERM;
      Ended e;
      while (!running.empty() && wait_child(e)) finish(e);
      break;
    }
    pollfd pfd{wake[0], POLLIN, 0};
    ::poll(&pfd, 1, 250);
    char buf[64];
    while (::read(wake[0], buf, sizeof buf) > 0) {
    }
    Ended e;
    while (reap_child(e)) finish(e);
    progress.tick();
  }
  progress.clear();
  g_wake_fd = -1;
  ::close(wake[0]);
  ::close(wake[1]);

  try {
    journal.close();
    write_results(plan.out_dir, records);
  } catch (const OutputError& err) {
    if (fatal.empty()) fatal = err.what();
  }
  const int left = static_cast<int>(items.size()) - skipped - done;
  std::string summary = "batch: " + std::to_string(done) + " done (" +
                        std::to_string(done - failed) + " ok, " + std::to_string(failed) +
                        " failed), " + std::to_string(skipped) + " skipped as done before";
  if (left > 0) summary += ", " + std::to_string(left) + " left to do";
  summary += ", in " + clock_text(progress.elapsed()) +
             "; results: " + (plan.out_dir / "results.csv").string();
  if (!fatal.empty()) {
    std::fprintf(stderr, "curv: error: %s: the batch stopped\n", fatal.c_str());
    info(g, summary);
    return kBadInput;
  }
  info(g, summary);
  if (g_stop_signal != 0 && left > 0) return 128 + g_stop_signal;
  // The exit code covers every item of this run's list, those done before included (they are ok).
  for (const Item& it : items) {
    const auto r = records.find({it.item, it.task});
    if (r == records.end() || r->second.status != "ok") return kBadInput;
  }
  return kOk;
}

}  // namespace

Job register_batch(CLI::App& sub, Globals& g) {
  auto a = std::make_shared<BatchArgs>();
  sub.footer(
      "curv batch SOURCE... --task TASK -o OUT_DIR [--jobs N] [--outputs LIST] [-- TASK OPTIONS]\n"
      "SOURCE: a folder (its .off .obj .ply .stl .xyz files, recursively), a glob ('meshes/**/"
      "*.off',\n"
      "quoted), a manifest (.csv or .json: input, task, options, outputs, item) or a file.\n"
      "Outputs: OUT_DIR/<item><suffix>, <item> the input's path below its source without the\n"
      "extension. estimate: ply .ply, csv .csv, diagnostics .diagnostics.csv, normals "
      ".normals.ply;\n"
      "segment: seg .seg, ply .seg.ply, png .seg.png, json .seg.json; render: png .png, svg "
      ".svg,\n"
      "stats .render.json; compare: report .compare/, csv .compare.csv (the first is the "
      "default).\n"
      "Results: OUT_DIR/results.jsonl and results.csv, one row per item. A rerun skips the items\n"
      "done with the same input (size, mtime), options and outputs, and does the rest.\n"
      "Exit codes: 0 every item ok, 1 usage, 2 an item failed or the output tree cannot be\n"
      "written, 3 internal failure, 128+N stopped by signal N (the finished items are kept).");
  sub.add_option("sources", a->sources, "Folders, globs, manifests (.csv, .json) or input files")
      ->required();
  sub.add_option("-o,--output", a->out_dir, "The output tree (created if absent)")->required();
  sub.add_option("-t,--task", a->task,
                 "estimate, segment, render or compare (the task of items a manifest row does "
                 "not give one)");
  sub.add_option("--outputs", a->outputs,
                 "The task's outputs to write, comma-separated (default: its first; see below)");
  sub.add_option("-j,--jobs", a->jobs,
                 "Worker processes; each item runs with --threads cores/jobs unless its options "
                 "give --threads")
      ->capture_default_str();
  sub.add_flag("--force", a->force, "Do every item again, even those done before");
  sub.add_flag("--dry-run", a->dry_run,
               "Print what a run would do (run or skip, item, task, why: tab-separated on stdout) "
               "and do nothing");
  sub.add_flag("--plan", a->plan,
               "Print what a run would do as JSON lines on stdout (action, reason, item, task, "
               "input, options, outputs, argv: the task's command line after 'curv', threads: "
               "whether --threads may be added) and do nothing; for programs that drive a batch");
  sub.add_flag("--rewrite-results", a->rewrite_results,
               "Rewrite results.jsonl and results.csv of OUT_DIR sorted, one row per item (what a "
               "run does at its end) and run nothing; for programs that append rows");
  Job job{[a, &g] { return run_batch(*a, g); }, [a, &g] { plan_batch(*a, g); }};
  job.commits_as_it_goes = true;
  return job;
}

}  // namespace curv::app
