#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstddef>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

#include "lpvbox/errors.hpp"
#include "lpvbox/io/svg_plot.hpp"

namespace lpvbox::io {
namespace {

using testing::ContainsRegex;
using testing::HasSubstr;
using testing::Not;
using testing::StartsWith;
using testing::StrEq;
using testing::ThrowsMessage;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

/// A series with `rows` samples over [0, 10] and `cols` states: band [-1 - s, 1 + s], s = t / 10.
BoundSeries make_series(const std::string& label, Eigen::Index rows, Eigen::Index cols,
                        const std::string& color = "#1f77b4") {
  BoundSeries s;
  s.label = label;
  s.color = color;
  s.t = Eigen::VectorXd::LinSpaced(rows, 0.0, 10.0);
  s.lower.resize(rows, cols);
  s.upper.resize(rows, cols);
  for (Eigen::Index k = 0; k < rows; ++k) {
    for (Eigen::Index j = 0; j < cols; ++j) {
      const double spread = s.t[k] / 10.0 + static_cast<double>(j);
      s.lower(k, j) = -1.0 - spread;
      s.upper(k, j) = 1.0 + spread;
    }
  }
  return s;
}

PlotSpec make_spec(Eigen::Index rows = 11, Eigen::Index cols = 1) {
  PlotSpec spec;
  spec.title = "Interval prediction";
  for (Eigen::Index j = 0; j < cols; ++j) spec.state_names.push_back("x" + std::to_string(j + 1));
  spec.series.push_back(make_series("novel", rows, cols));
  return spec;
}

std::size_t count(const std::string& haystack, const std::string& needle) {
  std::size_t n = 0;
  for (auto pos = haystack.find(needle); pos != std::string::npos;
       pos = haystack.find(needle, pos + needle.size())) {
    ++n;
  }
  return n;
}

std::string lowercase(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

/// Largest absolute coordinate in any path's d attribute (scanned by hand: std::regex recurses
/// per character and overflows the stack on long paths).
double max_path_coordinate(const std::string& svg) {
  double max_abs = 0.0;
  for (auto pos = svg.find(" d=\""); pos != std::string::npos; pos = svg.find(" d=\"", pos)) {
    pos += 4;
    const auto end = svg.find('"', pos);
    std::istringstream d(svg.substr(pos, end - pos));
    std::string token;
    while (d >> token) {
      const auto first = token.find_first_of("-0123456789");
      if (first == std::string::npos) continue;
      max_abs = std::max(max_abs, std::abs(std::stod(token.substr(first))));
    }
    pos = end;
  }
  return max_abs;
}

TEST(SvgPlot, IsAStandaloneSvgDocument) {
  const std::string svg = render_interval_plot_svg(make_spec());
  EXPECT_EQ(svg.rfind("<?xml", 0), 0U);
  EXPECT_THAT(svg, HasSubstr("<svg xmlns=\"http://www.w3.org/2000/svg\""));
  ASSERT_GE(svg.size(), 7U);
  EXPECT_EQ(svg.substr(svg.size() - 7), "</svg>\n");
  EXPECT_EQ(count(svg, "<svg"), 1U);
  EXPECT_EQ(count(svg, "<g"), count(svg, "</g>"));
  EXPECT_THAT(svg, HasSubstr("font-family=\"DejaVu Sans, Arial, sans-serif\""));
}

TEST(SvgPlot, OnePanelPerState) {
  for (Eigen::Index n : {1, 3}) {
    const std::string svg = render_interval_plot_svg(make_spec(11, n));
    EXPECT_EQ(count(svg, "class=\"panel\""), static_cast<std::size_t>(n));
    EXPECT_EQ(count(svg, "<clipPath"), static_cast<std::size_t>(n));
    // Only the bottom panel carries the shared time axis label.
    EXPECT_EQ(count(svg, "time t [s]"), 1U);
    for (Eigen::Index j = 0; j < n; ++j) {
      EXPECT_THAT(svg, HasSubstr(">x" + std::to_string(j + 1) + "</text>"));
    }
  }
}

TEST(SvgPlot, ContainsTitleLegendAndSolidBoundsForEverySeries) {
  PlotSpec spec = make_spec(21, 2);
  spec.series.push_back(make_series("naive", 21, 2, "#d62728"));
  spec.time_label = "time [h]";
  const std::string svg = render_interval_plot_svg(spec);
  EXPECT_THAT(svg, HasSubstr(">Interval prediction</text>"));
  EXPECT_THAT(svg, HasSubstr(">novel</text>"));
  EXPECT_THAT(svg, HasSubstr(">naive</text>"));
  EXPECT_THAT(svg, HasSubstr(">time [h]</text>"));
  EXPECT_THAT(svg, HasSubstr("class=\"legend\""));
  // Per panel and series: one band, one lower and one upper line, all in the series colour.
  EXPECT_EQ(count(svg, "class=\"band\""), 4U);
  EXPECT_EQ(count(svg, "class=\"lower\""), 4U);
  EXPECT_EQ(count(svg, "class=\"upper\""), 4U);
  EXPECT_THAT(svg, HasSubstr("fill-opacity=\"0.15\""));
  EXPECT_THAT(svg, HasSubstr("stroke=\"#d62728\""));
  EXPECT_THAT(svg, Not(HasSubstr("dasharray")));
}

TEST(SvgPlot, TickLabelsUseNiceCompactNumbers) {
  const std::string svg = render_interval_plot_svg(make_spec());
  // Time axis over [0, 10] and y axis over about [-2, 2].
  for (const char* label : {">0</text>", ">2</text>", ">10</text>", ">-1</text>", ">1</text>"}) {
    EXPECT_THAT(svg, HasSubstr(label));
  }

  PlotSpec big = make_spec();
  big.series[0].upper *= 6.75e5;
  big.series[0].lower *= 6.75e5;
  const std::string big_svg = render_interval_plot_svg(big);
  EXPECT_THAT(big_svg, ContainsRegex(">-?[0-9.]+e[56]</text>"));
  EXPECT_THAT(big_svg, Not(HasSubstr("e+0")));
}

TEST(SvgPlot, EscapesXmlSpecialCharacters) {
  PlotSpec spec = make_spec();
  spec.title = "A <b> & \"c\"";
  spec.state_names = {"x<1>"};
  spec.series[0].label = "a<b&c>d";
  const std::string svg = render_interval_plot_svg(spec);
  EXPECT_THAT(svg, HasSubstr("a&lt;b&amp;c&gt;d"));
  EXPECT_THAT(svg, HasSubstr("A &lt;b&gt; &amp; &quot;c&quot;"));
  EXPECT_THAT(svg, HasSubstr("x&lt;1&gt;"));
  EXPECT_THAT(svg, Not(HasSubstr("a<b&c>d")));
  EXPECT_THAT(svg, Not(HasSubstr("<b>")));
}

TEST(SvgPlot, FixedRangeClipsAndSaysSo) {
  PlotSpec spec = make_spec(1001, 2);
  for (Eigen::Index k = 0; k < spec.series[0].t.size(); ++k) {
    const double g = std::exp(1.34 * spec.series[0].t[k]);  // about 6.75e5 at t = 10
    spec.series[0].upper(k, 0) = g;
    spec.series[0].lower(k, 0) = -g;
  }
  EXPECT_THAT(render_interval_plot_svg(spec), Not(HasSubstr("clipped to")));

  spec.y_range = std::make_pair(-3.0, 3.0);
  const std::string svg = render_interval_plot_svg(spec);
  EXPECT_EQ(count(svg, "clipped to [-3, 3]"), 2U);
  EXPECT_THAT(svg, HasSubstr("font-style=\"italic\""));
  EXPECT_THAT(svg, HasSubstr("clip-path=\"url(#lpvbox-clip-0)\""));
  EXPECT_THAT(svg, HasSubstr("clip-path=\"url(#lpvbox-clip-1)\""));
  // Geometry is cut near the frame, not drawn at huge coordinates.
  EXPECT_LT(max_path_coordinate(svg), 1000.0);
}

TEST(SvgPlot, NonFiniteValuesAreSkipped) {
  PlotSpec spec = make_spec(11, 2);
  spec.series[0].lower(3, 0) = kNaN;
  spec.series[0].upper(5, 0) = kInf;
  spec.series[0].lower(6, 1) = -kInf;
  spec.series[0].t[8] = kNaN;
  const std::string svg = render_interval_plot_svg(spec);
  const std::string lower = lowercase(svg);
  EXPECT_THAT(lower, Not(HasSubstr("nan")));
  EXPECT_THAT(lower, Not(HasSubstr("inf")));
  // The lower line of state 1 breaks at the NaN: more than one subpath.
  EXPECT_THAT(svg, ContainsRegex("class=\"lower\" d=\"M[^\"]* M"));
}

TEST(SvgPlot, HandlesDegenerateData) {
  PlotSpec constant = make_spec();
  constant.series[0].lower.setConstant(2.0);
  constant.series[0].upper.setConstant(2.0);
  const std::string svg = render_interval_plot_svg(constant);
  EXPECT_THAT(svg, HasSubstr(">2</text>"));  // padded range around the constant
  EXPECT_THAT(lowercase(svg), Not(HasSubstr("nan")));

  PlotSpec all_nan = make_spec();
  all_nan.series[0].lower.setConstant(kNaN);
  all_nan.series[0].upper.setConstant(kNaN);
  EXPECT_THAT(lowercase(render_interval_plot_svg(all_nan)), Not(HasSubstr("nan")));

  PlotSpec single = make_spec(1, 1);  // one sample: zero time span
  EXPECT_THAT(lowercase(render_interval_plot_svg(single)), Not(HasSubstr("nan")));

  PlotSpec huge = make_spec();
  huge.series[0].upper.setConstant(1e308);
  huge.series[0].lower.setConstant(-1e308);
  const std::string huge_svg = lowercase(render_interval_plot_svg(huge));
  EXPECT_THAT(huge_svg, Not(HasSubstr("nan")));
  EXPECT_THAT(huge_svg, Not(HasSubstr("inf")));
}

TEST(SvgPlot, LongSeriesStayCompact) {
  const std::string svg = render_interval_plot_svg(make_spec(200001, 1));
  EXPECT_LT(svg.size(), 400'000U);
}

TEST(SvgPlot, RejectsEmptySeries) {
  PlotSpec spec = make_spec();
  spec.series.clear();
  EXPECT_THAT([&] { (void)render_interval_plot_svg(spec); },
              ThrowsMessage<InputError>(
                  StrEq("render_interval_plot_svg: no series to plot (series is empty)")));
}

TEST(SvgPlot, RejectsEmptyStateNames) {
  PlotSpec spec = make_spec();
  spec.state_names.clear();
  EXPECT_THAT([&] { (void)render_interval_plot_svg(spec); },
              ThrowsMessage<InputError>(StrEq(
                  "render_interval_plot_svg: state_names is empty (need one name per state)")));
}

TEST(SvgPlot, RejectsTimeLengthMismatch) {
  PlotSpec spec = make_spec();
  spec.series.push_back(make_series("naive", 11, 1));
  spec.series[1].t = Eigen::VectorXd::LinSpaced(5, 0.0, 1.0);
  EXPECT_THAT([&] { (void)render_interval_plot_svg(spec); },
              ThrowsMessage<InputError>(
                  StrEq("render_interval_plot_svg: series 'naive' has 5 time points but 11 rows in "
                        "lower/upper (t length must equal rows)")));
}

TEST(SvgPlot, RejectsLowerUpperShapeMismatch) {
  PlotSpec spec = make_spec();
  spec.series[0].label = "naive";
  spec.series[0].upper.conservativeResize(4, 1);
  EXPECT_THAT(
      [&] { (void)render_interval_plot_svg(spec); },
      ThrowsMessage<InputError>(StrEq("render_interval_plot_svg: series 'naive' has lower 11x1 "
                                      "but upper 4x1 (shapes must match)")));
}

TEST(SvgPlot, RejectsColumnCountMismatch) {
  PlotSpec spec = make_spec();
  spec.series.push_back(make_series("naive", 11, 3));
  EXPECT_THAT(
      [&] { (void)render_interval_plot_svg(spec); },
      ThrowsMessage<InputError>(StrEq("render_interval_plot_svg: series 'naive' has 3 columns, "
                                      "expected 1 (one per state)")));
}

// Bad arguments are the caller's input (InputError: exit 2 on the command line), not an
// internal error: the type itself, not only std::invalid_argument, which it derives from.
TEST(SvgPlot, BadArgumentsThrowInputError) {
  PlotSpec spec = make_spec();
  spec.y_range = std::make_pair(3.0, -3.0);
  try {
    (void)render_interval_plot_svg(spec);
    FAIL() << "expected an InputError";
  } catch (const InputError& error) {
    EXPECT_STREQ(error.what(),
                 "render_interval_plot_svg: y_range [3, -3] must be finite with lower < upper");
  }
}

TEST(SvgPlot, RejectsInvalidYRange) {
  PlotSpec spec = make_spec();
  for (const auto& range : {std::make_pair(3.0, -3.0), std::make_pair(1.0, 1.0),
                            std::make_pair(kNaN, 1.0), std::make_pair(0.0, kInf)}) {
    spec.y_range = range;
    EXPECT_THAT([&] { (void)render_interval_plot_svg(spec); },
                ThrowsMessage<InputError>(StartsWith("render_interval_plot_svg: y_range [")));
  }
}

}  // namespace
}  // namespace lpvbox::io
