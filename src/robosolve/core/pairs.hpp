#pragma once
// A GiNaC sum or product as GiNaC stores it: (rest, coeff) pairs and an overall numeric coefficient
//   add:  overall + sum_i coeff_i * rest_i        mul:  overall * prod_i rest_i ^ coeff_i
// ex::op(i) rebuilds each pair as a new expression (an allocation per term); traversals that only read
// the terms (printing, looking for a complex number) read the pairs in place instead.
#include <ginac/ginac.h>

namespace robosolve::core {

struct ExpairSeqParts : GiNaC::expairseq {
  static const GiNaC::epvector& pairs(const GiNaC::expairseq& s) { return s.*(&ExpairSeqParts::seq); }
  static const GiNaC::ex& overall(const GiNaC::expairseq& s) { return s.*(&ExpairSeqParts::overall_coeff); }
};

/// The pairs of a sum or product (see above).
inline const GiNaC::epvector& pairsOf(const GiNaC::expairseq& s) { return ExpairSeqParts::pairs(s); }
/// Its overall coefficient: 0 for a sum without constant term, 1 for a product without number factor.
inline const GiNaC::ex& overallCoeffOf(const GiNaC::expairseq& s) { return ExpairSeqParts::overall(s); }

}  // namespace robosolve::core
