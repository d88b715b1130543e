#pragma once
/// @file The front-end files of the viewer page and report.html (web/), compiled into the
/// library by cmake/twip_web_assets.cmake: the minified three.js and uPlot from
/// web/node_modules (pinned in web/package-lock.json; marked for report.html) and the viewer's own
/// HTML, JS and CSS.
#include <string_view>

namespace twip {

struct ViewerAssets {
  std::string_view three_js;  ///< three.js as a classic script defining THREE
  std::string_view uplot_js, uplot_css;
  std::string_view viewer_html;  ///< the page template (web/viewer/viewer.html)
  std::string_view viewer_js, viewer_css;
  std::string_view marked_js;              ///< marked, the Markdown renderer of report.html
  std::string_view report_html;            ///< report.html's template (web/report/report.html)
  std::string_view report_js, report_css;  ///< report.html's rendering, sortable tables, layout
};

/// The assets, built once.
const ViewerAssets& viewer_assets();

}  // namespace twip
