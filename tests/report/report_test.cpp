// The report library without the `curv` binary: write_report on estimates made here, its
// sections in page order, its shared scales equal to the library's own rules applied here, the
// statistics as the comparison writes them, the segmentations as segment_mesh makes them, point
// clouds and chosen picture kinds, and no partial report after a failure part-way.
#include "curv/report/report.h"
#include "curv/core/error.h"
#include "curv/estimators/estimate.h"
#include "curv/eval/accuracy.h"
#include "curv/eval/compare.h"
#include "curv/io/colormap.h"
#include "curv/render/image.h"
#include "curv/render/lines.h"
#include "curv/segment/segment.h"
#include "curv/surfaces/ground_truth.h"
#include "report/report_files.h"
#include "support/test_support.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>

namespace curv::test {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// normal-cycle has no derivatives (contours only); the reference is not the first method.
const std::vector<std::string> kMethods = {"normal-cycle", "rusinkiewicz", "cubic"};
constexpr int kReference = 1;

// A torus with its truth and the inputs of a report on it, computed once.
struct Fixture {
  GeneratedSurface torus;
  std::vector<CurvatureField> fields;
  Comparison comparison;
  std::vector<AccuracyStats> accuracy;

  Fixture() {
    GenerateOptions g;
    g.surface = AnalyticSurface::torus;
    g.vertices = 1200;
    torus = generate_surface(g);
    for (const auto& m : kMethods) {
      EstimateOptions eo;
      eo.method = parse_method(m);
      RunOptions run;
      run.derivatives = method_info(eo.method).derivatives;
      fields.push_back(estimate_curvature(torus.mesh, eo, run));
      accuracy.push_back(measure_accuracy(fields.back(), torus.truth));
    }
    ComparisonOptions co;
    co.reference = kReference;
    comparison = compare_fields(kMethods, fields, std::vector<double>(kMethods.size(), 0.0), co);
  }

  report::ReportInput input(bool with_truth) const {
    report::ReportInput in;
    in.input = "torus.off";
    in.surface = &torus.mesh;
    in.methods = kMethods;
    in.fields = &fields;
    in.comparison = &comparison;
    in.reference = kReference;
    if (with_truth) {
      in.truth_path = "torus_truth.csv";
      in.truth = &torus.truth;
      in.accuracy = accuracy;
    }
    return in;
  }
};
const Fixture& fixture() {
  static const Fixture f;
  return f;
}

report::ReportOptions small_report(const fs::path& dir, std::vector<std::string>* log) {
  report::ReportOptions o;
  o.dir = dir.string();
  o.kinds = report::report_kinds();
  o.width = 160;
  o.height = 136;
  o.clusters = 4;
  o.regions = 3;
  if (log) o.log = [log](const std::string& line) { log->push_back(line); };
  return o;
}

// The ids of the page's sections, in order.
std::vector<std::string> section_ids(const std::string& html) {
  std::vector<std::string> out;
  const std::regex re("<section id=\"([^\"]*)\">");
  for (auto it = std::sregex_iterator(html.begin(), html.end(), re); it != std::sregex_iterator();
       ++it)
    out.push_back((*it)[1].str());
  return out;
}

TEST(Report, EverySectionInPageOrderFromTheLibrary) {
  const Fixture& f = fixture();
  const fs::path dir = temp_dir() / "report";
  std::vector<std::string> log;
  report::write_report(f.input(/*with_truth=*/true), small_report(dir, &log));

  const json j = read_json(dir / "report.json");
  const std::vector<std::string> files = j["files"];
  EXPECT_EQ(files,
            (std::vector<std::string>{"stats.csv", "curvature.png", "errors.png", "contours.png",
                                      "segments.png", "report.json", "index.html"}));
  EXPECT_EQ(listing(dir), std::set<std::string>(files.begin(), files.end()));
  const std::string html = read_file(dir / "index.html");
  EXPECT_EQ(section_ids(html),
            (std::vector<std::string>{"summary", "curvature", "errors", "contours", "segments",
                                      "distributions", "files"}));
  // One line per picture and the page, in that order.
  ASSERT_EQ(log.size(), 5u);
  EXPECT_EQ(log[0].rfind("report: curvature maps, one scale +-", 0), 0u) << log[0];
  EXPECT_EQ(log[1].rfind("report: error maps", 0), 0u) << log[1];
  EXPECT_EQ(log[2].rfind("report: line drawings", 0), 0u) << log[2];
  EXPECT_EQ(log[3], "report: segmentations, K = 4, R = 3");
  EXPECT_EQ(log[4], "report: " + (dir / "index.html").string());

  // The statistics: stats.csv is the comparison's CSV without timings; the summary table has
  // each method's counts.
  EXPECT_EQ(read_file(dir / "stats.csv"), comparison_csv(f.comparison, false, &f.accuracy));
  const int n = f.torus.mesh.num_vertices();
  for (const auto& m : f.comparison.methods)
    EXPECT_NE(html.find("<tr><td>" + m.method + "</td><td>" + std::to_string(m.estimated) +
                        "</td><td>" + std::to_string(n - m.estimated) + "</td>"),
              std::string::npos)
        << m.method;
  for (size_t i = 0; i < kMethods.size(); ++i)
    EXPECT_EQ(j["errors"]["accuracy"][i]["rms_k1"].get<double>(), f.accuracy[i].rms_k1);

  // The curvature scale is the reference's PLY clamp; every panel has it; the sheet is 3 x 3.
  EXPECT_EQ(j["reference"], "rusinkiewicz");
  const double limit = robust_curvature_limit(f.fields[kReference]);
  EXPECT_EQ(j["curvature"]["limit"].get<double>(), limit);
  ASSERT_EQ(j["curvature"]["panels"].size(), 9u);
  for (const auto& p : j["curvature"]["panels"]) EXPECT_EQ(p["limit"].get<double>(), limit);
  EXPECT_NE(html.find("shared by all 9 panels: +-"), std::string::npos);
  const render::Image sheet = render::read_png((dir / "curvature.png").string());
  const json& last = j["curvature"]["panels"][8];
  EXPECT_GE(sheet.width, last["panel"]["x"].get<int>() + last["panel"]["width"].get<int>());
  EXPECT_EQ(last["map"]["width"], 160);
  EXPECT_EQ(last["label"], "CUBIC: K2");
  EXPECT_EQ(j["errors"]["panels"].size(), 9u);
  EXPECT_GT(j["errors"]["limit"].get<double>(), 0.0);

  // One feature size, rtsc's rule on the reference; suggestive contours where derivatives are.
  const double fs = render::feature_size(
      f.fields[kReference], render::bounding_sphere(f.torus.mesh.positions, f.torus.mesh.faces));
  EXPECT_EQ(j["contours"]["feature_size"].get<double>(), fs);
  ASSERT_EQ(j["contours"]["panels"].size(), 3u);
  EXPECT_EQ(j["contours"]["panels"][0]["label"], "NORMAL-CYCLE (CONTOURS ONLY)");
  EXPECT_EQ(j["contours"]["panels"][2]["lines"],
            (std::vector<std::string>{"contours", "suggestive", "boundaries"}));
  EXPECT_NE(html.find("normal-cycle: contours and boundaries only: this method does not"),
            std::string::npos);

  // Each segmentation is segment_mesh's with the report's K and R.
  segment::SegmentOptions so;
  so.clusters = 4;
  so.regions = 3;
  ASSERT_EQ(j["segments"]["panels"].size(), 3u);
  for (size_t m = 0; m < kMethods.size(); ++m) {
    const segment::Segmentation seg = segment::segment_mesh(f.torus.mesh, f.fields[m], so);
    EXPECT_EQ(j["segments"]["panels"][m]["regions"], seg.num_regions()) << kMethods[m];
    EXPECT_EQ(j["segments"]["panels"][m]["initial_regions"], seg.initial_regions) << kMethods[m];
  }
  EXPECT_NE(html.find("K = 4 clusters, R = 3 regions"), std::string::npos);
}

// Only the kinds asked for are drawn (error maps come with the truth alone), in page order.
TEST(Report, OnlyTheKindsAskedFor) {
  const fs::path dir = temp_dir() / "contours";
  report::ReportOptions o = small_report(dir, nullptr);
  o.kinds = {"contours"};
  report::write_report(fixture().input(/*with_truth=*/false), o);
  EXPECT_EQ(listing(dir),
            (std::set<std::string>{"stats.csv", "contours.png", "report.json", "index.html"}));
  EXPECT_EQ(section_ids(read_file(dir / "index.html")),
            (std::vector<std::string>{"summary", "contours", "distributions", "files"}));
  const json j = read_json(dir / "report.json");
  EXPECT_FALSE(j.contains("curvature"));
  EXPECT_FALSE(j.contains("errors"));
  EXPECT_TRUE(j.contains("camera"));
}

// A point cloud: the tables, and in each picture section the reason there is no picture.
TEST(Report, PointCloudGetsTheTablesAndTheReason) {
  const Fixture& f = fixture();
  Surface cloud;
  cloud.kind = SurfaceKind::point_cloud;
  cloud.positions = f.torus.mesh.positions;
  report::ReportInput in = f.input(/*with_truth=*/false);
  in.surface = &cloud;
  const fs::path dir = temp_dir() / "cloud";
  report::write_report(in, small_report(dir, nullptr));
  EXPECT_EQ(listing(dir), (std::set<std::string>{"stats.csv", "report.json", "index.html"}));
  const json j = read_json(dir / "report.json");
  EXPECT_FALSE(j.contains("camera"));
  for (const char* kind : {"curvature", "contours", "segments"})
    EXPECT_EQ(j[kind]["skipped"],
              "Skipped: the input is a point cloud and the pictures need a "
              "triangle mesh.")
        << kind;
  const std::string html = read_file(dir / "index.html");
  EXPECT_EQ(count_of(html, "the pictures need a triangle mesh"), 3);
  EXPECT_NE(html.find(std::to_string(cloud.num_vertices()) + " vertices (point cloud)"),
            std::string::npos);
}

// A step that fails part-way (the segmentation refuses K = 0, after the maps and the drawings
// are written) leaves REPORT_DIR as it was: no directory where there was none, and an earlier
// report byte for byte, nothing of the new one even while it is being written (it is built
// beside the destination and swapped in; before, the new pictures went into the earlier report
// and stayed beside its old index.html when the run failed).
TEST(Report, FailurePartWayLeavesTheDestinationAsItWas) {
  const Fixture& f = fixture();
  for (bool existed : {false, true}) {
    const fs::path dir = temp_dir() / (existed ? "existing" : "new");
    std::map<std::string, std::string> earlier;
    if (existed) {
      report::ReportOptions first = small_report(dir, nullptr);
      first.kinds = {"contours"};
      report::write_report(f.input(/*with_truth=*/false), first);
      earlier = directory_snapshot(dir);
      ASSERT_EQ(earlier.size(), 4u);
    }
    report::ReportOptions o = small_report(dir, nullptr);
    o.clusters = 0;
    bool reached_segmentation = false;
    std::set<std::string> at_segmentation;  // the destination when the segmentation starts
    o.log = [&](const std::string& line) {
      if (line.rfind("report: segmentations", 0) != 0) return;
      reached_segmentation = true;
      if (fs::exists(dir)) at_segmentation = listing(dir);
    };
    EXPECT_THROW(report::write_report(f.input(/*with_truth=*/true), o), UsageError);
    ASSERT_TRUE(reached_segmentation);
    std::set<std::string> earlier_names;
    for (const auto& [name, bytes] : earlier) earlier_names.insert(name);
    EXPECT_EQ(at_segmentation, earlier_names) << "the new report showed in the destination";
    if (existed) {
      EXPECT_EQ(directory_snapshot(dir), earlier);
    } else {
      EXPECT_FALSE(fs::exists(dir));
    }
    // Nothing is left beside it either: the staging directory went with the failure.
    EXPECT_EQ(listing(dir.parent_path()),
              existed ? std::set<std::string>{"existing"} : std::set<std::string>{});
  }
}

// A report written over an earlier one replaces it whole: the earlier report's pictures that
// this one does not draw are gone, so index.html lists exactly what is there.
TEST(Report, ARerunReplacesTheEarlierReportWhole) {
  const fs::path dir = temp_dir() / "report";
  report::write_report(fixture().input(/*with_truth=*/true), small_report(dir, nullptr));
  ASSERT_TRUE(fs::exists(dir / "curvature.png"));
  report::ReportOptions o = small_report(dir, nullptr);
  o.kinds = {"contours"};
  report::write_report(fixture().input(/*with_truth=*/false), o);
  EXPECT_EQ(listing(dir),
            (std::set<std::string>{"stats.csv", "contours.png", "report.json", "index.html"}));
  EXPECT_EQ(listing(dir.parent_path()), (std::set<std::string>{"report"}));
}

// A directory holding files that are not a report's is refused, not emptied.
TEST(Report, ADirectoryOfOtherFilesIsRefusedAndKept) {
  const fs::path dir = temp_dir() / "mine";
  fs::create_directories(dir);
  std::ofstream(dir / "keep.txt") << "mine\n";
  try {
    report::write_report(fixture().input(false), small_report(dir, nullptr));
    ADD_FAILURE() << "no error";
  } catch (const OutputError& e) {
    EXPECT_NE(std::string(e.what()).find("not a curv report"), std::string::npos) << e.what();
  }
  EXPECT_EQ(listing(dir), (std::set<std::string>{"keep.txt"}));
  EXPECT_EQ(read_file(dir / "keep.txt"), "mine\n");
  EXPECT_EQ(listing(dir.parent_path()), (std::set<std::string>{"mine"}));
  // An empty directory is fine.
  const fs::path empty = temp_dir() / "empty";
  fs::create_directories(empty);
  report::ReportOptions o = small_report(empty, nullptr);
  o.kinds = {};
  report::write_report(fixture().input(false), o);
  EXPECT_TRUE(fs::exists(empty / "index.html"));
}

TEST(Report, UncreatableDirectoryIsAnOutputError) {
  const fs::path file = temp_dir() / "a-file";
  std::ofstream(file) << "x\n";
  EXPECT_THROW(report::write_report(fixture().input(false), small_report(file / "report", nullptr)),
               OutputError);
  EXPECT_EQ(read_file(file), "x\n");
}

}  // namespace
}  // namespace curv::test
