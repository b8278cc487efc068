#pragma once
/// @file
/// Publication-quality SVG plots of interval predictions, written without external libraries.

#include <Eigen/Core>

#include <optional>
#include <utility>
#include <string>
#include <vector>

namespace lpvbox::io {

/// One predicted interval over time: row k of `lower`/`upper` bounds the state at `t[k]`.
struct BoundSeries {
  std::string label;        ///< legend entry, e.g. "novel (Theorem 1)"
  std::string color;        ///< SVG colour, e.g. "#1f77b4"
  Eigen::VectorXd t;        ///< K+1 times [s]
  Eigen::MatrixXd lower;    ///< (K+1) x n lower bounds
  Eigen::MatrixXd upper;    ///< (K+1) x n upper bounds
};

/// What to draw: one panel per state, every series in every panel.
struct PlotSpec {
  std::string title;                       ///< shown above the panels
  std::vector<std::string> state_names;    ///< n panel labels (y axis)
  std::vector<BoundSeries> series;         ///< at least one
  std::string time_label = "time t [s]";
  /// Fixed y range for every panel; values outside are clipped to the panel and a note
  /// ("clipped to [a, b]") is shown in every panel. Without it each panel fits its finite data.
  std::optional<std::pair<double, double>> y_range;
};

/// Renders `spec` as a standalone SVG document (one panel per state, axes with ticks and labels,
/// a legend naming each series, lower and upper bounds drawn as lines with the band between
/// them lightly filled). Non-finite values (NaN, +-inf) are skipped and break the lines; an empty
/// `color` picks one from a default palette. All text is XML-escaped.
/// @throws InputError when the series or state names are empty, a series' shapes
///         disagree (t length vs rows, lower vs upper, columns vs state_names.size()), or
///         y_range is not finite with lower < upper.
std::string render_interval_plot_svg(const PlotSpec& spec);

}  // namespace lpvbox::io
