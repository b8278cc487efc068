#include "plots.hpp"

#include <lpvbox/errors.hpp>
#include <lpvbox/io/atomic_file.hpp>

namespace lpvbox::cli {

std::string method_label(const Prediction& prediction) {
  return prediction.method == Method::novel ? "novel (Theorem 1, eq. IP_main)"
                                            : "naive (eq. IP_direct)";
}

io::BoundSeries plot_series(const Prediction& prediction) {
  return {method_label(prediction), prediction.method == Method::novel ? "#1f77b4" : "#d62728",
          prediction.t, prediction.lower, prediction.upper};
}

void write_plot(const std::filesystem::path& path, const io::PlotSpec& spec) {
  if (path.extension() != ".svg") {
    throw InputError("--plot: expected a file name ending in .svg, got '" + path.string() +
                     "' (convert to PNG with: rsvg-convert -o plot.png plot.svg)");
  }
  io::write_file_atomically(path, io::render_interval_plot_svg(spec));
}

}  // namespace lpvbox::cli
