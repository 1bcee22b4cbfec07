#include "robosolve/problems/robot_picture.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <stdexcept>

#include <fmt/format.h>

#include "robosolve/io/svg.hpp"
#include "robosolve/model/numeric_dynamics.hpp"
#include "robosolve/problems/common.hpp"

namespace robosolve::problems {

namespace svg = io::svg;
using Eigen::Vector2d;

namespace {

const char* const kPalette[] = {"#d62728", "#1f77b4", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#17becf"};
const char* color(std::size_t i) { return kPalette[i % (sizeof(kPalette) / sizeof(kPalette[0]))]; }

constexpr double kWidth = 960, kHeight = 600, kPanel = 340;  // the legend panel on the right

svg::Style st(const std::string& stroke, double width, const std::string& fill = "none", const std::string& dash = "") {
  svg::Style s;
  s.stroke = stroke;
  s.width = width;
  s.fill = fill;
  s.dash = dash;
  return s;
}

std::string px(double x) { return fmt::format("{:.2f}", x); }

/// A polygon in pixel coordinates (the helper has polygons in world coordinates only).
std::string polygonPx(const std::vector<Vector2d>& pts, const std::string& fill, const std::string& stroke) {
  std::string p;
  for (const auto& v : pts) p += (p.empty() ? "" : " ") + px(v.x()) + "," + px(v.y());
  return fmt::format(R"(<polygon points="{}" fill="{}" stroke="{}" stroke-width="1"/>)", p, fill, stroke) + "\n";
}

/// An arc of radius r around c from angle a0 to a1 (radians, world frame) with an arrow head at a1. The
/// head is a full-size arrow head along the arc's end (the arc's last polyline segment is far shorter
/// than a head, and an arrow over it alone would shrink the head to a dot).
void arcArrow(svg::Canvas& cv, const Vector2d& c, double r, double a0, double a1, const svg::Style& s) {
  constexpr double kHeadPx = 10.0;
  const double pxPerUnit = (cv.toPixel(1, 0) - cv.toPixel(0, 0)).norm();
  const double sweep = a1 - a0;
  if (!(r > 0) || !(pxPerUnit > 0) || std::fabs(sweep) * r * pxPerUnit < 1.0) return;  // nothing to see
  // The head spans the angle of a chord of kHeadPx / 0.6 pixels (svg::Canvas::arrow draws a head of at most
  // 0.6 times its length), at most the whole arc.
  const double headAngle = std::min(std::fabs(sweep), kHeadPx / 0.6 / (r * pxPerUnit));
  const double aHead = a1 - std::copysign(headAngle, sweep);
  const auto at = [&](double a) { return Vector2d(c + r * Vector2d(std::cos(a), std::sin(a))); };
  const int steps = std::max(8, static_cast<int>(std::fabs(aHead - a0) / 0.05));
  std::vector<Vector2d> body;
  for (int k = 0; k <= steps; ++k) body.push_back(at(a0 + (aHead - a0) * k / steps));
  if (std::fabs(aHead - a0) > 0) cv.polyline(body, s);
  const Vector2d from = at(aHead), to = at(a1);
  cv.arrow(from.x(), from.y(), to.x(), to.y(), s, kHeadPx);
}

/// The largest 1, 2 or 5 times a power of ten that is at most x (x > 0).
double niceBelow(double x) {
  const double mag = std::pow(10.0, std::floor(std::log10(x)));
  for (double k : {5.0, 2.0, 1.0})
    if (k * mag <= x) return k * mag;
  return mag;
}

struct Geometry {
  std::vector<Vector2d> joints;  // p_1 .. p_{n+1}
  std::vector<double> phi;
  double reach = 1;
};

Geometry geometry(const PlotInput& in) {
  Geometry g;
  const int n = in.robot.dof();
  Eigen::VectorXd phi = model::linkAngles(in.robot, in.q);
  g.phi.assign(phi.data(), phi.data() + phi.size());
  g.joints.push_back(Vector2d::Zero());
  for (int k = 0; k < n; ++k)
    g.joints.push_back(model::linkPoint(in.robot, in.q, k, in.robot.joints[static_cast<std::size_t>(k)].l));
  double len = 0;
  for (int k = 0; k < n; ++k) len += (g.joints[k + 1] - g.joints[k]).norm();
  g.reach = std::max(len, 1e-3);
  return g;
}

/// How velocities are drawn: task points, arrows of v * scale (world units), arcs of w * angleScale radians.
struct ArrowScales {
  std::vector<Vector2d> points;  // per task: its point (Point tasks), else 0
  double scale = 1.0;            // arrow length = velocity x scale
  double angleScale = 1.0;       // arc angle = angular velocity x angleScale
};

/// The scale keeps the longest arrow between 0.15 and 0.75 of the reach (else 0.4 of it, rounded to 1, 2, 5
/// times a power of ten); arcs use 1 rad per rad/s unless the fastest rate falls outside [0.6, 4].
ArrowScales arrowScales(const PlotInput& in, const Geometry& g) {
  ArrowScales s;
  s.points.assign(in.tasks.size(), Vector2d::Zero());
  double vmax = 0;
  for (std::size_t i = 0; i < in.tasks.size(); ++i) {
    const PlotTask& t = in.tasks[i];
    if (t.kind != PictureMark::Point) continue;
    s.points[i] = model::linkPoint(in.robot, in.q, t.link, t.at);
    vmax = std::max(vmax, t.v.head<2>().norm());
    if (t.achieved) vmax = std::max(vmax, t.achieved->head<2>().norm());
  }
  if (vmax > 0 && (vmax < 0.15 * g.reach || vmax > 0.75 * g.reach)) s.scale = niceBelow(0.4 * g.reach / vmax);
  double wmax = 0;
  for (const auto& t : in.tasks)
    if (t.kind == PictureMark::Angle) {
      wmax = std::max(wmax, std::fabs(t.v[0]));
      if (t.achieved) wmax = std::max(wmax, std::fabs((*t.achieved)[0]));
    }
  if (wmax > 0 && (wmax < 0.6 || wmax > 4.0)) s.angleScale = niceBelow(1.5 / wmax);
  return s;
}

/// The arc's sweep for a rate w, at most 1.7 pi either way (a full turn would close on itself).
double sweep(const ArrowScales& s, double w) { return std::clamp(w * s.angleScale, -1.7 * M_PI, 1.7 * M_PI); }

/// The radius of a link's rate arc: 0.6 of the link, within [0.06, 0.12] of the reach.
double arcRadius(const Geometry& g, int link) {
  const double l = (g.joints[static_cast<std::size_t>(link) + 1] - g.joints[static_cast<std::size_t>(link)]).norm();
  return std::clamp(0.6 * l, 0.06 * g.reach, 0.12 * g.reach);
}

/// The centre of mass of link k (0-based): dc_k along the link and dcy_k across it, from its joint.
Vector2d centreOfMass(const PlotInput& in, int k) {
  const model::NumericJoint& j = in.robot.joints[static_cast<std::size_t>(k)];
  return model::linkPoint(in.robot, in.q, k, j.dc, j.dcy);
}

/// The centre-of-mass symbol: a circle with two opposite quadrants filled, centred at c (pixels).
void comSymbol(svg::Canvas& cv, const Vector2d& c, double r) {
  cv.raw(fmt::format(R"(<circle cx="{}" cy="{}" r="{}" fill="white" stroke="black" stroke-width="1.3"/>)", px(c.x()),
                     px(c.y()), px(r)) + "\n");
  cv.raw(fmt::format(R"(<path d="M {0} {1} h {2} a {2} {2} 0 0 0 -{2} -{2} z M {0} {1} h -{2} a {2} {2} 0 0 0 {2} {2} z" fill="black"/>)",
                     px(c.x()), px(c.y()), px(r)) + "\n");
}

/// The payload symbol: a filled square of side 2 h centred at c (pixels).
void payloadSymbol(svg::Canvas& cv, const Vector2d& c, double h) {
  cv.raw(polygonPx({c + Vector2d(-h, -h), c + Vector2d(h, -h), c + Vector2d(h, h), c + Vector2d(-h, h)}, "#8c564b", "black"));
}

/// Each link's CoM (labelled C_i beside the link) and the payload at the tip, when it has a mass.
void drawMasses(svg::Canvas& cv, const PlotInput& in, const Geometry& g) {
  if (!in.centresOfMass) return;
  if (in.robot.payloadM > 0 || in.robot.payloadI > 0) {
    cv.raw("<g class=\"payload\">\n");
    payloadSymbol(cv, cv.toPixel(g.joints.back()), 8.0);
    cv.raw("</g>\n");
  }
  for (int k = 0; k < in.robot.dof(); ++k) {
    const Vector2d c = cv.toPixel(centreOfMass(in, k));
    cv.raw(fmt::format("<g class=\"com\" data-link=\"{}\">\n", k + 1));
    comSymbol(cv, c, 6.5);
    // The label on the link's normal, on the side away from the base (screen y grows downwards).
    const double phi = g.phi[static_cast<std::size_t>(k)];
    Vector2d nrm(-std::sin(phi), -std::cos(phi));
    if (nrm.y() > 0) nrm = -nrm;
    const Vector2d lp = c + 17.0 * nrm;
    cv.textPx(lp.x(), lp.y(), fmt::format("C{}", k + 1), {12.0, "middle", "black", "middle"});
    cv.raw("</g>\n");
  }
}

/// The world window (the robot, the base, the arrows and arcs, 8 % padding) on a canvas with the legend
/// panel on the right, and the title.
svg::Canvas canvasFor(const PlotInput& in, const Geometry& g, const ArrowScales& s) {
  double x0 = 0, x1 = 0, y0 = -0.12 * g.reach, y1 = 0;
  auto grow = [&](const Vector2d& p) {
    x0 = std::min(x0, p.x()), x1 = std::max(x1, p.x()), y0 = std::min(y0, p.y()), y1 = std::max(y1, p.y());
  };
  for (const auto& p : g.joints) grow(p);
  grow(Vector2d(0.2 * g.reach, 0.2 * g.reach));  // the base frame
  for (std::size_t i = 0; i < in.tasks.size(); ++i) {
    const PlotTask& t = in.tasks[i];
    if (t.kind == PictureMark::Point) {
      grow(s.points[i] + s.scale * t.v.head<2>());
      if (t.achieved) grow(s.points[i] + s.scale * t.achieved->head<2>());
    } else if (t.kind == PictureMark::Angle) {
      const Vector2d& c = g.joints[static_cast<std::size_t>(t.link)];
      const double r = 1.4 * arcRadius(g, t.link);
      grow(c + Vector2d(r, r));
      grow(c - Vector2d(r, r));
    }
  }
  for (const auto& o : in.obstacles) {
    grow(o.centre + Vector2d(o.radius, o.radius));
    grow(o.centre - Vector2d(o.radius, o.radius));
  }
  if (in.centresOfMass)
    for (int k = 0; k < in.robot.dof(); ++k) grow(centreOfMass(in, k));
  const double pad = 0.08 * std::max({x1 - x0, y1 - y0, 1e-3});
  svg::Canvas cv(kWidth, kHeight);
  cv.setView(x0 - pad, x1 + pad, y0 - pad, y1 + pad, svg::Margins{64, kPanel + 20, 40, 46}, /*equalAspect=*/true);
  cv.axes({"x [m]", "y [m]", "", 8, 7, true});
  cv.setDocumentTitle(in.title);
  const double fit = 15.0 * (kWidth - 24) / std::max(1.0, svg::textWidth(in.title, 15.0));
  cv.textPx(12, 22, in.title, {std::min(15.0, fit), "start", "black", "auto", 0.0, "title"});
  return cv;
}

/// The base: a ground triangle at the origin with hatching.
void drawBase(svg::Canvas& cv) {
  const Vector2d b = cv.toPixel(0, 0);
  cv.raw("<g class=\"base\">\n");
  cv.raw(polygonPx({b, b + Vector2d(-14, 22), b + Vector2d(14, 22)}, "#d9d9d9", "#404040"));
  cv.linePx(b.x() - 22, b.y() + 22, b.x() + 22, b.y() + 22, st("#404040", 1.5));
  for (int k = 0; k < 6; ++k) {
    double xh = b.x() - 20 + 8 * k;
    cv.linePx(xh, b.y() + 22, xh - 7, b.y() + 30, st("#404040", 1.0));
  }
  cv.raw("</g>\n");
}

/// Links as thick lines, revolute joints as circles, prismatic ones as squares, the tip as a dot.
void drawLinksAndJoints(svg::Canvas& cv, const PlotInput& in, const Geometry& g) {
  const int n = in.robot.dof();
  cv.raw("<g class=\"robot\">\n");
  for (int k = 0; k < n; ++k)
    cv.line(g.joints[k].x(), g.joints[k].y(), g.joints[k + 1].x(), g.joints[k + 1].y(), st("#3a3a3a", 9.0));
  for (int k = 0; k < n; ++k) {
    const Vector2d& p = g.joints[static_cast<std::size_t>(k)];
    if (in.robot.joints[static_cast<std::size_t>(k)].type == model::JointType::Prismatic) {
      const Vector2d c = cv.toPixel(p);
      cv.raw(polygonPx({c + Vector2d(-7, -7), c + Vector2d(7, -7), c + Vector2d(7, 7), c + Vector2d(-7, 7)}, "white",
                       "black"));
    } else {
      cv.circle(p.x(), p.y(), 7.0, st("black", 2.0, "white"));
    }
  }
  cv.circle(g.joints.back().x(), g.joints.back().y(), 4.5, st("black", 1.0, "black"));
  cv.raw("</g>\n");
}

/// The base frame x0, y0 (drawn over the links: a link along x0 must not hide it).
void drawBaseFrame(svg::Canvas& cv, const Geometry& g) {
  const double axis = 0.18 * g.reach;
  const svg::Style axisStyle = st("#7a7a7a", 1.3);
  cv.raw("<g class=\"frame\">\n");
  cv.arrow(0, 0, axis, 0, axisStyle, 8);
  cv.arrow(0, 0, 0, axis, axisStyle, 8);
  const Vector2d xe = cv.toPixel(axis, 0), ye = cv.toPixel(0, axis);
  cv.textPx(xe.x() - 2, xe.y() + 12, "x0", {12.0, "end", "#606060", "hanging"});
  cv.textPx(ye.x() - 6, ye.y() + 2, "y0", {12.0, "end", "#606060", "hanging"});
  cv.raw("</g>\n");
}

/// The desired arrow style of task i (its palette colour) and the dashed achieved one.
svg::Style desiredStyle(std::size_t i) { return st(color(i), 2.6); }
svg::Style achievedStyle() { return st("#111111", 1.8, "none", "6 4"); }

/// The 8 directions (45 deg first: it wins ties) of a point task's name, best first: farthest from its
/// arrows and from the links that meet at the point, so that neither an arrow nor a link runs through it.
std::vector<double> labelDirections(const PlotTask& t, const Geometry& g) {
  std::vector<double> taken;
  const auto addDir = [&](const Vector2d& d) {
    if (d.norm() > 1e-12) taken.push_back(std::atan2(d.y(), d.x()));
  };
  addDir(t.v.head<2>());
  if (t.achieved) addDir(t.achieved->head<2>());
  const std::size_t k = static_cast<std::size_t>(t.link);
  taken.push_back(g.phi[k]);
  taken.push_back(g.phi[k] + M_PI);
  if (k + 1 < g.phi.size()) taken.push_back(g.phi[k + 1]);
  if (k > 0) taken.push_back(g.phi[k - 1] + M_PI);
  std::vector<std::pair<double, double>> byGap;  // (gap, direction)
  for (int d = 0; d < 8; ++d) {
    const double a = M_PI / 4 * (d + 1);
    double gap = M_PI;
    for (double b : taken) gap = std::min(gap, std::fabs(std::remainder(a - b, 2 * M_PI)));
    byGap.push_back({gap, a});
  }
  std::stable_sort(byGap.begin(), byGap.end(), [](const auto& x, const auto& y) { return x.first > y.first + 1e-9; });
  std::vector<double> out;
  for (const auto& e : byGap) out.push_back(e.second);
  return out;
}

/// A point task: the point, the desired velocity as an arrow of v * scale, the achieved one dashed, the name.
void drawPointTask(svg::Canvas& cv, const PlotTask& t, std::size_t i, const Vector2d& p, const Geometry& g,
                   const ArrowScales& s, std::vector<Vector2d>& labels) {
  const Vector2d d = p + s.scale * t.v.head<2>();
  cv.circle(p.x(), p.y(), 5.0, st("white", 1.5, color(i)));
  cv.raw(fmt::format("<g class=\"task-arrow desired\" data-task=\"{}\">\n", svg::escape(t.name)));
  cv.arrow(p.x(), p.y(), d.x(), d.y(), desiredStyle(i), 12.0);
  cv.raw("</g>\n");
  if (t.achieved) {
    const Vector2d a = p + s.scale * t.achieved->head<2>();
    cv.raw(fmt::format("<g class=\"task-arrow achieved\" data-task=\"{}\">\n", svg::escape(t.name)));
    cv.arrow(p.x(), p.y(), a.x(), a.y(), achievedStyle(), 12.0);
    cv.raw("</g>\n");
  }
  // The best direction whose place no earlier name takes (tasks at the same point get different sides).
  Vector2d lp = Vector2d::Zero();
  for (double a : labelDirections(t, g)) {
    lp = cv.toPixel(p) + 15.0 * Vector2d(std::cos(a), -std::sin(a));
    if (std::none_of(labels.begin(), labels.end(), [&](const Vector2d& q) { return (q - lp).norm() < 14.0; })) break;
  }
  labels.push_back(lp);
  cv.textPx(lp.x(), lp.y(), t.name, {14.0, "middle", color(i), "middle"});
}

/// An angle task: arcs around the link's joint from the link's direction, of w * angleScale radians.
void drawAngleTask(svg::Canvas& cv, const PlotTask& t, std::size_t i, const Geometry& g, const ArrowScales& s) {
  const Vector2d& c = g.joints[static_cast<std::size_t>(t.link)];
  const double a0 = g.phi[static_cast<std::size_t>(t.link)], r = arcRadius(g, t.link), a1 = a0 + sweep(s, t.v[0]);
  cv.raw(fmt::format("<g class=\"task-arrow desired\" data-task=\"{}\">\n", svg::escape(t.name)));
  arcArrow(cv, c, r, a0, a1, desiredStyle(i));
  cv.raw("</g>\n");
  if (t.achieved) {
    cv.raw(fmt::format("<g class=\"task-arrow achieved\" data-task=\"{}\">\n", svg::escape(t.name)));
    arcArrow(cv, c, 1.3 * r, a0, a0 + sweep(s, (*t.achieved)[0]), achievedStyle());
    cv.raw("</g>\n");
  }
  // The label outside the arc, at its middle (the achieved arc's when the desired one is too short to
  // hold it, else beside the link, never on it).
  double am = 0.5 * (a0 + a1);
  if (std::fabs(a1 - a0) < 0.5) {
    const double ach = t.achieved ? sweep(s, (*t.achieved)[0]) : 0.0;
    am = std::fabs(ach) >= 0.5 ? a0 + 0.5 * ach : a0 + (a1 >= a0 ? 0.5 : -0.5);
  }
  const Vector2d lp = cv.toPixel(c + 1.55 * r * Vector2d(std::cos(am), std::sin(am)));
  cv.textPx(lp.x(), lp.y(), t.name, {14.0, "middle", color(i), "middle"});
}

/// Obstacles (discs), drawn under the task arrows.
void drawObstacles(svg::Canvas& cv, const PlotInput& in) {
  for (const auto& o : in.obstacles) {
    const double rPx = std::max(4.0, (cv.toPixel(o.centre + Vector2d(o.radius, 0)) - cv.toPixel(o.centre)).norm());
    cv.raw(fmt::format("<g class=\"obstacle\" data-name=\"{}\">\n", svg::escape(o.name)));
    cv.circle(o.centre.x(), o.centre.y(), rPx, st("#b03030", 1.5, "#f3d0d0"));
    const Vector2d lp = cv.toPixel(o.centre) + Vector2d(0, -rPx - 6);
    cv.textPx(lp.x(), lp.y(), o.name, {12.0, "middle", "#b03030"});
    cv.raw("</g>\n");
  }
}

/// Every task's marks (explicit Jacobians have none).
void drawTaskArrows(svg::Canvas& cv, const PlotInput& in, const Geometry& g, const ArrowScales& s) {
  std::vector<Vector2d> labels;  // pixel places of the names drawn so far
  for (std::size_t i = 0; i < in.tasks.size(); ++i) {
    const PlotTask& t = in.tasks[i];
    if (t.kind == PictureMark::Point)
      drawPointTask(cv, t, i, s.points[i], g, s, labels);
    else if (t.kind == PictureMark::Angle)
      drawAngleTask(cv, t, i, g, s);
  }
}

/// The legend panel's pen: rows of samples and text going down from the top.
struct LegendPen {
  svg::Canvas& cv;
  double lx = kWidth - kPanel + 12, ly = 62;
  /// A row of text, wrapped at spaces into further rows so that it stays inside the panel's frame.
  void text(const std::string& label, double indent = 38, const std::string& c = "black") {
    const double room = kPanel - 30 - indent;
    std::string line, word;
    auto flush = [&] {
      cv.textPx(lx + indent, ly, line, {12.0, "start", c, "middle", 0.0, "legend-entry"});
      ly += 19;
      line.clear();
    };
    for (std::size_t i = 0; i <= label.size(); ++i) {
      if (i < label.size() && label[i] != ' ') {
        word += label[i];
        continue;
      }
      const std::string joined = line.empty() ? word : line + " " + word;
      if (!line.empty() && svg::textWidth(joined, 12.0) > room) {
        flush();
        line = word;
      } else {
        line = joined;
      }
      word.clear();
    }
    if (!line.empty() || label.empty()) flush();
  }
  void lineSample(const svg::Style& s) { cv.linePx(lx, ly, lx + 30, ly, s); }
  void arrowSample(const svg::Style& s) {
    cv.linePx(lx, ly, lx + 21, ly, s);
    cv.raw(polygonPx({Vector2d(lx + 31, ly), Vector2d(lx + 20, ly - 4.5), Vector2d(lx + 20, ly + 4.5)}, s.stroke, s.stroke));
  }
};

/// The robot's entries: the links, and the kinds of joint it has.
void legendRobot(LegendPen& pen, const PlotInput& in) {
  pen.lineSample(st("#3a3a3a", 9.0));
  pen.text("robot at q");
  bool prismatic = false, revolute = false;
  for (const auto& j : in.robot.joints) (j.type == model::JointType::Prismatic ? prismatic : revolute) = true;
  if (revolute) {
    pen.cv.raw(fmt::format(R"(<circle cx="{}" cy="{}" r="7" stroke="black" stroke-width="2" fill="white"/>)",
                           px(pen.lx + 15), px(pen.ly)) +
               "\n");
    pen.text("revolute joint");
  }
  if (prismatic) {
    const double lx = pen.lx, ly = pen.ly;
    pen.cv.raw(polygonPx({Vector2d(lx + 8, ly - 7), Vector2d(lx + 22, ly - 7), Vector2d(lx + 22, ly + 7), Vector2d(lx + 8, ly + 7)},
                         "white", "black"));
    pen.text("prismatic joint");
  }
  if (!in.centresOfMass) return;
  comSymbol(pen.cv, Vector2d(pen.lx + 15, pen.ly), 6.5);
  std::string masses;
  for (const auto& j : in.robot.joints) masses += (masses.empty() ? "" : ", ") + fmt::format("{:.4g}", j.m);
  pen.text(fmt::format("C1..C{}: link CoMs, m = ({}) kg", in.robot.dof(), masses));
  if (in.robot.payloadM > 0 || in.robot.payloadI > 0) {
    payloadSymbol(pen.cv, Vector2d(pen.lx + 15, pen.ly), 6.0);
    pen.text(fmt::format("payload at the tip, m = {:.4g} kg", in.robot.payloadM));
  }
}

/// Each task: its sample, description, desired velocity and achieved J_i qdot. True when a task is an angle.
bool legendTasks(LegendPen& pen, const PlotInput& in) {
  bool angles = false;
  for (std::size_t i = 0; i < in.tasks.size(); ++i) {
    const PlotTask& t = in.tasks[i];
    if (t.kind == PictureMark::None) {
      pen.text(fmt::format("{}: explicit Jacobian (no point)", t.name), 0, "#606060");
      continue;
    }
    angles = angles || t.kind == PictureMark::Angle;
    pen.arrowSample(desiredStyle(i));
    pen.text(fmt::format("{}: {}", t.name, t.description), 38, color(i));
    const std::string& unit = t.kind == PictureMark::Angle ? in.angularUnit : in.velocityUnit;
    const char* quantity = in.accelerations ? (t.kind == PictureMark::Angle ? "wdot" : "a") : (t.kind == PictureMark::Angle ? "w" : "v");
    pen.text(fmt::format("desired {} = {} {}", quantity, formatVector(t.v, 3), unit));
    if (t.achieved) {
      pen.arrowSample(achievedStyle());
      const std::string achieved = in.accelerations ? fmt::format("J_{0} qddot + Jdot_{0} qdot", t.name) : fmt::format("J_{} qdot", t.name);
      pen.text(fmt::format("{} = {} {}", achieved, formatVector(*t.achieved, 3), unit));
    }
    pen.ly += 4;
  }
  return angles;
}

/// The legend panel (to the right of the drawing, so that it never hides the robot), framed.
void drawLegend(svg::Canvas& cv, const PlotInput& in, const ArrowScales& s) {
  LegendPen pen{cv};
  cv.textPx(pen.lx, 52, "Legend", {13.0, "start", "black", "middle"});
  pen.ly += 8;
  legendRobot(pen, in);
  pen.ly += 6;
  const bool angles = legendTasks(pen, in);
  pen.ly += 6;
  if (!in.scheme.empty()) pen.text("dashed: achieved with scheme " + in.scheme, 0);
  if (!in.tasks.empty()) pen.text(fmt::format("arrows: {:g} m long per 1 {}", s.scale, in.velocityUnit), 0, "#404040");
  if (angles) pen.text(fmt::format("arcs: {:g} rad per 1 {}", s.angleScale, in.angularUnit), 0, "#404040");
  std::string units;
  for (const auto& j : in.robot.joints) units += std::string(units.empty() ? "" : ", ") + (j.type == model::JointType::Prismatic ? "m" : "rad");
  pen.text("q = " + formatVector(in.q, 3) + " [" + units + "]", 0, "#404040");
  cv.raw(fmt::format(R"(<rect class="legend" x="{}" y="{}" width="{}" height="{}" fill="none" stroke="#808080" stroke-width="0.8"/>)",
                     px(pen.lx - 10), px(36), px(kPanel - 16), px(pen.ly - 36)) +
         "\n");
}

}  // namespace

std::string robotPictureSvg(const PlotInput& in) {
  const Geometry g = geometry(in);
  const ArrowScales s = arrowScales(in, g);
  svg::Canvas cv = canvasFor(in, g, s);
  drawBase(cv);
  drawLinksAndJoints(cv, in, g);
  drawBaseFrame(cv, g);
  drawMasses(cv, in, g);
  drawObstacles(cv, in);
  drawTaskArrows(cv, in, g, s);
  drawLegend(cv, in, s);
  return cv.str();
}

}  // namespace robosolve::problems
