#include "robosolve/model/size.hpp"

#include <fmt/format.h>

#include "robosolve/core/text.hpp"

namespace robosolve::model {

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

std::string symbolicModelJointsMessage(const std::string& kind, int n) {
  return fmt::format("{} joints: {} is solved for chains of at most {} joints (its model is symbolic in q, whatever the values)",
                     n, kind, core::kSymbolicModelJoints);
}

}  // namespace robosolve::model
