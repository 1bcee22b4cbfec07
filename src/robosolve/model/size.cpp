#include "robosolve/model/size.hpp"

#include <fmt/format.h>

#include "robosolve/core/text.hpp"

namespace robosolve::model {

std::string largestField(const Robot& robot) {
  std::string where = "robot.joints";
  double largest = 9;
  const auto consider = [&](const ex& e, const std::string& path) {
    const double t = core::estimatedTerms(e);
    if (t > largest) {
      largest = t;
      where = path;
    }
  };
  for (int i = 0; i < robot.dof(); ++i) {
    const Joint& j = robot.joints[static_cast<size_t>(i)];
    const std::string base = fmt::format("robot.joints[{}].", i);
    consider(j.l, base + "l");
    consider(j.offset, base + "offset");
    consider(j.dc, base + "dc");
    consider(j.dcy, base + "dcy");
    consider(j.I, base + "I");
    if (j.m) consider(*j.m, base + "m");
  }
  if (robot.payload) {
    consider(robot.payload->m, "robot.payload.m");
    consider(robot.payload->I, "robot.payload.I");
  }
  if (robot.gravity) {
    consider((*robot.gravity)[0], "robot.gravity[0]");
    consider((*robot.gravity)[1], "robot.gravity[1]");
  }
  return where;
}

std::string budgetMessage(const core::TermBudgetExceeded& e) {
  return fmt::format("the symbolic model would exceed {} terms (expression too large); give numbers in values, or "
                     "fewer joints",
                     core::termCount(e.limit));
}

std::string tooManySymbolicJointsMessage(int n, const std::vector<std::string>& missing) {
  std::vector<std::string> shown(missing.begin(), missing.begin() + std::min<size_t>(missing.size(), 6));
  return fmt::format("{} joints: symbolic results are given up to {} joints, and above that numeric results need a "
                     "number for every parameter (missing: {}{}); give them in values, or use at most {} joints",
                     n, core::kSymbolicJoints, core::join(shown, ", "), missing.size() > shown.size() ? ", ..." : "",
                     core::kSymbolicJoints);
}

}  // namespace robosolve::model
