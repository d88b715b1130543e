#pragma once
/// @file The viewer page (docs/viewer.md): trajectory CSVs and their sidecars in one HTML file
/// that shows the robot in 3-D (three.js) with linked plots (uPlot), both compiled into the
/// library from web/ (no file beside the binary, no network when the page is opened). `twip
/// view`, `twip.view` and the study report's views/ call these functions, so the same inputs
/// give the same bytes.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace twip {

/// At most this many trajectories overlaid in one page (each its own colour).
inline constexpr std::size_t kMaxViewerTrajectories = 8;

/// One trajectory as the page embeds it: {label, file, model, controller, robot, robot_units,
/// scenario, status, reason, units: {column: unit}, columns: {column: [numbers]}}. Columns are
/// named as trajectory_columns() declares them, units taken from the sidecar; numbers are the
/// CSV's cells, read and printed in the shortest form that reads back as the same double.
/// Throws InputError naming the file and field for a missing or malformed CSV or sidecar
/// (TRAJ.csv.json), a column trajectory_columns() does not declare, a sidecar whose columns
/// are not the CSV's header, a non-numeric or non-finite cell, times not increasing.
nlohmann::json viewer_trajectory(const std::string& csv_path);

/// How the page gets its code: inline (the default: one self-contained file) or from a script
/// beside it (`script_src`, e.g. "twip_viewer.js" from viewer_script()), for the report's many
/// views of one study, which would otherwise repeat ~0.7 MB of libraries each.
struct ViewerPageOptions {
  std::string title;       ///< the page title; empty: the trajectories' labels
  std::string script_src;  ///< empty: inline; else a relative URL of viewer_script()'s file
};

/// The page for trajectories already read by viewer_trajectory (1 to kMaxViewerTrajectories).
std::string viewer_page(const nlohmann::json& trajectories, const ViewerPageOptions& options = {});
/// The page for these CSV files (each with its sidecar): reads, checks, renders.
std::string viewer_page(const std::vector<std::string>& csv_paths,
                        const ViewerPageOptions& options = {});
/// The output rule of `twip view -o` and twip.view(out=): the path ends in .html; InputError
/// "source: key: path: the output must end in .html" otherwise.
void check_viewer_output(const std::string& out_path, const std::string& source,
                         const std::string& key);
/// viewer_page(csv_paths) written atomically to out_path (InputError for a bad output path).
void write_viewer_page(const std::vector<std::string>& csv_paths, const std::string& out_path);

/// The libraries, the viewer's script and its style as one JavaScript file (the style is
/// inserted by the script), for pages made with ViewerPageOptions::script_src.
std::string viewer_script();

}  // namespace twip
