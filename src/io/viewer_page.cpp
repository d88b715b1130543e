// The viewer page (twip/io/viewer_page.hpp): web/viewer/viewer.html with the trajectories'
// JSON and the compiled-in scripts and styles (viewer_assets.hpp) put in its placeholders.
#include "twip/io/viewer_page.hpp"

#include <algorithm>
#include <stdexcept>

#include "twip/errors.hpp"
#include "twip/io/atomic_file.hpp"
#include "viewer_assets.hpp"

namespace twip {

namespace {

/// Text for an HTML element's content or attribute value.
std::string html_escaped(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

/// JSON safe inside <script type="application/json">: '<' occurs only inside JSON strings,
/// where \u003c means the same, so no "</script>" or "<!--" of a label can end the element.
std::string script_safe_json(const nlohmann::json& value) {
  const std::string text = value.dump();
  std::string out;
  out.reserve(text.size());
  for (char c : text) out += c == '<' ? std::string("\\u003c") : std::string(1, c);
  return out;
}

/// The template with each "{{name}}" replaced, in one pass over the template (so a value
/// holding "{{...}}", e.g. a label, is never substituted); every field must occur.
std::string fill(const std::string& page, const std::vector<std::pair<std::string, std::string>>& fields) {
  std::string out;
  std::size_t from = 0, used = 0;
  for (std::size_t at = page.find("{{"); at != std::string::npos; at = page.find("{{", from)) {
    const std::size_t end = page.find("}}", at);
    if (end == std::string::npos) break;
    const std::string name = page.substr(at + 2, end - at - 2);
    const auto field = std::find_if(fields.begin(), fields.end(), [&](const auto& f) { return f.first == name; });
    if (field == fields.end()) throw std::logic_error("viewer.html: unknown field {{" + name + "}}");
    out += page.substr(from, at - from) + field->second;
    from = end + 2;
    ++used;
  }
  if (used != fields.size()) throw std::logic_error("viewer.html lacks a field");
  return out + page.substr(from);
}

std::string default_title(const nlohmann::json& trajectories) {
  std::string title;
  for (const nlohmann::json& t : trajectories)
    title += (title.empty() ? "" : ", ") + t.at("label").get<std::string>();
  return "twip view: " + title;
}

}  // namespace

std::string viewer_script() {
  const ViewerAssets& a = viewer_assets();
  const std::string css = nlohmann::json(std::string(a.uplot_css) + std::string(a.viewer_css)).dump();
  return std::string(a.three_js) + "\n" + std::string(a.uplot_js) + "\n" +
         "(function(){var s=document.createElement('style');s.textContent=" + css +
         ";document.head.appendChild(s);})();\n" + std::string(a.viewer_js);
}

std::string viewer_page(const nlohmann::json& trajectories, const ViewerPageOptions& options) {
  if (!trajectories.is_array() || trajectories.empty() || trajectories.size() > kMaxViewerTrajectories)
    throw InputError("view: give 1 to " + std::to_string(kMaxViewerTrajectories) +
                     " trajectories (" + std::to_string(trajectories.size()) + " given)");
  const ViewerAssets& a = viewer_assets();
  std::string style, script;
  if (options.script_src.empty()) {
    style = "<style>\n" + std::string(a.uplot_css) + "\n" + std::string(a.viewer_css) + "</style>";
    script = "<script>\n" + std::string(a.three_js) + "</script>\n<script>\n" +
             std::string(a.uplot_js) + "</script>\n<script>\n" + std::string(a.viewer_js) + "</script>";
  } else {
    script = "<script src=\"" + html_escaped(options.script_src) + "\"></script>";
  }
  const std::string title = options.title.empty() ? default_title(trajectories) : options.title;
  return fill(std::string(a.viewer_html), {{"title", html_escaped(title)},
                                           {"style", style},
                                           {"data", script_safe_json(trajectories)},
                                           {"script", script}});
}

std::string viewer_page(const std::vector<std::string>& csv_paths, const ViewerPageOptions& options) {
  if (csv_paths.empty() || csv_paths.size() > kMaxViewerTrajectories)
    throw InputError("view: give 1 to " + std::to_string(kMaxViewerTrajectories) +
                     " trajectory CSV files (" + std::to_string(csv_paths.size()) + " given)");
  nlohmann::json trajectories = nlohmann::json::array();
  for (const std::string& path : csv_paths) trajectories.push_back(viewer_trajectory(path));
  return viewer_page(trajectories, options);
}

void write_viewer_page(const std::vector<std::string>& csv_paths, const std::string& out_path) {
  check_output_path(out_path);
  write_file_atomically(out_path, viewer_page(csv_paths));
}

}  // namespace twip
