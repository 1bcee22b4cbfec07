#include "robosolve/core/budget.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace robosolve::core {

namespace {

constexpr double kSaturation = 1e18;

thread_local TermBudget* current = nullptr;

double saturate(double x) { return std::isfinite(x) ? std::min(x, kSaturation) : kSaturation; }

/// C(t + k - 1, k) in floating point (lgamma), saturated.
double monomialsOfDegree(double t, double k) {
  if (t <= 1 || k <= 1) return saturate(k <= 1 ? t : 1.0);
  const double logC = std::lgamma(t + k) - std::lgamma(k + 1) - std::lgamma(t);
  return logC > std::log(kSaturation) ? kSaturation : saturate(std::round(std::exp(logC)));  // an integer
}

/// (own estimate, largest estimate inside function arguments)
std::pair<double, double> estimate(const ex& e) {
  if (GiNaC::is_a<GiNaC::add>(e)) {
    double s = 0, inner = 0;
    for (size_t i = 0; i < e.nops(); ++i) {
      auto [t, in] = estimate(e.op(i));
      s = saturate(s + t);
      inner = std::max(inner, in);
    }
    return {s, inner};
  }
  if (GiNaC::is_a<GiNaC::mul>(e)) {
    double p = 1, inner = 0;
    for (size_t i = 0; i < e.nops(); ++i) {
      auto [t, in] = estimate(e.op(i));
      p = saturate(p * t);
      inner = std::max(inner, in);
    }
    return {p, inner};
  }
  if (GiNaC::is_a<GiNaC::power>(e)) {
    auto [t, inner] = estimate(e.op(0));
    const ex k = e.op(1);
    if (k.info(GiNaC::info_flags::posint)) {
      const double kd = GiNaC::ex_to<GiNaC::numeric>(k).to_double();
      return {monomialsOfDegree(t, kd), inner};
    }
    return {1.0, std::max(inner, t)};  // a negative or symbolic power stays one factor; its base is expanded
  }
  if (GiNaC::is_a<GiNaC::function>(e)) {
    double inner = 0;
    for (size_t i = 0; i < e.nops(); ++i) {
      auto [t, in] = estimate(e.op(i));
      inner = std::max({inner, t, in});
    }
    return {1.0, inner};
  }
  return {1.0, 0.0};
}

}  // namespace

double estimatedTerms(const ex& e) {
  auto [t, inner] = estimate(e);
  return std::max(t, inner);
}

TermBudgetExceeded::TermBudgetExceeded(double t, double l)
    : std::runtime_error(fmt::format("the symbolic model would exceed {} terms (about {} needed)", termCount(l), termCount(t))),
      terms(t),
      limit(l) {}

TermBudget::TermBudget(double limit) : limit_(limit), outer_(current) { current = this; }

TermBudget::~TermBudget() { current = outer_; }

void TermBudget::charge(double terms) {
  if (!current) return;
  current->used_ = saturate(current->used_ + terms);
  if (current->used_ > current->limit_) throw TermBudgetExceeded(current->used_, current->limit_);
}

void TermBudget::chargeProduct(const ex& a, const ex& b) {
  if (!current) return;
  const auto size = [](const ex& x) { return GiNaC::is_a<GiNaC::add>(x) ? static_cast<double>(x.nops()) : 1.0; };
  charge(size(a) * size(b));
}

std::string termCount(double terms) {
  return terms < 1e7 ? fmt::format("{:.0f}", terms) : fmt::format("{:.2g}", terms);
}

}  // namespace robosolve::core
