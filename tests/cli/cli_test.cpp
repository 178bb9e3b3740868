// End-to-end tests of the real `curv` binary: exit codes, outputs, formats, the malformed corpus.
#include "support/test_support.h"

#include "curv/io/read.h"
#include "curv/io/read_csv.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

namespace curv::test {
namespace {

namespace fs = std::filesystem;

// A small generated torus with its truth, shared by the tests below.
struct Torus {
  fs::path dir, mesh, truth;
  Torus() {
    dir = temp_dir();
    mesh = dir / "torus.off";
    truth = dir / "torus_truth.csv";
    const auto r = run_curv("generate --surface torus --tessellation regular --vertices 2000 -o " +
                            shell_quoted(mesh) + " --truth " + shell_quoted(truth) + " --quiet");
    if (r.exit_code != 0) throw std::runtime_error("generate failed: " + r.err);
  }
};
const Torus& torus() {
  static Torus t;
  return t;
}

TEST(Cli, HelpOnEverySubcommand) {
  for (const char* sub : {"", "estimate", "generate", "eval"}) {
    const auto r = run_curv(std::string(sub) + " --help");
    EXPECT_EQ(r.exit_code, 0) << sub;
    EXPECT_NE(r.out.find("Usage"), std::string::npos) << sub;
  }
}

TEST(Cli, HelpShowsTheDefaultsInUse) {
  // `curv estimate` takes a file's own normals where it has them (auto); `curv trace` uses Max's
  // on a mesh: each help must show the default that command really uses.
  for (const auto& [sub, shown] :
       {std::pair{"estimate", "--normals TEXT=auto"}, std::pair{"trace", "--normals TEXT=max"}}) {
    const auto r = run_curv(std::string(sub) + " --help");
    ASSERT_EQ(r.exit_code, 0) << sub;
    EXPECT_NE(r.out.find(shown), std::string::npos) << sub << ":\n" << r.out;
  }
}

TEST(Cli, UsageErrorsExitOne) {
  EXPECT_EQ(run_curv("").exit_code, 1);
  EXPECT_EQ(run_curv("no-such-command").exit_code, 1);
  EXPECT_EQ(run_curv("estimate").exit_code, 1);  // missing input
  EXPECT_EQ(
      run_curv("estimate " + shell_quoted(torus().mesh) + " -o x.ply --method no-such").exit_code,
      1);
  EXPECT_EQ(run_curv("estimate " + shell_quoted(torus().mesh)).exit_code, 1);  // nothing to write
  EXPECT_EQ(run_curv("generate --surface klein-bottle -o x.off").exit_code, 1);
}

//! Malformed list items and numbers are usage errors (exit 1, not internal failures), found before
//! any input is read (the input named does not exist). fuzz/regressions/options/ has them too.
TEST(Cli, MalformedListsAndNumbersAreUsageErrorsBeforeAnyInput) {
  const std::string missing = shell_quoted(temp_dir() / "missing.off");
  for (const std::string& args :
       {"render " + missing + " -o x.png --compare robust,,cubic",
        "segment " + missing + " --png x.png --size x600",
        "segment " + missing + " --png x.png --view 90,up",
        "compare " + missing + " -o report --view 1,,2", std::string("eval -n 2000,many"),
        std::string("eval --noise 0,x"), std::string("trace --near 5,zero,0")}) {
    const auto r = run_curv(args + " --quiet");
    EXPECT_EQ(r.exit_code, 1) << args << ": " << r.err;
    EXPECT_EQ(r.err.find("internal error"), std::string::npos) << args << ": " << r.err;
  }
}

//! --slivers sets the share of near-duplicates of the slivers tessellation; given for another
//! tessellation (or none in eval's list) or outside [0, 0.5] it is a usage error.
TEST(Cli, SliversFractionOnlyForTheSliversTessellation) {
  const fs::path dir = temp_dir();
  const fs::path mesh = dir / "s.off", truth = dir / "s.csv";
  const auto r = run_curv("generate -s helicoid -t slivers -n 2000 --slivers 0.2 -o " +
                          shell_quoted(mesh) + " --truth " + shell_quoted(truth) + " --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(read_surface(mesh.string()).num_vertices(), 2000);
  const std::string out = " -o " + shell_quoted(dir / "x.off") + " --quiet";
  EXPECT_EQ(run_curv("generate -t slivers -n 2000 --slivers 0.6" + out).exit_code, 1);
  EXPECT_EQ(run_curv("generate -t slivers -n 2000 --slivers -0.1" + out).exit_code, 1);
  EXPECT_EQ(run_curv("generate -t irregular -n 2000 --slivers 0.1" + out).exit_code, 1);
  EXPECT_EQ(run_curv("eval -t irregular -n 2000 --slivers 0.1 -m rusinkiewicz --quiet").exit_code,
            1);
  EXPECT_EQ(run_curv("trace -t regular -n 2000 --slivers 0.1 --quiet").exit_code, 1);
  EXPECT_EQ(
      run_curv("eval -t irregular,slivers -n 2000 --slivers 0.1 -m rusinkiewicz --quiet").exit_code,
      0);
}

TEST(Cli, EstimateWritesPlyAndCsvInInputOrder) {
  const fs::path dir = temp_dir();
  const fs::path ply = dir / "t.ply", csv = dir / "t.csv";
  const auto r =
      run_curv("estimate " + shell_quoted(torus().mesh) + " -o " + shell_quoted(ply) + " --csv " +
               shell_quoted(csv) + " --method rusinkiewicz --derivatives --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << "--quiet must silence stderr: " << r.err;
  const std::string header = read_file(ply).substr(0, 1200);
  for (const char* prop : {"x", "y", "z", "nx", "ny", "nz", "k1", "k2", "d1x", "d1y", "d1z", "d2x",
                           "d2y", "d2z", "a", "b", "c", "d", "quality"})
    EXPECT_NE(header.find(std::string("property double ") + prop + "\n"), std::string::npos)
        << prop;
  EXPECT_NE(header.find("property uchar red"), std::string::npos);
  EXPECT_NE(header.find("element face"), std::string::npos);
  // The PLY reads back through the front door with the same vertices and faces.
  const Surface back = read_surface(ply.string());
  const Surface orig = read_surface(torus().mesh.string());
  ASSERT_EQ(back.num_vertices(), orig.num_vertices());
  ASSERT_EQ(back.num_faces(), orig.num_faces());
  for (int i = 0; i < orig.num_vertices(); ++i) ASSERT_EQ(back.positions[i], orig.positions[i]);
  // The CSV: header contract, one row per vertex, plausible torus values.
  const std::string text = read_file(csv);
  EXPECT_EQ(text.substr(0, text.find('\n')),
            "k1,k2,d1x,d1y,d1z,d2x,d2y,d2z,nx,ny,nz,a,b,c,d,status");
  EXPECT_EQ(count_lines(text), orig.num_vertices() + 1);
  const CurvatureField field = read_curvature_csv(csv.string());
  const auto truth = read_truth_csv(torus().truth.string());
  ASSERT_EQ(field.size(), static_cast<int>(truth.size()));
  for (int i = 0; i < field.size(); ++i) {
    EXPECT_EQ(field.vertices[i].status, VertexStatus::ok);
    EXPECT_NEAR(field.vertices[i].k1, truth[i].k1, 0.05) << i;
    EXPECT_NEAR(field.vertices[i].k2, truth[i].k2, 0.05) << i;
  }
}

TEST(Cli, AsciiPlyAndThreadsGiveIdenticalResults) {
  const fs::path dir = temp_dir();
  const auto a = run_curv("estimate " + shell_quoted(torus().mesh) + " --csv " +
                          shell_quoted(dir / "1.csv") + " -j 1 -q");
  const auto b = run_curv("estimate " + shell_quoted(torus().mesh) + " --csv " +
                          shell_quoted(dir / "2.csv") + " -j 2 -q");
  ASSERT_EQ(a.exit_code, 0);
  ASSERT_EQ(b.exit_code, 0);
  EXPECT_EQ(read_file(dir / "1.csv"), read_file(dir / "2.csv"));
  const auto c = run_curv("estimate " + shell_quoted(torus().mesh) + " -o " +
                          shell_quoted(dir / "a.ply") + " --ascii -q");
  ASSERT_EQ(c.exit_code, 0);
  EXPECT_NE(read_file(dir / "a.ply").find("format ascii 1.0"), std::string::npos);
  EXPECT_EQ(read_surface((dir / "a.ply").string()).num_vertices(),
            read_surface(torus().mesh.string()).num_vertices());
}

TEST(Cli, GenerateIsDeterministicAndEvalPrintsTheTable) {
  const fs::path dir = temp_dir();
  for (const char* name : {"a", "b"}) {
    const auto r = run_curv(
        "generate --surface helicoid --tessellation irregular --vertices 1500 "
        "--noise 0.02 --seed 5 -q -o " +
        shell_quoted(dir / (std::string(name) + ".off")) + " --truth " +
        shell_quoted(dir / (std::string(name) + ".csv")));
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  EXPECT_EQ(read_file(dir / "a.off"), read_file(dir / "b.off"));
  EXPECT_EQ(read_file(dir / "a.csv"), read_file(dir / "b.csv"));
  EXPECT_EQ(read_file(dir / "a.csv").substr(0, 60),
            std::string("k1,k2,nx,ny,nz,d1x,d1y,d1z,d2x,d2y,d2z,interior,a,b,c,d,dcurv_valid\n")
                .substr(0, 60));

  const auto e = run_curv(
      "eval --surface torus --tessellation regular --vertices 2000 --noise 0,0.1 "
      "--methods rusinkiewicz -q --csv " +
      shell_quoted(dir / "eval.csv"));
  ASSERT_EQ(e.exit_code, 0) << e.err;
  EXPECT_NE(e.out.find("rms_k1"), std::string::npos);
  const std::string csv = read_file(dir / "eval.csv");
  EXPECT_EQ(count_lines(csv), 3);  // header + 2 cases
  EXPECT_NE(csv.find("torus,regular,2000"), std::string::npos);
}

TEST(Cli, RobustOptionsDiagnosticsRefinedNormalsAndTrace) {
  const fs::path dir = temp_dir();
  const auto r =
      run_curv("estimate " + shell_quoted(torus().mesh) + " --csv " + shell_quoted(dir / "r.csv") +
               " --diagnostics " + shell_quoted(dir / "d.csv") + " --refine-normals " +
               shell_quoted(dir / "n.ply") + " --region-scale 4 -q");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string diag = read_file(dir / "d.csv");
  EXPECT_EQ(diag.substr(0, diag.find('\n')), "iterations,sigma,mean_weight,samples,status");
  EXPECT_EQ(count_lines(diag), count_lines(read_file(dir / "r.csv")));
  const Surface refined = read_surface((dir / "n.ply").string());
  ASSERT_TRUE(refined.has_normals());
  const CurvatureField field = read_curvature_csv((dir / "r.csv").string());
  for (int i = 0; i < field.size(); ++i)
    EXPECT_NEAR((refined.normals[i] - field.vertices[i].normal).norm(), 0.0, 1e-12);
  // Diagnostics belong to the robust methods only.
  EXPECT_EQ(
      run_curv("estimate " + shell_quoted(torus().mesh) + " --csv " + shell_quoted(dir / "x.csv") +
               " --method rusinkiewicz --diagnostics " + shell_quoted(dir / "y.csv"))
          .exit_code,
      1);
  EXPECT_EQ(run_curv("estimate " + shell_quoted(torus().mesh) + " --csv " +
                     shell_quoted(dir / "x.csv") + " --normals robust:x")
                .exit_code,
            1);
  // The paper's Fig. 8: IRLS converges at the outer-equator vertex of a noisy torus.
  const auto t =
      run_curv("trace -s torus -n 4000 --noise 0.2 --csv " + shell_quoted(dir / "t.csv") +
               " --weights " + shell_quoted(dir / "w.ply") + " -q");
  ASSERT_EQ(t.exit_code, 0) << t.err;
  EXPECT_NE(t.out.find("iteration"), std::string::npos);
  EXPECT_GT(count_lines(read_file(dir / "t.csv")), 2);
  EXPECT_EQ(read_surface((dir / "w.ply").string()).num_vertices(), 4000);
  const auto m = run_curv("methods --cloud");
  EXPECT_EQ(m.exit_code, 0);
  EXPECT_EQ(m.out, "robust,cubic\n");
}

TEST(Cli, CompareTableAndCsv) {
  const fs::path dir = temp_dir();
  const auto r = run_curv("compare " + shell_quoted(torus().mesh) +
                          " --methods robust,rusinkiewicz,normal-cycle -q --csv " +
                          shell_quoted(dir / "c.csv"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("Spearman"), std::string::npos);
  EXPECT_NE(r.out.find("reference robust"), std::string::npos);
  EXPECT_EQ(count_lines(read_file(dir / "c.csv")), 4);
}

TEST(Cli, SegmentWritesLabelsAndAPicture) {
  const fs::path dir = temp_dir();
  const auto r = run_curv("segment " + shell_quoted(torus().mesh) + " --method rusinkiewicz -o " +
                          shell_quoted(dir / "t.seg") + " --png " + shell_quoted(dir / "t.png") +
                          " --size 200x150 -q");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(count_lines(read_file(dir / "t.seg")), read_surface(torus().mesh.string()).num_faces());
  const std::string png = read_file(dir / "t.png");
  ASSERT_GT(png.size(), 24u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  EXPECT_EQ(run_curv("segment " + shell_quoted(torus().mesh) + " --png " +
                     shell_quoted(dir / "x.png") + " --size 200")
                .exit_code,
            1);
}

TEST(Cli, PointCloudWithMeshOnlyMethodIsAUsageError) {
  const fs::path dir = temp_dir();
  const fs::path xyz = dir / "c.xyz";
  {
    std::ofstream out(xyz);
    for (int i = 0; i < 50; ++i) out << i * 0.1 << " " << (i % 7) * 0.1 << " 0\n";
  }
  const auto r = run_curv("estimate " + shell_quoted(xyz) + " -o " + shell_quoted(dir / "c.ply") +
                          " --method rusinkiewicz");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("point cloud"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "c.ply"));
}

// Every file of the malformed corpus: exit code 2, one line on stderr naming the file, fast,
// and no output file left behind.
TEST(Cli, MalformedCorpusFailsFastWithExitTwo) {
  const fs::path corpus = test_data_dir() / "malformed";
  std::ifstream manifest(corpus / "expected.tsv");
  ASSERT_TRUE(manifest) << "missing " << (corpus / "expected.tsv");
  std::string line;
  int n = 0;
  while (std::getline(manifest, line)) {
    if (line.empty() || line[0] == '#') continue;
    const std::string name = line.substr(0, line.find('\t'));
    const fs::path out = temp_dir() / "out.ply";
    const auto t0 = std::chrono::steady_clock::now();
    const auto r =
        run_curv("estimate " + shell_quoted(corpus / name) + " -o " + shell_quoted(out) + " -q");
    const double secs =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_EQ(r.exit_code, 2) << name << ": " << r.err;
    EXPECT_EQ(count_lines(r.err), 1) << name << ": " << r.err;
    EXPECT_NE(r.err.find(name), std::string::npos) << "message must name the file: " << r.err;
    EXPECT_LT(secs, 5.0) << name;
    EXPECT_FALSE(fs::exists(out)) << name;
    EXPECT_TRUE(fs::is_empty(out.parent_path())) << name << ": temporary file left behind";
    ++n;
  }
  EXPECT_GE(n, 20);
}

// Every command on every file of ../shared/data: tests/reliability/stress_shared_data_test.cpp.

// The vertex element of a binary little-endian PLY the suite wrote: each property's name, whether
// it is float (else double; uchar properties are read as their byte), and the rows.
struct PlyVertices {
  std::vector<std::string> names;
  std::vector<std::string> types;
  std::vector<std::vector<double>> rows;
};

PlyVertices read_ply_vertices(const fs::path& path) {
  const std::string bytes = read_file(path);
  PlyVertices v;
  const size_t end = bytes.find("end_header\n");
  EXPECT_NE(end, std::string::npos);
  std::istringstream header(bytes.substr(0, end));
  std::string line;
  long count = 0;
  bool in_vertex = false;
  while (std::getline(header, line)) {
    std::istringstream w(line);
    std::string word, type, name;
    w >> word;
    if (word == "element") {
      w >> name >> count;
      in_vertex = name == "vertex";
      if (in_vertex) v.rows.resize(static_cast<size_t>(count));
    } else if (word == "property" && in_vertex) {
      w >> type >> name;
      v.types.push_back(type);
      v.names.push_back(name);
    }
  }
  size_t at = end + 11;
  for (auto& row : v.rows)
    for (const std::string& t : v.types) {
      if (t == "float") {
        float f;
        std::memcpy(&f, bytes.data() + at, 4);
        row.push_back(f);
        at += 4;
      } else if (t == "double") {
        double d;
        std::memcpy(&d, bytes.data() + at, 8);
        row.push_back(d);
        at += 8;
      } else {
        row.push_back(static_cast<unsigned char>(bytes[at]));
        at += 1;
      }
    }
  return v;
}

TEST(Cli, FloatPlyIsSmallerReadsBackAndHoldsTheDoublesRounded) {
  const fs::path dir = temp_dir();
  const std::string in = shell_quoted(torus().mesh);
  const fs::path d = dir / "d.ply", f = dir / "f.ply", fa = dir / "fa.ply";
  const std::string common = " -m rusinkiewicz --derivatives -q";
  ASSERT_EQ(run_curv("estimate " + in + " -o " + shell_quoted(d) + common).exit_code, 0);
  const auto r = run_curv("estimate " + in + " -o " + shell_quoted(f) + " --float" + common);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ASSERT_EQ(run_curv("estimate " + in + " -o " + shell_quoted(fa) + " --float --ascii" + common)
                .exit_code,
            0);
  const PlyVertices dv = read_ply_vertices(d), fv = read_ply_vertices(f);
  ASSERT_EQ(dv.names, fv.names);
  ASSERT_EQ(dv.rows.size(), fv.rows.size());
  // The generated torus's coordinates are not floats: the default keeps them double.
  EXPECT_EQ(dv.types[0], "double");
  for (size_t k = 0; k < fv.types.size(); ++k)
    EXPECT_EQ(fv.types[k], fv.names[k] == "red" || fv.names[k] == "green" || fv.names[k] == "blue"
                               ? "uchar"
                               : "float")
        << fv.names[k];
  for (size_t i = 0; i < dv.rows.size(); ++i)
    for (size_t k = 0; k < dv.names.size(); ++k)
      ASSERT_EQ(fv.rows[i][k], static_cast<double>(static_cast<float>(dv.rows[i][k])))
          << "vertex " << i << " " << dv.names[k];
  EXPECT_LT(fs::file_size(f), fs::file_size(d) * 6 / 10);
  // Both read back through curv's reader as the float rounding of the positions: the binary one
  // exactly, the ascii one as the shortest text of that float (read as a double, it rounds to
  // the same float).
  const Surface orig = read_surface(torus().mesh.string());
  for (const fs::path& p : {f, fa}) {
    const Surface back = read_surface(p.string());
    ASSERT_EQ(back.num_vertices(), orig.num_vertices());
    ASSERT_EQ(back.faces, orig.faces);
    for (int i = 0; i < orig.num_vertices(); ++i)
      for (int k = 0; k < 3; ++k) {
        const float want = static_cast<float>(orig.positions[i][k]);
        if (p == f) {
          ASSERT_EQ(back.positions[i][k], static_cast<double>(want)) << "vertex " << i;
        } else {
          ASSERT_EQ(static_cast<float>(back.positions[i][k]), want) << "ascii vertex " << i;
        }
      }
  }
  // Coordinates that are floats already are written as float by default (lossless), the
  // curvature as double.
  const fs::path exact = dir / "exact.off";
  {
    std::ofstream o(exact);
    o << "OFF\n" << orig.num_vertices() << " " << orig.num_faces() << " 0\n";
    o.precision(17);  // the float's own value, as a double reads it back exactly
    auto as_float = [](double x) { return static_cast<double>(static_cast<float>(x)); };
    for (const Vec3& p : orig.positions)
      o << as_float(p.x()) << " " << as_float(p.y()) << " " << as_float(p.z()) << "\n";
    for (const Face& t : orig.faces) o << "3 " << t[0] << " " << t[1] << " " << t[2] << "\n";
  }
  const fs::path e = dir / "e.ply";
  ASSERT_EQ(
      run_curv("estimate " + shell_quoted(exact) + " -o " + shell_quoted(e) + common).exit_code, 0);
  const PlyVertices ev = read_ply_vertices(e);
  EXPECT_EQ(ev.types[0], "float");
  EXPECT_EQ(ev.types[2], "float");
  EXPECT_EQ(ev.types[3], "double");  // nx
  EXPECT_EQ(ev.types[6], "double");  // k1
  const Surface eback = read_surface(e.string()), eorig = read_surface(exact.string());
  EXPECT_EQ(eback.positions, eorig.positions);
  // --float is for PLY outputs.
  EXPECT_EQ(run_curv("estimate " + in + " --csv " + shell_quoted(dir / "x.csv") + " --float -q")
                .exit_code,
            1);
  EXPECT_FALSE(fs::exists(dir / "x.csv"));
}

TEST(Cli, CsvPrecisionGivesThatManySignificantDigits) {
  const fs::path dir = temp_dir();
  const std::string in = shell_quoted(torus().mesh);
  const fs::path full = dir / "full.csv", short5 = dir / "p5.csv";
  const std::string common = " -m rusinkiewicz --derivatives -q";
  ASSERT_EQ(run_curv("estimate " + in + " --csv " + shell_quoted(full) + common).exit_code, 0);
  ASSERT_EQ(
      run_curv("estimate " + in + " --csv " + shell_quoted(short5) + " --precision 5" + common)
          .exit_code,
      0);
  std::istringstream a(read_file(full)), b(read_file(short5));
  std::string la, lb;
  std::getline(a, la);
  std::getline(b, lb);
  EXPECT_EQ(la, lb);  // the header
  int rows = 0, shortened = 0;
  while (std::getline(a, la)) {
    ASSERT_TRUE(std::getline(b, lb));
    std::istringstream fa(la), fb(lb);
    std::string ta, tb;
    while (std::getline(fa, ta, ',')) {
      ASSERT_TRUE(std::getline(fb, tb, ','));
      if (ta.find_first_of("0123456789") == std::string::npos) {  // status
        EXPECT_EQ(ta, tb);
        continue;
      }
      char want[40];
      std::snprintf(want, sizeof want, "%.5g", std::stod(ta));
      ASSERT_EQ(tb, want) << "row " << rows << ": " << ta;
      shortened += tb.size() < ta.size();
    }
    ++rows;
  }
  EXPECT_FALSE(std::getline(b, lb));
  EXPECT_EQ(rows, read_surface(torus().mesh.string()).num_vertices());
  EXPECT_GT(shortened, rows);  // most numbers of a round-trip CSV have more than 5 digits
  EXPECT_LT(fs::file_size(short5), fs::file_size(full));
  // Out of range or not a number: a usage error before anything is read or written.
  for (const char* bad : {"0", "-1", "18", "x", "2.5"}) {
    const auto r = run_curv("estimate " + in + " --csv " + shell_quoted(dir / "bad.csv") +
                            " --precision " + bad + common);
    EXPECT_EQ(r.exit_code, 1) << bad << ": " << r.err;
    EXPECT_FALSE(fs::exists(dir / "bad.csv")) << bad;
  }
  EXPECT_EQ(run_curv("estimate " + in + " -o " + shell_quoted(dir / "bad.ply") + " --precision 5" +
                     common)
                .exit_code,
            1);
  EXPECT_FALSE(fs::exists(dir / "bad.ply"));
}

TEST(Cli, RenderWritesTheFormatItsExtensionNames) {
  const fs::path dir = temp_dir();
  const std::string in = shell_quoted(torus().mesh);
  const std::string common = " -m rusinkiewicz --size 64x48 -q";
  struct Case {
    const char* name;
    std::vector<std::string> magics;  // any of them
  };
  const std::vector<Case> cases = {
      {"a.png", {"\x89PNG\r\n\x1a\n"}},
      {"b.PNG", {"\x89PNG\r\n\x1a\n"}},
      {"c.jpg", {"\xff\xd8\xff"}},
      {"d.jpeg", {"\xff\xd8\xff"}},
      {"e.tif", {std::string("II*\0", 4), std::string("MM\0*", 4)}},
      {"f.tiff", {std::string("II*\0", 4), std::string("MM\0*", 4)}},
      {"g.exr", {"\x76\x2f\x31\x01"}},
      {"h.svg", {"<?xml", "<svg"}},
  };
  for (const Case& c : cases) {
    const fs::path out = dir / c.name;
    const auto r = run_curv("render " + in + " -o " + shell_quoted(out) + common);
    if (r.exit_code == 1 && r.err.find("this OpenImageIO has no") != std::string::npos) {
      std::cout << "[  SKIPPED ] " << c.name << ": " << r.err;  // a format this OIIO lacks
      continue;
    }
    ASSERT_EQ(r.exit_code, 0) << c.name << ": " << r.err;
    const std::string bytes = read_file(out);
    bool matched = false;
    for (const std::string& m : c.magics) matched |= bytes.rfind(m, 0) == 0;
    EXPECT_TRUE(matched) << c.name << " starts with " << testing::PrintToString(bytes.substr(0, 8));
    if (std::string(c.name) == "h.svg") {
      EXPECT_NE(bytes.find("<polyline"), std::string::npos);
    }
  }
  // An unknown extension is refused before any work, naming the accepted ones; nothing written.
  const fs::path refused = temp_dir();
  for (const std::string name : {"x.bmpx", "x", "x.png.txt"}) {
    const auto r = run_curv("render " + in + " -o " + shell_quoted(refused / name) + common);
    EXPECT_EQ(r.exit_code, 1) << name;
    EXPECT_NE(r.err.find(".png, .jpg"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(".svg"), std::string::npos) << r.err;
  }
  // An SVG is of one drawing, not of a --compare sheet; segment --png writes PNG only.
  EXPECT_EQ(run_curv("render " + in + " --compare rusinkiewicz,cubic -o " +
                     shell_quoted(refused / "s.svg") + " --size 64x48 -q")
                .exit_code,
            1);
  EXPECT_EQ(run_curv("segment " + in + " -m rusinkiewicz --png " + shell_quoted(refused / "s.jpg") +
                     " --size 64x48 -q")
                .exit_code,
            1);
  EXPECT_TRUE(fs::is_empty(refused));
}

}  // namespace
}  // namespace curv::test
