#include "svg_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace pavise_host {
namespace {

constexpr double kW = 760, kH = 440, kLeft = 70, kRight = 20, kBottom = 60;

std::string num(double v, int prec = 1) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", prec, v);
  return b;
}

std::string tick_label(double v) {
  char b[64];
  if (v != 0.0 && (std::fabs(v) >= 1e5 || std::fabs(v) < 1e-2)) {
    std::snprintf(b, sizeof b, "%.0e", v);
  } else {
    std::snprintf(b, sizeof b, "%g", v);
  }
  return b;
}

std::string escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '<')
      o += "&lt;";
    else if (c == '>')
      o += "&gt;";
    else if (c == '&')
      o += "&amp;";
    else
      o += c;
  }
  return o;
}

// The plot's geometry: the x range (lo, hi; a, b after the log transform), the y top, the plot box.
struct Frame {
  bool log_x = false;
  double lo = 0.0, hi = 0.0, a = 0.0, b = 0.0, ytop = 1.0;
  double top = 0.0, pw = 0.0, ph = 0.0;
  double tx(double v) const { return log_x ? std::log10(v) : v; }
  double px(double t) const { return kLeft + (t - a) / (b - a) * pw; }
  double py(double c) const { return top + ph - c / ytop * ph; }
};

bool usable(const HistogramSpec& spec, double v) { return std::isfinite(v) && (!spec.log_x || v > 0.0); }

// The x axis range: the spec's, else the data's, widened to whole decades (log) or by 5 % (linear).
void x_range(const HistogramSpec& spec, const std::vector<PlotSeries>& series, Frame* f) {
  double lo = spec.x_min, hi = spec.x_max;
  if (!(lo < hi)) {
    lo = INFINITY;
    hi = -INFINITY;
    for (const PlotSeries& s : series)
      for (double v : s.values)
        if (usable(spec, v)) {
          lo = std::min(lo, v);
          hi = std::max(hi, v);
        }
    if (!(lo <= hi)) lo = hi = 1.0;
    if (spec.log_x) {
      lo = std::pow(10.0, std::floor(std::log10(lo)));
      hi = std::pow(10.0, std::ceil(std::log10(hi)));
      if (!(hi > lo)) hi = lo * 10.0;
    } else {
      const double pad = (hi - lo) * 0.05 + (hi == lo ? 1.0 : 0.0);
      lo -= pad;
      hi += pad;
    }
  }
  f->log_x = spec.log_x;
  f->lo = lo;
  f->hi = hi;
  f->a = f->tx(lo);
  f->b = f->tx(hi);
}

// Per series and bin: the count, or the cumulative share of the series' own usable samples. Sets the y top.
std::vector<std::vector<double>> bin_heights(const HistogramSpec& spec, const std::vector<PlotSeries>& series, int nb,
                                             Frame* f) {
  std::vector<std::vector<int>> counts(series.size(), std::vector<int>(static_cast<std::size_t>(nb), 0));
  int ymax = 1;
  for (std::size_t k = 0; k < series.size(); ++k) {
    for (double v : series[k].values) {
      if (!usable(spec, v)) continue;
      int i = static_cast<int>(std::floor((f->tx(v) - f->a) / (f->b - f->a) * nb));
      i = std::min(std::max(i, 0), nb - 1);  // values on the axis ends go to the end bins
      ymax = std::max(ymax, ++counts[k][static_cast<std::size_t>(i)]);
    }
  }
  std::vector<std::vector<double>> height(series.size(), std::vector<double>(static_cast<std::size_t>(nb), 0.0));
  double ytop = ymax;
  for (std::size_t k = 0; k < series.size(); ++k) {
    double total = 0.0, run = 0.0;
    for (int c : counts[k]) total += c;
    for (std::size_t i = 0; i < static_cast<std::size_t>(nb); ++i) {
      run += counts[k][i];
      height[k][i] = spec.cumulative ? (total > 0 ? run / total : 0.0) : counts[k][i];
    }
  }
  if (spec.cumulative) {
    ytop = 1.0;
  } else {
    // A round top (1, 2, 4, 5 or 8 x 10^k, at least 4) so that the four tick steps are round numbers too.
    const double mag = std::pow(10.0, std::floor(std::log10(std::max(4.0, ytop))));
    for (double fac : {1.0, 2.0, 4.0, 5.0, 8.0, 10.0}) {
      if (fac * mag >= ytop) {
        ytop = fac * mag;
        break;
      }
    }
  }
  f->ytop = ytop;
  return height;
}

void axes(const HistogramSpec& spec, const Frame& f, std::ostringstream& o) {
  const double kTop = f.top, pw = f.pw, ph = f.ph;
  o << "<line x1=\"" << kLeft << "\" y1=\"" << kTop + ph << "\" x2=\"" << kLeft + pw << "\" y2=\"" << kTop + ph
    << "\" stroke=\"black\"/>\n<line x1=\"" << kLeft << "\" y1=\"" << kTop << "\" x2=\"" << kLeft << "\" y2=\""
    << kTop + ph << "\" stroke=\"black\"/>\n";
  std::vector<double> ticks;
  if (spec.log_x) {
    for (double e = std::ceil(f.a - 1e-9); e <= f.b + 1e-9; e += 1.0) ticks.push_back(std::pow(10.0, e));
  } else {
    const double span = f.hi - f.lo, raw = span / 6.0, mag = std::pow(10.0, std::floor(std::log10(raw)));
    const double step = raw / mag < 2 ? 2 * mag : raw / mag < 5 ? 5 * mag : 10 * mag;
    for (double t = std::ceil(f.lo / step) * step; t <= f.hi + 1e-9 * span; t += step) ticks.push_back(t);
  }
  for (double t : ticks) {
    const double x = f.px(f.tx(t));
    o << "<line x1=\"" << num(x) << "\" y1=\"" << kTop + ph << "\" x2=\"" << num(x) << "\" y2=\"" << kTop + ph + 5
      << "\" stroke=\"black\"/><text x=\"" << num(x) << "\" y=\"" << kTop + ph + 18 << "\" text-anchor=\"middle\">"
      << tick_label(t) << "</text>\n";
  }
  for (int k = 0; k <= 4; ++k) {
    const double c = f.ytop * k / 4.0, y = f.py(c);
    o << "<line x1=\"" << kLeft - 5 << "\" y1=\"" << num(y) << "\" x2=\"" << kLeft << "\" y2=\"" << num(y)
      << "\" stroke=\"black\"/><text x=\"" << kLeft - 8 << "\" y=\"" << num(y + 4) << "\" text-anchor=\"end\">"
      << num(c, spec.cumulative ? 2 : (c == std::floor(c) ? 0 : 1)) << "</text>\n";
  }
  o << "<text x=\"" << kLeft + pw / 2 << "\" y=\"" << kH - 18 << "\" text-anchor=\"middle\">" << escape(spec.x_label)
    << "</text>\n<text transform=\"translate(18," << kTop + ph / 2 << ") rotate(-90)\" text-anchor=\"middle\">"
    << escape(spec.y_label) << "</text>\n";
}

// Series as filled step outlines (cumulative: lines), each with its legend line.
void series_paths(const HistogramSpec& spec, const std::vector<PlotSeries>& series,
                  const std::vector<std::vector<double>>& height, int nb, const Frame& f, std::ostringstream& o) {
  const double a = f.a, b = f.b;
  for (std::size_t k = 0; k < series.size(); ++k) {
    std::ostringstream d;
    d << "M" << num(f.px(a)) << ',' << num(f.py(0));
    for (int i = 0; i < nb; ++i) {
      const double x0 = f.px(a + (b - a) * i / nb), x1 = f.px(a + (b - a) * (i + 1) / nb);
      const double y = f.py(height[k][static_cast<std::size_t>(i)]);
      d << " L" << num(x0) << ',' << num(y) << " L" << num(x1) << ',' << num(y);
    }
    if (!spec.cumulative) d << " L" << num(f.px(b)) << ',' << num(f.py(0)) << " Z";
    o << "<path d=\"" << d.str() << "\" fill=\"" << (spec.cumulative ? std::string("none") : series[k].colour)
      << "\" fill-opacity=\"0.25\" stroke=\"" << series[k].colour << "\" stroke-width=\"" << (spec.cumulative ? 2 : 1.5)
      << "\"/>\n";
    const double ly = 44 + 16.0 * static_cast<double>(k);
    o << "<rect x=\"" << kLeft << "\" y=\"" << ly - 10 << "\" width=\"12\" height=\"12\" fill=\"" << series[k].colour
      << "\"/><text x=\"" << kLeft + 18 << "\" y=\"" << ly << "\">" << escape(series[k].name) << "</text>\n";
  }
}

void markers(const HistogramSpec& spec, const Frame& f, std::ostringstream& o) {
  for (std::size_t k = 0; k < spec.markers.size(); ++k) {
    const auto& m = spec.markers[k];
    if (!usable(spec, m.first)) continue;
    const double x = f.px(f.tx(m.first));
    // Labels stacked down the plot, right of their line (left of it past the middle), so they do not overlap.
    const bool left = x > kLeft + 0.6 * f.pw;
    o << "<line x1=\"" << num(x) << "\" y1=\"" << f.top << "\" x2=\"" << num(x) << "\" y2=\"" << f.top + f.ph
      << "\" stroke=\"#444\" stroke-dasharray=\"4 3\"/><text x=\"" << num(left ? x - 3 : x + 3) << "\" y=\""
      << num(f.top + 12 + 14.0 * static_cast<double>(k)) << "\" font-size=\"11\" fill=\"#444\" text-anchor=\""
      << (left ? "end" : "start") << "\">" << escape(m.second) << "</text>\n";
  }
}

}  // namespace

std::string histogram_svg(const HistogramSpec& spec, const std::vector<PlotSeries>& series) {
  Frame f;
  x_range(spec, series, &f);
  const int nb = std::max(1, spec.bins);
  const std::vector<std::vector<double>> height = bin_heights(spec, series, nb, &f);
  // The legend sits between the title and the plot, one line per series, so it never covers data.
  f.top = 44 + 16.0 * static_cast<double>(series.size());
  f.pw = kW - kLeft - kRight;
  f.ph = kH - f.top - kBottom;
  std::ostringstream o;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << kW << "\" height=\"" << kH << "\" viewBox=\"0 0 " << kW
    << ' ' << kH << "\" font-family=\"sans-serif\" font-size=\"12\">\n";
  o << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  o << "<text x=\"" << kW / 2 << "\" y=\"22\" text-anchor=\"middle\" font-size=\"15\">" << escape(spec.title)
    << "</text>\n";
  axes(spec, f, o);
  series_paths(spec, series, height, nb, f, o);
  markers(spec, f, o);
  o << "</svg>\n";
  return o.str();
}

namespace {

std::vector<double> linear_ticks(double lo, double hi) {
  std::vector<double> ticks;
  const double span = hi - lo, raw = span / 6.0, mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double step = raw / mag < 2 ? 2 * mag : raw / mag < 5 ? 5 * mag : 10 * mag;
  for (double t = std::ceil(lo / step) * step; t <= hi + 1e-9 * span; t += step) ticks.push_back(t);
  return ticks;
}

}  // namespace

std::string line_svg(const LineSpec& spec, const std::vector<LineSeries>& series) {
  auto usable_y = [&](double v) { return std::isfinite(v) && (!spec.log_y || v > 0.0); };
  double xlo = spec.x_min, xhi = spec.x_max, ylo = spec.y_min, yhi = spec.y_max;
  const bool x_auto = !(xlo < xhi), y_auto = !(ylo < yhi);
  if (x_auto) xlo = INFINITY, xhi = -INFINITY;
  if (y_auto) ylo = INFINITY, yhi = -INFINITY;
  for (const LineSeries& s : series) {
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !usable_y(s.y[i])) continue;
      if (x_auto) xlo = std::min(xlo, s.x[i]), xhi = std::max(xhi, s.x[i]);
      if (y_auto) ylo = std::min(ylo, s.y[i]), yhi = std::max(yhi, s.y[i]);
    }
  }
  if (!(xlo <= xhi)) xlo = 0.0, xhi = 1.0;
  if (!(ylo <= yhi)) ylo = spec.log_y ? 1.0 : 0.0, yhi = spec.log_y ? 10.0 : 1.0;
  if (x_auto) {
    const double pad = (xhi - xlo) * 0.05 + (xhi == xlo ? 1.0 : 0.0);
    xlo -= pad, xhi += pad;
  }
  if (spec.log_y) {
    ylo = std::pow(10.0, std::floor(std::log10(ylo)));
    yhi = std::pow(10.0, std::ceil(std::log10(yhi)));
    if (!(yhi > ylo)) yhi = ylo * 10.0;
  } else if (y_auto) {
    const double pad = (yhi - ylo) * 0.05 + (yhi == ylo ? 1.0 : 0.0);
    ylo -= pad, yhi += pad;
  }
  const double top = 44 + 16.0 * static_cast<double>(series.size()), pw = kW - kLeft - kRight, ph = kH - top - kBottom;
  auto ty = [&](double v) { return spec.log_y ? std::log10(v) : v; };
  const double ya = ty(ylo), yb = ty(yhi);
  auto px = [&](double x) { return kLeft + (x - xlo) / (xhi - xlo) * pw; };
  auto py = [&](double y) { return top + ph - (ty(y) - ya) / (yb - ya) * ph; };
  std::ostringstream o;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << kW << "\" height=\"" << kH << "\" viewBox=\"0 0 " << kW
    << ' ' << kH << "\" font-family=\"sans-serif\" font-size=\"12\">\n";
  o << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  o << "<text x=\"" << kW / 2 << "\" y=\"22\" text-anchor=\"middle\" font-size=\"15\">" << escape(spec.title)
    << "</text>\n";
  o << "<line x1=\"" << kLeft << "\" y1=\"" << top + ph << "\" x2=\"" << kLeft + pw << "\" y2=\"" << top + ph
    << "\" stroke=\"black\"/>\n<line x1=\"" << kLeft << "\" y1=\"" << top << "\" x2=\"" << kLeft << "\" y2=\""
    << top + ph << "\" stroke=\"black\"/>\n";
  for (double t : linear_ticks(xlo, xhi)) {
    const double x = px(t);
    o << "<line x1=\"" << num(x) << "\" y1=\"" << top + ph << "\" x2=\"" << num(x) << "\" y2=\"" << top + ph + 5
      << "\" stroke=\"black\"/><text x=\"" << num(x) << "\" y=\"" << top + ph + 18 << "\" text-anchor=\"middle\">"
      << tick_label(t) << "</text>\n";
  }
  std::vector<double> yticks;
  if (spec.log_y) {
    for (double e = std::ceil(ya - 1e-9); e <= yb + 1e-9; e += 1.0) yticks.push_back(std::pow(10.0, e));
  } else {
    yticks = linear_ticks(ylo, yhi);
  }
  for (double t : yticks) {
    const double y = py(t);
    o << "<line x1=\"" << kLeft - 5 << "\" y1=\"" << num(y) << "\" x2=\"" << kLeft + pw << "\" y2=\"" << num(y)
      << "\" stroke=\"#ddd\"/><text x=\"" << kLeft - 8 << "\" y=\"" << num(y + 4) << "\" text-anchor=\"end\">"
      << tick_label(t) << "</text>\n";
  }
  o << "<text x=\"" << kLeft + pw / 2 << "\" y=\"" << kH - 18 << "\" text-anchor=\"middle\">" << escape(spec.x_label)
    << "</text>\n<text transform=\"translate(18," << top + ph / 2 << ") rotate(-90)\" text-anchor=\"middle\">"
    << escape(spec.y_label) << "</text>\n";
  for (std::size_t k = 0; k < series.size(); ++k) {
    const LineSeries& s = series[k];
    std::ostringstream d, dots;
    bool pen = false;
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !usable_y(s.y[i])) {
        pen = false;
        continue;
      }
      const double x = px(s.x[i]), y = py(std::min(std::max(s.y[i], ylo), yhi));
      d << (pen ? " L" : " M") << num(x) << ',' << num(y);
      pen = true;
      dots << "<circle cx=\"" << num(x) << "\" cy=\"" << num(y) << "\" r=\"2.5\" fill=\"" << s.colour << "\"/>";
    }
    o << "<path d=\"" << d.str() << "\" fill=\"none\" stroke=\"" << s.colour << "\" stroke-width=\"2\""
      << (s.dashed ? " stroke-dasharray=\"6 4\"" : "") << "/>\n"
      << dots.str() << "\n";
    const double ly = 44 + 16.0 * static_cast<double>(k);
    o << "<line x1=\"" << kLeft << "\" y1=\"" << ly - 4 << "\" x2=\"" << kLeft + 14 << "\" y2=\"" << ly - 4
      << "\" stroke=\"" << s.colour << "\" stroke-width=\"2\"" << (s.dashed ? " stroke-dasharray=\"4 2\"" : "")
      << "/><text x=\"" << kLeft + 20 << "\" y=\"" << ly << "\">" << escape(s.name) << "</text>\n";
  }
  o << "</svg>\n";
  return o.str();
}

}  // namespace pavise_host
