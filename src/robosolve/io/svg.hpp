#pragma once
// A minimal SVG writer for plots and robot drawings: a canvas in pixels with a world window (x right,
// y up) mapped onto a plot area, and the primitives polyline, line, circle, arrow, text, axes with ticks.
// Primitives take world coordinates unless their name ends in Px. Output is plain SVG 1.1 text.
#include <string>
#include <vector>

#include <Eigen/Core>

namespace robosolve::io::svg {

struct Style {
  std::string stroke = "black";
  double width = 1.0;         // stroke width in pixels
  std::string fill = "none";
  std::string dash;           // stroke-dasharray, e.g. "6 4" ("" = solid)
  double opacity = 1.0;
};

struct TextStyle {
  double size = 12.0;              // font size in pixels
  std::string anchor = "start";    // start | middle | end
  std::string color = "black";
  std::string baseline = "auto";   // auto (y is the baseline) | middle | hanging (y is the middle / top)
  double rotate = 0.0;             // degrees, counter-clockwise on screen
  std::string cls = "";            // the element's class attribute ("" = none): title, axis-label, ...
};

/// The colour of series i of a plot (joint i): eight distinct colours, repeated.
const std::string& seriesColour(std::size_t i);

struct Margins {
  double left = 60, right = 20, top = 30, bottom = 45;
};

struct AxesOptions {
  std::string xLabel, yLabel, title;
  int xTicks = 6, yTicks = 6;  // target number of ticks
  bool grid = true;
};

/// "Nice" tick positions (1, 2, 5 times a power of ten) covering [lo, hi], about `target` of them.
std::vector<double> niceTicks(double lo, double hi, int target);
/// A tick label: the shortest of fixed notations that shows the step's precision.
std::string tickLabel(double value, double step);
/// The top of a y range [lo, hi] raised so that a legend of `entries` rows (font fontPx) fits above the
/// data in a plot area `plotHeightPx` tall: the data keep the area's height less the legend's.
double withLegendRoom(double lo, double hi, double plotHeightPx, int entries, double fontPx = 11.0);
/// Escapes &, <, >, ", ' for text content and attributes, and drops the control characters XML 1.0
/// does not allow (a case name is free text).
std::string escape(const std::string& s);
/// The width in pixels of `s` in a sans-serif font of `sizePx` (an estimate: 0.56 em per character).
double textWidth(const std::string& s, double sizePx);

class Canvas {
 public:
  Canvas(double widthPx, double heightPx);

  /// The world window [xmin, xmax] x [ymin, ymax] drawn inside the margins; with `equalAspect` one world
  /// unit has the same length on both axes (the window grows to fit, centred). Degenerate ranges are widened.
  void setView(double xmin, double xmax, double ymin, double ymax, const Margins& m = {}, bool equalAspect = false);
  Eigen::Vector2d toPixel(double x, double y) const;
  Eigen::Vector2d toPixel(const Eigen::Vector2d& p) const { return toPixel(p.x(), p.y()); }
  double xmin() const { return x0_; }
  double xmax() const { return x1_; }
  double ymin() const { return y0_; }
  double ymax() const { return y1_; }

  void line(double x1, double y1, double x2, double y2, const Style& s = {});
  void polyline(const std::vector<Eigen::Vector2d>& points, const Style& s = {});
  void polygon(const std::vector<Eigen::Vector2d>& points, const Style& s = {});
  /// A circle of radius rPx pixels centred at a world point.
  void circle(double x, double y, double rPx, const Style& s = {});
  void rect(double x1, double y1, double x2, double y2, const Style& s = {});
  /// A line with a filled arrow head of headPx pixels at (x2, y2).
  void arrow(double x1, double y1, double x2, double y2, const Style& s = {}, double headPx = 9.0);
  void text(double x, double y, const std::string& str, const TextStyle& t = {});

  void linePx(double x1, double y1, double x2, double y2, const Style& s = {});
  void textPx(double x, double y, const std::string& str, const TextStyle& t = {});

  /// A frame around the plot area, ticks and tick labels on the left and bottom, optional grid, axis
  /// labels (class "axis-label") and a title (class "title"). The y label stays clear of the tick labels.
  void axes(const AxesOptions& a = {});
  /// A legend box (<g class="legend">, entries <text class="legend-entry">) in the corner of the plot area
  /// that covers the fewest points of the curves and lines drawn so far (top-right first).
  void legend(const std::vector<std::pair<Style, std::string>>& entries, double fontPx = 12.0);
  /// The document's <title> (what viewers show as its name).
  void setDocumentTitle(const std::string& title) { docTitle_ = title; }

  /// Raw SVG markup appended as it is (for what the primitives do not cover).
  void raw(const std::string& markup) { body_ += markup; }

  std::string str() const;
  /// Writes the SVG document; throws std::runtime_error when the file cannot be written.
  void save(const std::string& path) const;

 private:
  double w_, h_;
  Margins m_;
  double x0_ = 0, x1_ = 1, y0_ = 0, y1_ = 1;
  std::string body_, docTitle_;
  std::vector<Eigen::Vector2d> drawn_;  // pixel points of polylines and world lines (for the legend)
  void record(const Eigen::Vector2d& a, const Eigen::Vector2d& b);  // samples of a drawn segment
};

}  // namespace robosolve::io::svg
