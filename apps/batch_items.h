#pragma once
// The item list of `curv batch`: the sources of the command line (folders, globs, manifests,
// files) read into one sorted list of items, each an input, a task, its options and the outputs
// it writes in the output tree. The format of manifests and the naming of outputs are the
// README's "curv batch" section.
#include <filesystem>
#include <string>
#include <vector>

namespace curv::app::batch {

//! One output a task can write: its name in --outputs, the task's flag that writes it, and the
//! suffix appended to the item's name (a trailing '/' is a directory: compare's report).
struct OutputKind {
  const char* name;
  const char* flag;
  const char* suffix;
};

//! A task of the batch: a subcommand and the outputs it can write, the first the default.
struct Task {
  const char* name;
  std::vector<OutputKind> outputs;
};

//! estimate, segment, render and compare.
const std::vector<Task>& tasks();
//! The task named `name`. \throw UsageError naming the known tasks.
const Task& find_task(const std::string& name);

//! What an item does: the input, the task, its options and outputs.
struct Item {
  std::string item;                  //!< output name: the outputs are <out_dir>/<item><suffix>
  std::string task;                  //!< a name of tasks()
  std::string input;                 //!< absolute, lexically normal
  std::vector<std::string> options;  //!< the task's options (words), as given
  std::vector<std::string> outputs;  //!< names of the task's OutputKinds, in the task's order
  std::string origin;                //!< where it came from, for messages ("list.csv:3")
};

//! The defaults of items a source does not specify (a folder, a glob, a file, a manifest row
//! without a task, options or outputs column).
struct ItemDefaults {
  std::string task;                  //!< --task; empty: a manifest row must name its task
  std::vector<std::string> options;  //!< the words after "--"
  std::vector<std::string> outputs;  //!< --outputs; empty: the task's default output
};

//! Reads every source into items, sorted by (item, task). A source is a glob when it holds
//! '*', '?' or '[' ("**" is any number of folders), a folder (every mesh and point-cloud file
//! below it: .off .obj .ply .stl .xyz, any case), a manifest (.csv or .json) or an input file.
//! Files and folders under `out_dir`, and hidden ones, are left out of folders and globs.
//! \throw UsageError for a source that names nothing, an unknown task or output, or two items
//! with the same outputs; InputError for a manifest that cannot be read or is malformed (its
//! line or index named).
std::vector<Item> list_items(const std::vector<std::string>& sources, const ItemDefaults& defaults,
                             const std::filesystem::path& out_dir);

//! The relative paths of an item's outputs in the output tree (a directory with a trailing '/').
std::vector<std::string> output_paths(const Item& item);

//! Splits a text into words as a POSIX shell would without expansions: blanks separate words,
//! single quotes keep everything, double quotes keep all but \" and \\, a backslash escapes the
//! next character. \throw UsageError for an unterminated quote.
std::vector<std::string> split_words(const std::string& text);
//! The words as one text that split_words reads back (quoted where needed).
std::string join_words(const std::vector<std::string>& words);

}  // namespace curv::app::batch
