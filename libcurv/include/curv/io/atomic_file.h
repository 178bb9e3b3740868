#pragma once
//! \file
//! Atomic output: write to a temporary file in the destination's directory, then rename it
//! over the destination. A failure (exception, crash, Ctrl-C) never leaves a partial file under
//! the destination's name.
//!
//! - A destination that exists and is not a regular file (a device such as /dev/null, a FIFO)
//!   is written straight into, never replaced; "-" is the standard output. A symbolic link to a
//!   regular file is followed: its target is replaced, the link kept.
//! - Temporaries are named `<dir>/.<name>.tmp.<pid>.<n>` (the name shortened with a hash where
//!   that would pass NAME_MAX); creating one removes those of processes that no longer exist,
//!   left by a SIGKILL or a power cut.
//! - Within an OutputTransaction, commit() leaves each output under its temporary name and the
//!   transaction's commit() renames them all at the end: a run that fails leaves none of them.
#include "curv/export.h"

#include <cstdio>
#include <string>
#include <string_view>

namespace curv {

class CURV_API AtomicFile {
 public:
  //! Opens the temporary file (or the destination itself: see above) for binary writing.
  //! \throw OutputError if it cannot be created, or the destination is a directory.
  explicit AtomicFile(std::string path);
  //! Removes the temporary file unless commit() succeeded.
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  void write(const void* data, std::size_t size);
  void write(std::string_view text) { write(text.data(), text.size()); }
  //! Flushes, fsyncs and renames onto the destination (within an OutputTransaction: stages it,
  //! renamed by the transaction's commit). \throw OutputError on any failure.
  void commit();

  const std::string& path() const { return path_; }
  //! The file written: the temporary, or the destination itself when it is written directly.
  const std::string& temp_path() const { return temp_; }

 private:
  std::string path_, target_, temp_;
  std::FILE* file_ = nullptr;
  std::size_t written_ = 0, flushed_ = 0;  //!< bytes written; bytes handed to writeback
  bool committed_ = false;
  bool direct_ = false;  //!< writing into a device, FIFO or stdout: no temporary
};

//! An output directory built beside its destination and swapped in whole: a run that fails (or
//! is interrupted) leaves the destination as it was, a run that succeeds replaces it at once.
//! Files are written into path() (with AtomicFile as usual: they go straight into the staging
//! directory, not through the transaction); commit() exchanges the staging directory with the
//! destination (renameat2 RENAME_EXCHANGE; where the file system lacks it, two renames) and
//! removes the old contents. Within an OutputTransaction the swap waits for its commit().
//! The staging directory is `<parent>/.<name>.tmp.<pid>.<n>` and is removed on failure, on a
//! signal (by remove_pending_temp_files) and, after a SIGKILL, by the next run writing there.
class CURV_API AtomicDirectory {
 public:
  //! Creates the destination's parent directories and the staging directory.
  //! \throw OutputError if they cannot be created or `path` exists and is not a directory.
  explicit AtomicDirectory(std::string path);
  //! Removes the staging directory unless commit() succeeded.
  ~AtomicDirectory();
  AtomicDirectory(const AtomicDirectory&) = delete;
  AtomicDirectory& operator=(const AtomicDirectory&) = delete;

  //! The staging directory, where the files are written.
  const std::string& path() const { return temp_; }
  //! The destination.
  const std::string& destination() const { return target_; }
  //! Swaps the staging directory in (or stages it in the active transaction).
  //! \throw OutputError on failure (the destination then is as it was).
  void commit();

 private:
  std::string target_, temp_;
  bool committed_ = false;
};

//! Writes `contents` to `path` atomically.
CURV_API void write_file_atomically(const std::string& path, std::string_view contents);

//! One run's outputs committed together: while it lives (one at a time per process), every
//! AtomicFile::commit() stages its file; commit() renames all of them into place; the destructor
//! removes the staged files of a transaction that was not committed. Outputs written directly
//! (devices, FIFOs, stdout) are not staged.
class CURV_API OutputTransaction {
 public:
  //! \throw std::logic_error if another transaction is active.
  OutputTransaction();
  ~OutputTransaction();
  OutputTransaction(const OutputTransaction&) = delete;
  OutputTransaction& operator=(const OutputTransaction&) = delete;
  //! Renames every staged output onto its destination, in the order they were staged.
  //! \throw OutputError if a rename fails (the outputs not yet renamed are removed).
  void commit();
};

//! Removes every temporary file and staging directory of this process: for an app's signal
//! handler before it exits (async-signal-safe: system calls only, no allocation).
CURV_API void remove_pending_temp_files();

}  // namespace curv
