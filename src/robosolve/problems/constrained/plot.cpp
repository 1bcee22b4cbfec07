#include "robosolve/problems/constrained/plot.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "robosolve/io/case.hpp"
#include "robosolve/io/svg.hpp"
#include "robosolve/model/numeric_dynamics.hpp"

namespace robosolve::constrained {

namespace svg = robosolve::io::svg;
using Eigen::Vector2d;

namespace {

const std::vector<std::string> kColours = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b"};

// A canvas document placed at (x, y) inside the composite picture.
std::string placed(const svg::Canvas& c, double x, double y) {
  std::string s = c.str();
  s = s.substr(s.find("<svg"));
  return "<svg x=\"" + fmt::format("{:g}", x) + "\" y=\"" + fmt::format("{:g}", y) + "\" " + s.substr(5);
}

// One time plot: each series (values per sample) as a polyline.
svg::Canvas timePlot(const std::vector<double>& t, const std::vector<std::vector<double>>& series,
                     const std::vector<std::string>& names, const std::string& title, const std::string& yLabel) {
  double lo = INFINITY, hi = -INFINITY;
  for (const auto& s : series)
    for (double v : s) {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  if (!std::isfinite(lo)) lo = hi = 0;
  // A series at round-off level (lambda ~ 1e-13 N when lambda_d = 0) is drawn as the flat line it is, on an
  // axis of readable span, not magnified into noise with 13-digit tick labels.
  const double minSpan = 2e-3 * std::max({1.0, std::fabs(lo), std::fabs(hi)});
  if (hi - lo < minSpan) {
    const double mid = 0.5 * (lo + hi);
    lo = mid - 0.5 * minSpan;
    hi = mid + 0.5 * minSpan;
  }
  const double pad = 0.06 * (hi - lo);
  svg::Canvas c(520, 300);
  svg::Margins m;
  m.left = 74;  // tick labels such as -0.0010 and the y label beside them
  c.setView(0, t.empty() ? 1 : t.back(), lo - pad,
            svg::withLegendRoom(lo - pad, hi + pad, 300 - m.top - m.bottom, static_cast<int>(series.size())), m);
  c.axes({"t [s]", yLabel, title, 6, 7, true});
  std::vector<std::pair<svg::Style, std::string>> legend;
  for (size_t i = 0; i < series.size(); ++i) {
    svg::Style st{kColours[i % kColours.size()], 1.8, "none", i == 1 && names.size() == 2 && names[1].find(",d") != std::string::npos ? "6 4" : "", 1.0};
    std::vector<Vector2d> pts;
    for (size_t k = 0; k < t.size(); ++k) pts.emplace_back(t[k], series[i][k]);
    c.polyline(pts, st);
    legend.push_back({st, names[i]});
  }
  c.legend(legend, 11);
  return c;
}

std::vector<double> component(const std::vector<Eigen::VectorXd>& v, int i) {
  std::vector<double> out;
  for (const auto& x : v) out.push_back(x[i]);
  return out;
}

// The robot at the start, the constraint lines, the traced path of the tracked point.
svg::Canvas robotPanel(const ConstrainedCase& c, const model::NumericRobot& r, const ConstrainedSimulation& sim) {
  const int n = r.dof();
  auto joints = [&](const Eigen::VectorXd& q) {
    std::vector<Vector2d> p = {Vector2d::Zero()};
    for (int l = 0; l < n; ++l) p.push_back(model::linkPoint(r, q, l, r.joints[l].l));
    return p;
  };
  std::vector<Vector2d> tip;
  for (const auto& q : sim.q) tip.push_back(joints(q).back());
  double reach = 0.1;
  for (const auto& j : r.joints) reach += std::fabs(j.l) + (j.type == model::JointType::Prismatic ? 1.0 : 0.0);
  svg::Canvas cv(520, 600);  // two rows of time plots tall
  cv.setView(-reach, reach, -reach, reach, {}, true);
  cv.axes({"x [m]", "y [m]", "the robot at t = 0, the constraint and the path", 6, 6, true});
  std::vector<std::pair<svg::Style, std::string>> legend;
  for (const auto& s : c.constraints) {
    const auto value = io::number(s.value, c.common.values);
    if (s.h || !value) continue;
    const double v = *value;
    svg::Style guide{"#888888", 6, "none", "", 0.5};
    if (s.axis == 0) cv.line(v, -reach, v, reach, guide);
    else cv.line(-reach, v, reach, v, guide);
    if (legend.empty()) legend.push_back({guide, "constraint line"});
  }
  const svg::Style path{"#d62728", 2.5, "none", "", 1.0}, links{"#1f77b4", 5, "none", "", 1.0};
  cv.polyline(tip, path);
  const auto p = joints(sim.q.front());
  cv.polyline(p, links);
  for (const auto& j : p) cv.circle(j.x(), j.y(), 4, {"black", 1.5, "white", "", 1.0});
  legend.insert(legend.begin(), {{links, "robot at t = 0"}, {path, "path of the tip"}});
  cv.legend(legend, 11);
  return cv;
}

}  // namespace

std::string motionPlotSvg(const ConstrainedCase& c, const std::optional<model::NumericRobot>& robot, const NumericSystem& s,
                          const ConstrainedSimulation& sim, const std::string& coordinate) {
  const int n = s.n, k = s.k;
  constexpr double top = 34;  // the heading: the case's name
  std::string body;
  // Two columns: with a robot, its picture spans the first two rows on the left, the profile and the
  // command are on the right, lambda and tau below; without one, a 2 x 2 grid.
  const double rowV = robot ? 300 : 0, rowLT = robot ? 600 : 300;  // the rows of vdot_d and of lambda, tau
  if (robot) body += placed(robotPanel(c, *robot, sim), 0, top);
  // Units: a tracked joint's own, a point coordinate's metres; tau per joint kind; lambda a force when
  // every constraint puts a point on a line.
  const bool trackedP = s.trackedJoint >= 0 && c.prismatic[static_cast<std::size_t>(s.trackedJoint)];
  const std::string yUnit = s.trackedJoint >= 0 && !trackedP ? "rad" : "m";
  const bool geometric = std::none_of(c.constraints.begin(), c.constraints.end(), [](const ConstraintSpec& cs) { return cs.h.has_value(); });
  const bool anyP = std::find(c.prismatic.begin(), c.prismatic.end(), true) != c.prismatic.end();
  const bool anyR = std::find(c.prismatic.begin(), c.prismatic.end(), false) != c.prismatic.end();
  body += placed(timePlot(sim.t, {sim.y, sim.yd}, {coordinate + " [" + yUnit + "]", coordinate + ",d [" + yUnit + "]"},
                          coordinate + "(t) and " + coordinate + ",d(t)", coordinate + " [" + yUnit + "]"),
                 robot ? 520 : 0, top);
  std::vector<std::vector<double>> vd;
  std::vector<std::string> vn;
  for (int i = 0; i < n - k; ++i) {
    vd.push_back(component(sim.vdotD, i));
    vn.push_back(n - k == 1 ? "vdot_d" : fmt::format("vdot_d{}", i + 1));
  }
  body += placed(timePlot(sim.t, vd, vn, "vdot_d(t)", anyP && !anyR ? "vdot_d [m/s^2]" : "vdot_d [m/s^2, rad/s^2]"),
                 520, top + rowV);
  std::vector<std::vector<double>> ls, ts;
  std::vector<std::string> ln, tn;
  for (int i = 0; i < k; ++i) {
    ls.push_back(component(sim.lambda, i));
    ln.push_back(fmt::format("lambda{}{}", i + 1, geometric ? " [N]" : ""));
  }
  for (int i = 0; i < n; ++i) {
    ts.push_back(component(sim.tau, i));
    tn.push_back(fmt::format("tau{} [{}]", i + 1, c.prismatic[static_cast<std::size_t>(i)] ? "N" : "N m"));
  }
  body += placed(timePlot(sim.t, ls, ln, "lambda(t)", geometric ? "lambda [N]" : "lambda [N, N m]"), 0, top + rowLT);
  body += placed(timePlot(sim.t, ts, tn, "tau(t)", anyP && anyR ? "tau [N m, N]" : anyP ? "tau [N]" : "tau [N m]"), 520, top + rowLT);
  const double W = 1040;
  svg::Canvas fig(W, top + rowLT + 300);
  const std::string heading = c.common.name.empty() ? "constrained motion" : c.common.name;
  fig.setDocumentTitle(heading);
  const double fit = 15.0 * (W - 20) / std::max(1.0, svg::textWidth(heading, 15.0));
  fig.textPx(12, 23, heading, svg::TextStyle{std::min(15.0, fit), "start", "black", "auto", 0.0, "title"});
  fig.raw(body);
  return fig.str();
}

}  // namespace robosolve::constrained
