#pragma once
// Random expressions for printer tests, and the same expressions over symbols made in another order (so
// GiNaC stores their sums and products in another order: it orders by hash values of symbol serials).
#include <map>
#include <random>
#include <string>
#include <vector>

#include <ginac/ginac.h>

namespace robosolve::testing {

using GiNaC::ex;

// A random expression over the given symbols: sums of products
// of powers, sums raised to integer powers (of either sign), sines and cosines of sums, rational
// coefficients, and float ones outside powers. (A float inside a sum raised to a power is where GiNaC
// itself builds different trees by its storage order: it takes the content out of (2/3 + a + 0.75*d)^2
// or not, by which term it stores first. Robosolve's answers have no such float.)
inline ex randomExpression(std::mt19937& rng, const std::map<std::string, ex>& syms, int depth, bool floats = true) {
  auto pick = [&](int n) { return static_cast<int>(rng() % static_cast<unsigned>(n)); };
  auto leaf = [&]() -> ex {
    switch (pick(4)) {
      case 0: return GiNaC::numeric(pick(7) - 3, 1 + pick(3));
      default: return std::next(syms.begin(), pick(static_cast<int>(syms.size())))->second;
    }
  };
  if (depth == 0) return leaf();
  switch (pick(6)) {
    case 0:
    case 1: {
      ex s = 0;
      for (int i = 0, n = 2 + pick(3); i < n; ++i) s += GiNaC::numeric(pick(9) - 4, 1 + pick(2)) * randomExpression(rng, syms, depth - 1, floats);
      return s;
    }
    case 2: {
      ex p = GiNaC::numeric(pick(5) - 2 == 0 ? 1 : pick(5) - 2, 1 + pick(2));
      for (int i = 0, n = 2 + pick(2); i < n; ++i) p *= randomExpression(rng, syms, depth - 1, floats);
      return p;
    }
    case 3: {
      return pow(randomExpression(rng, syms, depth - 1, false) + leaf() - leaf(), pick(5) - 2);
    }
    case 4: return (pick(2) ? GiNaC::sin(randomExpression(rng, syms, depth - 1, floats)) : GiNaC::cos(leaf() - leaf())) * leaf();
    default: return (floats ? ex(0.25 * (pick(9) - 4)) : ex(GiNaC::numeric(pick(9) - 4, 4))) * leaf() + leaf();
  }
}

// Symbols made in the given order, after `shift` other symbols (serial numbers differ between sets).
inline std::map<std::string, ex> symbolsMadeIn(const std::vector<std::string>& order, int shift) {
  std::vector<GiNaC::symbol> padding;
  for (int i = 0; i < shift; ++i) padding.emplace_back("pad");
  std::map<std::string, ex> syms;
  for (const auto& name : order) syms.emplace(name, GiNaC::symbol(name));
  return syms;
}

// The expression over new symbols of the same names, made in reverse order of names (so GiNaC stores
// its sums and products in another order).
inline ex withSymbolsMadeAgain(const ex& e) {
  std::map<std::string, ex> old;
  for (auto it = e.preorder_begin(); it != e.preorder_end(); ++it)
    if (GiNaC::is_exactly_a<GiNaC::symbol>(*it)) old.emplace(GiNaC::ex_to<GiNaC::symbol>(*it).get_name(), *it);
  GiNaC::exmap fresh;
  for (auto it = old.rbegin(); it != old.rend(); ++it) fresh[it->second] = GiNaC::symbol(it->first);
  return e.subs(fresh);
}

}  // namespace robosolve::testing
