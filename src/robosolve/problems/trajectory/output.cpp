#include "robosolve/problems/trajectory/output.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "robosolve/io/svg.hpp"

namespace robosolve::trajectory {

namespace {

namespace svg = io::svg;
const std::vector<std::string> kColours = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b"};

struct Curve {
  std::vector<double> t;
  std::vector<Eigen::VectorXd> q, qdot, tau;
};

Curve sample(const MotionEvaluator& ev, double s) {
  Curve c;
  for (int seg = 0; seg < static_cast<int>(ev.segments().size()); ++seg)
    for (double t : gridInstants(ev.segments()[seg].a, ev.segments()[seg].b, 200)) {
      State st = ev.at(seg, t);
      c.t.push_back(t / s);
      c.q.push_back(st.q);
      c.qdot.push_back(st.qdot * s);
      c.tau.push_back(st.tauScaled(s));
    }
  return c;
}

/// A quantity's unit per joint: `revolute` for an R joint, `prismatic` for a P one.
struct Units {
  std::string revolute, prismatic;
  const std::string& of(const std::vector<bool>& p, int i) const { return p[static_cast<std::size_t>(i)] ? prismatic : revolute; }
  /// The axis unit: the one the joints share, else both ("rad, m").
  std::string axis(const std::vector<bool>& p) const {
    const bool anyP = std::find(p.begin(), p.end(), true) != p.end(), anyR = std::find(p.begin(), p.end(), false) != p.end();
    return anyP && anyR ? revolute + ", " + prismatic : anyP ? prismatic : revolute;
  }
};

// One panel: every joint's curve, and horizontal dashed lines at the bounds.
std::string panel(const std::vector<double>& t, const std::vector<Eigen::VectorXd>& y,
                  const std::vector<std::pair<int, double>>& levels, const std::string& title, const std::string& name,
                  const Units& units, const std::vector<bool>& prismatic) {
  svg::Canvas cv(480, 250);
  double lo = 0, hi = 0;
  for (const auto& v : y) {
    lo = std::min(lo, v.minCoeff());
    hi = std::max(hi, v.maxCoeff());
  }
  for (const auto& [i, l] : levels) {
    lo = std::min(lo, l);
    hi = std::max(hi, l);
  }
  const double pad = 0.05 * std::max(hi - lo, 1e-9);
  const int n = y.empty() ? 0 : static_cast<int>(y[0].size());
  std::vector<int> boundJoints;
  for (const auto& lv : levels)
    if (std::find(boundJoints.begin(), boundJoints.end(), lv.first) == boundJoints.end()) boundJoints.push_back(lv.first);
  const svg::Margins margins;
  const double plotH = 250 - margins.top - margins.bottom;
  cv.setView(t.front(), t.back(), lo - pad, svg::withLegendRoom(lo - pad, hi + pad, plotH, n + static_cast<int>(boundJoints.size())),
             margins);
  svg::AxesOptions ax;
  ax.title = title;
  ax.xLabel = "t [s]";
  ax.yLabel = name + " [" + units.axis(prismatic) + "]";
  cv.axes(ax);
  std::vector<std::pair<svg::Style, std::string>> legend;
  for (int i = 0; i < n; ++i) {
    svg::Style st{kColours[i % kColours.size()], 1.8, "none", "", 1.0};
    std::vector<Eigen::Vector2d> pts;
    for (size_t k = 0; k < t.size(); ++k) pts.emplace_back(t[k], y[k][i]);
    cv.polyline(pts, st);
    legend.push_back({st, fmt::format("{}{} [{}]", name, i + 1, units.of(prismatic, i))});
  }
  std::vector<bool> bounded(static_cast<std::size_t>(n), false);
  for (const auto& [i, l] : levels) {
    const svg::Style st{kColours[i % kColours.size()], 1.0, "none", "6 4", 0.9};
    cv.line(t.front(), l, t.back(), l, st);
    if (!bounded[static_cast<std::size_t>(i)]) legend.push_back({st, fmt::format("bounds of {}{}", name, i + 1)});
    bounded[static_cast<std::size_t>(i)] = true;
  }
  cv.legend(legend, 11);
  std::string s = cv.str();
  return s.substr(s.find('\n') + 1);  // without the XML declaration: nested in the figure
}

std::string place(const std::string& svgDoc, double x, double y) {
  std::string s = svgDoc;
  s.insert(s.find("<svg ") + 5, fmt::format("x=\"{}\" y=\"{}\" ", x, y));
  return s;
}

}  // namespace

std::string plotSvg(const MotionEvaluator& ev, const std::optional<Bounds>& bounds, std::optional<double> k,
                    const std::string& title, const std::vector<bool>& prismatic, const std::string& motion) {
  const int n = ev.dof();
  std::vector<std::pair<int, double>> tauLevels, qdLevels;
  if (bounds)
    for (int i = 0; i < n; ++i) {
      if (bounds->tauMax[i]) tauLevels.push_back({i, *bounds->tauMax[i]});
      if (bounds->tauMin[i]) tauLevels.push_back({i, *bounds->tauMin[i]});
      if (bounds->qdotMax[i]) {
        qdLevels.push_back({i, *bounds->qdotMax[i]});
        qdLevels.push_back({i, -*bounds->qdotMax[i]});
      }
    }
  const int cols = k ? 2 : 1;
  svg::Canvas fig(480.0 * cols, 30 + 3 * 250.0);
  const std::string heading = title.empty() ? "trajectory" : title;
  fig.setDocumentTitle(heading);
  const double fit = 14.0 * (480.0 * cols - 20) / std::max(1.0, svg::textWidth(heading, 14.0));
  fig.textPx(10, 20, heading, svg::TextStyle{std::min(14.0, fit), "start", "black", "auto", 0, "title"});
  std::vector<bool> p = prismatic;
  p.resize(static_cast<std::size_t>(n), false);
  const Units qU{"rad", "m"}, qdotU{"rad/s", "m/s"}, tauU{"N m", "N"};
  for (int col = 0; col < cols; ++col) {
    const double s = col == 0 ? 1.0 : 1.0 / *k;
    const Curve c = sample(ev, s);
    const std::string what = col == 0 ? motion : fmt::format("scaled motion (k = {:.6g})", *k);
    fig.raw(place(panel(c.t, c.q, {}, "q(t), " + what, "q", qU, p), 480.0 * col, 30));
    fig.raw(place(panel(c.t, c.qdot, qdLevels, "qdot(t), " + what, "qdot", qdotU, p), 480.0 * col, 280));
    fig.raw(place(panel(c.t, c.tau, tauLevels, "tau(t), " + what, "tau", tauU, p), 480.0 * col, 530));
  }
  return fig.str();
}

std::string samplesCsv(const MotionEvaluator& ev, std::optional<double> k) {
  const int n = ev.dof();
  std::string out = "t";
  auto cols = [&](const std::string& pre) {
    for (int i = 0; i < n; ++i) out += fmt::format(",{}{}", pre, i + 1);
  };
  cols("q");
  cols("qdot");
  cols("qddot");
  cols("tau");
  if (k) {
    out += ",t_scaled";
    cols("qdot_scaled");
    cols("qddot_scaled");
    cols("tau_scaled");
  }
  out += "\n";
  auto put = [&](const Eigen::VectorXd& v) {
    for (int i = 0; i < v.size(); ++i) out += fmt::format(",{:.10g}", v[i]);
  };
  for (int seg = 0; seg < static_cast<int>(ev.segments().size()); ++seg)
    for (double t : gridInstants(ev.segments()[seg].a, ev.segments()[seg].b, 200)) {
      State st = ev.at(seg, t);
      out += fmt::format("{:.10g}", t);
      put(st.q);
      put(st.qdot);
      put(st.qddot);
      put(st.tau());
      if (k) {
        const double s = 1.0 / *k;
        out += fmt::format(",{:.10g}", t * *k);
        put(st.qdot * s);
        put(st.qddot * s * s);
        put(st.tauScaled(s));
      }
      out += "\n";
    }
  return out;
}

}  // namespace robosolve::trajectory
