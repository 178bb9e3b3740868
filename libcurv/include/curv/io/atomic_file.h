#pragma once
//! \file
//! Atomic output: write to a temporary file in the destination's directory, then rename it
//! over the destination. A failure (exception, crash, Ctrl-C) never leaves a partial file under
//! the destination's name.
#include "curv/export.h"

#include <cstdio>
#include <string>
#include <string_view>

namespace curv {

class CURV_API AtomicFile {
 public:
  //! Opens `<dir>/.<name>.tmp.<pid>.<n>` for binary writing.
  //! \throw OutputError if the temporary file cannot be created.
  explicit AtomicFile(std::string path);
  //! Removes the temporary file unless commit() succeeded.
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  void write(const void* data, std::size_t size);
  void write(std::string_view text) { write(text.data(), text.size()); }
  //! Flushes, fsyncs and renames onto the destination. \throw OutputError on any failure.
  void commit();

  const std::string& path() const { return path_; }
  const std::string& temp_path() const { return temp_; }

 private:
  std::string path_, temp_;
  std::FILE* file_ = nullptr;
  std::size_t written_ = 0, flushed_ = 0;  //!< bytes written; bytes handed to writeback
  bool committed_ = false;
};

//! Writes `contents` to `path` atomically.
CURV_API void write_file_atomically(const std::string& path, std::string_view contents);

//! Temporary files currently open, so an app's signal handler can unlink them before exiting
//! (async-signal-safe: fills `out` with up to `max` C strings owned by the registry).
CURV_API int pending_temp_files(const char** out, int max);

}  // namespace curv
