#pragma once
// `curv compare INPUT -o REPORT_DIR`: the estimators compared as a report a person would rather
// look at. Writes into REPORT_DIR (created if needed; files of the same names are replaced,
// others are left alone), every file atomically, index.html last:
//   curvature.png  mean curvature H and k1, k2 of every method (rows H, k1, k2; one column per
//                  method) on ONE diverging scale +-c shared by every panel, each with its colour bar;
//                  c = 95th percentile of |H| over the reference method (the PLY colour clamp,
//                  robust_curvature_limit), or --clamp;
//   errors.png     with --truth: signed errors (estimate - truth) of H, k1, k2, one scale +-e for
//                  every panel, e = 95th percentile of |error| over all methods, quantities and
//                  interior vertices (vertices that are not interior are grey);
//   contours.png   line drawings with ONE feature size (rtsc's rule on the reference method's
//                  curvature): contours, suggestive contours and boundaries for methods with
//                  derivatives, contours and boundaries for the others (noted in the label);
//   segments.png   curvature-clustering segmentations with ONE K, R (or merge threshold) and seed;
//   stats.csv      the statistics table (as --csv, without the timing column; RMS errors with --truth);
//   report.json    what the pictures show: scales, camera, per-panel rectangles, region counts;
//   index.html     all of it with captions: one self-contained page, relative links, no scripts.
// Deterministic: the same input and options give byte-identical files (timings are left out;
// `curv compare` prints them on stdout).
#include "app.h"

#include "curv/core/curvature.h"
#include "curv/core/surface.h"
#include "curv/eval/accuracy.h"
#include "curv/eval/compare.h"
#include "curv/surfaces/ground_truth.h"

#include <string>
#include <vector>

namespace curv::app {

//! The report's picture kinds, in page order (--what names).
inline const std::vector<std::string>& report_kinds() {
  static const std::vector<std::string> k{"curvature", "contours", "segments"};
  return k;
}
//! Whether this build has the segmentation library (segments pictures).
bool report_has_segments();

struct ReportOptions {
  std::string dir;
  std::vector<std::string> kinds;  //!< subset of report_kinds()
  int width = 400, height = 340;   //!< rendered size of each panel (the colour bar is added beside)
  double azimuth = 0.0, elevation = 0.0, distance = 0.0;  //!< orbit view (degrees; distance in
                                                          //!< bounding-sphere radii, 0: framing)
  double clamp = 0.0;      //!< curvature colour clamp; 0: automatic (see above)
  int clusters = 6;        //!< K
  int regions = 0;         //!< R; 0: merge by the segmentation's default threshold
  int threads = 0;
  std::string normals = "auto";  //!< the --normals flag (rendering normals use it unless robust[:N])
};

struct ReportInput {
  std::string input;  //!< the path as given
  const Surface* surface = nullptr;
  std::vector<std::string> methods;
  const std::vector<CurvatureField>* fields = nullptr;
  const Comparison* comparison = nullptr;
  int reference = 0;
  double threshold = 0.25;  //!< the --threshold of the comparison
  std::string truth_path;   //!< empty: no ground truth
  const std::vector<TruthVertex>* truth = nullptr;
  std::vector<AccuracyStats> accuracy;  //!< per method, with truth
};

//! Parses --what ("curvature,contours,segments"). \throw UsageError for unknown names, or
//! segments in a build without the segmentation library.
std::vector<std::string> parse_report_kinds(const std::string& what);

//! Parses --view AZ,EL[,DIST] into `o` (empty: the renderer's default view).
void parse_report_view(const std::string& view, ReportOptions& o);
//! Parses --size WxH into `o`.
void parse_report_size(const std::string& size, ReportOptions& o);

//! Writes the report. \throw UsageError, InputError, OutputError as the steps do.
void write_report(const ReportInput& in, const ReportOptions& options, const Globals& g);

}  // namespace curv::app
