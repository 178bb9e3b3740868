#pragma once
//! \file The page of a report: a self-contained index.html (inline CSS, no scripts, no network,
//! relative links only) built from a small page model.
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace curv::report {

struct HtmlTable {
  std::string title;                // shown above the table (may be empty)
  std::vector<std::string> header;  // first column is the row label
  std::vector<std::vector<std::string>> rows;
};

struct HtmlFigure {
  std::string image;  // file name relative to the report directory
  std::string alt;
  int width = 0, height = 0;  // the PNG's size in pixels
};

struct HtmlSection {
  std::string id, title;
  std::vector<std::string> paragraphs;  // plain text (escaped)
  std::vector<HtmlTable> tables;
  std::vector<HtmlFigure> figures;
  std::string caption;  // under the figure (plain text, escaped)
};

struct HtmlPage {
  std::string title;
  std::vector<std::pair<std::string, std::string>> facts;  // label, value (plain text)
  std::vector<HtmlSection> sections;
  std::vector<std::pair<std::string, std::string>> files;  // relative path, what it holds
  std::string footer;
};

//! &, <, >, " and ' escaped.
std::string html_escape(std::string_view text);

//! The whole page. Deterministic: the same model gives the same bytes.
std::string render_html(const HtmlPage& page);

}  // namespace curv::report
