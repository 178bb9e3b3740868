#include "batch_results.h"

#include "curv/core/error.h"
#include "curv/io/atomic_file.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <fstream>
#include <sstream>

namespace curv::app::batch {

namespace fs = std::filesystem;

namespace {
std::string format_utc(std::time_t t, long nanoseconds, bool with_ns) {
  std::tm tm{};
  ::gmtime_r(&t, &tm);
  char buf[64];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  std::string s = buf;
  if (with_ns) {
    std::snprintf(buf, sizeof buf, ".%09ld", nanoseconds);
    s += buf;
  }
  return s + "Z";
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string number_text(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", x);
  return buf;
}
}  // namespace

Stamp stamp_of(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return {};
  return {static_cast<std::int64_t>(st.st_size),
          format_utc(st.st_mtim.tv_sec, st.st_mtim.tv_nsec, true)};
}

std::string utc_now() { return format_utc(std::time(nullptr), 0, false); }

std::string json_line(const Record& r) {
  nlohmann::ordered_json j;
  j["item"] = r.item;
  j["task"] = r.task;
  j["input"] = r.input;
  j["options"] = r.options;
  j["status"] = r.status;
  j["exit_code"] = r.exit_code;
  j["message"] = r.message;
  j["seconds"] = std::stod(number_text(r.seconds));
  j["peak_rss_kib"] = r.peak_rss_kib;
  j["input_bytes"] = r.stamp.bytes;
  j["input_mtime"] = r.stamp.mtime;
  j["outputs"] = r.outputs;
  j["finished"] = r.finished;
  // Invalid UTF-8 (a file name, a message) is replaced, not an error: the line stays a record.
  return j.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
}

Record parse_json_line(const std::string& line) {
  const nlohmann::json j = nlohmann::json::parse(line);
  Record r;
  r.item = j.at("item").get<std::string>();
  r.task = j.at("task").get<std::string>();
  r.input = j.at("input").get<std::string>();
  r.options = j.at("options").get<std::vector<std::string>>();
  r.status = j.at("status").get<std::string>();
  r.exit_code = j.at("exit_code").get<int>();
  r.message = j.at("message").get<std::string>();
  r.seconds = j.at("seconds").get<double>();
  r.peak_rss_kib = j.at("peak_rss_kib").get<long long>();
  r.stamp.bytes = j.at("input_bytes").get<std::int64_t>();
  r.stamp.mtime = j.at("input_mtime").get<std::string>();
  r.outputs = j.at("outputs").get<std::vector<std::string>>();
  r.finished = j.at("finished").get<std::string>();
  return r;
}

std::string csv_header() {
  return "item,task,input,options,status,exit_code,message,seconds,peak_rss_kib,input_bytes,"
         "input_mtime,outputs,finished\n";
}

std::string csv_row(const Record& r) {
  std::string s;
  for (const std::string& f :
       {r.item, r.task, r.input, join_words(r.options), r.status, std::to_string(r.exit_code),
        r.message, number_text(r.seconds), std::to_string(r.peak_rss_kib),
        std::to_string(r.stamp.bytes), r.stamp.mtime, join_words(r.outputs), r.finished}) {
    if (!s.empty()) s += ',';
    s += csv_field(f);
  }
  return s + "\n";
}

std::map<Key, Record> read_results(const fs::path& out_dir) {
  std::map<Key, Record> records;
  const fs::path path = out_dir / "results.jsonl";
  std::error_code ec;
  if (!fs::exists(path, ec)) return records;
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string() + ": cannot open: " + std::strerror(errno));
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    try {
      Record r = parse_json_line(line);
      records[{r.item, r.task}] = std::move(r);
    } catch (const std::exception&) {
      // Not a record: the cut end of a line a crash left; that item is done again.
    }
  }
  if (in.bad()) throw InputError(path.string() + ": read failed: " + std::strerror(errno));
  return records;
}

void write_results(const fs::path& out_dir, const std::map<Key, Record>& records) {
  std::string jsonl, csv = csv_header();
  for (const auto& [key, r] : records) {
    jsonl += json_line(r) + "\n";
    csv += csv_row(r);
  }
  // The CSV first: results.jsonl, the state, is replaced last, when the table agrees with it.
  write_file_atomically((out_dir / "results.csv").string(), csv);
  write_file_atomically((out_dir / "results.jsonl").string(), jsonl);
}

Journal::Journal(const fs::path& out_dir) : path_((out_dir / "results.jsonl").string()) {
  fd_ = ::open(path_.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0666);
  if (fd_ < 0) throw OutputError(path_ + ": cannot open for writing: " + std::strerror(errno));
}

Journal::~Journal() {
  if (fd_ >= 0) ::close(fd_);
}

void Journal::append(const Record& r) {
  const std::string line = json_line(r) + "\n";
  size_t done = 0;
  while (done < line.size()) {
    const ssize_t n = ::write(fd_, line.data() + done, line.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw OutputError(path_ + ": write failed: " + std::strerror(errno));
    done += static_cast<size_t>(n);
  }
  if (::fdatasync(fd_) != 0) throw OutputError(path_ + ": write failed: " + std::strerror(errno));
}

void Journal::close() {
  if (fd_ >= 0 && ::close(fd_) != 0) {
    fd_ = -1;
    throw OutputError(path_ + ": write failed: " + std::strerror(errno));
  }
  fd_ = -1;
}

TreeLock::TreeLock(const fs::path& out_dir) {
  const std::string path = (out_dir / ".batch.lock").string();
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
  if (fd_ < 0) throw OutputError(path + ": cannot create the lock: " + std::strerror(errno));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    ::close(fd_);
    fd_ = -1;
    if (err == EWOULDBLOCK)
      throw OutputError(out_dir.string() +
                        ": another curv batch is writing this output tree (it holds .batch.lock)");
    throw OutputError(path + ": cannot lock: " + std::strerror(err));
  }
}

TreeLock::~TreeLock() {
  if (fd_ >= 0) ::close(fd_);
}

}  // namespace curv::app::batch
