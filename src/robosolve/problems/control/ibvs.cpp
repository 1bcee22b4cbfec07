// ibvs: the interaction matrix of a point feature (u, v) at depth Z with focal length lam,
//   J_p = [[-lam/Z, 0, u/Z, u v/lam, -(lam^2 + u^2)/lam, v], [0, -lam/Z, v/Z, (lam^2 + v^2)/lam, -u v/lam, -u]],
// so that (du, dv) = J_p (V, Omega) in the camera frame; k features stacked (2k x 6) or averaged (the barycenter);
// the command V = k J^# (s_d - s) (J^# the pseudoinverse) makes s_dot = k J J^# (s_d - s).
#include <random>

#include <Eigen/Dense>
#include <fmt/format.h>

#include "robosolve/core/error.hpp"
#include "robosolve/problems/control/laws.hpp"

namespace robosolve::control {

namespace {

std::vector<ex> pointJacobian(const Feature& f, const ex& lam) {
  const ex& u = f.u;
  const ex& v = f.v;
  const ex& Z = f.Z;
  return {-lam / Z, 0, u / Z, u * v / lam, -(GiNaC::pow(lam, 2) + GiNaC::pow(u, 2)) / lam, v,
          0, -lam / Z, v / Z, (GiNaC::pow(lam, 2) + GiNaC::pow(v, 2)) / lam, -u * v / lam, -u};
}

// Every symbol without a value gets a random positive number (the rank of a symbolic J at a generic point).
GiNaC::exmap randomPositive(const std::vector<ex>& cells, const core::Values& values, std::mt19937& rng) {
  std::uniform_real_distribution<double> draw(0.3, 1.7);
  GiNaC::exmap at = values.map;
  for (const auto& e : cells)
    for (const auto& s : core::freeSymbols(values.subs(e)))
      if (!at.count(s)) at[s] = draw(rng);
  return at;
}

Eigen::MatrixXd numbersOf(const std::vector<ex>& cells, int rows, const GiNaC::exmap& at) {
  Eigen::MatrixXd m(rows, 6);
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < 6; ++j) {
      double x = 0;
      core::toDouble(cells[static_cast<size_t>(i * 6 + j)].subs(at).evalf(), x);
      m(i, j) = x;
    }
  return m;
}

// A basis of the null space of J (rows x 6) in closed form: r independent rows and pivot columns found at a generic
// point; for each free column j the vector with x_j = 1, the other free entries 0, x_pivot = -A_pp^-1 A_pj.
std::optional<std::vector<std::vector<ex>>> symbolicNullSpace(const std::vector<ex>& J, int rows, const Eigen::MatrixXd& generic) {
  std::vector<int> pr, pc;  // independent rows, pivot columns (greedy, by rank growth)
  const auto rankOf = [&](const std::vector<int>& r, const std::vector<int>& c) {
    Eigen::MatrixXd sub(r.size(), c.size());
    for (size_t i = 0; i < r.size(); ++i)
      for (size_t j = 0; j < c.size(); ++j) sub(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = generic(r[i], c[j]);
    Eigen::FullPivLU<Eigen::MatrixXd> lu(sub);
    lu.setThreshold(1e-9);
    return static_cast<size_t>(lu.rank());
  };
  for (int i = 0; i < rows; ++i) {
    std::vector<int> all(6);
    for (int j = 0; j < 6; ++j) all[static_cast<size_t>(j)] = j;
    std::vector<int> r = pr;
    r.push_back(i);
    if (rankOf(r, all) == r.size()) pr = r;
  }
  for (int j = 0; j < 6 && pc.size() < pr.size(); ++j) {
    std::vector<int> c = pc;
    c.push_back(j);
    if (rankOf(pr, c) == c.size()) pc = c;
  }
  const size_t r = pr.size();
  if (r > 4) return std::nullopt;  // a 5 x 5 symbolic inverse and beyond: too long to read
  GiNaC::matrix A(static_cast<unsigned>(r), static_cast<unsigned>(r));
  for (size_t i = 0; i < r; ++i)
    for (size_t j = 0; j < r; ++j) A(static_cast<unsigned>(i), static_cast<unsigned>(j)) = J[static_cast<size_t>(pr[i] * 6 + pc[j])];
  const GiNaC::matrix Ainv = A.inverse();
  std::vector<std::vector<ex>> basis;
  for (int j = 0; j < 6; ++j) {
    if (std::find(pc.begin(), pc.end(), j) != pc.end()) continue;
    std::vector<ex> v(6, ex(0));
    v[static_cast<size_t>(j)] = 1;
    for (size_t a = 0; a < r; ++a) {
      ex s = 0;
      for (size_t b = 0; b < r; ++b) s += Ainv(static_cast<unsigned>(a), static_cast<unsigned>(b)) * J[static_cast<size_t>(pr[b] * 6 + j)];
      v[static_cast<size_t>(pc[a])] = (-s).normal();
    }
    basis.push_back(v);
  }
  return basis;
}

}  // namespace

void solveIbvs(io::Report& rep, const ControlCase& c) {
  const IbvsLaw& b = *c.ibvs;
  const core::Values& values = c.common.values;
  const std::string sec = "Interaction matrix";
  const int k = static_cast<int>(b.features.size());
  const int rows = b.average ? 2 : 2 * k;
  std::vector<ex> J, s, sd;
  if (b.average) {
    J.assign(12, ex(0));
    for (const auto& f : b.features) {
      const auto Jp = pointJacobian(f, b.focal);
      for (size_t i = 0; i < 12; ++i) J[i] += Jp[i] / k;
    }
    for (auto& e : J) e = e.normal();
    ex u = 0, v = 0;
    for (const auto& f : b.features) u += f.u / k, v += f.v / k;
    s = {u.normal(), v.normal()};
    if (b.desired) {
      ex ud = 0, vd = 0;
      for (const auto& f : *b.desired) ud += f.u / k, vd += f.v / k;
      sd = {ud.normal(), vd.normal()};
    }
  } else {
    for (size_t i = 0; i < b.features.size(); ++i) {
      const auto Jp = pointJacobian(b.features[i], b.focal);
      J.insert(J.end(), Jp.begin(), Jp.end());
      s.push_back(b.features[i].u);
      s.push_back(b.features[i].v);
      if (b.desired) {
        sd.push_back((*b.desired)[i].u);
        sd.push_back((*b.desired)[i].v);
      }
    }
  }
  rep.section(sec).notes.push_back(b.average ? fmt::format("the mean of the {} point Jacobians J_p (the barycenter feature)", k)
                                             : fmt::format("{} point feature{} stacked: {} x 6", k, k > 1 ? "s" : "", rows));
  rep.add(sec, io::Item{"/features", b.average ? "s (the barycenter)" : "s = (u_1, v_1, ...)", io::Value::exprVector(s), false, ""});
  rep.add(sec, io::Item{"/J", "J", io::Value::exprMatrix(rows, 6, J), false, "rows du, dv; columns V_x, V_y, V_z, Omega_x, Omega_y, Omega_z"});
  std::mt19937 rng(20261225);
  const GiNaC::exmap at = randomPositive(J, values, rng);
  bool numeric = true;
  for (const auto& e : J) numeric = numeric && io::number(e, values).has_value();
  const Eigen::MatrixXd Jn = numbersOf(J, rows, at);
  // beyond these magnitudes the SVD's rank and the pseudoinverse are rounding noise
  if (!Jn.allFinite() || Jn.cwiseAbs().maxCoeff() > 1e12)
    throw NumberOverflowError("the interaction matrix has entries beyond 1e12 (a depth Z near 0, a feature far off, or a focal "
                              "length out of range)");
  if (numeric) rep.add(sec, io::Item{"/J", "J", io::Value::numberMatrix(Jn), true, ""});
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(Jn, Eigen::ComputeFullV);
  const double tol = 1e-9 * std::max(1.0, svd.singularValues().maxCoeff());
  const long rank = (svd.singularValues().array() > tol).count();
  rep.add(sec, io::Item{"/rank", "rank J", io::Value::integer(rank), true, numeric ? "" : "at random positive values of its symbols"});
  rep.add(sec, io::Item{"/null_dim", "dim null(J) = 6 - rank", io::Value::integer(6 - rank), true,
                        6 - rank > 0 ? "camera motions that leave the features still" : ""});
  if (rank < 6) {
    if (numeric) {
      const Eigen::MatrixXd N = svd.matrixV().rightCols(6 - rank).transpose();
      rep.add(sec, io::Item{"/null_space", "a basis of null(J)", io::Value::numberMatrix(N), true, "one twist per row (unit length)"});
    } else if (auto basis = symbolicNullSpace(J, rows, Jn)) {
      std::vector<ex> cells;
      for (const auto& v : *basis) cells.insert(cells.end(), v.begin(), v.end());
      rep.add(sec, io::Item{"/null_space", "a basis of null(J)", io::Value::exprMatrix(static_cast<int>(basis->size()), 6, cells), false,
                            "one twist per row"});
    } else {
      rep.section(sec).notes.push_back("null(J) has no closed form here (rank above 4: too long to read): give every symbol a "
                                       "number for a numeric basis");
    }
  }
  if (b.twist) {
    std::vector<ex> rate;
    for (int i = 0; i < rows; ++i) {
      ex r = 0;
      for (int j = 0; j < 6; ++j) r += J[static_cast<size_t>(i * 6 + j)] * (*b.twist)[static_cast<size_t>(j)];
      rate.push_back(r.normal());
    }
    rep.add(sec, io::Item{"/feature_rate", "s_dot = J (V, Omega)", io::Value::exprVector(rate), false, ""});
    if (auto n = io::numbers(rate, values)) rep.add(sec, io::Item{"/feature_rate", "s_dot = J (V, Omega)", io::Value::numberVector(*n), true, ""});
  }
  if (!sd.empty()) {
    const std::string law = "Visual servoing command";
    rep.section(law).notes.push_back("V = k J^# (s_d - s), J^# the pseudoinverse: s_dot = -k J J^# (s - s_d)");
    std::vector<ex> err;
    for (size_t i = 0; i < s.size(); ++i) err.push_back((sd[i] - s[i]).normal());
    rep.add(law, io::Item{"/feature_error", "s_d - s", io::Value::exprVector(err), false, ""});
    rep.add(law, io::Item{"/gain", "k", io::Value::expr(b.gain), false, "(1 when not given)"});
    const auto en = io::numbers(err, values);
    const auto gain = io::number(b.gain, values);
    if (!numeric || !en || !gain) {
      rep.section(law).notes.push_back("the command is given with numbers for J, s_d - s and k (the pseudoinverse of a symbolic J is too long)");
      return;
    }
    const Eigen::VectorXd V = *gain * Jn.completeOrthogonalDecomposition().pseudoInverse() * *en;
    rep.add(law, io::Item{"/twist_command", "V = k J^# (s_d - s)", io::Value::numberVector(V), true, "(V, Omega) in the camera frame"});
  }
}

}  // namespace robosolve::control
