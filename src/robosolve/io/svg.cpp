#include "robosolve/io/svg.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <stdexcept>

#include <fmt/format.h>

#include "robosolve/core/text.hpp"

namespace robosolve::io::svg {

const std::string& seriesColour(std::size_t i) {
  static const std::vector<std::string> colours = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e",
                                                   "#9467bd", "#8c564b", "#e377c2", "#17becf"};
  return colours[i % colours.size()];
}
namespace {

std::string num(double x) {
  if (std::fabs(x) < 5e-4) x = 0.0;
  std::string s = fmt::format("{:.2f}", x);
  while (!s.empty() && s.back() == '0') s.pop_back();
  if (!s.empty() && s.back() == '.') s.pop_back();
  return s == "-0" ? "0" : s;
}

std::string styleAttributes(const Style& s) {
  std::string out = fmt::format(R"( stroke="{}" stroke-width="{}" fill="{}")", escape(s.stroke), num(s.width), escape(s.fill));
  if (!s.dash.empty()) out += fmt::format(R"( stroke-dasharray="{}")", escape(s.dash));
  if (s.opacity < 1.0) out += fmt::format(R"( opacity="{}")", num(s.opacity));
  return out;
}

TextStyle ts(double size, const std::string& anchor, const std::string& baseline = "auto", double rotate = 0.0) {
  TextStyle t;
  t.size = size;
  t.anchor = anchor;
  t.baseline = baseline;
  t.rotate = rotate;
  return t;
}

std::string points(const std::vector<Eigen::Vector2d>& px) {
  std::string out;
  for (const auto& p : px) out += (out.empty() ? "" : " ") + num(p.x()) + "," + num(p.y());
  return out;
}

}  // namespace

std::string escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default:
        // XML 1.0 has no control characters but tab and newline; a case's name may hold any: escaped
        if (static_cast<unsigned char>(c) < 0x20 || c == 0x7F)
          out += core::oneLine(std::string(1, c));
        else
          out += c;
    }
  }
  return out;
}

double withLegendRoom(double lo, double hi, double plotHeightPx, int entries, double fontPx) {
  const double box = fontPx * 1.5 * entries + 8 + 14;  // the box (as legend() draws it) and its gaps
  const double dataPx = std::max(0.5 * plotHeightPx, plotHeightPx - box);
  return lo + (hi - lo) * plotHeightPx / dataPx;
}

double textWidth(const std::string& s, double sizePx) {
  double chars = 0;
  for (char c : s)
    if ((static_cast<unsigned char>(c) & 0xC0) != 0x80) chars += 1;  // UTF-8: count code points
  return 0.56 * sizePx * chars;
}

std::vector<double> niceTicks(double lo, double hi, int target) {
  if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi)) return {lo};
  target = std::max(target, 2);
  double raw = (hi - lo) / target;
  double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double k : {1.0, 2.0, 5.0, 10.0}) {
    step = k * mag;
    if (step >= raw) break;
  }
  std::vector<double> out;
  for (double t = std::ceil(lo / step - 1e-9) * step; t <= hi + 1e-9 * step; t += step)
    out.push_back(std::fabs(t) < 1e-12 * step ? 0.0 : t);
  return out;
}

std::string tickLabel(double value, double step) {
  int decimals = step > 0 ? std::max(0, static_cast<int>(std::ceil(-std::log10(step) - 1e-9))) : 2;
  decimals = std::min(decimals, 8);
  if (std::fabs(value) < 0.5 * std::pow(10.0, -decimals)) value = 0.0;
  return fmt::format("{:.{}f}", value, decimals);
}

Canvas::Canvas(double widthPx, double heightPx) : w_(widthPx), h_(heightPx) {}

void Canvas::setView(double xmin, double xmax, double ymin, double ymax, const Margins& m, bool equalAspect) {
  m_ = m;
  auto widen = [](double& a, double& b) {
    if (!(b > a)) {
      double c = 0.5 * (a + b), d = std::max(1.0, std::fabs(c)) * 0.5;
      a = c - d;
      b = c + d;
    }
  };
  widen(xmin, xmax);
  widen(ymin, ymax);
  if (equalAspect) {
    double pw = w_ - m.left - m.right, ph = h_ - m.top - m.bottom;
    double sx = pw / (xmax - xmin), sy = ph / (ymax - ymin), s = std::min(sx, sy);
    double cx = 0.5 * (xmin + xmax), cy = 0.5 * (ymin + ymax);
    xmin = cx - 0.5 * pw / s;
    xmax = cx + 0.5 * pw / s;
    ymin = cy - 0.5 * ph / s;
    ymax = cy + 0.5 * ph / s;
  }
  x0_ = xmin, x1_ = xmax, y0_ = ymin, y1_ = ymax;
}

Eigen::Vector2d Canvas::toPixel(double x, double y) const {
  double pw = w_ - m_.left - m_.right, ph = h_ - m_.top - m_.bottom;
  return {m_.left + (x - x0_) / (x1_ - x0_) * pw, m_.top + (y1_ - y) / (y1_ - y0_) * ph};
}

void Canvas::record(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const int steps = std::min(200, 1 + static_cast<int>((b - a).norm() / 6.0));  // a point every 6 px or so
  for (int k = 0; k < steps; ++k) drawn_.push_back(a + (b - a) * (static_cast<double>(k) / steps));
  drawn_.push_back(b);
}

void Canvas::linePx(double x1, double y1, double x2, double y2, const Style& s) {
  body_ += fmt::format(R"(<line x1="{}" y1="{}" x2="{}" y2="{}"{}/>)", num(x1), num(y1), num(x2), num(y2),
                       styleAttributes(s)) + "\n";
}

void Canvas::line(double x1, double y1, double x2, double y2, const Style& s) {
  auto a = toPixel(x1, y1), b = toPixel(x2, y2);
  record(a, b);
  linePx(a.x(), a.y(), b.x(), b.y(), s);
}

void Canvas::polyline(const std::vector<Eigen::Vector2d>& pts, const Style& s) {
  std::vector<Eigen::Vector2d> px;
  px.reserve(pts.size());
  for (const auto& p : pts) px.push_back(toPixel(p));
  for (size_t k = 0; k + 1 < px.size(); ++k) record(px[k], px[k + 1]);
  body_ += fmt::format(R"(<polyline points="{}"{} stroke-linejoin="round"/>)", points(px), styleAttributes(s)) + "\n";
}

void Canvas::polygon(const std::vector<Eigen::Vector2d>& pts, const Style& s) {
  std::vector<Eigen::Vector2d> px;
  for (const auto& p : pts) px.push_back(toPixel(p));
  body_ += fmt::format(R"(<polygon points="{}"{}/>)", points(px), styleAttributes(s)) + "\n";
}

void Canvas::circle(double x, double y, double rPx, const Style& s) {
  auto c = toPixel(x, y);
  body_ += fmt::format(R"(<circle cx="{}" cy="{}" r="{}"{}/>)", num(c.x()), num(c.y()), num(rPx), styleAttributes(s)) + "\n";
}

void Canvas::rect(double x1, double y1, double x2, double y2, const Style& s) {
  auto a = toPixel(std::min(x1, x2), std::max(y1, y2)), b = toPixel(std::max(x1, x2), std::min(y1, y2));
  body_ += fmt::format(R"(<rect x="{}" y="{}" width="{}" height="{}"{}/>)", num(a.x()), num(a.y()), num(b.x() - a.x()),
                       num(b.y() - a.y()), styleAttributes(s)) + "\n";
}

void Canvas::arrow(double x1, double y1, double x2, double y2, const Style& s, double headPx) {
  Eigen::Vector2d a = toPixel(x1, y1), b = toPixel(x2, y2), d = b - a;
  double len = d.norm();
  if (len < 1e-9) return;
  Eigen::Vector2d u = d / len, n(-u.y(), u.x());
  double head = std::min(headPx, 0.6 * len);
  Eigen::Vector2d base = b - head * u;
  linePx(a.x(), a.y(), base.x(), base.y(), s);
  std::vector<Eigen::Vector2d> tri = {b, base + 0.4 * head * n, base - 0.4 * head * n};
  Style hs = s;
  hs.fill = s.stroke;
  hs.dash.clear();
  body_ += fmt::format(R"(<polygon points="{}"{}/>)", points(tri), styleAttributes(hs)) + "\n";
}

void Canvas::textPx(double x, double y, const std::string& str, const TextStyle& t) {
  std::string rot = t.rotate != 0.0 ? fmt::format(R"x( transform="rotate({} {} {})")x", num(-t.rotate), num(x), num(y)) : "";
  // A vertical shift rather than dominant-baseline, which not every renderer honours.
  std::string base = t.baseline == "middle" ? R"( dy="0.35em")" : t.baseline == "hanging" ? R"( dy="0.8em")" : "";
  std::string cls = t.cls.empty() ? "" : fmt::format(R"( class="{}")", escape(t.cls));
  body_ += fmt::format(R"(<text{} x="{}" y="{}" font-family="sans-serif" font-size="{}" text-anchor="{}" fill="{}"{}{}>{}</text>)",
                       cls, num(x), num(y), num(t.size), escape(t.anchor), escape(t.color), base, rot, escape(str)) + "\n";
}

void Canvas::text(double x, double y, const std::string& str, const TextStyle& t) {
  auto p = toPixel(x, y);
  textPx(p.x(), p.y(), str, t);
}

void Canvas::axes(const AxesOptions& a) {
  const double left = m_.left, right = w_ - m_.right, top = m_.top, bottom = h_ - m_.bottom;
  Style grid{"#d0d0d0", 0.7, "none", "", 1.0};
  Style tick;
  auto xt = niceTicks(x0_, x1_, a.xTicks), yt = niceTicks(y0_, y1_, a.yTicks);
  double xs = xt.size() > 1 ? xt[1] - xt[0] : 1.0, ys = yt.size() > 1 ? yt[1] - yt[0] : 1.0;
  for (double x : xt) {
    double px = toPixel(x, y0_).x();
    if (px < left - 0.5 || px > right + 0.5) continue;
    if (a.grid) linePx(px, top, px, bottom, grid);
    linePx(px, bottom, px, bottom + 5, tick);
    textPx(px, bottom + 18, tickLabel(x, xs), ts(11.0, "middle"));
  }
  double widest = 0;  // of the y tick labels: the y label goes left of them
  for (double y : yt) {
    double py = toPixel(x0_, y).y();
    if (py < top - 0.5 || py > bottom + 0.5) continue;
    if (a.grid) linePx(left, py, right, py, grid);
    linePx(left - 5, py, left, py, tick);
    const std::string label = tickLabel(y, ys);
    widest = std::max(widest, textWidth(label, 11.0));
    textPx(left - 8, py, label, ts(11.0, "end", "middle"));
  }
  body_ += fmt::format(R"(<rect x="{}" y="{}" width="{}" height="{}" stroke="black" stroke-width="1" fill="none"/>)",
                       num(left), num(top), num(right - left), num(bottom - top)) + "\n";
  auto cls = [](TextStyle t, const char* c) {
    t.cls = c;
    return t;
  };
  if (!a.xLabel.empty()) textPx(0.5 * (left + right), h_ - 8, a.xLabel, cls(ts(12.0, "middle"), "axis-label"));
  // Rotated, the label's glyphs lie left of its baseline: about 10 px at 12 px.
  const double yLabelX = std::max(13.0, left - 8 - widest - 6);
  if (!a.yLabel.empty()) textPx(yLabelX, 0.5 * (top + bottom), a.yLabel, cls(ts(12.0, "middle", "auto", 90.0), "axis-label"));
  if (!a.title.empty()) textPx(0.5 * (left + right), top - 10, a.title, cls(ts(14.0, "middle"), "title"));
}

void Canvas::legend(const std::vector<std::pair<Style, std::string>>& entries, double fontPx) {
  if (entries.empty()) return;
  double longest = 0;
  for (const auto& e : entries) longest = std::max(longest, textWidth(e.second, fontPx));
  const double lineH = fontPx * 1.5, boxW = 36 + longest + 10;
  const double boxH = lineH * static_cast<double>(entries.size()) + 8;
  // The corner (top-right, top-left, bottom-right, bottom-left) whose box covers the fewest drawn points.
  const double xr = w_ - m_.right - boxW - 8, xl = m_.left + 8, yt = m_.top + 8, yb = h_ - m_.bottom - boxH - 8;
  const std::pair<double, double> corners[] = {{xr, yt}, {xl, yt}, {xr, yb}, {xl, yb}};
  double x = xr, y = yt;
  long fewest = -1;
  for (const auto& corner : corners) {
    const double cx = corner.first, cy = corner.second;  // (a lambda cannot capture structured bindings in C++17)
    long covered = std::count_if(drawn_.begin(), drawn_.end(), [&](const Eigen::Vector2d& p) {
      return p.x() >= cx - 4 && p.x() <= cx + boxW + 4 && p.y() >= cy - 4 && p.y() <= cy + boxH + 4;
    });
    if (fewest < 0 || covered < fewest) fewest = covered, x = cx, y = cy;
  }
  body_ += "<g class=\"legend\">\n";
  body_ += fmt::format(R"(<rect x="{}" y="{}" width="{}" height="{}" stroke="#808080" stroke-width="0.8" fill="white" opacity="0.9"/>)",
                       num(x), num(y), num(boxW), num(boxH)) + "\n";
  for (size_t i = 0; i < entries.size(); ++i) {
    double yy = y + 4 + lineH * (static_cast<double>(i) + 0.5);
    linePx(x + 6, yy, x + 30, yy, entries[i].first);
    TextStyle t = ts(fontPx, "start", "middle");
    t.cls = "legend-entry";
    textPx(x + 36, yy, entries[i].second, t);
  }
  body_ += "</g>\n";
}

std::string Canvas::str() const {
  return fmt::format(R"(<?xml version="1.0" encoding="UTF-8"?>)"
                     "\n"
                     R"(<svg xmlns="http://www.w3.org/2000/svg" version="1.1" width="{}" height="{}" viewBox="0 0 {} {}">)"
                     "\n"
                     "\n{}"
                     R"(<rect x="0" y="0" width="{}" height="{}" fill="white"/>)"
                     "\n{}</svg>\n",
                     num(w_), num(h_), num(w_), num(h_), docTitle_.empty() ? "" : "<title>" + escape(docTitle_) + "</title>\n",
                     num(w_), num(h_), body_);
}

void Canvas::save(const std::string& path) const {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path);
  out << str();
  if (!out) throw std::runtime_error("cannot write " + path);
}

}  // namespace robosolve::io::svg
