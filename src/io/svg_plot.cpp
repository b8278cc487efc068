/// @file
/// SVG rendering of interval predictions: stacked panels, nice ticks, clipped bands and lines.

#include "lpvbox/io/svg_plot.hpp"

#include "lpvbox/errors.hpp"

#include "axis_ticks.hpp"
#include "xml_escape.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <string_view>
#include <tuple>
#include <utility>
#include <vector>

namespace lpvbox::io {
namespace {

// ---- layout constants (pixels) ----------------------------------------------------------------
constexpr double kWidth = 800.0;
constexpr double kPanelHeight = 200.0;  // plot area of one panel
constexpr double kPanelGap = 18.0;      // between stacked panels (no tick labels there)
constexpr double kTopPad = 10.0;
constexpr double kTitleHeight = 30.0;
constexpr double kLegendRowHeight = 20.0;
constexpr double kLegendGap = 8.0;   // between legend and first panel
constexpr double kBottomPad = 50.0;  // x tick labels + x axis label
constexpr double kTickLen = 4.0;
constexpr double kTickFont = 12.0;
constexpr double kLabelFont = 13.0;
constexpr double kTitleFont = 16.0;
constexpr double kCharEm = 0.58;     // typical DejaVu Sans advance of a lowercase letter [em]
constexpr double kClipMargin = 3.0;  // geometric pre-clip rectangle extends past the frame
constexpr double kThinDist = 0.25;   // drop points closer than this to the last one kept [px]
// Normalised coordinates are clamped to this magnitude so that pixel values stay finite and small
// enough for renderers; visible geometry changes by far less than a pixel.
constexpr double kMaxNorm = 1e6;
// Data magnitudes beyond this are treated as this for range finding (keeps spans finite).
constexpr double kMaxData = 1e300;

constexpr std::array<const char*, 10> kPalette = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e",
                                                  "#9467bd", "#8c564b", "#e377c2", "#7f7f7f",
                                                  "#bcbd22", "#17becf"};

struct Pt {
  double x;
  double y;
};

struct Rect {
  double x0, y0, x1, y1;  // x0 < x1, y0 < y1 (SVG coordinates: y grows downwards)
};

// ---- text and number formatting ---------------------------------------------------------------

using detail::escape_xml;

/// %g-style formatting with `precision` significant digits, locale independent, with a compact
/// exponent ("1e+05" -> "1e5", "2.5e-07" -> "2.5e-7").
std::string format_general(double v, int precision) {
  if (v == 0.0) return "0";  // also turns -0 into 0
  std::array<char, 64> buf{};
  const auto res =
      std::to_chars(buf.data(), buf.data() + buf.size(), v, std::chars_format::general, precision);
  std::string s(buf.data(), res.ptr);
  const auto e = s.find('e');
  if (e == std::string::npos) return s;
  std::string mant = s.substr(0, e);
  std::string exp = s.substr(e + 1);
  const bool neg = !exp.empty() && exp[0] == '-';
  if (!exp.empty() && (exp[0] == '+' || exp[0] == '-')) exp.erase(0, 1);
  exp.erase(0, std::min(exp.find_first_not_of('0'), exp.size() - 1));
  return mant + "e" + (neg ? "-" : "") + exp;
}

/// Compact number for notes and labels: up to 4 significant digits.
std::string format_number(double v) { return format_general(v, 4); }

double parse_number(const std::string& s) {
  double v = 0.0;
  std::from_chars(s.data(), s.data() + s.size(), v);
  return v;
}

/// Pixel coordinate with at most 2 decimals and no trailing zeros.
void append_coord(std::string& out, double v) {
  std::array<char, 48> buf{};
  if (std::abs(v) < 0.005) v = 0.0;
  const auto res =
      std::to_chars(buf.data(), buf.data() + buf.size(), v, std::chars_format::fixed, 2);
  char* end = res.ptr;
  while (end > buf.data() && *(end - 1) == '0') --end;
  if (end > buf.data() && *(end - 1) == '.') --end;
  out.append(buf.data(), end);
}

std::string coord(double v) {
  std::string s;
  append_coord(s, v);
  return s;
}

/// Rough rendered width of `s`: no font metrics are available, so use typical DejaVu Sans
/// advances (in em) per character class; errs on the wide side.
double estimate_text_width(std::string_view s, double font_size) {
  double em = 0.0;
  for (char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if ((u & 0xC0) == 0x80) continue;  // UTF-8 continuation byte: same code point
    if (u >= 0x80) {
      em += kCharEm;
    } else if (std::isdigit(u) != 0) {
      em += 0.64;
    } else if (std::isupper(u) != 0) {
      em += 0.70;
    } else if (c == ' ' || c == '.' || c == ',' || c == ':' || c == ';' || c == 'i' || c == 'l' ||
               c == '\'' || c == '|') {
      em += 0.32;
    } else {
      em += kCharEm;
    }
  }
  return em * font_size;
}

/// Largest font size <= `base` (but >= 9 px) at which `s` is estimated to fit in `avail` pixels.
double fit_font(std::string_view s, double base, double avail) {
  const double w = estimate_text_width(s, base);
  return w <= avail ? base : std::max(9.0, std::floor(base * avail / w));
}

// ---- axes ------------------------------------------------------------------------------------

struct Axis {
  double lo = 0.0;
  double hi = 1.0;
  std::vector<double> ticks;
  std::vector<std::string> labels;
};

/// Shortest labels (at least 4 significant digits) that tell the ticks apart and round-trip them.
std::vector<std::string> tick_labels(const std::vector<double>& ticks, double step) {
  std::vector<std::string> labels;
  for (int prec = 4; prec <= 17; ++prec) {
    labels.clear();
    bool ok = true;
    for (double v : ticks) {
      labels.push_back(format_general(v, prec));
      if (std::abs(parse_number(labels.back()) - v) > 1e-6 * step) ok = false;
    }
    for (std::size_t i = 1; ok && i < labels.size(); ++i) ok = labels[i] != labels[i - 1];
    if (ok) break;
  }
  return labels;
}

/// Axis over [lo, hi] with at most `target` intervals between ticks (more when that leaves fewer
/// than 3 ticks), ticks inside the range.
Axis make_axis(double lo, double hi, double target) {
  Axis a;
  a.lo = lo;
  a.hi = hi;
  double step = detail::nice_step_at_least((hi - lo) / target);
  a.ticks = detail::ticks_at_multiples(lo, hi, step);
  for (int i = 0; i < 4 && a.ticks.size() < 3; ++i) {
    step = detail::next_smaller_nice_step(step);
    a.ticks = detail::ticks_at_multiples(lo, hi, step);
  }
  a.labels = tick_labels(a.ticks, step);
  return a;
}

/// Widens a degenerate or empty range so that a constant signal sits in the middle of a panel.
std::pair<double, double> pad_degenerate(double lo, double hi) {
  if (!(lo <= hi)) return {-1.0, 1.0};  // no finite data at all
  const double mag = std::max(std::abs(lo), std::abs(hi));
  if (hi - lo <= 1e-9 * mag || hi - lo == 0.0) {
    const double mid = 0.5 * (lo + hi);
    const double pad = mid == 0.0 ? 1.0 : 0.1 * std::abs(mid);
    return {mid - pad, mid + pad};
  }
  return {lo, hi};
}

// ---- geometry --------------------------------------------------------------------------------

/// Maps a data value into [0, 1] over [lo, hi], clamped to +-kMaxNorm so that points far outside a
/// fixed y range stay representable. Only segments with both ends far outside can shift, and by a
/// negligible amount.
double normalise(double v, double lo, double hi) {
  const double w = (v - lo) / (hi - lo);
  return std::clamp(w, -kMaxNorm, kMaxNorm);
}

/// Liang-Barsky clipping of segment a-b to r. Returns false when nothing is visible.
bool clip_segment(Pt& a, Pt& b, const Rect& r) {
  const double dx = b.x - a.x;
  const double dy = b.y - a.y;
  double t0 = 0.0;
  double t1 = 1.0;
  const std::array<double, 4> p = {-dx, dx, -dy, dy};
  const std::array<double, 4> q = {a.x - r.x0, r.x1 - a.x, a.y - r.y0, r.y1 - a.y};
  for (std::size_t i = 0; i < 4; ++i) {
    if (p[i] == 0.0) {
      if (q[i] < 0.0) return false;
      continue;
    }
    const double t = q[i] / p[i];
    if (p[i] < 0.0) {
      if (t > t1) return false;
      t0 = std::max(t0, t);
    } else {
      if (t < t0) return false;
      t1 = std::min(t1, t);
    }
  }
  const Pt a0 = a;
  if (t1 < 1.0) b = {a0.x + t1 * dx, a0.y + t1 * dy};
  if (t0 > 0.0) a = {a0.x + t0 * dx, a0.y + t0 * dy};
  return true;
}

bool inside(const Pt& p, const Rect& r) {
  return p.x >= r.x0 && p.x <= r.x1 && p.y >= r.y0 && p.y <= r.y1;
}

/// Sutherland-Hodgman clipping of a (possibly concave) polygon to r. Concave inputs may gain
/// zero-width edges along r; r lies outside the visible frame, so they never show.
std::vector<Pt> clip_polygon(std::vector<Pt> poly, const Rect& r) {
  for (int edge = 0; edge < 4 && !poly.empty(); ++edge) {
    auto in = [&](const Pt& p) {
      switch (edge) {
        case 0:
          return p.x >= r.x0;
        case 1:
          return p.x <= r.x1;
        case 2:
          return p.y >= r.y0;
        default:
          return p.y <= r.y1;
      }
    };
    auto cut = [&](const Pt& a, const Pt& b) {
      double t = 0.0;
      switch (edge) {
        case 0:
          t = (r.x0 - a.x) / (b.x - a.x);
          break;
        case 1:
          t = (r.x1 - a.x) / (b.x - a.x);
          break;
        case 2:
          t = (r.y0 - a.y) / (b.y - a.y);
          break;
        default:
          t = (r.y1 - a.y) / (b.y - a.y);
          break;
      }
      return Pt{a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)};
    };
    std::vector<Pt> out;
    out.reserve(poly.size() + 4);
    for (std::size_t i = 0; i < poly.size(); ++i) {
      const Pt& cur = poly[i];
      const Pt& prev = poly[(i + poly.size() - 1) % poly.size()];
      const bool cin = in(cur);
      const bool pin = in(prev);
      if (cin) {
        if (!pin) out.push_back(cut(prev, cur));
        out.push_back(cur);
      } else if (pin) {
        out.push_back(cut(prev, cur));
      }
    }
    poly = std::move(out);
  }
  return poly;
}

/// Accumulates SVG path data, dropping points within kThinDist of the last one written so that
/// very long series stay compact with sub-pixel error.
class PathBuilder {
 public:
  void move_to(const Pt& p) {
    flush();
    d_ += d_.empty() ? "M" : " M";
    write(p);
    has_pen_ = true;
  }

  void line_to(const Pt& p) {
    if (!has_pen_) {
      move_to(p);
      return;
    }
    if (std::hypot(p.x - last_.x, p.y - last_.y) < kThinDist) {
      pending_ = p;
      has_pending_ = true;
      return;
    }
    has_pending_ = false;
    d_ += " L";
    write(p);
  }

  /// Zero-length subpath: drawn as a dot thanks to round line caps.
  void dot(const Pt& p) {
    move_to(p);
    d_ += " h0";
  }

  void close() {
    flush();
    d_ += " Z";
    has_pen_ = false;
  }

  void end_run() {
    flush();
    has_pen_ = false;
  }

  /// Whether the pen currently sits on `p` (continuing the same subpath).
  [[nodiscard]] bool at(const Pt& p) const {
    const Pt& cur = has_pending_ ? pending_ : last_;
    return has_pen_ && cur.x == p.x && cur.y == p.y;
  }

  [[nodiscard]] std::string take() {
    flush();
    return std::move(d_);
  }

 private:
  void flush() {
    if (!has_pending_) return;
    has_pending_ = false;
    d_ += " L";
    write(pending_);
  }

  void write(const Pt& p) {
    append_coord(d_, p.x);
    d_ += ' ';
    append_coord(d_, p.y);
    last_ = p;
  }

  std::string d_;
  Pt last_{0.0, 0.0};
  Pt pending_{0.0, 0.0};
  bool has_pen_ = false;
  bool has_pending_ = false;
};

// ---- validation ------------------------------------------------------------------------------

void validate(const PlotSpec& spec) {
  const std::string fn = "render_interval_plot_svg: ";
  if (spec.series.empty()) throw InputError(fn + "no series to plot (series is empty)");
  if (spec.state_names.empty()) {
    throw InputError(fn + "state_names is empty (need one name per state)");
  }
  const auto n = static_cast<Eigen::Index>(spec.state_names.size());
  for (const BoundSeries& s : spec.series) {
    const std::string name = "series '" + s.label + "'";
    if (s.lower.rows() != s.upper.rows() || s.lower.cols() != s.upper.cols()) {
      throw InputError(fn + name + " has lower " + std::to_string(s.lower.rows()) + "x" +
                       std::to_string(s.lower.cols()) + " but upper " +
                       std::to_string(s.upper.rows()) + "x" + std::to_string(s.upper.cols()) +
                       " (shapes must match)");
    }
    if (s.lower.cols() != n) {
      throw InputError(fn + name + " has " + std::to_string(s.lower.cols()) +
                       " columns, expected " + std::to_string(n) + " (one per state)");
    }
    if (s.t.size() != s.lower.rows()) {
      throw InputError(fn + name + " has " + std::to_string(s.t.size()) + " time points but " +
                       std::to_string(s.lower.rows()) +
                       " rows in lower/upper (t length must equal rows)");
    }
    if (s.t.size() == 0) throw InputError(fn + name + " has no time points");
  }
  if (spec.y_range) {
    const auto [a, b] = *spec.y_range;
    if (!std::isfinite(a) || !std::isfinite(b) || !(a < b)) {
      throw InputError(fn + "y_range [" + format_number(a) + ", " + format_number(b) +
                       "] must be finite with lower < upper");
    }
  }
}

// ---- drawing ---------------------------------------------------------------------------------

struct Panel {
  Rect frame;
  Axis y;
};

std::string color_of(const BoundSeries& s, std::size_t i) {
  return escape_xml(s.color.empty() ? kPalette[i % kPalette.size()] : s.color);
}

/// Finite data range of state column j over all series (time points must be finite too).
std::pair<double, double> data_range(const PlotSpec& spec, Eigen::Index j) {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -lo;
  for (const BoundSeries& s : spec.series) {
    for (Eigen::Index k = 0; k < s.t.size(); ++k) {
      if (!std::isfinite(s.t[k])) continue;
      for (double v : {s.lower(k, j), s.upper(k, j)}) {
        if (!std::isfinite(v)) continue;
        v = std::clamp(v, -kMaxData, kMaxData);
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
    }
  }
  return {lo, hi};
}

std::pair<double, double> time_range(const PlotSpec& spec) {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -lo;
  for (const BoundSeries& s : spec.series) {
    for (Eigen::Index k = 0; k < s.t.size(); ++k) {
      if (!std::isfinite(s.t[k])) continue;
      const double v = std::clamp(s.t[k], -kMaxData, kMaxData);
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  }
  return pad_degenerate(lo, hi);
}

struct Mapper {
  const Axis& x;
  const Axis& y;
  const Rect& f;
  [[nodiscard]] Pt operator()(double t, double v) const {
    return {f.x0 + normalise(t, x.lo, x.hi) * (f.x1 - f.x0),
            f.y1 - normalise(v, y.lo, y.hi) * (f.y1 - f.y0)};
  }
};

/// Path data of one bound as a polyline broken at non-finite values and cut to `clip`.
std::string line_path(const BoundSeries& s, const Eigen::MatrixXd& m, Eigen::Index j,
                      const Mapper& map, const Rect& clip) {
  PathBuilder pb;
  bool have_prev = false;
  bool run_drawn = false;  // whether the current run of finite points produced a segment
  Pt prev{0.0, 0.0};
  for (Eigen::Index k = 0; k <= s.t.size(); ++k) {
    const bool ok = k < s.t.size() && std::isfinite(s.t[k]) && std::isfinite(m(k, j));
    if (!ok) {
      // A lone finite point between gaps would otherwise vanish.
      if (have_prev && !run_drawn && inside(prev, clip)) pb.dot(prev);
      pb.end_run();
      have_prev = false;
      run_drawn = false;
      continue;
    }
    const Pt p = map(s.t[k], m(k, j));
    if (have_prev) {
      Pt a = prev;
      Pt b = p;
      if (clip_segment(a, b, clip)) {
        if (!pb.at(a)) pb.move_to(a);
        pb.line_to(b);
        run_drawn = true;
      }
    }
    prev = p;
    have_prev = true;
  }
  return pb.take();
}

/// Path data of the band between lower and upper: one closed polygon per run of finite points.
std::string band_path(const BoundSeries& s, Eigen::Index j, const Mapper& map, const Rect& clip) {
  PathBuilder pb;
  std::vector<Pt> lower;
  std::vector<Pt> upper;
  auto emit = [&] {
    if (lower.size() >= 2) {
      std::vector<Pt> poly = lower;
      poly.insert(poly.end(), upper.rbegin(), upper.rend());
      poly = clip_polygon(std::move(poly), clip);
      if (poly.size() >= 3) {
        pb.move_to(poly.front());
        for (std::size_t i = 1; i < poly.size(); ++i) pb.line_to(poly[i]);
        pb.close();
      }
    }
    lower.clear();
    upper.clear();
  };
  for (Eigen::Index k = 0; k < s.t.size(); ++k) {
    const double lo = s.lower(k, j);
    const double hi = s.upper(k, j);
    if (!std::isfinite(s.t[k]) || !std::isfinite(lo) || !std::isfinite(hi)) {
      emit();
      continue;
    }
    lower.push_back(map(s.t[k], lo));
    upper.push_back(map(s.t[k], hi));
  }
  emit();
  return pb.take();
}

void append_text(std::string& out, double x, double y, std::string_view text,
                 std::string_view attrs) {
  out += "<text x=\"" + coord(x) + "\" y=\"" + coord(y) + "\" ";
  out += attrs;
  out += ">";
  out += escape_xml(text);
  out += "</text>\n";
}

void append_line(std::string& out, double x0, double y0, double x1, double y1,
                 std::string_view attrs) {
  out += "<line x1=\"" + coord(x0) + "\" y1=\"" + coord(y0) + "\" x2=\"" + coord(x1) + "\" y2=\"" +
         coord(y1) + "\" ";
  out += attrs;
  out += "/>\n";
}

struct LegendItem {
  std::string label;
  std::string color;
  double width;  // swatch + gap + text + spacing
};

constexpr double kSwatchW = 24.0;
constexpr double kSwatchH = 10.0;
constexpr double kLegendSpacing = 22.0;

/// Splits legend items into rows that fit `avail` pixels.
std::vector<std::vector<LegendItem>> legend_rows(const PlotSpec& spec, double avail) {
  std::vector<std::vector<LegendItem>> rows(1);
  double used = 0.0;
  for (std::size_t i = 0; i < spec.series.size(); ++i) {
    const BoundSeries& s = spec.series[i];
    LegendItem item{s.label, color_of(s, i),
                    kSwatchW + 6.0 + estimate_text_width(s.label, kTickFont)};
    if (!rows.back().empty() && used + kLegendSpacing + item.width > avail) {
      rows.emplace_back();
      used = 0.0;
    }
    used += (rows.back().empty() ? 0.0 : kLegendSpacing) + item.width;
    rows.back().push_back(std::move(item));
  }
  return rows;
}

}  // namespace

std::string render_interval_plot_svg(const PlotSpec& spec) {
  validate(spec);
  const std::size_t n = spec.state_names.size();

  // Axes first: the left margin depends on the widest y tick label.
  const auto [t_lo, t_hi] = time_range(spec);
  std::vector<Axis> y_axes;
  double max_label_w = 0.0;
  for (std::size_t j = 0; j < n; ++j) {
    double lo = 0.0;
    double hi = 0.0;
    if (spec.y_range) {
      std::tie(lo, hi) = *spec.y_range;
    } else {
      const auto [dlo, dhi] = data_range(spec, static_cast<Eigen::Index>(j));
      std::tie(lo, hi) = pad_degenerate(dlo, dhi);
      const double pad = 0.05 * (hi - lo);  // breathing room so lines don't sit on the frame
      lo -= pad;
      hi += pad;
    }
    y_axes.push_back(make_axis(lo, hi, 5.0));
    for (const auto& l : y_axes.back().labels) {
      max_label_w = std::max(max_label_w, estimate_text_width(l, kTickFont));
    }
  }

  const double left = std::max(64.0, 18.0 + 10.0 + max_label_w + kTickLen + 6.0);
  Axis x_axis = make_axis(t_lo, t_hi, 8.0);
  double right_pad = 20.0;
  if (!x_axis.labels.empty() && x_axis.ticks.back() >= t_hi - 1e-9 * (t_hi - t_lo)) {
    right_pad = std::max(right_pad, 0.5 * estimate_text_width(x_axis.labels.back(), kTickFont) + 6);
  }
  const double plot_x0 = left;
  const double plot_x1 = kWidth - right_pad;

  const auto rows = legend_rows(spec, plot_x1 - plot_x0);
  const double title_h = spec.title.empty() ? 0.0 : kTitleHeight;
  const double legend_top = kTopPad + title_h;
  const double panels_top =
      legend_top + static_cast<double>(rows.size()) * kLegendRowHeight + kLegendGap;
  const double panels_h =
      static_cast<double>(n) * kPanelHeight + static_cast<double>(n - 1) * kPanelGap;
  const double height = panels_top + panels_h + kBottomPad;

  std::string out;
  out.reserve(64 * 1024);
  out += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  out += "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"" + coord(kWidth) +
         "\" height=\"" + coord(height) + "\" viewBox=\"0 0 " + coord(kWidth) + " " +
         coord(height) + "\" font-family=\"DejaVu Sans, Arial, sans-serif\">\n";
  out += "<rect x=\"0\" y=\"0\" width=\"100%\" height=\"100%\" fill=\"#ffffff\"/>\n";

  if (!spec.title.empty()) {
    append_text(out, 0.5 * (plot_x0 + plot_x1), kTopPad + 20.0, spec.title,
                "class=\"title\" text-anchor=\"middle\" font-size=\"" +
                    coord(fit_font(spec.title, kTitleFont, plot_x1 - plot_x0)) +
                    "\" font-weight=\"bold\" fill=\"#111111\"");
  }

  const std::string tick_text = "font-size=\"" + coord(kTickFont) + "\" fill=\"#333333\"";

  // Legend above the panels so it never hides data.
  out += "<g class=\"legend\">\n";
  for (std::size_t r = 0; r < rows.size(); ++r) {
    double row_w = 0.0;
    for (const auto& it : rows[r]) row_w += it.width;
    row_w += kLegendSpacing * static_cast<double>(rows[r].size() - 1);
    double x = 0.5 * (plot_x0 + plot_x1 - row_w);
    const double cy = legend_top + kLegendRowHeight * (static_cast<double>(r) + 0.5);
    for (const auto& it : rows[r]) {
      const double sy0 = cy - 0.5 * kSwatchH;
      const double sy1 = cy + 0.5 * kSwatchH;
      out += "<rect x=\"" + coord(x) + "\" y=\"" + coord(sy0) + "\" width=\"" + coord(kSwatchW) +
             "\" height=\"" + coord(kSwatchH) + "\" fill=\"" + it.color +
             "\" fill-opacity=\"0.15\" stroke=\"none\"/>\n";
      const std::string stroke = "stroke=\"" + it.color + "\" stroke-width=\"1.5\"";
      append_line(out, x, sy0, x + kSwatchW, sy0, stroke);
      append_line(out, x, sy1, x + kSwatchW, sy1, stroke);
      append_text(out, x + kSwatchW + 6.0, cy + 4.0, it.label, tick_text);
      x += it.width + kLegendSpacing;
    }
  }
  out += "</g>\n";

  out += "<defs>\n";
  std::vector<Panel> panels;
  for (std::size_t j = 0; j < n; ++j) {
    const double y0 = panels_top + static_cast<double>(j) * (kPanelHeight + kPanelGap);
    panels.push_back({Rect{plot_x0, y0, plot_x1, y0 + kPanelHeight}, y_axes[j]});
    const Rect& f = panels.back().frame;
    out += "<clipPath id=\"lpvbox-clip-" + std::to_string(j) + "\"><rect x=\"" + coord(f.x0) +
           "\" y=\"" + coord(f.y0) + "\" width=\"" + coord(f.x1 - f.x0) + "\" height=\"" +
           coord(f.y1 - f.y0) + "\"/></clipPath>\n";
  }
  out += "</defs>\n";

  const std::string tick_attrs = "stroke=\"#333333\" stroke-width=\"1\"";
  const std::string grid_attrs = "stroke=\"#e5e5e5\" stroke-width=\"1\"";
  for (std::size_t j = 0; j < n; ++j) {
    const Panel& p = panels[j];
    const Rect& f = p.frame;
    const Mapper map{x_axis, p.y, f};
    const Rect clip{f.x0 - kClipMargin, f.y0 - kClipMargin, f.x1 + kClipMargin, f.y1 + kClipMargin};
    const bool bottom = j + 1 == n;
    out += "<g class=\"panel\" data-state=\"" + escape_xml(spec.state_names[j]) + "\">\n";

    // Grid behind the data.
    for (double t : x_axis.ticks) {
      const double x = map(t, 0.0).x;
      append_line(out, x, f.y0, x, f.y1, grid_attrs);
    }
    for (double v : p.y.ticks) {
      const double y = map(x_axis.lo, v).y;
      append_line(out, f.x0, y, f.x1, y, grid_attrs);
    }

    // Data: all bands first so no band washes over another series' lines.
    out += "<g clip-path=\"url(#lpvbox-clip-" + std::to_string(j) + ")\">\n";
    const auto jj = static_cast<Eigen::Index>(j);
    for (std::size_t i = 0; i < spec.series.size(); ++i) {
      const BoundSeries& s = spec.series[i];
      const std::string d = band_path(s, jj, map, clip);
      if (d.empty()) continue;
      out += "<path class=\"band\" d=\"" + d + "\" fill=\"" + color_of(s, i) +
             "\" fill-opacity=\"0.15\" stroke=\"none\"/>\n";
    }
    for (std::size_t i = 0; i < spec.series.size(); ++i) {
      const BoundSeries& s = spec.series[i];
      const std::string col = color_of(s, i);
      for (const auto* m : {&s.lower, &s.upper}) {
        const std::string d = line_path(s, *m, jj, map, clip);
        if (d.empty()) continue;
        out += std::string("<path class=\"") + (m == &s.lower ? "lower" : "upper") + "\" d=\"" + d +
               "\" fill=\"none\" stroke=\"" + col +
               "\" stroke-width=\"1.5\" stroke-linejoin=\"round\" stroke-linecap=\"round\"/>\n";
      }
    }
    out += "</g>\n";

    // Frame, ticks and labels on top of the data.
    out += "<rect class=\"frame\" x=\"" + coord(f.x0) + "\" y=\"" + coord(f.y0) + "\" width=\"" +
           coord(f.x1 - f.x0) + "\" height=\"" + coord(f.y1 - f.y0) +
           "\" fill=\"none\" stroke=\"#333333\" stroke-width=\"1\"/>\n";
    for (std::size_t k = 0; k < p.y.ticks.size(); ++k) {
      const double y = map(x_axis.lo, p.y.ticks[k]).y;
      append_line(out, f.x0 - kTickLen, y, f.x0, y, tick_attrs);
      append_text(out, f.x0 - kTickLen - 3.0, y + 4.0, p.y.labels[k],
                  tick_text + " text-anchor=\"end\"");
    }
    for (std::size_t k = 0; k < x_axis.ticks.size(); ++k) {
      const double x = map(x_axis.ticks[k], 0.0).x;
      append_line(out, x, f.y1, x, f.y1 + kTickLen, tick_attrs);
      if (bottom) {
        append_text(out, x, f.y1 + kTickLen + 14.0, x_axis.labels[k],
                    tick_text + " text-anchor=\"middle\"");
      }
    }
    const double ylabel_x = f.x0 - kTickLen - 3.0 - max_label_w - 10.0;
    const double ylabel_y = 0.5 * (f.y0 + f.y1);
    append_text(out, ylabel_x, ylabel_y, spec.state_names[j],
                "class=\"ylabel\" text-anchor=\"middle\" font-size=\"" +
                    coord(fit_font(spec.state_names[j], kLabelFont, kPanelHeight - 8.0)) +
                    "\" fill=\"#111111\" transform=\"rotate(-90 " + coord(ylabel_x) + " " +
                    coord(ylabel_y) + ")\"");
    if (spec.y_range) {
      const std::string note = "clipped to [" + format_number(spec.y_range->first) + ", " +
                               format_number(spec.y_range->second) + "]";
      const double w = estimate_text_width(note, 11.0) + 8.0;
      // A translucent backing keeps the note legible over data.
      out += "<rect x=\"" + coord(f.x1 - 4.0 - w) + "\" y=\"" + coord(f.y0 + 4.0) + "\" width=\"" +
             coord(w) + "\" height=\"16\" fill=\"#ffffff\" fill-opacity=\"0.8\"/>\n";
      append_text(out, f.x1 - 8.0, f.y0 + 16.0, note,
                  "class=\"clip-note\" text-anchor=\"end\" font-size=\"11\" font-style=\"italic\" "
                  "fill=\"#555555\"");
    }
    if (bottom && !spec.time_label.empty()) {
      append_text(out, 0.5 * (f.x0 + f.x1), f.y1 + kTickLen + 36.0, spec.time_label,
                  "class=\"xlabel\" text-anchor=\"middle\" font-size=\"" + coord(kLabelFont) +
                      "\" fill=\"#111111\"");
    }
    out += "</g>\n";
  }
  out += "</svg>\n";
  return out;
}

}  // namespace lpvbox::io
