#pragma once
//! \file The estimators compared as a report a person would rather look at (`curv compare INPUT
//! -o REPORT_DIR`): contact sheets drawn by render/, segmentations by segment/, tables from the
//! comparison of eval/, and a page. write_report builds the report in a directory beside
//! REPORT_DIR and swaps it in whole (AtomicDirectory): REPORT_DIR is new, empty or an earlier
//! report, which the new one replaces at once; a directory holding other files is refused.
//! One section of the page each:
//!   summary        the statistics table; stats.csv is the same table (as `curv compare --csv`,
//!                  without the timing column; RMS errors with ground truth);
//!   curvature.png  mean curvature H and k1, k2 of every method (rows H, k1, k2; one column per
//!                  method) on ONE diverging scale +-c shared by every panel, each with its colour
//!                  bar; c = 95th percentile of |H| over the reference method (the PLY colour
//!                  clamp, robust_curvature_limit), or ReportOptions::clamp;
//!   errors.png     with ground truth: signed errors (estimate - truth) of H, k1, k2, one scale +-e
//!                  for every panel, e = 95th percentile of |error| over all methods, quantities
//!                  and interior vertices (vertices that are not interior are grey), and the RMS
//!                  errors;
//!   contours.png   line drawings with ONE feature size (rtsc's rule on the reference method's
//!                  curvature): contours, suggestive contours and boundaries for methods with
//!                  derivatives, contours and boundaries for the others (noted in the label);
//!   segments.png   curvature-clustering segmentations with ONE K, R (or merge threshold) and seed;
//!   distributions  the percentiles and the rank correlations;
//!   report.json    what the pictures show: scales, camera, per-panel rectangles, region counts;
//!   index.html     all of it with captions: one self-contained page, relative links, no scripts.
//! A point cloud gets the tables, and the reason for no pictures in their sections.
//! Deterministic: the same input and options give byte-identical files (timings are left out).
#include "curv/core/curvature.h"
#include "curv/core/surface.h"
#include "curv/eval/accuracy.h"
#include "curv/eval/compare.h"
#include "curv/surfaces/ground_truth.h"

#include <functional>
#include <string>
#include <vector>

namespace curv::report {

//! The report's picture kinds, in page order (the names of ReportOptions::kinds).
inline const std::vector<std::string>& report_kinds() {
  static const std::vector<std::string> k{"curvature", "contours", "segments"};
  return k;
}

struct ReportOptions {
  std::string dir;                 //!< the report directory
  std::vector<std::string> kinds;  //!< subset of report_kinds() (error maps come with the truth)
  int width = 400, height = 340;   //!< rendered size of each panel (the colour bar is added beside)
  double azimuth = 0.0, elevation = 0.0, distance = 0.0;  //!< orbit view (degrees; distance in
                                                          //!< bounding-sphere radii, 0: framing)
  double clamp = 0.0;            //!< curvature colour clamp; 0: automatic (see above)
  int clusters = 6;              //!< K of the segmentations
  int regions = 0;               //!< R; 0: merge by the segmentation's default threshold
  int threads = 0;               //!< 0: all
  std::string normals = "auto";  //!< the --normals value: rendering normals use it unless
                                 //!< robust[:N] (then automatic, as `curv render --compare`)
  //! Receives one line per picture and the page's path ("report: ..."); empty: silent.
  std::function<void(const std::string&)> log;
};

//! The comparison the report shows; the pointers must outlive write_report.
struct ReportInput {
  std::string input;  //!< the path as given
  const Surface* surface = nullptr;
  std::vector<std::string> methods;
  const std::vector<CurvatureField>* fields = nullptr;  //!< one per method, in that order
  const Comparison* comparison = nullptr;               //!< of `fields`
  int reference = 0;                                    //!< index into methods
  double threshold = 0.25;  //!< the threshold of the comparison (ComparisonOptions::threshold)
  std::string truth_path;   //!< empty: no ground truth
  const std::vector<TruthVertex>* truth = nullptr;  //!< one per vertex, or null
  std::vector<AccuracyStats> accuracy;              //!< per method, with truth
};

//! Writes the report. A failure part-way leaves REPORT_DIR as it was: an earlier report intact,
//! no directory where there was none. Within an OutputTransaction the swap waits for its commit.
//! \throw OutputError when the directory cannot be created or a file written, or REPORT_DIR
//! holds files that are not a report's; UsageError and
//! InputError as the renderer and the segmentation throw them (e.g. `clusters` < 1).
void write_report(const ReportInput& in, const ReportOptions& options);

}  // namespace curv::report
