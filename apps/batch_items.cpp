#include "batch_items.h"

#include "curv/core/error.h"

#include <fnmatch.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string_view>
#include <tuple>

namespace curv::app::batch {

namespace fs = std::filesystem;

const std::vector<Task>& tasks() {
  static const std::vector<Task> t = {
      {"estimate",
       {{"ply", "-o", ".ply"},
        {"csv", "--csv", ".csv"},
        {"diagnostics", "--diagnostics", ".diagnostics.csv"},
        {"normals", "--refine-normals", ".normals.ply"}}},
      {"segment",
       {{"seg", "-o", ".seg"},
        {"ply", "--ply", ".seg.ply"},
        {"png", "--png", ".seg.png"},
        {"json", "--json", ".seg.json"}}},
      {"render",
       {{"png", "-o", ".png"}, {"svg", "--svg", ".svg"}, {"stats", "--stats", ".render.json"}}},
      {"compare", {{"report", "-o", ".compare/"}, {"csv", "--csv", ".compare.csv"}}},
  };
  return t;
}

const Task& find_task(const std::string& name) {
  std::string known;
  for (const Task& t : tasks()) {
    if (t.name == name) return t;
    known += known.empty() ? t.name : std::string(", ") + t.name;
  }
  throw UsageError("unknown task '" + name + "' (the tasks: " + known + ")");
}

std::vector<std::string> split_words(const std::string& text) {
  std::vector<std::string> words;
  std::string word;
  bool in_word = false;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == ' ' || c == '\t' || c == '\n' || c == '\r') {
      if (in_word) words.push_back(word);
      word.clear();
      in_word = false;
      continue;
    }
    in_word = true;
    if (c == '\\') {
      if (++i == text.size()) throw UsageError("options '" + text + "': a trailing backslash");
      word += text[i];
    } else if (c == '\'') {
      const size_t end = text.find('\'', i + 1);
      if (end == std::string::npos)
        throw UsageError("options '" + text + "': an unterminated single quote");
      word += text.substr(i + 1, end - i - 1);
      i = end;
    } else if (c == '"') {
      for (++i;; ++i) {
        if (i == text.size())
          throw UsageError("options '" + text + "': an unterminated double quote");
        if (text[i] == '"') break;
        if (text[i] == '\\' && i + 1 < text.size() && (text[i + 1] == '"' || text[i + 1] == '\\'))
          ++i;
        word += text[i];
      }
    } else {
      word += c;
    }
  }
  if (in_word) words.push_back(word);
  return words;
}

std::string join_words(const std::vector<std::string>& words) {
  std::string out;
  for (const std::string& w : words) {
    if (!out.empty()) out += ' ';
    const bool plain = !w.empty() && std::all_of(w.begin(), w.end(), [](char c) {
      return std::isalnum(static_cast<unsigned char>(c)) ||
             std::string_view("-_.,:/=+@%").find(c) != std::string_view::npos;
    });
    if (plain) {
      out += w;
      continue;
    }
    out += '\'';
    for (char c : w) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
    out += '\'';
  }
  return out;
}

std::vector<std::string> output_paths(const Item& item) {
  const Task& task = find_task(item.task);
  std::vector<std::string> out;
  for (const OutputKind& k : task.outputs)
    if (std::find(item.outputs.begin(), item.outputs.end(), k.name) != item.outputs.end())
      out.push_back(item.item + k.suffix);
  return out;
}

namespace {

bool is_mesh_file(const fs::path& p) {
  std::string ext = p.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".off" || ext == ".obj" || ext == ".ply" || ext == ".stl" || ext == ".xyz";
}

bool is_hidden(const fs::path& p) {
  const std::string name = p.filename().string();
  return !name.empty() && name[0] == '.';
}

bool has_wildcard(const std::string& s) { return s.find_first_of("*?[") != std::string::npos; }

fs::path absolute_path(const fs::path& p) { return fs::absolute(p).lexically_normal(); }

//! The output folder, to be left out of the walks (empty when it does not exist yet).
struct Walk {
  fs::path out_dir;                                  // canonical
  std::vector<std::pair<fs::path, fs::path>> files;  // (file, base)

  bool skip_dir(const fs::path& dir) const {
    if (out_dir.empty()) return false;
    std::error_code ec;
    return fs::equivalent(dir, out_dir, ec);
  }

  void folder(const fs::path& dir, const fs::path& base) {
    std::error_code ec;
    fs::directory_iterator it(dir, ec), end;
    if (ec) throw InputError(dir.string() + ": cannot list the folder: " + ec.message());
    std::vector<fs::path> entries;
    for (; it != end; it.increment(ec)) {
      if (ec) throw InputError(dir.string() + ": cannot list the folder: " + ec.message());
      entries.push_back(it->path());
    }
    for (const fs::path& p : entries) {
      if (is_hidden(p)) continue;
      if (fs::is_directory(p, ec)) {
        if (!fs::is_symlink(p, ec) && !skip_dir(p)) folder(p, base);
      } else if (fs::is_regular_file(p, ec) && is_mesh_file(p)) {
        files.emplace_back(p, base);
      }
    }
  }

  //! The entries of `dir` matching the pattern components comps[i...].
  void glob(const fs::path& dir, const std::vector<std::string>& comps, size_t i,
            const fs::path& base) {
    std::error_code ec;
    const bool last = i + 1 == comps.size();
    if (comps[i] == "**") {
      if (!last) glob(dir, comps, i + 1, base);
      for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
        if (!is_hidden(it->path()) && fs::is_directory(it->path(), ec) &&
            !fs::is_symlink(it->path(), ec) && !skip_dir(it->path()))
          glob(it->path(), comps, i, base);
      return;
    }
    for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
      const fs::path& p = it->path();
      if (::fnmatch(comps[i].c_str(), p.filename().c_str(), FNM_PERIOD) != 0) continue;
      if (last) {
        if (fs::is_regular_file(p, ec)) files.emplace_back(p, base);
      } else if (fs::is_directory(p, ec) && !skip_dir(p)) {
        glob(p, comps, i + 1, base);
      }
    }
  }
};

//! The item name of `file` under `base`: its relative path without the extension.
std::string item_name(const fs::path& file, const fs::path& base) {
  return absolute_path(file).lexically_relative(absolute_path(base)).replace_extension().string();
}

//! An item name from a manifest: relative, inside the output tree.
bool valid_item_name(const std::string& name) {
  if (name.empty() || name[0] == '/') return false;
  for (const auto& part : fs::path(name))
    if (part == ".." || part == ".") return false;
  return name.back() != '/';
}

std::vector<std::string> parse_outputs(const std::string& list) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : list + ",") {
    if (c == ',' || c == ' ') {
      if (!cur.empty()) out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  return out;
}

//! The outputs of an item, checked against its task and put in the task's order.
std::vector<std::string> checked_outputs(const Task& task, const std::vector<std::string>& names,
                                         const std::string& where) {
  if (names.empty()) return {task.outputs.front().name};
  std::vector<std::string> out;
  for (const std::string& n : names) {
    const auto known = std::find_if(task.outputs.begin(), task.outputs.end(),
                                    [&](const OutputKind& k) { return k.name == n; });
    if (known == task.outputs.end()) {
      std::string list;
      for (const OutputKind& k : task.outputs)
        list += (list.empty() ? "" : ", ") + std::string(k.name);
      throw UsageError(where + "outputs: '" + n + "' is not an output of " + task.name +
                       " (its outputs: " + list + ")");
    }
  }
  for (const OutputKind& k : task.outputs)
    if (std::find(names.begin(), names.end(), k.name) != names.end()) out.push_back(k.name);
  return out;
}

//! One row of a manifest, as read (empty fields: the defaults).
struct Row {
  std::string input, task, item, where;
  std::vector<std::string> options, outputs;
  bool has_options = false, has_outputs = false;
};

//! The rows of a CSV manifest (RFC 4180: quoted fields with "" for a quote, CRLF or LF).
std::vector<Row> read_csv_manifest(const fs::path& path, const std::string& text) {
  std::vector<std::vector<std::string>> records;
  std::vector<int> lines;
  std::vector<std::string> fields;
  std::string field;
  bool quoted = false, any = false;
  int line = 1, record_line = 1;
  for (size_t i = 0; i <= text.size(); ++i) {
    const bool end = i == text.size();
    const char c = end ? '\n' : text[i];
    if (quoted && !end) {
      if (c == '"') {
        if (i + 1 < text.size() && text[i + 1] == '"') {
          field += '"';
          ++i;
        } else {
          quoted = false;
        }
      } else {
        if (c == '\n') ++line;
        field += c;
      }
      continue;
    }
    if (quoted)
      throw InputError(path.string() + ":" + std::to_string(record_line) +
                       ": an unterminated quoted field");
    if (c == '"' && field.empty()) {
      quoted = any = true;
    } else if (c == ',') {
      fields.push_back(field);
      field.clear();
      any = true;
    } else if (c == '\n') {
      if (!field.empty() && field.back() == '\r') field.pop_back();
      if (any || !field.empty()) {
        fields.push_back(field);
        records.push_back(fields);
        lines.push_back(record_line);
      }
      fields.clear();
      field.clear();
      any = false;
      record_line = ++line;
    } else {
      field += c;
      any = true;
    }
  }
  if (records.empty()) throw InputError(path.string() + ": empty manifest (no header line)");
  std::map<std::string, size_t> column;
  for (size_t i = 0; i < records[0].size(); ++i) {
    const std::string& name = records[0][i];
    if (name != "input" && name != "task" && name != "options" && name != "outputs" &&
        name != "item")
      throw InputError(path.string() + ":1: unknown column '" + name +
                       "' (the columns: input, task, options, outputs, item)");
    if (!column.emplace(name, i).second)
      throw InputError(path.string() + ":1: column '" + name + "' twice");
  }
  if (!column.count("input")) throw InputError(path.string() + ":1: no 'input' column");
  std::vector<Row> rows;
  for (size_t r = 1; r < records.size(); ++r) {
    const auto& rec = records[r];
    Row row;
    row.where = path.string() + ":" + std::to_string(lines[r]);
    if (rec.size() != records[0].size())
      throw InputError(row.where + ": " + std::to_string(rec.size()) + " fields, the header has " +
                       std::to_string(records[0].size()));
    const auto get = [&](const char* name) {
      const auto it = column.find(name);
      return it == column.end() ? std::string() : rec[it->second];
    };
    row.input = get("input");
    row.task = get("task");
    row.item = get("item");
    try {
      row.options = split_words(get("options"));
    } catch (const UsageError& e) {
      throw InputError(row.where + ": " + e.what());
    }
    row.has_options = !get("options").empty();
    row.outputs = parse_outputs(get("outputs"));
    row.has_outputs = !row.outputs.empty();
    rows.push_back(row);
  }
  return rows;
}

//! The rows of a JSON manifest: an array of objects (or {"items": [...]}).
std::vector<Row> read_json_manifest(const fs::path& path, const std::string& text) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(path.string() + ": not valid JSON: " + e.what());
  }
  if (j.is_object() && j.contains("items")) j = j["items"];
  if (!j.is_array())
    throw InputError(path.string() + ": expected an array of items (or {\"items\": [...]})");
  std::vector<Row> rows;
  for (size_t i = 0; i < j.size(); ++i) {
    const nlohmann::json& o = j[i];
    Row row;
    row.where = path.string() + ": item " + std::to_string(i);
    if (!o.is_object()) throw InputError(row.where + ": not an object");
    for (auto kv = o.begin(); kv != o.end(); ++kv) {
      const std::string key = kv.key();
      const nlohmann::json& value = kv.value();
      const auto text_of = [&]() {
        if (!value.is_string()) throw InputError(row.where + ": '" + key + "' is not a string");
        return value.get<std::string>();
      };
      const auto words_of = [&]() {
        std::vector<std::string> words;
        if (value.is_string()) {
          try {
            return key == "options" ? split_words(value.get<std::string>())
                                    : parse_outputs(value.get<std::string>());
          } catch (const UsageError& e) {
            throw InputError(row.where + ": " + e.what());
          }
        }
        if (!value.is_array())
          throw InputError(row.where + ": '" + key + "' is neither a string nor an array");
        for (const auto& w : value) {
          if (!w.is_string())
            throw InputError(row.where + ": '" + key + "' holds something else than strings");
          words.push_back(w.get<std::string>());
        }
        return words;
      };
      if (key == "input") {
        row.input = text_of();
      } else if (key == "task") {
        row.task = text_of();
      } else if (key == "item") {
        row.item = text_of();
      } else if (key == "options") {
        row.options = words_of();
        row.has_options = true;
      } else if (key == "outputs") {
        row.outputs = words_of();
        row.has_outputs = !row.outputs.empty();
      } else {
        throw InputError(row.where + ": unknown key '" + key +
                         "' (the keys: input, task, options, outputs, item)");
      }
    }
    rows.push_back(row);
  }
  return rows;
}

}  // namespace

std::vector<Item> list_items(const std::vector<std::string>& sources, const ItemDefaults& defaults,
                             const fs::path& out_dir) {
  Walk walk;
  std::error_code ec;
  if (fs::is_directory(out_dir, ec)) walk.out_dir = fs::canonical(out_dir, ec);
  std::vector<Item> items;
  const auto add = [&](const fs::path& input, const std::string& name, const Row* row,
                       const std::string& where) {
    Item it;
    it.input = absolute_path(input).string();
    it.item = name;
    it.origin = where;
    it.task = row && !row->task.empty() ? row->task : defaults.task;
    if (it.task.empty())
      throw UsageError(where + ": no task: give --task or a task column in the manifest");
    const Task& task = find_task(it.task);
    it.options = defaults.options;
    if (row) it.options.insert(it.options.end(), row->options.begin(), row->options.end());
    it.outputs = checked_outputs(task, row && row->has_outputs ? row->outputs : defaults.outputs,
                                 row ? where + ": " : std::string());
    items.push_back(std::move(it));
  };
  for (const std::string& source : sources) {
    const fs::path p(source);
    if (has_wildcard(source)) {
      std::vector<std::string> comps;
      fs::path base;
      bool literal = true;
      for (const auto& part : p) {
        const std::string s = part.string();
        if (literal && !has_wildcard(s)) {
          base /= part;
        } else {
          literal = false;
          comps.push_back(s);
        }
      }
      if (base.empty()) base = ".";
      const size_t before = walk.files.size();
      if (fs::is_directory(base, ec)) walk.glob(base, comps, 0, base);
      if (walk.files.size() == before) throw UsageError(source + ": matches no file");
    } else if (fs::is_directory(p, ec)) {
      const size_t before = walk.files.size();
      walk.folder(p, p);
      if (walk.files.size() == before)
        throw UsageError(source + ": no mesh or point-cloud file (.off .obj .ply .stl .xyz) in it");
    } else if (p.extension() == ".csv" || p.extension() == ".json") {
      std::ifstream in(p, std::ios::binary);
      if (!in) throw UsageError(source + ": cannot open the manifest");
      std::stringstream text;
      text << in.rdbuf();
      if (in.bad()) throw InputError(source + ": cannot read the manifest");
      const std::vector<Row> rows = p.extension() == ".csv" ? read_csv_manifest(p, text.str())
                                                            : read_json_manifest(p, text.str());
      const fs::path base = p.parent_path().empty() ? fs::path(".") : p.parent_path();
      for (const Row& row : rows) {
        if (row.input.empty()) throw InputError(row.where + ": no input");
        const fs::path input =
            fs::path(row.input).is_absolute() ? fs::path(row.input) : base / row.input;
        std::string name = row.item;
        if (name.empty()) {
          name = item_name(input, base);
          // An input outside the manifest's folder: its file name.
          if (name.empty() || name.rfind("..", 0) == 0 || fs::path(name).is_absolute())
            name = input.filename().replace_extension().string();
        } else if (!valid_item_name(name)) {
          throw InputError(row.where + ": item '" + name +
                           "' must be a relative path inside the output tree");
        }
        add(input, name, &row, row.where);
      }
    } else if (fs::exists(p, ec)) {
      add(p, p.filename().replace_extension().string(), nullptr, source);
    } else {
      throw UsageError(source + ": no such file or folder");
    }
  }
  for (const auto& [file, base] : walk.files)
    add(file, item_name(file, base), nullptr, file.string());

  std::sort(items.begin(), items.end(), [](const Item& a, const Item& b) {
    return std::tie(a.item, a.task, a.input) < std::tie(b.item, b.task, b.input);
  });
  // The same item twice (a file under two sources) is one item; two items writing the same
  // output are a mistake.
  std::vector<Item> unique;
  std::map<std::string, const Item*> writer;
  for (Item& it : items) {
    if (!unique.empty() && unique.back().item == it.item && unique.back().task == it.task &&
        unique.back().input == it.input && unique.back().options == it.options &&
        unique.back().outputs == it.outputs)
      continue;
    unique.push_back(std::move(it));
  }
  for (const Item& it : unique)
    for (const std::string& out : output_paths(it)) {
      const auto [pos, fresh] = writer.emplace(out, &it);
      if (!fresh)
        throw UsageError("two items write " + out + ": " + pos->second->origin + " and " +
                         it.origin + " (give manifest rows their own item names)");
    }
  return unique;
}

}  // namespace curv::app::batch
