#pragma once
//! \file
//! Exceptions thrown by libcurv. The library never prints: every failure reaches the caller
//! as one of these (or as a per-vertex status, for numerical failures of single samples).
#include "curv/export.h"

#include <stdexcept>
#include <string>

namespace curv {

//! Input that cannot be used: a malformed or truncated file, non-finite coordinates, a mesh the
//! requested method cannot handle. `what()` is one line naming the file and, where known, the line
//! or element. Apps map it to exit code 2.
class CURV_API InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

//! A request that does not make sense whatever the input: unknown method, bad option value,
//! a method applied to a kind of surface it cannot handle. Apps map it to exit code 1.
class CURV_API UsageError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

//! Writing an output failed (disk full, permissions). Apps map it to exit code 2.
class CURV_API OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace curv
