#pragma once
//! \file The checks of the CSV readers of libcurv/include/curv/io/write.h (read_curvature_csv, the
//! input of `curv segment --curvature-csv`, and read_truth_csv) for the fuzz targets curvature_csv
//! and truth_csv. These readers take a path: the caller writes the input to a file first. See
//! harness_common.h.
#include "harness_common.h"

#include "curv/core/curvature.h"
#include "curv/core/error.h"
#include "curv/io/read_csv.h"
#include "curv/surfaces/ground_truth.h"

#include <array>
#include <cmath>
#include <exception>
#include <string>
#include <vector>

namespace curv::fuzz {

//! Reads the file at `path` with read_curvature_csv and checks the outcome: every number finite,
//! every status a VertexStatus; or an InputError with a one-line message naming the path.
inline std::string check_curvature_csv_file(const std::string& path) {
  try {
    const CurvatureField field = read_curvature_csv(path);
    for (const VertexCurvature& v : field.vertices) {
      if (!std::isfinite(v.k1) || !std::isfinite(v.k2) || !v.d1.allFinite() || !v.d2.allFinite() ||
          !v.normal.allFinite())
        return "non-finite value accepted";
      for (double c : v.dcurv)
        if (!std::isfinite(c)) return "non-finite derivative accepted";
      if (static_cast<int>(v.status) >= kVertexStatusCount) return "status out of range";
      if (!field.has_derivatives && v.dcurv != std::array<double, 4>{0, 0, 0, 0})
        return "derivatives without the derivative columns";
    }
    return "";
  } catch (const InputError& e) {
    return check_message(e.what(), path, /*printable=*/true);
  } catch (const std::exception& e) {
    return std::string("unexpected exception (not InputError): ") + e.what();
  } catch (...) {
    return "unexpected non-standard exception";
  }
}

//! Reads the file at `path` with read_truth_csv and checks the outcome: every number finite; or an
//! InputError with a one-line message naming the path.
inline std::string check_truth_csv_file(const std::string& path) {
  try {
    const std::vector<TruthVertex> truth = read_truth_csv(path);
    for (const TruthVertex& t : truth) {
      if (!std::isfinite(t.k1) || !std::isfinite(t.k2) || !t.normal.allFinite() ||
          !t.d1.allFinite() || !t.d2.allFinite())
        return "non-finite value accepted";
      for (double c : t.dcurv)
        if (!std::isfinite(c)) return "non-finite derivative accepted";
    }
    return "";
  } catch (const InputError& e) {
    return check_message(e.what(), path, /*printable=*/true);
  } catch (const std::exception& e) {
    return std::string("unexpected exception (not InputError): ") + e.what();
  } catch (...) {
    return "unexpected non-standard exception";
  }
}

}  // namespace curv::fuzz
