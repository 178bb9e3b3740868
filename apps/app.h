#pragma once
// Shared pieces of the `curv` command: subcommand registration, progress, messages.
// Exit codes: 0 ok, 1 usage, 2 bad input or I/O, 3 internal failure.
#include <CLI/CLI.hpp>

#include <chrono>
#include <functional>
#include <string>
#include <vector>

namespace curv::app {

enum Exit : int { kOk = 0, kUsage = 1, kBadInput = 2, kInternal = 3 };

struct Globals {
  bool quiet = false;
  //! The words after "--" on a `curv batch` command line: the task's options (CommandLine::parse).
  std::vector<std::string> task_words;
};

//! A subcommand's job, as its registration returns it.
struct Job {
  //! Runs the job: checks the options, reads, computes and writes; returns the exit code.
  std::function<int()> run;
  //! Makes every check of the options that `run` makes before it reads or writes anything (the
  //! option tables' rows applied to their targets, lists and sizes parsed, flags that exclude
  //! each other), and nothing else. \throw UsageError as `run` would.
  std::function<void()> check;
  //! main() runs the job inside one OutputTransaction (its outputs renamed into place together
  //! when it succeeds) unless this is set: the job commits each output as it writes it (batch:
  //! its results are kept after every item, and each item's outputs are its child process's).
  bool commits_as_it_goes = false;
};

//! A subcommand: registers its options on `sub` and returns its job.
Job register_estimate(CLI::App& sub, Globals& g);
Job register_generate(CLI::App& sub, Globals& g);
Job register_eval(CLI::App& sub, Globals& g);
Job register_compare(CLI::App& sub, Globals& g);
Job register_trace(CLI::App& sub, Globals& g);
Job register_methods(CLI::App& sub, Globals& g);
Job register_segment(CLI::App& sub, Globals& g);
Job register_segeval(CLI::App& sub, Globals& g);
Job register_render(CLI::App& sub, Globals& g);
Job register_batch(CLI::App& sub, Globals& g);

//! Prints to stderr unless quiet.
void info(const Globals& g, const std::string& line);

//! Progress on stderr for work that may take more than a few seconds: silent for the first
//! second, then a percentage at most every half second (carriage-return updates on a terminal,
//! whole lines otherwise). Thread-safe enough for ProgressFn (called one at a time).
class Progress {
 public:
  Progress(const Globals& g, std::string label);
  ~Progress();
  void operator()(double fraction);
  std::function<void(double)> fn() {
    return [this](double f) { (*this)(f); };
  }

 private:
  bool quiet_;
  std::string label_;
  bool tty_;
  bool printed_ = false;
  double last_fraction_ = 0.0;
  std::chrono::steady_clock::time_point start_, last_;
};

//! Seconds since `t0`.
double seconds_since(std::chrono::steady_clock::time_point t0);

//! Splits "a,b,c" into its parts (spaces dropped). \throw UsageError for an empty part (a
//! CLI11 error would reach main() after the parse, as an internal failure).
std::vector<std::string> split_list(const std::string& s);

//! Parses "1,2.5,-3" (split_list's parts) as finite numbers. \throw UsageError naming the flag
//! `what` for a part that is not a finite number.
std::vector<double> parse_numbers(const std::string& s, const char* what);

//! CLI11's PositiveNumber lets "nan" through (nan <= 0 is false): a finite number > 0.
const CLI::Validator& finite_positive();

//! Parses "16,2000" as integers in [lo, hi]. \throw UsageError naming the flag `what`.
std::vector<int> parse_integers(const std::string& s, const char* what, long lo, long hi);

//! Throws UsageError when two of a command's outputs (flag, path; empty paths skipped) name the
//! same file, however spelled ("-" is the standard output): the second would overwrite the first.
void check_distinct_outputs(const std::vector<std::pair<std::string, std::string>>& outputs);

//! --keep-orientation on `sub`, stored in `keep`.
void add_keep_orientation(CLI::App& sub, bool& keep);

//! The reader's notes on an input (orientation fixed, unreferenced vertices, non-manifold or
//! degenerate elements), one line each.

//! An image size in pixels.
struct Size {
  int width = 0, height = 0;
};

//! Parses "WxH" (or "WXH") with lo <= W, H <= hi. \throw UsageError naming the flag `what`, with
//! `example` as the expected form when there is no 'x'.
Size parse_size(const std::string& s, const char* what, int lo, int hi, const char* example);

}  // namespace curv::app
