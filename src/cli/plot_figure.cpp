// `--plot FILE` of twip roa and twip robustness (plot_figure.hpp).
#include "plot_figure.hpp"

#include <filesystem>
#include <stdexcept>

#include "../experiment/reports/report.hpp"
#include "twip/io/atomic_file.hpp"

namespace twip::cli {

void plot_figure(const std::string& file, const nlohmann::json& out, std::ostream& info) {
  const std::string png = check_output_path(file);
  write_file_atomically(png + ".json", out.dump(1) + "\n");
  const std::string log = png + ".log";
  if (!report::run_python_script("plot_figure.py", {png + ".json", png}, log, info, nullptr))
    throw std::runtime_error("the figure " + png + " was not written: see " + log);
  std::error_code ec;
  std::filesystem::remove(log, ec);  // the script's output matters only when it failed
  info << "twip: wrote " << png << " (its data: " << png << ".json)\n";
}

}  // namespace twip::cli
