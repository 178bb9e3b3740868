#pragma once
// The rows of a frontend option table (frontend/options.h) as CLI11 flags: each row's name,
// short name, group, help and default. What the command line gave comes back as a
// frontend::Given, applied through the rows' own checks, as the Python module applies keywords.
#include "options.h"

#include <CLI/CLI.hpp>

#include <memory>
#include <string>
#include <vector>

namespace curv::app {

template <class Target>
class CliOptions {
 public:
  //! Registers every row of `table` on `sub`, its --help default read from a default `Target`.
  CliOptions(CLI::App& sub, const frontend::Table<Target>& table) : table_(&table) {
    const Target defaults{};
    for (const auto& row : table) {
      auto slot = std::make_unique<Slot>();
      std::string names = "--" + std::string(row.name);
      if (!row.short_name.empty()) names = "-" + std::string(row.short_name) + "," + names;
      const std::string help(row.help);
      if (row.kind == frontend::Kind::flag) {
        slot->option = sub.add_flag(names, slot->flag, help);
      } else {
        slot->option = sub.add_option(names, slot->text, help);
        slot->option->type_name(row.kind == frontend::Kind::integer          ? "INT"
                                : row.kind == frontend::Kind::number         ? "FLOAT"
                                : row.kind == frontend::Kind::number_or_text ? "FLOAT|TEXT"
                                                                             : "TEXT");
        const std::string def = frontend::format_value(row.get(defaults));
        if (!def.empty()) slot->option->default_str(def);
      }
      if (!row.group.empty()) slot->option->group(std::string(row.group));
      slots_.push_back(std::move(slot));
    }
    for (size_t i = 0; i < table.size(); ++i)
      if (!table[i].excludes.empty())
        for (size_t j = 0; j < table.size(); ++j)
          if (table[j].name == table[i].excludes) slots_[i]->option->excludes(slots_[j]->option);
  }

  //! The flag of row `name` (to change its help default, or to test whether it was given).
  CLI::Option* option(std::string_view name) const {
    for (size_t i = 0; i < table_->size(); ++i)
      if ((*table_)[i].name == name) return slots_[i]->option;
    return nullptr;
  }

  //! What the parsed command line gave, read as each row's kind. \throw UsageError for a value
  //! that is not of its kind.
  frontend::Given<Target> given() const {
    frontend::Given<Target> g(*table_);
    for (size_t i = 0; i < slots_.size(); ++i) {
      const Slot& s = *slots_[i];
      if (s.option->count() == 0) continue;
      const auto& row = (*table_)[i];
      g.give(row.name, row.kind == frontend::Kind::flag
                           ? frontend::Value(s.flag)
                           : frontend::parse_value(row.kind, s.text, row.name));
    }
    return g;
  }

 private:
  struct Slot {
    std::string text;
    bool flag = false;
    CLI::Option* option = nullptr;
  };
  const frontend::Table<Target>* table_;
  std::vector<std::unique_ptr<Slot>> slots_;
};

}  // namespace curv::app
