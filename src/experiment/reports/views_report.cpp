// The study report's trajectory viewers (docs/viewer.md): one viewer page per run group with
// saved trajectories (its scenario, controller and sweep point; every model overlaid, so
// `reduced` and `full` are watched side by side), views/<scenario>_<controller>[_p<point>].html,
// all sharing the libraries in views/twip_viewer.js rather than repeating ~0.8 MB each.
#include <map>
#include <sstream>

#include "report.hpp"
#include "twip/io/atomic_file.hpp"
#include "twip/io/viewer_page.hpp"

namespace twip::report {

namespace {

constexpr const char* kViewerScript = "twip_viewer.js";

/// The view of a run's group, relative to the output folder.
std::string view_name(const Inputs& in, const RunRecord& r) {
  std::string name = "views/" + r.scenario + "_" + r.controller;
  if (in.record.points > 1) name += "_p" + std::to_string(r.point);
  return name + ".html";
}

/// view file => the runs it shows, in run order (at most kMaxViewerTrajectories: a group has
/// one run per model, and a study has at most the model table's five).
std::map<std::string, std::vector<const RunRecord*>> view_groups(const Inputs& in) {
  std::map<std::string, std::vector<const RunRecord*>> groups;
  for (const RunRecord& r : in.runs)
    if (!r.trajectory.empty()) groups[view_name(in, r)].push_back(&r);
  return groups;
}

std::string section(const Inputs& in, const std::map<std::string, std::string>& view_of) {
  const bool points = in.record.points > 1;
  std::ostringstream o;
  o << "## Trajectory viewers\n\nEach run with a saved trajectory opens in the 3-D viewer of its "
       "group (docs/viewer.md): the robot, its contact forces and plots, every model of the same "
       "scenario and controller"
    << (points ? " and sweep point" : "") << " overlaid; the pages load their code from views/"
    << kViewerScript << ".\n\n"
    << "| run | scenario | controller |" << (points ? " point |" : "")
    << " model | status | viewer |\n"
    << "|---|---|---|" << (points ? "---|" : "") << "---|---|---|\n";
  for (const RunRecord& r : in.runs) {
    if (r.trajectory.empty()) continue;
    const std::string& view = view_of.at(r.trajectory);
    o << "| " << r.run << " | " << r.scenario << " | " << r.controller << " |"
      << (points ? " " + std::to_string(r.point) + " |" : "") << " " << r.model << " | "
      << to_string(r.status) << " | [" << view.substr(6, view.size() - 11) << "](" << view
      << ") |\n";
  }
  return o.str() + "\n";
}

}  // namespace

std::string write_views(const Inputs& in, const std::string& out_dir, std::ostream& log) {
  const auto groups = view_groups(in);
  if (groups.empty()) return "";
  ensure_directory(out_dir + "/views");
  write_file_atomically(out_dir + "/views/" + kViewerScript, viewer_script());
  std::map<std::string, std::string> view_of;  // trajectory => view
  for (const auto& [view, runs] : groups) {
    std::vector<std::string> csvs;
    for (const RunRecord* r : runs) {
      csvs.push_back(out_dir + "/" + r->trajectory);
      view_of[r->trajectory] = view;
    }
    const std::string title =
        in.record.name + ": " + runs.front()->scenario + " / " + runs.front()->controller;
    write_file_atomically(out_dir + "/" + view, viewer_page(csvs, {title, kViewerScript}));
  }
  log << "twip: wrote " << groups.size() << " trajectory viewers in " << out_dir << "/views/\n";
  return section(in, view_of);
}

}  // namespace twip::report
