#include "curv/report/html.h"

namespace curv::report {

namespace {

constexpr const char* kStyle =
    R"(body { font-family: sans-serif; margin: 1.5em auto; max-width: 110em; padding: 0 1em; color: #222; }
h1 { font-size: 1.5em; }
h2 { font-size: 1.2em; margin-top: 2em; border-bottom: 1px solid #ccc; }
h3 { font-size: 1em; margin-bottom: 0.3em; }
table { border-collapse: collapse; margin: 0.5em 0 1em 0; font-size: 0.9em; }
th, td { border: 1px solid #ccc; padding: 0.2em 0.6em; text-align: right; }
th:first-child, td:first-child { text-align: left; }
th { background: #f0f0f0; }
dl.facts { display: grid; grid-template-columns: max-content auto; gap: 0.2em 1em; }
dl.facts dt { font-weight: bold; }
dl.facts dd { margin: 0; }
figure { margin: 0.5em 0; }
figure img { max-width: 100%; height: auto; border: 1px solid #ddd; }
figcaption { max-width: 60em; font-size: 0.9em; margin-top: 0.4em; }
nav a { margin-right: 1em; }
footer { margin-top: 3em; font-size: 0.85em; color: #666; }
)";

void table_html(std::string& s, const HtmlTable& t) {
  if (!t.title.empty()) s += "<h3>" + html_escape(t.title) + "</h3>\n";
  s += "<table>\n<thead><tr>";
  for (const auto& h : t.header) s += "<th>" + html_escape(h) + "</th>";
  s += "</tr></thead>\n<tbody>\n";
  for (const auto& row : t.rows) {
    s += "<tr>";
    for (const auto& c : row) s += "<td>" + html_escape(c) + "</td>";
    s += "</tr>\n";
  }
  s += "</tbody>\n</table>\n";
}

}  // namespace

std::string html_escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string render_html(const HtmlPage& page) {
  std::string s;
  s += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  s += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n";
  s += "<title>" + html_escape(page.title) + "</title>\n<style>\n" + kStyle +
       "</style>\n</head>\n<body>\n";
  s += "<h1>" + html_escape(page.title) + "</h1>\n";
  if (!page.facts.empty()) {
    s += "<dl class=\"facts\">\n";
    for (const auto& [k, v] : page.facts)
      s += "<dt>" + html_escape(k) + "</dt><dd>" + html_escape(v) + "</dd>\n";
    s += "</dl>\n";
  }
  if (!page.sections.empty()) {
    s += "<nav>";
    for (const auto& sec : page.sections)
      s += "<a href=\"#" + html_escape(sec.id) + "\">" + html_escape(sec.title) + "</a>";
    s += "</nav>\n";
  }
  for (const auto& sec : page.sections) {
    s += "<section id=\"" + html_escape(sec.id) + "\">\n<h2>" + html_escape(sec.title) + "</h2>\n";
    for (const auto& p : sec.paragraphs) s += "<p>" + html_escape(p) + "</p>\n";
    for (const auto& f : sec.figures) {
      s += "<figure>\n<a href=\"" + html_escape(f.image) + "\"><img src=\"" + html_escape(f.image) +
           "\" alt=\"" + html_escape(f.alt) + "\" width=\"" + std::to_string(f.width) +
           "\" height=\"" + std::to_string(f.height) + "\"></a>\n";
      if (!sec.caption.empty()) s += "<figcaption>" + html_escape(sec.caption) + "</figcaption>\n";
      s += "</figure>\n";
    }
    if (sec.figures.empty() && !sec.caption.empty())
      s += "<p>" + html_escape(sec.caption) + "</p>\n";
    for (const auto& t : sec.tables) table_html(s, t);
    s += "</section>\n";
  }
  if (!page.files.empty()) {
    s += "<section id=\"files\">\n<h2>Files</h2>\n<ul>\n";
    for (const auto& [path, what] : page.files)
      s += "<li><a href=\"" + html_escape(path) + "\">" + html_escape(path) +
           "</a>: " + html_escape(what) + "</li>\n";
    s += "</ul>\n</section>\n";
  }
  if (!page.footer.empty()) s += "<footer>" + html_escape(page.footer) + "</footer>\n";
  s += "</body>\n</html>\n";
  return s;
}

}  // namespace curv::report
