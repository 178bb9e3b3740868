#include "curv/io/atomic_file.h"

#include "curv/core/error.h"

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/syscall.h>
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
  bool directory = false;
};
std::mutex g_stage_mutex;
bool g_transaction = false;
std::list<Staged> g_staged;
std::list<std::string> g_staging_dirs;  // AtomicDirectory's, while files are written into them

//! Whether `target` lies directly in a staging directory (its file then goes straight in: the
//! directory is the unit the transaction swaps). Call with g_stage_mutex held.
bool in_staging_dir(const std::string& target) {
  const std::string parent = std::filesystem::path(target).parent_path().string();
  for (const std::string& d : g_staging_dirs)
    if (d == parent) return true;
  return false;
}

//! Removes `path` whether it is a file or a (staging) directory.
void remove_output(const std::string& path, bool directory) {
  if (!directory) {
    std::remove(path.c_str());
    return;
  }
  std::error_code ec;
  std::filesystem::remove_all(path, ec);
}

//! Puts the staging directory `temp` in place of `target`: a rename where there is nothing, an
//! exchange (then the old contents, now under `temp`, removed) where a directory is.
void swap_in_directory(const std::string& temp, const std::string& target) {
  struct stat st {};
  if (::lstat(target.c_str(), &st) != 0) {
    if (std::rename(temp.c_str(), target.c_str()) != 0)
      throw OutputError(target + ": cannot move the directory into place: " + errno_text());
    return;
  }
  if (::renameat2(AT_FDCWD, temp.c_str(), AT_FDCWD, target.c_str(), RENAME_EXCHANGE) != 0) {
    if (errno != EINVAL && errno != ENOSYS && errno != ENOTSUP)
      throw OutputError(target + ": cannot swap the new directory in: " + errno_text());
    // No exchange on this file system: the old one aside, the new one in, the old one back on
    // failure.
    const std::string old = temp + ".old";
    if (std::rename(target.c_str(), old.c_str()) != 0)
      throw OutputError(target + ": cannot move the old directory aside: " + errno_text());
    if (std::rename(temp.c_str(), target.c_str()) != 0) {
      const std::string why = errno_text();
      std::rename(old.c_str(), target.c_str());
      throw OutputError(target + ": cannot move the directory into place: " + why);
    }
    remove_output(old, true);
    return;
  }
  remove_output(temp, true);  // the old contents
}

//! Empties and removes a flat directory with system calls only (for a signal handler).
void remove_flat_directory(const char* path) {
  const int fd = ::open(path, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  alignas(8) char buf[4096];
  for (;;) {
    const long n = ::syscall(SYS_getdents64, fd, buf, sizeof buf);
    if (n <= 0) break;
    for (long off = 0; off < n;) {
      // struct linux_dirent64: ino (8), off (8), reclen (2), type (1), name.
      unsigned short reclen = 0;
      std::memcpy(&reclen, buf + off + 16, sizeof reclen);
      const char* name = buf + off + 19;
      if (!(name[0] == '.' && (name[1] == 0 || (name[1] == '.' && name[2] == 0))))
        ::unlinkat(fd, name, 0);
      off += reclen;
    }
  }
  ::close(fd);
  ::rmdir(path);
}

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
    if (::kill(static_cast<pid_t>(pid), 0) == -1 && errno == ESRCH) {
      const std::string stale = dir + "/" + std::string(name);
      if (::unlink(stale.c_str()) != 0 && errno == EISDIR) remove_output(stale, true);
    }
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
    if (g_transaction && !in_staging_dir(target_)) {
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
    remove_output(s.temp, s.directory);
    unregister_temp(s.temp.c_str());
  }
  g_staged.clear();
  g_transaction = false;
}

void OutputTransaction::commit() {
  std::lock_guard<std::mutex> lock(g_stage_mutex);
  while (!g_staged.empty()) {
    const Staged& s = g_staged.front();
    std::string why;
    if (s.directory) {
      try {
        swap_in_directory(s.temp, s.target);
      } catch (const OutputError& e) {
        why = e.what();
      }
    } else if (std::rename(s.temp.c_str(), s.target.c_str()) != 0) {
      why = s.target + ": cannot move output into place: " + errno_text();
    }
    if (!why.empty()) {
      for (const Staged& rest : g_staged) {
        remove_output(rest.temp, rest.directory);
        unregister_temp(rest.temp.c_str());
      }
      g_staged.clear();
      throw OutputError(why);
    }
    unregister_temp(s.temp.c_str());
    g_staged.pop_front();
  }
}

AtomicDirectory::AtomicDirectory(std::string path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  target_ = fs::is_symlink(path, ec) ? fs::weakly_canonical(path, ec).string() : path;
  if (ec || target_.empty()) target_ = path;
  // "." or "dir/": the directory by its name, so that its parent is where the staging goes.
  const auto by_name = [](fs::path p) {
    p = p.lexically_normal();
    return p.filename().empty() && p.has_parent_path() ? p.parent_path() : p;
  };
  fs::path dest = by_name(target_);
  if (dest.filename() == "." || dest.filename() == ".." || dest.filename().empty())
    dest = by_name(fs::absolute(dest, ec));
  target_ = dest.string();
  struct stat st {};
  if (::stat(target_.c_str(), &st) == 0 && !S_ISDIR(st.st_mode))
    throw OutputError(path + ": exists and is not a directory");
  fs::path parent = dest.parent_path();
  if (parent.empty()) parent = ".";
  fs::create_directories(parent, ec);
  if (ec || !fs::is_directory(parent))
    throw OutputError(path + ": cannot create the directory" + (ec ? ": " + ec.message() : ""));
  const std::string prefix = temp_prefix(dest.filename().string());
  remove_stale_temporaries(parent.string(), prefix);
  temp_ = (parent /
           (prefix + std::to_string(::getpid()) + "." + std::to_string(g_counter.fetch_add(1))))
              .string();
  register_temp(temp_.c_str());
  if (::mkdir(temp_.c_str(), 0777) != 0) {
    const std::string why = errno_text();
    unregister_temp(temp_.c_str());
    throw OutputError(path + ": cannot create the directory: " + why);
  }
  std::lock_guard<std::mutex> lock(g_stage_mutex);
  g_staging_dirs.push_back(temp_);
}

AtomicDirectory::~AtomicDirectory() {
  {
    std::lock_guard<std::mutex> lock(g_stage_mutex);
    g_staging_dirs.remove(temp_);
  }
  if (!committed_) remove_output(temp_, true);
  unregister_temp(temp_.c_str());
}

void AtomicDirectory::commit() {
  if (committed_) throw OutputError(target_ + ": directory already committed");
  std::lock_guard<std::mutex> lock(g_stage_mutex);
  g_staging_dirs.remove(temp_);
  if (g_transaction) {
    for (const Staged& s : g_staged)
      if (s.target == target_) throw OutputError(target_ + ": written twice in one run");
    g_staged.push_back({temp_, target_, /*directory=*/true});
    register_temp(g_staged.back().temp.c_str());
    unregister_temp(temp_.c_str());
    committed_ = true;
    return;
  }
  swap_in_directory(temp_, target_);
  committed_ = true;
}

void remove_pending_temp_files() {
  for (auto& slot : g_pending) {
    const char* p = slot.load();
    if (p && ::unlink(p) != 0 && errno == EISDIR) remove_flat_directory(p);
  }
}

}  // namespace curv
