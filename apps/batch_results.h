#pragma once
// The results of `curv batch`: one record per item, kept in the output tree as results.jsonl
// (the state a rerun resumes from, one JSON object per line) and results.csv (the same table for
// people and spreadsheets). The fields and their meaning are the README's "curv batch" section.
#include "batch_items.h"

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace curv::app::batch {

//! The size and modification time of an input, which a rerun compares.
struct Stamp {
  std::int64_t bytes = -1;  //!< -1: the input could not be read
  std::string mtime;        //!< UTC, ISO 8601 with nanoseconds ("2026-12-22T15:09:57.123456789Z")
  bool operator==(const Stamp&) const = default;
};
//! The stamp of `path` (bytes -1 and no mtime when it cannot be stat'ed).
Stamp stamp_of(const std::string& path);
//! The current time as Stamp::mtime writes it, to the second.
std::string utc_now();

//! What an item's last run did.
struct Record {
  std::string item, task, input;
  std::vector<std::string> options, outputs;  //!< outputs: paths relative to the output tree
  Stamp stamp;                                //!< the input's, when the item ran
  std::string status;                         //!< "ok" or "failed"
  int exit_code = 0;           //!< the task's exit code, 128 + N when killed by signal N
  std::string message;         //!< why it failed (the task's error line), empty when ok
  double seconds = 0.0;        //!< wall time
  long long peak_rss_kib = 0;  //!< the task process's peak resident memory (wait4's ru_maxrss)
  std::string finished;        //!< UTC time it ended
};

using Key = std::pair<std::string, std::string>;  //!< (item, task): a record's identity

//! The results of the output tree (results.jsonl; none when it does not exist). A line that is
//! not a record (the end of a line cut by a crash) is skipped; of two lines of one item the later
//! wins. \throw InputError when the file cannot be read.
std::map<Key, Record> read_results(const std::filesystem::path& out_dir);

//! Writes results.jsonl and results.csv of the output tree atomically, one row per record in key
//! order. \throw OutputError naming the file.
void write_results(const std::filesystem::path& out_dir, const std::map<Key, Record>& records);

//! results.jsonl opened for appending, each record synced to disk as it is added.
class Journal {
 public:
  //! \throw OutputError when the file cannot be opened.
  explicit Journal(const std::filesystem::path& out_dir);
  ~Journal();
  Journal(const Journal&) = delete;
  Journal& operator=(const Journal&) = delete;
  //! \throw OutputError on a failed write or sync (a full disk).
  void append(const Record& r);
  void close();

 private:
  std::string path_;
  int fd_ = -1;
};

//! Holds the output tree's lock (.batch.lock) while it lives: one batch at a time per tree.
//! \throw OutputError when another process holds it or it cannot be created.
class TreeLock {
 public:
  explicit TreeLock(const std::filesystem::path& out_dir);
  ~TreeLock();
  TreeLock(const TreeLock&) = delete;
  TreeLock& operator=(const TreeLock&) = delete;

 private:
  int fd_ = -1;
};

//! The CSV line of the header and of a record (the columns: item, task, input, options, status,
//! exit_code, message, seconds, peak_rss_kib, input_bytes, input_mtime, outputs, finished).
std::string csv_header();
std::string csv_row(const Record& r);
//! A record as one line of results.jsonl (no newline), and back. \throw std::exception (from
//! the JSON parser or a missing field) for a line that is not a record.
std::string json_line(const Record& r);
Record parse_json_line(const std::string& line);

}  // namespace curv::app::batch
