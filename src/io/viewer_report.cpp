// report.html (twip/io/viewer_report.hpp): web/report/report.html with the Markdown and the
// compiled-in scripts (viewer_assets.hpp) in its placeholders.
#include "twip/io/viewer_report.hpp"

#include <nlohmann/json.hpp>

#include "viewer_assets.hpp"
#include "viewer_html.hpp"

namespace twip {

std::string report_html(const std::string& markdown, const std::string& title) {
  const ViewerAssets& a = viewer_assets();
  return fill_template(std::string(a.report_html),
                       {{"title", html_escaped(title)},
                        {"style", std::string(a.report_css)},
                        {"markdown", script_safe_json(nlohmann::json(markdown))},
                        {"marked", std::string(a.marked_js)},
                        {"script", std::string(a.report_js)}});
}

}  // namespace twip
