// `curv batch` end to end: a small corpus made in the test (generated surfaces, the bundled
// fandisk, a malformed file) run through the real binary: outputs byte-identical to the single
// commands, --jobs 1 and 2 alike, a bad input a failed row, reruns that skip what is done and
// redo what changed, Ctrl-C and resume, globs and manifests, usage errors up front.
#include "support/test_support.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

extern char** environ;

namespace curv::test {
namespace {

namespace fs = std::filesystem;

//! corpus/a/sphere.off, corpus/a/torus.off, corpus/b/fandisk.off, corpus/bad.off (malformed)
//! and corpus/notes.txt (not a mesh: left out of the folder's items).
struct Corpus {
  fs::path dir;
  std::vector<std::string> good = {"a/sphere", "a/torus", "b/fandisk"};
  Corpus() {
    dir = temp_dir() / "corpus";
    fs::create_directories(dir / "a");
    fs::create_directories(dir / "b");
    for (const auto& [surface, n] : {std::pair{"sphere", 600}, std::pair{"torus", 900}}) {
      const auto r =
          run_curv("generate --surface " + std::string(surface) +
                   " --tessellation irregular --vertices " + std::to_string(n) + " -o " +
                   shell_quoted(dir / "a" / (std::string(surface) + ".off")) + " --quiet");
      if (r.exit_code != 0) throw std::runtime_error("generate failed: " + r.err);
    }
    fs::copy_file(fs::path(CURV_SOURCE_DIR) / "examples" / "fandisk.off",
                  dir / "b" / "fandisk.off");
    std::ofstream(dir / "bad.off") << "OFF\n3 1 0\n0 0 0\n1 0 0\n";
    std::ofstream(dir / "notes.txt") << "not a mesh\n";
  }
};
const Corpus& corpus() {
  static Corpus c;
  return c;
}

//! The rows of results.jsonl by item.
std::map<std::string, nlohmann::json> results(const fs::path& out) {
  std::map<std::string, nlohmann::json> rows;
  std::ifstream in(out / "results.jsonl");
  std::string line;
  while (std::getline(in, line))
    if (!line.empty()) {
      const nlohmann::json j = nlohmann::json::parse(line);
      rows[j.at("item").get<std::string>()] = j;
    }
  return rows;
}

//! A row without the fields that measure the run (time, memory, when).
nlohmann::json without_timings(nlohmann::json j) {
  for (const char* k : {"seconds", "peak_rss_kib", "finished"}) j.erase(k);
  return j;
}

//! Every regular file below `dir` (relative path -> bytes), results and lock left out.
std::map<std::string, std::string> tree(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string rel = fs::relative(e.path(), dir).string();
    if (e.is_regular_file() && rel.rfind("results.", 0) != 0 && rel != ".batch.lock")
      files[rel] = read_file(e.path());
  }
  return files;
}

const std::string kFast = " -- --method rusinkiewicz";  // the cheapest estimator: a quick suite

TEST(Batch, OutputsAreTheSingleCommandsAndABadInputIsAFailedRow) {
  const fs::path out = temp_dir() / "out";
  const auto r = run_curv("batch " + shell_quoted(corpus().dir) + " --task segment -o " +
                          shell_quoted(out) + " --outputs seg,json --jobs 2" + kFast);
  EXPECT_EQ(r.exit_code, 2) << r.err;  // the malformed file failed; the others did not
  EXPECT_NE(r.err.find("bad"), std::string::npos) << r.err;
  const auto rows = results(out);
  ASSERT_EQ(rows.size(), 4u);
  ASSERT_TRUE(rows.count("bad"));
  EXPECT_EQ(rows.at("bad")["status"], "failed");
  EXPECT_EQ(rows.at("bad")["exit_code"], 2);
  EXPECT_NE(rows.at("bad")["message"].get<std::string>().find("bad.off"), std::string::npos)
      << rows.at("bad");
  for (const std::string& item : corpus().good) {
    ASSERT_TRUE(rows.count(item)) << item;
    EXPECT_EQ(rows.at(item)["status"], "ok") << rows.at(item);
    EXPECT_GT(rows.at(item)["peak_rss_kib"].get<long long>(), 0);
    EXPECT_EQ(rows.at(item)["outputs"], nlohmann::json::array({item + ".seg", item + ".seg.json"}));
    // The single command with the same options writes the same bytes.
    const fs::path single = temp_dir();
    const auto s = run_curv("segment " + shell_quoted(corpus().dir / (item + ".off")) + " -o " +
                            shell_quoted(single / "x.seg") + " --method rusinkiewicz --quiet");
    ASSERT_EQ(s.exit_code, 0) << s.err;
    const std::string batch_seg = read_file(out / (item + ".seg"));
    EXPECT_FALSE(batch_seg.empty()) << item;
    EXPECT_EQ(batch_seg, read_file(single / "x.seg")) << item;
    EXPECT_TRUE(fs::is_regular_file(out / (item + ".seg.json"))) << item;
  }
  EXPECT_FALSE(fs::exists(out / "notes.seg"));
  // results.csv: the same rows, sorted by item.
  const std::string csv = read_file(out / "results.csv");
  EXPECT_EQ(count_lines(csv), 5) << csv;
  EXPECT_EQ(csv.rfind("item,task,input,options,status,exit_code,message,seconds,", 0), 0u);
  EXPECT_LT(csv.find("\na/sphere,"), csv.find("\nb/fandisk,"));
  EXPECT_LT(csv.find("\nb/fandisk,"), csv.find("\nbad,"));
}

TEST(Batch, OneJobAndTwoJobsGiveTheSameOutputsAndResults) {
  const fs::path one = temp_dir() / "one", two = temp_dir() / "two";
  const std::string src = shell_quoted(corpus().dir) + " --task estimate --outputs ply,csv -o ";
  const auto a = run_curv("batch " + src + shell_quoted(one) + " --jobs 1 --quiet" + kFast);
  const auto b = run_curv("batch " + src + shell_quoted(two) + " --jobs 2 --quiet" + kFast);
  EXPECT_EQ(a.exit_code, 2) << a.err;
  EXPECT_EQ(b.exit_code, 2) << b.err;
  const auto ta = tree(one), tb = tree(two);
  EXPECT_EQ(ta.size(), 6u);  // three good items, a PLY and a CSV each
  EXPECT_TRUE(ta == tb);
  const auto ra = results(one), rb = results(two);
  ASSERT_EQ(ra.size(), rb.size());
  for (const auto& [item, row] : ra) EXPECT_EQ(without_timings(row), without_timings(rb.at(item)));
  // The table's order is the items', whatever the order they finished in.
  std::string ca = read_file(one / "results.csv"), cb = read_file(two / "results.csv");
  const auto items_of = [](const std::string& csv) {
    std::vector<std::string> items;
    std::istringstream in(csv);
    std::string line;
    while (std::getline(in, line)) items.push_back(line.substr(0, line.find(',')));
    return items;
  };
  EXPECT_EQ(items_of(ca), items_of(cb));
}

TEST(Batch, ARerunSkipsWhatIsDoneAndRedoesWhatChanged) {
  const fs::path dir = temp_dir();
  const fs::path in = dir / "in", out = dir / "out";
  fs::create_directories(in);
  for (const std::string& item : corpus().good)
    fs::copy_file(corpus().dir / (item + ".off"),
                  in / (fs::path(item).filename().string() + ".off"));
  const std::string cmd =
      "batch " + shell_quoted(in) + " --task segment -o " + shell_quoted(out) + " --jobs 2";
  ASSERT_EQ(run_curv(cmd + kFast).exit_code, 0);
  const auto first = results(out);
  const auto files = tree(out);
  ASSERT_EQ(first.size(), 3u);
  const auto mtime = fs::last_write_time(out / "torus.seg");

  // The same command again: every item skipped, nothing written.
  const auto again = run_curv(cmd + kFast);
  EXPECT_EQ(again.exit_code, 0) << again.err;
  EXPECT_NE(again.err.find("0 done (0 ok, 0 failed), 3 skipped"), std::string::npos) << again.err;
  EXPECT_EQ(fs::last_write_time(out / "torus.seg"), mtime);
  EXPECT_EQ(results(out), first);
  EXPECT_TRUE(tree(out) == files);

  // A changed input redoes its item only; --dry-run says so first, and does nothing.
  { std::ofstream(in / "sphere.off", std::ios::app) << "\n"; }
  const auto dry = run_curv(cmd + " --dry-run" + kFast);
  EXPECT_EQ(dry.exit_code, 0) << dry.err;
  EXPECT_EQ(dry.out,
            "skip\tfandisk\tsegment\tdone before\nrun\tsphere\tsegment\tinput changed\n"
            "skip\ttorus\tsegment\tdone before\n");
  EXPECT_EQ(results(out), first);
  const auto touched = run_curv(cmd + kFast);
  EXPECT_EQ(touched.exit_code, 0) << touched.err;
  EXPECT_NE(touched.err.find("1 done (1 ok, 0 failed), 2 skipped"), std::string::npos)
      << touched.err;
  EXPECT_EQ(results(out).at("torus"), first.at("torus"));
  EXPECT_NE(results(out).at("sphere")["finished"], nullptr);

  // Changed options redo every item, with the single command's outputs for the new options.
  const auto changed = run_curv(cmd + kFast + " --clusters 3");
  EXPECT_EQ(changed.exit_code, 0) << changed.err;
  EXPECT_NE(changed.err.find("3 done (3 ok, 0 failed), 0 skipped"), std::string::npos)
      << changed.err;
  EXPECT_EQ(results(out).at("torus")["options"],
            nlohmann::json::array({"--method", "rusinkiewicz", "--clusters", "3"}));
  const fs::path single = temp_dir() / "t.seg";
  ASSERT_EQ(run_curv("segment " + shell_quoted(in / "torus.off") + " -o " + shell_quoted(single) +
                     " --method rusinkiewicz --clusters 3 -q")
                .exit_code,
            0);
  EXPECT_EQ(read_file(out / "torus.seg"), read_file(single));

  // A deleted output redoes its item; --force redoes them all.
  fs::remove(out / "fandisk.seg");
  EXPECT_NE(run_curv(cmd + kFast + " --clusters 3").err.find("1 done"), std::string::npos);
  EXPECT_TRUE(fs::exists(out / "fandisk.seg"));
  EXPECT_NE(run_curv(cmd + " --force" + kFast + " --clusters 3").err.find("3 done"),
            std::string::npos);
}

TEST(Batch, CtrlCKeepsTheFinishedItemsAndTheRerunDoesTheRest) {
  const fs::path dir = temp_dir();
  const fs::path in = dir / "in", out = dir / "out";
  fs::create_directories(in);
  const int n = 8;
  for (int i = 0; i < n; ++i)
    fs::copy_file(corpus().dir / "b" / "fandisk.off", in / ("f" + std::to_string(i) + ".off"));
  const std::vector<std::string> args{"batch", in.string(),  "--task",      "estimate",
                                      "-o",    out.string(), "--jobs",      "1",
                                      "--",    "--method",   "rusinkiewicz"};
  const pid_t pid = spawn_curv(args, dir / "err.txt");
  ASSERT_GT(pid, 0);
  // Ctrl-C once the first item is recorded, before the last (about 0.1 s each).
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < deadline &&
         read_file(out / "results.jsonl").find('\n') == std::string::npos)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ::kill(pid, SIGINT);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status);
  const size_t kept = results(out).size();
  ASSERT_GE(kept, 1u);
  if (kept == static_cast<size_t>(n)) GTEST_SKIP() << "the batch ended before the signal";
  EXPECT_EQ(WEXITSTATUS(status), 130) << read_file(dir / "err.txt");
  // No temporary is left, and every item recorded has its output.
  for (const auto& e : fs::recursive_directory_iterator(out))
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path();
  for (const auto& [item, row] : results(out)) EXPECT_TRUE(fs::exists(out / (item + ".ply")));
  const auto rerun = run_curv("batch " + shell_quoted(in) + " --task estimate -o " +
                              shell_quoted(out) + " --jobs 2" + kFast);
  EXPECT_EQ(rerun.exit_code, 0) << rerun.err;
  EXPECT_NE(rerun.err.find(std::to_string(n - kept) + " done (" + std::to_string(n - kept) +
                           " ok, 0 failed), " + std::to_string(kept) + " skipped"),
            std::string::npos)
      << rerun.err;
  EXPECT_EQ(results(out).size(), static_cast<size_t>(n));
  // Every copy of the one input gives the same bytes.
  for (int i = 1; i < n; ++i)
    EXPECT_EQ(read_file(out / ("f" + std::to_string(i) + ".ply")), read_file(out / "f0.ply"));
}

//! The pids of the children of `pid` (empty where the kernel does not list them).
std::vector<pid_t> children_of(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/task/" + std::to_string(pid) + "/children");
  std::vector<pid_t> out;
  for (pid_t c; in >> c;) out.push_back(c);
  return out;
}

TEST(Batch, AKilledTaskIsAFailedRowAndTheOthersRunOn) {
  if (!fs::exists("/proc/self/task/" + std::to_string(::getpid()) + "/children"))
    GTEST_SKIP() << "the kernel does not list a process's children";
  const fs::path dir = temp_dir();
  const fs::path in = dir / "in", out = dir / "out";
  fs::create_directories(in);
  for (const char* name : {"a", "b", "c"})
    fs::copy_file(corpus().dir / "b" / "fandisk.off", in / (std::string(name) + ".off"));
  // robust, the default method: long enough (about a second each) to be killed on the way.
  const pid_t pid =
      spawn_curv({"batch", in.string(), "--task", "estimate", "-o", out.string()}, dir / "err.txt");
  ASSERT_GT(pid, 0);
  std::vector<pid_t> kids;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (kids.empty() && std::chrono::steady_clock::now() < deadline) {
    kids = children_of(pid);
    if (kids.empty()) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  ASSERT_EQ(kids.size(), 1u);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));  // into its work
  ::kill(kids[0], SIGKILL);                                     // as the out-of-memory killer would
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2) << read_file(dir / "err.txt");
  const auto rows = results(out);
  ASSERT_EQ(rows.size(), 3u);
  ASSERT_TRUE(rows.count("a"));
  EXPECT_EQ(rows.at("a")["status"], "failed");
  EXPECT_EQ(rows.at("a")["exit_code"], 128 + SIGKILL);
  EXPECT_EQ(rows.at("a")["message"], "killed by SIGKILL (out of memory?)");
  EXPECT_FALSE(fs::exists(out / "a.ply"));
  EXPECT_EQ(rows.at("b")["status"], "ok");
  EXPECT_EQ(rows.at("c")["status"], "ok");
  // The rerun does the killed item only; no temporary is left in the tree.
  const auto rerun =
      run_curv("batch " + shell_quoted(in) + " --task estimate -o " + shell_quoted(out));
  EXPECT_EQ(rerun.exit_code, 0) << rerun.err;
  EXPECT_NE(rerun.err.find("1 done (1 ok, 0 failed), 2 skipped"), std::string::npos) << rerun.err;
  EXPECT_EQ(read_file(out / "a.ply"), read_file(out / "b.ply"));
  for (const auto& e : fs::directory_iterator(out))
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path();
}

TEST(Batch, GlobsAndManifests) {
  // A glob (quoted: the batch expands it, "**" any depth), relative to its folder.
  const fs::path out = temp_dir() / "glob";
  const auto g =
      run_curv("batch '" + (corpus().dir / "**" / "*s*.off").string() + "' --task render -o " +
               shell_quoted(out) + " -q" + kFast + " --size 200x160");
  EXPECT_EQ(g.exit_code, 0) << g.err;
  EXPECT_TRUE(fs::is_regular_file(out / "a" / "sphere.png"));
  EXPECT_TRUE(fs::is_regular_file(out / "a" / "torus.png"));
  EXPECT_TRUE(fs::is_regular_file(out / "b" / "fandisk.png"));
  EXPECT_EQ(results(out).size(), 3u);  // bad.off has no 's'
  EXPECT_EQ(run_curv("batch '" + (corpus().dir / "*.nothing").string() + "' --task render -o " +
                     shell_quoted(out) + " -q")
                .exit_code,
            1);

  // A CSV manifest: rows with their own task, options and outputs; paths relative to it.
  const fs::path dir = temp_dir();
  fs::copy_file(corpus().dir / "a" / "torus.off", dir / "torus.off");
  std::ofstream(dir / "list.csv") << "input,task,options,outputs\n"
                                  << "torus.off,estimate,\"--method rusinkiewicz\",csv\n"
                                  << "torus.off,segment,--method rusinkiewicz --clusters 4,\n"
                                  << "missing.off,estimate,--method cubic,\n";
  const fs::path mout = dir / "out";
  const auto m =
      run_curv("batch " + shell_quoted(dir / "list.csv") + " -o " + shell_quoted(mout) + " -q");
  EXPECT_EQ(m.exit_code, 2) << m.err;  // missing.off
  EXPECT_NE(m.err.find("missing"), std::string::npos) << m.err;
  const fs::path single = temp_dir();
  ASSERT_EQ(run_curv("estimate " + shell_quoted(dir / "torus.off") + " --csv " +
                     shell_quoted(single / "t.csv") + " --method rusinkiewicz -q")
                .exit_code,
            0);
  EXPECT_EQ(read_file(mout / "torus.csv"), read_file(single / "t.csv"));
  EXPECT_FALSE(fs::exists(mout / "torus.ply"));  // outputs: csv only
  EXPECT_TRUE(fs::is_regular_file(mout / "torus.seg"));
  const std::string csv = read_file(mout / "results.csv");
  EXPECT_NE(csv.find("torus,estimate,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("torus,segment,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("missing,estimate,"), std::string::npos) << csv;

  // The same as JSON: the rerun skips the two items done (same inputs, options, outputs).
  std::ofstream(dir / "list.json")
      << R"([{"input": "torus.off", "task": "estimate", "options": ["--method", "rusinkiewicz"],)"
      << R"( "outputs": ["csv"]},)"
      << R"( {"input": "torus.off", "task": "segment", "options": "--method rusinkiewicz --clusters 4"}])";
  const auto j = run_curv("batch " + shell_quoted(dir / "list.json") + " -o " + shell_quoted(mout));
  EXPECT_EQ(j.exit_code, 0) << j.err;
  EXPECT_NE(j.err.find("0 done (0 ok, 0 failed), 2 skipped"), std::string::npos) << j.err;

  // A malformed manifest is exit 2 naming the line; nothing runs.
  std::ofstream(dir / "broken.csv") << "input,task\n\"torus.off,estimate\n";
  const auto b = run_curv("batch " + shell_quoted(dir / "broken.csv") + " -o " +
                          shell_quoted(dir / "out2") + " -q");
  EXPECT_EQ(b.exit_code, 2) << b.err;
  EXPECT_NE(b.err.find("broken.csv:2"), std::string::npos) << b.err;
  EXPECT_FALSE(fs::exists(dir / "out2" / "results.csv"));
}

TEST(Batch, UsageErrorsComeBeforeAnyItem) {
  const fs::path out = temp_dir() / "out";
  const std::string src = "batch " + shell_quoted(corpus().dir) + " -o " + shell_quoted(out);
  for (const std::string& args :
       {src + " --task segment -- --clusters many", src + " --task segment -- --no-such-flag",
        src + " --task estimate -- --csv x.csv", src + " --task estimate -- -o x.ply",
        src + " --task smooth", src + " --task segment --outputs svg",
        src + " --task estimate --jobs 0", src + " --task render -- --help"}) {
    const auto r = run_curv(args);
    EXPECT_EQ(r.exit_code, 1) << args << "\n" << r.err;
    EXPECT_EQ(count_lines(r.err), 1) << args << "\n" << r.err;
    EXPECT_FALSE(fs::exists(out)) << args;  // nothing written
  }
  // The task's options without the "--": the message says where they go.
  const auto forgot = run_curv(src + " --task segment --clusters 8");
  EXPECT_EQ(forgot.exit_code, 1);
  EXPECT_NE(forgot.err.find("--clusters"), std::string::npos) << forgot.err;
  EXPECT_NE(forgot.err.find("go after \"--\""), std::string::npos) << forgot.err;
  // A manifest row's options are checked with the rest, before any item runs.
  const fs::path dir = temp_dir();
  std::ofstream(dir / "list.csv") << "input,task,options,item\n"
                                  << (corpus().dir / "a" / "torus.off").string()
                                  << ",estimate,,x/torus\n"
                                  << (corpus().dir / "a" / "sphere.off").string()
                                  << ",segment,--clusters 0,\n";
  const auto r = run_curv("batch " + shell_quoted(dir / "list.csv") + " -o " + shell_quoted(out));
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("list.csv:3"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));  // nothing written
  // The item column names a row's outputs; an input outside the manifest's folder without one is
  // named by its file.
  std::ofstream(dir / "good.csv") << "input,task,options,item\n"
                                  << (corpus().dir / "a" / "torus.off").string()
                                  << ",estimate,--method rusinkiewicz,x/torus\n"
                                  << (corpus().dir / "b" / "fandisk.off").string()
                                  << ",render,--method rusinkiewicz,\n";
  const auto ok = run_curv("batch " + shell_quoted(dir / "good.csv") + " -o " + shell_quoted(out));
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_TRUE(fs::is_regular_file(out / "x" / "torus.ply"));
  EXPECT_TRUE(fs::is_regular_file(out / "fandisk.png"));
  const auto help = run_curv("batch --help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("results.jsonl"), std::string::npos);
}

TEST(Batch, AFullDiskIsAClearFailure) {
  // A file-size limit makes every write past it fail as on a full disk (EFBIG, not ENOSPC).
  const fs::path out = temp_dir() / "out";
  const std::string cmd = "sh -c \"ulimit -f 8; exec '" + curv_exe().string() + "' batch '" +
                          (corpus().dir / "b").string() + "' --task estimate -o '" + out.string() +
                          "' -q -- --method rusinkiewicz\" 2>'" + out.string() + ".err'";
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2);
  const std::string err = read_file(out.string() + ".err");
  EXPECT_NE(err.find("File too large"), std::string::npos) << err;
  EXPECT_EQ(results(out).at("fandisk")["status"], "failed");
  EXPECT_FALSE(fs::exists(out / "fandisk.ply"));

  // The results themselves cannot be written (one 512-byte block: the second row passes it):
  // the batch stops, naming the file; the rows written before it are kept.
  const fs::path out2 = temp_dir() / "out2";
  const std::string cmd2 = "sh -c \"ulimit -f 1; exec '" + curv_exe().string() + "' batch '" +
                           (corpus().dir / "a").string() + "' --task estimate -o '" +
                           out2.string() + "' -q -- --method rusinkiewicz\" 2>'" + out2.string() +
                           ".err'";
  const int status2 = std::system(cmd2.c_str());
  ASSERT_TRUE(WIFEXITED(status2));
  EXPECT_EQ(WEXITSTATUS(status2), 2);
  const std::string err2 = read_file(out2.string() + ".err");
  EXPECT_NE(err2.find("results"), std::string::npos) << err2;
  EXPECT_NE(err2.find("File too large"), std::string::npos) << err2;
  EXPECT_NE(err2.find("the batch stopped"), std::string::npos) << err2;
  EXPECT_EQ(err2.substr(err2.rfind('\n', err2.size() - 2) + 1).rfind("curv: error: ", 0), 0u)
      << err2;  // the last line
}

}  // namespace
}  // namespace curv::test
