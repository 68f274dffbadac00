#pragma once
// Small self-contained SVG charts for the evaluation report (docs/results.md): overlaid histograms with a linear or
// logarithmic x axis. Deterministic text output (fixed number formatting), no fonts or scripts needed. Host only.
#include <string>
#include <vector>

namespace pavise_host {

struct PlotSeries {
  std::string name;            //!< legend text
  std::string colour;          //!< CSS colour, e.g. "#1f77b4"
  std::vector<double> values;  //!< samples (non-finite or, on a log axis, non-positive ones are dropped and counted)
};

struct HistogramSpec {
  std::string title, x_label, y_label = "throws";
  bool log_x = false;
  int bins = 40;
  //! Draw each series' cumulative share (0..1) as a step line instead of its counts.
  bool cumulative = false;
  double x_min = 0.0, x_max = 0.0;  //!< axis range; x_min >= x_max: from the data
  //! Vertical marker lines (e.g. medians), each with a label.
  std::vector<std::pair<double, std::string>> markers;
};

//! A line chart's series: points (x[i], y[i]) joined in order (non-finite points, or non-positive y on a log axis,
//! break the line).
struct LineSeries {
  std::string name, colour;
  std::vector<double> x, y;
  bool dashed = false;
};

struct LineSpec {
  std::string title, x_label, y_label;
  bool log_y = false;
  double y_min = 0.0, y_max = 0.0;  //!< y_min >= y_max: from the data
  double x_min = 0.0, x_max = 0.0;  //!< x_min >= x_max: from the data
};

//! One SVG document: the series as polylines with point marks, axes, ticks and a legend.
std::string line_svg(const LineSpec& spec, const std::vector<LineSeries>& series);

//! One SVG document: the series as step outlines over shared bins, with axes, ticks, legend and markers.
std::string histogram_svg(const HistogramSpec& spec, const std::vector<PlotSeries>& series);

}  // namespace pavise_host
