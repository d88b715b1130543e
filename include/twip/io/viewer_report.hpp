#pragma once
/// @file report.html (docs/viewer.md): a study's report.md rendered in the browser by the
/// compiled-in marked (web/report/), with sortable tables. The page holds the Markdown text
/// itself, so report.md and report.html never differ in content or numbers.
#include <string>

namespace twip {

/// The HTML page of `markdown` (the exact text of report.md), titled `title`.
std::string report_html(const std::string& markdown, const std::string& title);

}  // namespace twip
