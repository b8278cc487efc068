#pragma once
// Plots of predictions for the command line.

#include <lpvbox/io/svg_plot.hpp>
#include <lpvbox/prediction.hpp>

#include <filesystem>
#include <string>

namespace lpvbox::cli {

/// Legend label of a prediction: the method and the equation it implements.
std::string method_label(const Prediction& prediction);
/// A plot series for a prediction, in a colour fixed per method.
io::BoundSeries plot_series(const Prediction& prediction);
/// Writes an SVG plot (atomically). @throws InputError when the file name does not end in .svg.
void write_plot(const std::filesystem::path& path, const io::PlotSpec& spec);

}  // namespace lpvbox::cli
