// curv segeval: the Princeton Segmentation Benchmark's metrics of a segmentation against one or
// more reference segmentations of the same mesh, averaged over the references.
#include "app.h"

#include "curv/core/error.h"
#include "curv/io/atomic_file.h"
#include "curv/io/read.h"
#include "curv/segment/metrics.h"
#include "curv/segment/seg_file.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>

namespace curv::app {

namespace {
struct SegevalArgs {
  std::string mesh, labels, json;
  std::vector<std::string> references;
  bool no_cut = false;
};

nlohmann::json score_json(const segment::SegmentationScores& s) {
  auto num = [](double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); };
  return {{"rand_index_error", num(s.rand_index_error)},
          {"hamming", num(s.hamming)},
          {"missing_rate", num(s.missing_rate)},
          {"false_alarm_rate", num(s.false_alarm_rate)},
          {"gce", num(s.gce)},
          {"lce", num(s.lce)},
          {"cut_discrepancy", num(s.cut_discrepancy)},
          {"segments", s.segments},
          {"reference_segments", s.reference_segments}};
}

std::string row(const std::string& name, const segment::SegmentationScores& s) {
  char buf[512];
  char cd[32];
  if (std::isfinite(s.cut_discrepancy))
    std::snprintf(cd, sizeof cd, "%9.6f", s.cut_discrepancy);
  else
    std::snprintf(cd, sizeof cd, "%9s", "-");
  std::snprintf(buf, sizeof buf, "%-28s %9.6g %9.6g %9.6g %9.6g %9.6g %9.6g %s %5d\n", name.c_str(),
                s.rand_index_error, s.hamming, s.missing_rate, s.false_alarm_rate, s.gce, s.lce, cd,
                s.reference_segments);
  return buf;
}

int run_segeval(const SegevalArgs& a, const Globals& g) {
  ReadOptions ro;
  ro.require_mesh = true;
  const Surface mesh = read_surface(a.mesh, ro);
  const int n = mesh.input_face_count > 0 ? mesh.input_face_count : mesh.num_faces();
  const std::vector<int> labels = segment::read_seg(a.labels, n);
  segment::ScoreOptions so;
  so.cut_discrepancy = !a.no_cut;
  std::vector<segment::SegmentationScores> scores;
  for (const auto& ref : a.references) {
    const std::vector<int> reference = segment::read_seg(ref, n);
    try {
      scores.push_back(segment::score_segmentation(mesh, labels, reference, so));
    } catch (const InputError& e) {
      throw InputError(a.mesh + ": " + e.what());  // the mesh is what cannot be scored
    }
  }
  const segment::SegmentationScores mean = segment::mean_scores(scores);

  std::string table;
  char head[512];
  std::snprintf(head, sizeof head, "%-28s %9s %9s %9s %9s %9s %9s %9s %5s\n", "reference", "1-RI",
                "HD", "Rm", "Rf", "GCE", "LCE", "CD", "segs");
  table += head;
  for (std::size_t i = 0; i < scores.size(); ++i)
    table += row(std::filesystem::path(a.references[i]).filename().string(), scores[i]);
  if (scores.size() > 1)
    table += row("mean (" + std::to_string(scores.size()) + " references)", mean);
  std::cout << a.labels << ": " << labels.size() << " faces, " << mean.segments << " segments\n"
            << table;

  if (!a.json.empty()) {
    nlohmann::json j;
    j["mesh"] = a.mesh;
    j["labels"] = a.labels;
    j["faces"] = n;
    j["segments"] = mean.segments;
    nlohmann::json per = nlohmann::json::array();
    for (std::size_t i = 0; i < scores.size(); ++i) {
      nlohmann::json s = score_json(scores[i]);
      s["reference"] = a.references[i];
      per.push_back(s);
    }
    j["references"] = per;
    j["mean"] = score_json(mean);
    write_file_atomically(a.json, j.dump(2) + "\n");
  }
  (void)g;
  return kOk;
}
}  // namespace

Job register_segeval(CLI::App& sub, Globals& g) {
  auto a = std::make_shared<SegevalArgs>();
  sub.footer(
      "Metrics (Chen, Golovinskiy & Funkhouser 2009): 1-RI = 1 - Rand index over faces; HD = "
      "Hamming\n"
      "distance (Rm + Rf) / 2, area-weighted (Rm missing rate, Rf false alarm rate); GCE, LCE =\n"
      "consistency errors (area-weighted); CD = cut discrepancy over avgRadius ('-' when a side "
      "has\n"
      "no cut). The last row averages over the references. Lower is better everywhere.");
  sub.add_option("mesh", a->mesh, "The mesh the labels refer to (its face order)")->required();
  sub.add_option("labels", a->labels, "Segmentation to score (.seg, one label per face)")
      ->required();
  sub.add_option("references", a->references, "Reference segmentations (.seg)")->required();
  sub.add_option("--json", a->json, "Also write the scores as JSON");
  sub.add_flag("--no-cut-discrepancy", a->no_cut,
               "Skip the cut discrepancy (the only metric needing distances)");
  return {[a, &g] { return run_segeval(*a, g); }, [] {}};  // files only, nothing to check
}

}  // namespace curv::app
