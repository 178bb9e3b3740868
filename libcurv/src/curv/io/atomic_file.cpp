#include "curv/io/atomic_file.h"

#include "curv/core/error.h"

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <charconv>
#include <climits>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <list>
#include <mutex>
#include <stdexcept>

namespace curv {

namespace {
// A fixed table of registered temporary paths that a signal handler may read without locks.
constexpr int kSlots = 4096;  // a report stages a few hundred pictures
std::array<std::atomic<const char*>, kSlots> g_pending{};
std::atomic<unsigned> g_counter{0};

void register_temp(const char* p) {
  for (auto& slot : g_pending) {
    const char* expected = nullptr;
    if (slot.compare_exchange_strong(expected, p)) return;
  }
}
void unregister_temp(const char* p) {
  for (auto& slot : g_pending) {
    const char* expected = p;
    if (slot.compare_exchange_strong(expected, nullptr)) return;
  }
}
std::string errno_text() { return std::strerror(errno); }

// The staged outputs of the active OutputTransaction (the list keeps each string in place, so
// the signal table may point into it).
struct Staged {
  std::string temp, target;
};
std::mutex g_stage_mutex;
bool g_transaction = false;
std::list<Staged> g_staged;

#ifndef NAME_MAX
constexpr std::size_t kNameMax = 255;
#else
constexpr std::size_t kNameMax = NAME_MAX;
#endif

//! The temporaries' common prefix for an output named `name` (the file name only): ".name.tmp.",
//! or, where the pid and counter would pass NAME_MAX, the name's head and a hash of it.
std::string temp_prefix(const std::string& name) {
  constexpr std::size_t kSuffix = 32;  // ".tmp." + pid + "." + counter, with room
  if (name.size() + 1 + kSuffix <= kNameMax) return "." + name + ".tmp.";
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a: the same for the same name, any run
  for (unsigned char c : name) h = (h ^ c) * 1099511628211ull;
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return "." + name.substr(0, kNameMax - kSuffix - 18) + "~" + hex + ".tmp.";
}

//! Removes the temporaries `prefix<pid>.<n>` in `dir` of processes that no longer exist.
void remove_stale_temporaries(const std::string& dir, const std::string& prefix) {
  DIR* d = ::opendir(dir.c_str());
  if (!d) return;
  const pid_t self = ::getpid();
  while (const dirent* e = ::readdir(d)) {
    const std::string_view name(e->d_name);
    if (name.substr(0, prefix.size()) != prefix) continue;
    const std::string_view rest = name.substr(prefix.size());
    long pid = 0;
    const auto r = std::from_chars(rest.data(), rest.data() + rest.size(), pid);
    if (r.ec != std::errc() || r.ptr == rest.data() || *r.ptr != '.' || pid <= 0 || pid == self)
      continue;
    if (::kill(static_cast<pid_t>(pid), 0) == -1 && errno == ESRCH)
      ::unlink((dir + "/" + std::string(name)).c_str());
  }
  ::closedir(d);
}
}  // namespace

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)) {
  namespace fs = std::filesystem;
  if (path_ == "-") {  // the standard output
    direct_ = true;
    temp_ = target_ = path_;
    file_ = stdout;
    return;
  }
  struct stat st {};
  if (::stat(path_.c_str(), &st) == 0) {
    if (S_ISDIR(st.st_mode)) throw OutputError(path_ + ": is a directory");
    if (!S_ISREG(st.st_mode)) {  // a device or FIFO: written into, never replaced
      direct_ = true;
      temp_ = target_ = path_;
      file_ = std::fopen(path_.c_str(), "wb");
      if (!file_) throw OutputError(path_ + ": cannot open output: " + errno_text());
      return;
    }
  }
  // A symbolic link to a regular file: replace the target, keep the link.
  std::error_code ec;
  target_ = fs::is_symlink(path_, ec) ? fs::weakly_canonical(path_, ec).string() : path_;
  if (ec || target_.empty()) target_ = path_;
  const fs::path dest(target_);
  fs::path dir = dest.parent_path();
  if (dir.empty()) dir = ".";
  const std::string prefix = temp_prefix(dest.filename().string());
  remove_stale_temporaries(dir.string(), prefix);
  std::string name = prefix;
  name += std::to_string(::getpid());
  name += '.';
  name += std::to_string(g_counter.fetch_add(1));
  temp_ = (dir / name).string();
  // Registered before it exists, so a signal arriving just after its creation still removes it.
  register_temp(temp_.c_str());
  file_ = std::fopen(temp_.c_str(), "wb");
  if (!file_) {
    const std::string why = errno_text();
    unregister_temp(temp_.c_str());
    throw OutputError(path_ + ": cannot create output file: " + why);
  }
}

AtomicFile::~AtomicFile() {
  if (direct_) {
    if (file_ && file_ != stdout) std::fclose(file_);
    return;
  }
  if (file_) std::fclose(file_);
  if (!committed_) std::remove(temp_.c_str());
  unregister_temp(temp_.c_str());
}

void AtomicFile::write(const void* data, std::size_t size) {
  if (size == 0) return;
  if (!file_ || std::fwrite(data, 1, size, file_) != size)
    throw OutputError(path_ + ": write failed: " + errno_text());
  written_ += size;
#if defined(__linux__) && defined(SYNC_FILE_RANGE_WRITE)
  // Start the disk writes of every 8 MiB as they come (asynchronous: no wait), so that commit()'s
  // fsync, which still waits for all of them, finds less left (150 MB PLY: fsync 94 -> 62 ms). A
  // hint only; a failure here is found again by the fsync.
  constexpr std::size_t kWriteback = std::size_t{8} << 20;
  if (!direct_ && written_ - flushed_ >= kWriteback && std::fflush(file_) == 0) {
    ::sync_file_range(::fileno(file_), static_cast<off_t>(flushed_),
                      static_cast<off_t>(written_ - flushed_), SYNC_FILE_RANGE_WRITE);
    flushed_ = written_;
  }
#endif
}

void AtomicFile::commit() {
  if (!file_) throw OutputError(path_ + ": output already closed");
  if (direct_) {
    const bool ok = std::fflush(file_) == 0;
    const int close_rc = file_ == stdout ? 0 : std::fclose(file_);
    file_ = nullptr;
    if (!ok || close_rc != 0) throw OutputError(path_ + ": write failed: " + errno_text());
    committed_ = true;
    return;
  }
  const bool ok = std::fflush(file_) == 0 && ::fsync(::fileno(file_)) == 0;
  const int close_rc = std::fclose(file_);
  file_ = nullptr;
  if (!ok || close_rc != 0) throw OutputError(path_ + ": write failed: " + errno_text());
  {
    std::lock_guard<std::mutex> lock(g_stage_mutex);
    if (g_transaction) {
      for (const Staged& s : g_staged)
        if (s.target == target_) throw OutputError(path_ + ": written twice in one run");
      g_staged.push_back({temp_, target_});
      register_temp(g_staged.back().temp.c_str());  // before the old entry goes: no gap
      unregister_temp(temp_.c_str());
      committed_ = true;
      return;
    }
  }
  if (std::rename(temp_.c_str(), target_.c_str()) != 0)
    throw OutputError(path_ + ": cannot move output into place: " + errno_text());
  committed_ = true;
}

void write_file_atomically(const std::string& path, std::string_view contents) {
  AtomicFile f(path);
  f.write(contents);
  f.commit();
}

OutputTransaction::OutputTransaction() {
  std::lock_guard<std::mutex> lock(g_stage_mutex);
  if (g_transaction) throw std::logic_error("OutputTransaction: one is active already");
  g_transaction = true;
}

OutputTransaction::~OutputTransaction() {
  std::lock_guard<std::mutex> lock(g_stage_mutex);
  for (const Staged& s : g_staged) {
    std::remove(s.temp.c_str());
    unregister_temp(s.temp.c_str());
  }
  g_staged.clear();
  g_transaction = false;
}

void OutputTransaction::commit() {
  std::lock_guard<std::mutex> lock(g_stage_mutex);
  while (!g_staged.empty()) {
    const Staged& s = g_staged.front();
    if (std::rename(s.temp.c_str(), s.target.c_str()) != 0) {
      const std::string why = s.target + ": cannot move output into place: " + errno_text();
      for (const Staged& rest : g_staged) {
        std::remove(rest.temp.c_str());
        unregister_temp(rest.temp.c_str());
      }
      g_staged.clear();
      throw OutputError(why);
    }
    unregister_temp(s.temp.c_str());
    g_staged.pop_front();
  }
}

int pending_temp_files(const char** out, int max) {
  int n = 0;
  for (auto& slot : g_pending) {
    const char* p = slot.load();
    if (p && n < max) out[n++] = p;
  }
  return n;
}

}  // namespace curv
