// curv generate: an analytic surface, tessellated, with its exact differential geometry.
#include "app.h"
#include "option_table.h"

#include "curv/io/atomic_file.h"
#include "curv/io/write.h"
#include "curv/surfaces/ground_truth.h"

namespace curv::app {

namespace {
struct GenerateArgs {
  std::string output, truth, regions;
  std::shared_ptr<CliOptions<GenerateOptions>> options;
};

GenerateOptions plan_generate(const GenerateArgs& a) {
  check_distinct_outputs({{"-o", a.output}, {"--truth", a.truth}, {"--regions", a.regions}});
  GenerateOptions opt;
  a.options->given().apply(opt);
  return opt;
}

int run_generate(const GenerateArgs& a, const Globals& g) {
  const GenerateOptions opt = plan_generate(a);
  const auto t0 = std::chrono::steady_clock::now();
  const GeneratedSurface gen = generate_surface(opt);
  write_off(a.output, gen.mesh);
  if (!a.truth.empty()) write_truth_csv(a.truth, gen.truth);
  if (!a.regions.empty()) {
    std::string seg;
    for (int r : gen.face_region) seg += std::to_string(r) + "\n";
    write_file_atomically(a.regions, seg);
  }
  info(g, std::string(name_of(opt.surface)) + " (" + std::string(name_of(opt.tessellation)) +
              "): " + std::to_string(gen.mesh.num_vertices()) + " vertices, " +
              std::to_string(gen.mesh.num_faces()) + " triangles in " +
              std::to_string(seconds_since(t0)) + " s");
  return kOk;
}
}  // namespace

Job register_generate(CLI::App& sub, Globals& g) {
  auto a = std::make_shared<GenerateArgs>();
  sub.footer(
      "Surfaces: sphere, ellipsoid, torus (R=4, r=1), cylinder, helicoid, monkey-saddle,\n"
      "cylinder-cone, gaussian-bump, box, rounded-box. Tessellations: regular, irregular,\n"
      "mixed (monkey-saddle, sphere, ellipsoid), slivers (irregular, then --slivers F of the\n"
      "vertices inserted as near-duplicates 1-5% of the median edge from a vertex: slivers\n"
      "and valence-3 vertices, every vertex on the surface).\n"
      "Noise: each vertex moved by P x median edge length in a uniform random direction.\n"
      "Truth CSV: k1,k2,nx,ny,nz,d1x,d1y,d1z,d2x,d2y,d2z,interior,a,b,c,d,dcurv_valid");
  a->options = std::make_shared<CliOptions<GenerateOptions>>(sub, frontend::generate_options());
  sub.add_option("-o,--output", a->output, "Output mesh (OFF)")->required();
  sub.add_option("--truth", a->truth, "Output ground truth CSV, one row per vertex");
  sub.add_option("--regions", a->regions,
                 "Output the true region of each face (.seg: one label per line)");
  return {[a, &g] { return run_generate(*a, g); }, [a] { plan_generate(*a); }};
}

}  // namespace curv::app
