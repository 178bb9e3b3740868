#pragma once
// The `curv` command line: the CLI11 app with every subcommand registered. main() parses argv
// with it and runs the chosen job; the option parser's fuzz target (fuzz/fuzz_options.cpp) parses
// with the very same app and runs only the job's option checks.
#include "app.h"

#include <CLI/CLI.hpp>

namespace curv::app {

class CommandLine {
 public:
  //! The app, every subcommand registered with its --quiet flag.
  CommandLine();
  CommandLine(const CommandLine&) = delete;
  CommandLine& operator=(const CommandLine&) = delete;

  CLI::App& app() { return app_; }
  //! Parses `argv` with app(). On a `curv batch` command line the words after the first "--"
  //! are the task's own options: they are kept apart (Globals::task_words) and CLI11 parses the
  //! words before it (CLI11 would read them as the batch's positional inputs). Every other
  //! subcommand gets its whole command line, "--" included. \throw CLI::ParseError as
  //! CLI::App::parse.
  void parse(int argc, const char* const* argv);
  //! The job of the subcommand the parsed command line chose (empty before a parse chose one).
  const Job& job() const { return job_; }

 private:
  CLI::App app_;
  Globals globals_;
  Job job_;
};

}  // namespace curv::app
