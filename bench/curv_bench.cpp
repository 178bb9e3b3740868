// curv_bench: seconds per million vertices of each estimator on generated tori and on the real
// meshes of ../shared/data/meshes, with the peak memory and each method's ratio to rusinkiewicz
// measured in the same run; and `--check`, which verifies that the robust estimator's results do
// not depend on the thread count or on the vector width of its kernels.
//
// Each (input, method, repetition) runs in a fresh child process (this executable with --run),
// which loads the mesh and runs the whole estimate (topology, input normals, estimator), as
// `curv estimate` does without writing outputs; the parent reads the child's wall times for the
// load and the estimate and its peak resident memory (VmHWM) from a pipe, and its CPU time from
// wait4().
// Timings are medians over the repetitions. Benchmarks are not tests: nothing here has a timing
// threshold.
#include "process_memory.h"

#include "curv/core/curvature.h"
#include "curv/core/error.h"
#include "curv/core/topology.h"
#include "curv/estimators/estimate.h"
#include "curv/estimators/robust.h"
#include "curv/estimators/robust_kernels.h"
#include "curv/io/read.h"
#include "curv/io/write.h"
#include "curv/normals/normals.h"
#include "curv/surfaces/ground_truth.h"

#include <spawn.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::vector<std::string> split(const std::string& s, char sep = ',') {
  std::vector<std::string> out;
  std::stringstream in(s);
  for (std::string item; std::getline(in, item, sep);)
    if (!item.empty()) out.push_back(item);
  return out;
}

std::string first_line(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  return line;
}

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  return "unknown";
}

bool exists(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0;
}

// ---------------------------------------------------------------------------------------------
// Child: load, estimate, report.

int run_child(const std::string& input, const std::string& method, int threads) {
  const auto t0 = Clock::now();
  const curv::Surface surface = curv::read_surface(input);
  const double t_load = seconds_since(t0);
  curv::EstimateOptions opt;
  opt.method = curv::parse_method(method);
  curv::RunOptions run;
  run.threads = threads;
  const bool robust = method == "robust" || method == "robust-edge";
  opt.robust.diagnostics = robust;  // for the mean IRLS iteration count (negligible cost)
  const auto t1 = Clock::now();
  const curv::CurvatureField field = curv::estimate_curvature(surface, opt, run);
  const double t_est = seconds_since(t1);
  double iterations = -1.0;
  if (robust && !field.diagnostics.iterations.empty()) {
    double s = 0.0;
    for (int it : field.diagnostics.iterations) s += it;
    iterations = s / static_cast<double>(field.diagnostics.iterations.size());
  }
  int ok = 0;
  for (const auto& v : field.vertices) ok += curv::status_has_estimate(v.status) ? 1 : 0;
  // Peak resident memory of this process since its exec (wait4's ru_maxrss would include the
  // parent's, inherited through the spawn).
  long hwm_kb = 0;
  {
    std::ifstream in("/proc/self/status");
    for (std::string line; std::getline(in, line);)
      if (line.rfind("VmHWM:", 0) == 0) hwm_kb = std::atol(line.c_str() + 6);
  }
  std::printf("RESULT load=%.6f estimate=%.6f vertices=%d estimated=%d irls=%.3f peak_kb=%ld\n",
              t_load, t_est, surface.num_vertices(), ok, iterations, hwm_kb);
  return 0;
}

// ---------------------------------------------------------------------------------------------
// Parent: spawn, collect.

struct Sample {
  bool ok = false;
  double load = 0, estimate = 0, total = 0, cpu = 0, irls = -1;
  long peak_kb = 0;
  int vertices = 0;
};

Sample spawn_child(const std::string& exe, const std::string& input, const std::string& method,
                   int threads) {
  Sample s;
  int fd[2];
  if (::pipe(fd) != 0) return s;
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fd[1], STDOUT_FILENO);
  posix_spawn_file_actions_addclose(&actions, fd[0]);
  const std::string th = std::to_string(threads);
  std::vector<std::string> args = {exe, "--run", input, method, th};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const auto t0 = Clock::now();
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, exe.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(fd[1]);
  if (rc != 0) {
    ::close(fd[0]);
    return s;
  }
  std::string out;
  char buf[4096];
  for (ssize_t got; (got = ::read(fd[0], buf, sizeof buf)) > 0;)
    out.append(buf, static_cast<size_t>(got));
  ::close(fd[0]);
  int status = 0;
  struct rusage ru;
  std::memset(&ru, 0, sizeof ru);
  if (::wait4(pid, &status, 0, &ru) != pid) return s;
  s.total = seconds_since(t0);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) return s;
  const auto pos = out.find("RESULT ");
  if (pos == std::string::npos) return s;
  int estimated = 0;
  if (std::sscanf(out.c_str() + pos,
                  "RESULT load=%lf estimate=%lf vertices=%d estimated=%d irls=%lf peak_kb=%ld",
                  &s.load, &s.estimate, &s.vertices, &estimated, &s.irls, &s.peak_kb) != 6)
    return s;
  s.cpu = static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
          1e-6 * static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
  s.ok = true;
  return s;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct Row {
  std::string input, method;
  int vertices = 0, reps = 0;
  double load = 0, estimate = 0, total = 0, cpu = 0, irls = -1;
  long peak_kb = 0;
};

// ---------------------------------------------------------------------------------------------
// --check: results independent of threads and of the kernels' vector width.

bool same_field(const curv::CurvatureField& a, const curv::CurvatureField& b, std::string& why) {
  if (a.size() != b.size()) {
    why = "sizes differ";
    return false;
  }
  auto eq = [](const auto& x, const auto& y) { return std::memcmp(&x, &y, sizeof x) == 0; };
  for (int i = 0; i < a.size(); ++i) {
    const auto &u = a.vertices[i], &v = b.vertices[i];
    if (u.status != v.status || !eq(u.k1, v.k1) || !eq(u.k2, v.k2) || !eq(u.d1, v.d1) ||
        !eq(u.d2, v.d2) || !eq(u.normal, v.normal) || !eq(u.dcurv, v.dcurv)) {
      why = "vertex " + std::to_string(i) + " differs";
      return false;
    }
  }
  const auto &da = a.diagnostics, &db = b.diagnostics;
  if (da.iterations != db.iterations || da.samples != db.samples ||
      std::memcmp(da.sigma.data(), db.sigma.data(), da.sigma.size() * sizeof(double)) != 0 ||
      std::memcmp(da.mean_weight.data(), db.mean_weight.data(),
                  da.mean_weight.size() * sizeof(double)) != 0) {
    why = "diagnostics differ";
    return false;
  }
  return true;
}

int run_check() {
  using namespace curv;
  int failures = 0, checks = 0;
  auto make = [](AnalyticSurface s, Tessellation t, int n, double noise) {
    GenerateOptions o;
    o.surface = s;
    o.tessellation = t;
    o.vertices = n;
    o.noise = noise;
    return generate_surface(o).mesh;
  };
  struct Case {
    std::string name;
    Surface surface;
  };
  std::vector<Case> cases;
  cases.push_back({"torus regular 3K noise 0.05",
                   make(AnalyticSurface::torus, Tessellation::regular, 3000, 0.05)});
  cases.push_back({"helicoid irregular 3K noise 0.05",
                   make(AnalyticSurface::helicoid, Tessellation::irregular, 3000, 0.05)});
  {
    Surface cloud;
    cloud.kind = SurfaceKind::point_cloud;
    cloud.positions =
        make(AnalyticSurface::ellipsoid, Tessellation::irregular, 3000, 0.02).positions;
    cases.push_back({"ellipsoid cloud 3K noise 0.02", cloud});
  }
  for (const auto& c : cases) {
    const bool mesh = c.surface.is_mesh();
    std::optional<MeshTopology> topo;
    if (mesh) topo.emplace(c.surface);
    NormalOptions no;
    no.method = mesh ? NormalMethod::max1999 : NormalMethod::pca;
    const auto normals = vertex_normals(c.surface, topo ? &*topo : nullptr, no);
    std::vector<RobustOptions> variants;
    {
      RobustOptions o;
      o.diagnostics = true;
      variants.push_back(o);
      if (mesh) {
        o.sampling = RobustSampling::edges;
        variants.push_back(o);
      }
      RobustOptions p = RobustOptions::paper();
      p.diagnostics = true;
      p.residual_scaling = ResidualScaling::length;
      variants.push_back(p);
    }
    for (auto o : variants) {
      const std::string what = c.name + ", " + std::string(name_of(o.sampling)) +
                               (o.refine_normals == 0 ? ", paper + length scaling" : "");
      RunOptions run;
      run.derivatives = true;
      run.threads = 1;
      detail::set_kernel_isa(detail::KernelIsa::automatic);
      const std::string wide = detail::kernel_isa_name();
      const auto a = robust_curvature(c.surface, topo ? &*topo : nullptr, normals, o, run);
      run.threads = 2;
      const auto b = robust_curvature(c.surface, topo ? &*topo : nullptr, normals, o, run);
      std::string why;
      ++checks;
      if (!same_field(a, b, why)) {
        ++failures;
        std::printf("FAIL  %s: 1 vs 2 threads: %s\n", what.c_str(), why.c_str());
      } else {
        std::printf("ok    %s: 1 and 2 threads identical\n", what.c_str());
      }
      // Each narrower vector width the processor has against the widest.
      for (auto isa : {detail::KernelIsa::avx2, detail::KernelIsa::baseline}) {
        detail::set_kernel_isa(isa);
        const std::string narrow = detail::kernel_isa_name();
        if (narrow == wide) continue;  // the processor has no wider kernels
        const auto s = robust_curvature(c.surface, topo ? &*topo : nullptr, normals, o, run);
        ++checks;
        if (!same_field(b, s, why)) {
          ++failures;
          std::printf("FAIL  %s: %s vs %s kernels: %s\n", what.c_str(), wide.c_str(),
                      narrow.c_str(), why.c_str());
        } else {
          std::printf("ok    %s: %s and %s kernels identical\n", what.c_str(), wide.c_str(),
                      narrow.c_str());
        }
      }
      detail::set_kernel_isa(detail::KernelIsa::automatic);
    }
  }
  std::printf("%d passed, %d failed\n", checks - failures, failures);
  return failures == 0 ? 0 : 1;
}

void usage() {
  std::puts(
      "usage: curv_bench [options]\n"
      "  --sizes LIST     generated regular tori with 2% noise, vertex counts (default "
      "100000,1000000)\n"
      "  --meshes LIST    real meshes: files, or 'default' (the dragon and the armadillo of\n"
      "                   ../shared/data/meshes), or 'none' (default: default)\n"
      "  --methods LIST   estimators (default rusinkiewicz,normal-cycle,cubic,robust-edge,robust)\n"
      "  -j, --threads N  threads per estimate (0: all cores; default 0)\n"
      "  --repeat K       repetitions per (input, method); medians are reported (default 3)\n"
      "  --work DIR       where generated meshes are cached (default /tmp/curv_bench)\n"
      "  --csv FILE       also write the table as CSV\n"
      "  --check          verify that robust results do not depend on the thread count or on the\n"
      "                   kernels' vector width (exit 1 if they do); runs nothing else\n"
      "  --run INPUT METHOD THREADS   (internal) one measurement in this process");
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (!args.empty() && args[0] == "--run") {
    if (args.size() != 4) return 2;
    // The memory policy of the `curv` command (curv_process_memory), so a child costs what
    // `curv estimate` costs.
    curv::process_memory::use_policy();
    try {
      return run_child(args[1], args[2], std::atoi(args[3].c_str()));
    } catch (const std::exception& e) {
      std::fprintf(stderr, "curv_bench: %s\n", e.what());
      return 3;
    }
  }
  std::vector<int> sizes = {100000, 1000000};
  std::string meshes = "default", csv, work = "/tmp/curv_bench";
  std::vector<std::string> methods = {"rusinkiewicz", "normal-cycle", "cubic", "robust-edge",
                                      "robust"};
  int threads = 0, repeat = 3;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= args.size()) {
        usage();
        std::exit(2);
      }
      return args[++i];
    };
    if (a == "--check") {
      try {
        return run_check();
      } catch (const std::exception& e) {
        std::fprintf(stderr, "curv_bench: %s\n", e.what());
        return 3;
      }
    } else if (a == "--sizes") {
      sizes.clear();
      for (const auto& s : split(value())) sizes.push_back(std::atoi(s.c_str()));
      if (sizes.size() == 1 && sizes[0] == 0) sizes.clear();
    } else if (a == "--meshes") {
      meshes = value();
    } else if (a == "--methods") {
      methods = split(value());
    } else if (a == "-j" || a == "--threads") {
      threads = std::atoi(value().c_str());
    } else if (a == "--repeat") {
      repeat = std::max(1, std::atoi(value().c_str()));
    } else if (a == "--work") {
      work = value();
    } else if (a == "--csv") {
      csv = value();
    } else {
      usage();
      return a == "-h" || a == "--help" ? 0 : 2;
    }
  }
  char self[4096];
  const ssize_t len = ::readlink("/proc/self/exe", self, sizeof self - 1);
  if (len <= 0) return 3;
  self[len] = 0;
  const std::string exe = self;

  // Inputs: generated tori (cached as OFF files), then the real meshes.
  std::vector<std::pair<std::string, std::string>> inputs;  // label, path
  ::mkdir(work.c_str(), 0755);
  for (int n : sizes) {
    const std::string path = work + "/torus_regular_" + std::to_string(n) + "_noise0.02.off";
    if (!exists(path)) {
      std::fprintf(stderr, "generating %s ...\n", path.c_str());
      curv::GenerateOptions g;
      g.vertices = n;
      g.noise = 0.02;
      curv::write_off(path, curv::generate_surface(g).mesh);
    }
    inputs.push_back({"torus " + std::to_string(n / 1000) + "K", path});
  }
  if (meshes == "default") {
    const std::string dir = std::string(CURV_SHARED_DATA_DIR) + "/meshes/";
    for (const char* f : {"stanford_dragon_vrip.ply", "armadillo_cc2_synthetic.ply"})
      if (exists(dir + f))
        inputs.push_back({f, dir + f});
      else
        std::fprintf(stderr, "note: %s%s not found, skipped\n", dir.c_str(), f);
  } else if (meshes != "none") {
    for (const auto& f : split(meshes)) inputs.push_back({f.substr(f.find_last_of('/') + 1), f});
  }

  std::printf("curv_bench: %s, %u hardware threads, threads per estimate: %d, robust kernels: %s\n",
              cpu_model().c_str(), std::thread::hardware_concurrency(), threads,
              curv::detail::kernel_isa_name());
  std::printf("load average at start: %s\n", first_line("/proc/loadavg").c_str());
  std::printf(
      "medians of %d runs; estimate = topology + input normals + estimator (as curv estimate,\n"
      "without writing); total = the child process's wall time (load + estimate + exit)\n\n",
      repeat);
  std::printf("%-28s %9s %-17s %4s %7s %9s %9s %8s %8s %8s %6s %9s %9s\n", "input", "vertices",
              "method", "reps", "load_s", "estim_s", "s/Mvert", "cpu_s", "total_s", "peak_MB",
              "irls", "x_rus_est", "x_rus_tot");
  std::vector<Row> rows;
  for (const auto& [label, path] : inputs) {
    std::map<std::string, Row> by_method;
    for (const auto& method : methods) {
      std::vector<double> load, est, total, cpu, irls;
      Row r;
      r.input = label;
      r.method = method;
      for (int k = 0; k < repeat; ++k) {
        const Sample s = spawn_child(exe, path, method, threads);
        if (!s.ok) continue;
        load.push_back(s.load);
        est.push_back(s.estimate);
        total.push_back(s.total);
        cpu.push_back(s.cpu);
        irls.push_back(s.irls);
        r.vertices = s.vertices;
        r.peak_kb = std::max(r.peak_kb, s.peak_kb);
      }
      r.reps = static_cast<int>(est.size());
      if (r.reps == 0) {
        std::printf("%-28s %9s %-17s failed\n", label.c_str(), "-", method.c_str());
        continue;
      }
      r.load = median(load);
      r.estimate = median(est);
      r.total = median(total);
      r.cpu = median(cpu);
      r.irls = median(irls);
      by_method[method] = r;
      const auto rus = by_method.find("rusinkiewicz");
      const bool have_rus = rus != by_method.end() && rus->second.estimate > 0.0;
      char ratio_est[32] = "-", ratio_tot[32] = "-", irls_s[16] = "-";
      if (have_rus) {
        std::snprintf(ratio_est, sizeof ratio_est, "%.1f", r.estimate / rus->second.estimate);
        std::snprintf(ratio_tot, sizeof ratio_tot, "%.1f", r.total / rus->second.total);
      }
      if (r.irls >= 0) std::snprintf(irls_s, sizeof irls_s, "%.2f", r.irls);
      std::printf("%-28s %9d %-17s %4d %7.2f %9.2f %9.2f %8.2f %8.2f %8.0f %6s %9s %9s\n",
                  label.c_str(), r.vertices, method.c_str(), r.reps, r.load, r.estimate,
                  r.estimate / (1e-6 * std::max(1, r.vertices)), r.cpu, r.total,
                  static_cast<double>(r.peak_kb) / 1024.0, irls_s, ratio_est, ratio_tot);
      std::fflush(stdout);
      rows.push_back(r);
    }
  }
  std::printf("\nload average at end: %s\n", first_line("/proc/loadavg").c_str());
  if (!csv.empty()) {
    std::ofstream out(csv);
    out << "input,vertices,method,reps,load_s,estimate_s,s_per_mvert,cpu_s,total_s,peak_mb,irls\n";
    for (const auto& r : rows)
      out << r.input << ',' << r.vertices << ',' << r.method << ',' << r.reps << ',' << r.load
          << ',' << r.estimate << ',' << r.estimate / (1e-6 * std::max(1, r.vertices)) << ','
          << r.cpu << ',' << r.total << ',' << static_cast<double>(r.peak_kb) / 1024.0 << ','
          << r.irls << '\n';
  }
  return 0;
}
