#pragma once
//! \file
//! Readers of the suite's CSV tables, the files write_curvature_csv and write_truth_csv
//! (io/write.h) write. Every malformed file throws InputError with "<file>:<line>: <reason>"; the
//! column count of every row is checked before any number is parsed.
#include "curv/core/curvature.h"
#include "curv/export.h"
#include "curv/surfaces/ground_truth.h"

#include <string>
#include <vector>

namespace curv {

//! Reads a file written by write_curvature_csv (with or without the derivative and standard-error
//! columns). \throw InputError.
CURV_API CurvatureField read_curvature_csv(const std::string& path);

//! Reads a file written by write_truth_csv. \throw InputError.
CURV_API std::vector<TruthVertex> read_truth_csv(const std::string& path);

}  // namespace curv
