#include "robosolve/problems/constrained/profile.hpp"

#include <cmath>

#include <fmt/format.h>

#include "robosolve/io/format.hpp"

namespace robosolve::constrained {

int QuinticProfile::segmentAt(double t) const {
  if (t <= 0) return 0;
  int p = static_cast<int>(std::floor(t / segment + 1e-12));
  return cycle ? p : std::min(p, 1);
}

QuinticProfile::Sample QuinticProfile::at(double t, int p) const {
  if (!cycle && p >= 1) return {to, 0, 0};
  const bool back = cycle && p % 2 == 1;
  const double y0 = back ? to : from, dy = back ? from - to : to - from;
  const double s = (t - p * segment) / segment, s2 = s * s, s3 = s2 * s;
  Sample out;
  out.y = y0 + dy * (10 * s3 - 15 * s2 * s2 + 6 * s3 * s2);
  out.yd = 30 * dy / segment * (s2 - 2 * s3 + s2 * s2);
  out.ydd = 60 * dy / (segment * segment) * (s - 3 * s2 + 2 * s3);
  return out;
}

std::vector<double> QuinticProfile::switchingTimes(double duration) const {
  std::vector<double> out;
  for (int p = 1; p * segment < duration * (1 - 1e-12); ++p) {
    out.push_back(p * segment);
    if (!cycle) break;
  }
  return out;
}

ProfileFormulas profileFormulas(bool cycle, const core::ex& from, const core::ex& to, const core::ex& time,
                                const std::string& name, const std::string& accelerationName) {
  auto number = [](const core::ex& e, double& x) {
    if (!GiNaC::is_a<GiNaC::numeric>(e)) return false;
    x = GiNaC::ex_to<GiNaC::numeric>(e).to_double();
    return true;
  };
  auto txt = [&](const core::ex& e) {
    double x = 0;  // numbers as the exam writes them (0.95, not 19/20)
    std::string s = number(e, x) ? fmt::format("{:g}", x) : io::formatText(e);
    bool simple = s.find_first_of("+-*/ ") == std::string::npos;
    return simple ? s : "(" + s + ")";
  };
  // y0 + dy (...) and c (...), numbers folded (0.3 - (-0.2) is 0.5, 60 * 0.5 / 1^2 is 30), a negative dy as "- |dy|"
  auto plus = [&](const core::ex& y0e, const core::ex& dy) {
    double x = 0;  // the leading term needs no parentheses (-0.2 + 0.5 (...))
    const std::string y0 = number(y0e, x) ? fmt::format("{:g}", x) : io::formatText(y0e);
    if (number(dy, x) && x < 0) return fmt::format("{} - {}", y0, txt(-dy));
    return fmt::format("{} + {}", y0, txt(dy));
  };
  const core::ex Ts = cycle ? core::ex(time / 2) : time;
  double tsValue = 0;
  const bool unitTs = number(Ts, tsValue) && tsValue == 1;
  const std::string TsText = txt(Ts);  // in a quotient: parenthesized when compound
  const std::string TsPlain = number(Ts, tsValue) ? fmt::format("{:g}", tsValue) : io::formatText(Ts);
  const std::string quintic = "(10 sigma^3 - 15 sigma^4 + 6 sigma^5)", cubic = "(sigma - 3 sigma^2 + 2 sigma^3)";
  ProfileFormulas f;
  auto piece = [&](const core::ex& y0, const core::ex& y1, const std::string& sigma, const std::string& range) {
    const core::ex dy = y1 - y0, c = 60 * dy / GiNaC::pow(Ts, 2);
    double cv = 0;
    const std::string coefficient = number(c, cv) ? fmt::format("{:g}", cv) : txt(c);
    f.position.push_back(fmt::format("{}(t) = {} {}, sigma = {}, t in {}", name, plus(y0, dy), quintic, sigma, range));
    f.acceleration.push_back(fmt::format("{}(t) = {} {}, sigma = {}, t in {}", accelerationName, coefficient, cubic, sigma, range));
  };
  piece(from, to, unitTs ? "t" : "t/" + TsText, fmt::format("[0, {}]", TsPlain));
  if (cycle) {
    piece(to, from, unitTs ? "t - 1" : fmt::format("(t - {})/{}", TsPlain, TsText), fmt::format("[{}, {}]", TsPlain, txt(time)));
    f.position.push_back(fmt::format("{}(t + {}) = {}(t) (period {})", name, txt(time), name, txt(time)));
  } else {
    f.position.push_back(fmt::format("{}(t) = {} for t >= {}", name, txt(to), TsPlain));
    f.acceleration.push_back(fmt::format("{}(t) = 0 for t >= {}", accelerationName, TsPlain));
  }
  return f;
}

}  // namespace robosolve::constrained
