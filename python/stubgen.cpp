// Writes the curv module's type stubs: the template python/curv/__init__.pyi.in with each
// @JOB@ marker replaced by that job's keyword options, read from the frontend tables.
// Usage: curv_stubgen TEMPLATE OUTPUT
#include "options.h"

#include "curv/io/atomic_file.h"

#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

namespace {

template <class Target>
std::string keywords(const curv::frontend::Table<Target>& table) {
  std::string s;
  for (const auto& row : table) {
    s += "    " + curv::frontend::python_keyword(row.name) + ": Optional[" +
         std::string(curv::frontend::python_type(row.kind)) + "] = ...,\n";
  }
  if (!s.empty()) s.erase(s.size() - 2);  // the last ",\n": the template closes the list
  return s;
}

void replace(std::string& text, const std::string& marker, const std::string& by) {
  for (size_t at = text.find(marker); at != std::string::npos; at = text.find(marker, at)) {
    text.replace(at, marker.size(), by);
    at += by.size();
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: curv_stubgen TEMPLATE OUTPUT\n";
    return 1;
  }
  std::ifstream in(argv[1]);
  if (!in) {
    std::cerr << "curv_stubgen: cannot read " << argv[1] << "\n";
    return 2;
  }
  std::stringstream buf;
  buf << in.rdbuf();
  std::string text = buf.str();
  replace(text, "@ESTIMATE@", keywords(curv::frontend::estimate_options()));
  replace(text, "@SEGMENT@", keywords(curv::frontend::segment_options()));
  replace(text, "@RENDER@", keywords(curv::frontend::render_options()));
  replace(text, "@GENERATE@", keywords(curv::frontend::generate_options()));
  try {
    curv::write_file_atomically(argv[2], text);
  } catch (const std::exception& e) {
    std::cerr << "curv_stubgen: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
