#pragma once
//! \file The checks of the `curv` command's option parsing for the fuzz target options: an input
//! is an argument vector (the words after `curv`), parsed by the command's own CLI11 app
//! (apps/command_line.h) and, when it parses, given to the chosen subcommand's option checks
//! (Job::check: the option tables' rows applied to their targets, lists, sizes and methods
//! parsed) without running the job, so nothing is read or written. See harness_common.h.
#include "harness_common.h"

#include "command_line.h"
#include "curv/core/error.h"

#include <CLI/CLI.hpp>

#include <cstddef>
#include <exception>
#include <string>
#include <string_view>
#include <typeinfo>
#include <vector>

namespace curv::fuzz {

//! The most words an input gives (the rest is ignored): enough for every flag of a subcommand.
inline constexpr std::size_t kMaxWords = 256;

//! The argument words of an input: the bytes between NUL or newline bytes ("estimate\nin.off\n-o
//! \nout.ply"). A separator at the end ends the last word; two in a row give an empty word.
inline std::vector<std::string> argument_words(std::string_view bytes) {
  std::vector<std::string> words;
  std::string word;
  bool open = false;
  for (char c : bytes) {
    if (c == '\0' || c == '\n') {
      words.push_back(word);
      word.clear();
      open = false;
      if (words.size() == kMaxWords) return words;
    } else {
      word += c;
      open = true;
    }
  }
  if (open) words.push_back(word);
  return words;
}

//! Parses `curv WORDS...` as main() does and runs the chosen subcommand's option checks. The
//! guarantees: parsing ends or throws a CLI::ParseError (main() prints it, exit 1, 0 for --help);
//! the checks end or throw a UsageError (exit 1) with a one-line message, or an InputError (exit
//! 2). Anything else reaching main() would be reported as an internal failure (exit 3).
inline std::string check_command_line(const std::vector<std::string>& words) {
  std::vector<const char*> argv{"curv"};
  for (const std::string& w : words) argv.push_back(w.c_str());
  app::CommandLine cli;
  try {
    cli.parse(static_cast<int>(argv.size()), argv.data());
  } catch (const CLI::ParseError&) {
    return "";
  } catch (const std::exception& e) {
    return std::string("parsing threw ") + typeid(e).name() + ": " + e.what();
  } catch (...) {
    return "parsing threw a non-standard exception";
  }
  const app::Job& job = cli.job();
  if (!job.run) return "";  // no subcommand chosen: main() exits 1
  if (!job.check) return "the subcommand's job has no option check";
  try {
    job.check();
  } catch (const UsageError& e) {
    const std::string what = e.what();
    if (what.empty()) return "UsageError without a message";
    if (what.find('\n') != std::string::npos) return "UsageError message is not one line: " + what;
  } catch (const InputError&) {
  } catch (const std::exception& e) {
    return std::string("the option checks threw ") + typeid(e).name() + ": " + e.what();
  } catch (...) {
    return "the option checks threw a non-standard exception";
  }
  return "";
}

//! check_command_line of the words of an input.
inline std::string check_options_input(std::string_view bytes) {
  return check_command_line(argument_words(bytes));
}

}  // namespace curv::fuzz
