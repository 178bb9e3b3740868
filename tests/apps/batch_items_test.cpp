// The item list and results table of `curv batch` (apps/batch_items.h, apps/batch_results.h):
// words, sources, names, manifests and records, without running anything.
#include "batch_items.h"
#include "batch_results.h"
#include "batch_run.h"

#include "support/test_support.h"

#include "curv/core/error.h"

#include <sys/mman.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace curv::app::batch {
namespace {

namespace fs = std::filesystem;

TEST(BatchWords, SplitAsAShellAndJoinBack) {
  EXPECT_EQ(split_words("  --clusters 8\t--view '30, 20'  \"a \\\"b\\\"\" c\\ d "),
            (std::vector<std::string>{"--clusters", "8", "--view", "30, 20", "a \"b\"", "c d"}));
  EXPECT_TRUE(split_words("").empty());
  EXPECT_EQ(split_words("''"), (std::vector<std::string>{""}));
  EXPECT_THROW(split_words("--view '30"), UsageError);
  EXPECT_THROW(split_words("a\\"), UsageError);
  for (const std::vector<std::string>& words :
       {std::vector<std::string>{"--method", "rusinkiewicz"},
        std::vector<std::string>{"it's", "", "a b", "\"q\"", "back\\slash", "$HOME", "*.off"}}) {
    const std::string text = join_words(words);
    EXPECT_EQ(split_words(text), words) << text;
  }
  EXPECT_EQ(join_words({"--method", "rusinkiewicz", "--view", "30,20"}),
            "--method rusinkiewicz --view 30,20");
}

struct Tree {
  fs::path dir = curv::test::temp_dir();
  void file(const std::string& rel, const std::string& text = "OFF\n0 0 0\n") {
    fs::create_directories((dir / rel).parent_path());
    std::ofstream(dir / rel) << text;
  }
};

std::vector<std::string> names(const std::vector<Item>& items) {
  std::vector<std::string> out;
  for (const Item& it : items) out.push_back(it.item + ":" + it.task);
  return out;
}

TEST(BatchItems, FoldersGlobsAndFilesNameTheirItemsBelowTheirBase) {
  Tree t;
  t.file("in/b/y.OFF");
  t.file("in/a/x.ply");
  t.file("in/a/deep/z.stl");
  t.file("in/notes.txt");
  t.file("in/.hidden.off");
  t.file("in/out/old.off");  // the output tree inside the source: left out
  t.file("other/w.obj");
  ItemDefaults d;
  d.task = "estimate";
  const fs::path out = t.dir / "in" / "out";
  const auto folder = list_items({(t.dir / "in").string()}, d, out);
  EXPECT_EQ(names(folder),
            (std::vector<std::string>{"a/deep/z:estimate", "a/x:estimate", "b/y:estimate"}));
  EXPECT_EQ(folder[0].input, (t.dir / "in" / "a" / "deep" / "z.stl").string());
  EXPECT_EQ(folder[0].outputs, (std::vector<std::string>{"ply"}));
  EXPECT_EQ(output_paths(folder[0]), (std::vector<std::string>{"a/deep/z.ply"}));
  // A glob: its base is the part before the first wildcard; "**" is any depth, zero included.
  EXPECT_EQ(names(list_items({(t.dir / "in" / "**" / "*.??l").string()}, d, out)),
            (std::vector<std::string>{"a/deep/z:estimate"}));
  // Any file a glob matches, whatever its extension; the output tree is left out.
  EXPECT_EQ(names(list_items({(t.dir / "in" / "*" / "*").string()}, d, out)),
            (std::vector<std::string>{"a/x:estimate", "b/y:estimate"}));
  EXPECT_THROW(list_items({(t.dir / "in" / "*.xyz").string()}, d, out), UsageError);
  // A file: named after itself; two sources giving one item are one item.
  EXPECT_EQ(
      names(list_items({(t.dir / "other" / "w.obj").string(), (t.dir / "other" / "w.obj").string()},
                       d, out)),
      (std::vector<std::string>{"w:estimate"}));
  EXPECT_THROW(list_items({(t.dir / "missing.off").string()}, d, out), UsageError);
  // Two inputs with one name write the same outputs: a usage error.
  t.file("in/b/y.obj");
  EXPECT_THROW(list_items({(t.dir / "in").string()}, d, out), UsageError);
}

TEST(BatchItems, ManifestsGiveTasksOptionsOutputsAndNames) {
  Tree t;
  t.file("m/x.off");
  t.file("y.off");
  t.file("m/list.csv",
         "input,task,options,outputs,item\r\n"
         "x.off,segment,\"--clusters 4 --view '30, 20'\",\"png,seg\",\n"
         "../y.off,,,,\n"
         "x.off,render,,,named/x\n");
  ItemDefaults d;
  d.task = "estimate";
  d.options = {"-q"};
  const auto items = list_items({(t.dir / "m" / "list.csv").string()}, d, t.dir / "out");
  ASSERT_EQ(names(items), (std::vector<std::string>{"named/x:render", "x:segment", "y:estimate"}));
  EXPECT_EQ(items[1].options,
            (std::vector<std::string>{"-q", "--clusters", "4", "--view", "30, 20"}));
  EXPECT_EQ(items[1].outputs, (std::vector<std::string>{"seg", "png"}));  // the task's order
  EXPECT_EQ(output_paths(items[1]), (std::vector<std::string>{"x.seg", "x.seg.png"}));
  EXPECT_EQ(items[2].input, (t.dir / "y.off").string());  // outside: named by its file
  EXPECT_EQ(items[1].origin, (t.dir / "m" / "list.csv").string() + ":2");

  t.file("m/list.json",
         R"({"items": [{"input": "x.off", "task": "compare", "outputs": ["report", "csv"]}]})");
  const auto json = list_items({(t.dir / "m" / "list.json").string()}, d, t.dir / "out");
  ASSERT_EQ(json.size(), 1u);
  EXPECT_EQ(output_paths(json[0]), (std::vector<std::string>{"x.compare/", "x.compare.csv"}));

  for (const auto& [name, text] : std::vector<std::pair<std::string, std::string>>{
           {"a.csv", "input,colour\nx.off,red\n"},
           {"b.csv", "task\nsegment\n"},
           {"c.csv", "input,task\nx.off\n"},
           {"d.csv", "input,item\nx.off,../escape\n"},
           {"e.json", "[{\"input\": 3}]"},
           {"f.json", "{\"input\": \"x.off\"}"},
           {"g.json", "[{\"input\": \"x.off\", \"colour\": \"red\"}]"},
           {"h.json", "[{\"input\": \"x.off\""}}) {
    t.file("m/" + name, text);
    EXPECT_THROW(list_items({(t.dir / "m" / name).string()}, d, t.dir / "out"), InputError) << name;
  }
  t.file("m/u.csv", "input,task,outputs\nx.off,smooth,\n");
  EXPECT_THROW(list_items({(t.dir / "m" / "u.csv").string()}, d, t.dir / "out"), UsageError);
  t.file("m/v.csv", "input,task,outputs\nx.off,render,seg\n");
  EXPECT_THROW(list_items({(t.dir / "m" / "v.csv").string()}, d, t.dir / "out"), UsageError);
}

TEST(BatchResults, RecordsRoundTripAndACutLineIsSkipped) {
  Record r;
  r.item = "a/x, \"y\"";
  r.task = "segment";
  r.input = "/data/a/x.off";
  r.options = {"--view", "30, 20"};
  r.outputs = {"a/x.seg"};
  r.stamp = {1234, "2026-01-02T03:04:05.000000006Z"};
  r.status = "failed";
  r.exit_code = 137;
  r.message = "killed by SIGKILL (out of memory?)";
  r.seconds = 1.5;
  r.peak_rss_kib = 4096;
  r.finished = "2026-01-02T03:04:07Z";
  const Record back = parse_json_line(json_line(r));
  EXPECT_EQ(json_line(back), json_line(r));
  EXPECT_EQ(csv_row(r),
            "\"a/x, \"\"y\"\"\",segment,/data/a/x.off,\"--view '30, 20'\",failed,137,killed by "
            "SIGKILL (out of memory?),1.500,4096,1234,2026-01-02T03:04:05.000000006Z,a/x.seg,"
            "2026-01-02T03:04:07Z\n");

  const fs::path dir = curv::test::temp_dir();
  Record later = r;
  later.status = "ok";
  std::ofstream(dir / "results.jsonl") << json_line(r) << "\n"
                                       << json_line(later) << "\n"
                                       << json_line(r).substr(0, 40);
  const auto records = read_results(dir);
  ASSERT_EQ(records.size(), 1u);
  EXPECT_EQ(records.begin()->second.status, "ok");  // the later line wins
  write_results(dir, records);
  EXPECT_EQ(curv::test::read_file(dir / "results.jsonl"), json_line(later) + "\n");
  EXPECT_EQ(curv::test::read_file(dir / "results.csv"), csv_header() + csv_row(later));
  EXPECT_TRUE(read_results(dir / "nothing").empty());
}

TEST(BatchResults, OneBatchPerTree) {
  const fs::path dir = curv::test::temp_dir();
  const TreeLock lock(dir);
  EXPECT_THROW(TreeLock{dir}, OutputError);
}

//! A memory file holding `text`, as a child's standard error would.
int stderr_with(const std::string& text) {
  const int fd = ::memfd_create("test", 0);
  EXPECT_EQ(::write(fd, text.data(), text.size()), static_cast<ssize_t>(text.size()));
  return fd;
}

TEST(BatchRun, TheMessageIsTheTasksLastErrorLineOrWhatEndedIt) {
  EXPECT_EQ(failure_message(stderr_with("note: x\ncurv: error: in.off:3: bad vertex\n\n"), 2),
            "in.off:3: bad vertex");
  EXPECT_EQ(failure_message(stderr_with("curv: internal error: broken\n"), 3),
            "internal error: broken");
  EXPECT_EQ(failure_message(stderr_with(""), 2), "exit code 2");
  EXPECT_EQ(failure_message(stderr_with(""), 128 + 9), "killed by SIGKILL (out of memory?)");
  EXPECT_EQ(failure_message(stderr_with("half a line"), 128 + 11),
            "killed by SIGSEGV: half a line");
  // Only the end of a long log is read.
  EXPECT_EQ(failure_message(stderr_with(std::string(100000, 'x') + "\ncurv: error: last\n"), 2),
            "last");
}

}  // namespace
}  // namespace curv::app::batch
