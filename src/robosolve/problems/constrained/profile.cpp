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
  auto txt = [](const core::ex& e) {
    // numbers as the exam writes them (0.95, not 19/20)
    std::string s = GiNaC::is_a<GiNaC::numeric>(e) ? fmt::format("{:g}", GiNaC::ex_to<GiNaC::numeric>(e).to_double())
                                                    : io::formatText(e);
    bool simple = s.find_first_of("+-*/ ") == std::string::npos;
    return simple ? s : "(" + s + ")";
  };
  const std::string A = txt(from), B = txt(to);
  const std::string Ts = cycle ? fmt::format("{}/2", txt(time)) : txt(time);
  const std::string TsP = cycle ? "(" + Ts + ")" : Ts;
  const std::string quintic = "(10 sigma^3 - 15 sigma^4 + 6 sigma^5)", cubic = "(sigma - 3 sigma^2 + 2 sigma^3)";
  ProfileFormulas f;
  auto piece = [&](const std::string& y0, const std::string& y1, const std::string& sigma, const std::string& range) {
    f.position.push_back(fmt::format("{}(t) = {} + ({} - {}) {}, sigma = {}, t in {}", name, y0, y1, y0, quintic, sigma, range));
    f.acceleration.push_back(fmt::format("{}(t) = 60 ({} - {})/{}^2 {}, sigma = {}, t in {}", accelerationName, y1, y0, TsP, cubic, sigma, range));
  };
  piece(A, B, "t/" + TsP, fmt::format("[0, {}]", Ts));
  if (cycle) {
    piece(B, A, fmt::format("(t - {})/{}", Ts, TsP), fmt::format("[{}, {}]", Ts, txt(time)));
    f.position.push_back(fmt::format("{}(t + {}) = {}(t) (period {})", name, txt(time), name, txt(time)));
  } else {
    f.position.push_back(fmt::format("{}(t) = {} for t >= {}", name, B, Ts));
    f.acceleration.push_back(fmt::format("{}(t) = 0 for t >= {}", accelerationName, Ts));
  }
  return f;
}

}  // namespace robosolve::constrained
