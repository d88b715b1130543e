// The viewer page (twip/io/viewer_page.hpp): web/viewer/viewer.html with the trajectories'
// JSON and the compiled-in scripts and styles (viewer_assets.hpp) put in its placeholders.
#include "twip/io/viewer_page.hpp"

#include "twip/errors.hpp"
#include "twip/format.hpp"
#include "twip/io/atomic_file.hpp"
#include "viewer_assets.hpp"
#include "viewer_html.hpp"

namespace twip {

namespace {

std::string default_title(const nlohmann::json& trajectories) {
  std::string title;
  for (const nlohmann::json& t : trajectories)
    title += (title.empty() ? "" : ", ") + t.at("label").get<std::string>();
  return "twip view: " + title;
}

}  // namespace

std::string viewer_script() {
  const ViewerAssets& a = viewer_assets();
  const std::string css =
      nlohmann::json(std::string(a.uplot_css) + std::string(a.viewer_css)).dump();
  return std::string(a.three_js) + "\n" + std::string(a.uplot_js) + "\n" +
         "(function(){var s=document.createElement('style');s.textContent=" + css +
         ";document.head.appendChild(s);})();\n" + std::string(a.viewer_js);
}

std::string viewer_page(const nlohmann::json& trajectories, const ViewerPageOptions& options) {
  if (!trajectories.is_array() || trajectories.empty() ||
      trajectories.size() > kMaxViewerTrajectories)
    throw InputError("view: give 1 to " + std::to_string(kMaxViewerTrajectories) +
                     " trajectories (" + std::to_string(trajectories.size()) + " given)");
  const ViewerAssets& a = viewer_assets();
  std::string style, script;
  if (options.script_src.empty()) {
    style = "<style>\n" + std::string(a.uplot_css) + "\n" + std::string(a.viewer_css) + "</style>";
    script = "<script>\n" + std::string(a.three_js) + "</script>\n<script>\n" +
             std::string(a.uplot_js) + "</script>\n<script>\n" + std::string(a.viewer_js) +
             "</script>";
  } else {
    script = "<script src=\"" + html_escaped(options.script_src) + "\"></script>";
  }
  const std::string title = options.title.empty() ? default_title(trajectories) : options.title;
  return fill_template(std::string(a.viewer_html), {{"title", html_escaped(title)},
                                                    {"style", style},
                                                    {"data", script_safe_json(trajectories)},
                                                    {"script", script}});
}

std::string viewer_page(const std::vector<std::string>& csv_paths,
                        const ViewerPageOptions& options) {
  if (csv_paths.empty() || csv_paths.size() > kMaxViewerTrajectories)
    throw InputError("view: give 1 to " + std::to_string(kMaxViewerTrajectories) +
                     " trajectory CSV files (" + std::to_string(csv_paths.size()) + " given)");
  nlohmann::json trajectories = nlohmann::json::array();
  for (const std::string& path : csv_paths) trajectories.push_back(viewer_trajectory(path));
  return viewer_page(trajectories, options);
}

void check_viewer_output(const std::string& out_path, const std::string& source,
                         const std::string& key) {
  const std::size_t n = out_path.size();
  if (n < 5 || out_path.compare(n - 5, 5, ".html") != 0)
    throw input_error(source, key, shorten_for_message(out_path), "the output must end in .html");
}

void write_viewer_page(const std::vector<std::string>& csv_paths, const std::string& out_path) {
  check_output_path(out_path);
  write_file_atomically(out_path, viewer_page(csv_paths));
}

}  // namespace twip
