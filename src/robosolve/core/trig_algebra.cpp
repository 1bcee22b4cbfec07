#include "robosolve/core/trig_algebra.hpp"

#include <map>
#include <stdexcept>

namespace robosolve::core {

TrigMatrix multiply(const TrigMatrix& X, const TrigMatrix& Y) {
  if (X.cols != Y.rows) throw std::invalid_argument("multiply: inner sizes differ");
  const int n = X.data.empty() ? Y.data.front().angles() : X.data.front().angles();
  TrigMatrix out(X.rows, Y.cols, n);
  for (int i = 0; i < X.rows; ++i)
    for (int j = 0; j < Y.cols; ++j) {
      TrigPoly::Builder b(n);
      for (int k = 0; k < X.cols; ++k)
        if (!X(i, k).isZero() && !Y(k, j).isZero()) b.add(X(i, k) * Y(k, j));
      out(i, j) = b.build();
    }
  return out;
}

TrigMatrix transpose(const TrigMatrix& X) {
  TrigMatrix out(X.cols, X.rows, X.data.empty() ? 0 : X.data.front().angles());
  for (int i = 0; i < X.rows; ++i)
    for (int j = 0; j < X.cols; ++j) out(j, i) = X(i, j);
  return out;
}

TrigMatrix stackRows(const TrigMatrix& X, const TrigMatrix& Y) {
  if (X.cols != Y.cols) throw std::invalid_argument("stackRows: column counts differ");
  TrigMatrix out;
  out.rows = X.rows + Y.rows;
  out.cols = X.cols;
  out.data = X.data;
  out.data.insert(out.data.end(), Y.data.begin(), Y.data.end());
  return out;
}

TrigMatrix columns(const TrigMatrix& X, int from, int count) {
  TrigMatrix out(X.rows, count, X.data.front().angles());
  for (int i = 0; i < X.rows; ++i)
    for (int j = 0; j < count; ++j) out(i, j) = X(i, from + j);
  return out;
}

TrigMatrix rowMatrix(const std::vector<TrigPoly>& row) {
  TrigMatrix out;
  out.rows = 1;
  out.cols = static_cast<int>(row.size());
  out.data = row;
  return out;
}

TrigMatrix columnMatrix(const std::vector<TrigPoly>& v) {
  TrigMatrix out = rowMatrix(v);
  std::swap(out.rows, out.cols);
  return out;
}

std::vector<TrigPoly> columnOf(const TrigMatrix& X, int j) {
  std::vector<TrigPoly> out;
  for (int i = 0; i < X.rows; ++i) out.push_back(X(i, j));
  return out;
}

TrigMatrix scaled(const TrigMatrix& X, const ex& factor) {
  TrigMatrix out = X;
  for (auto& p : out.data) p = p.scaled(factor);
  return out;
}

TrigMatrix operator+(const TrigMatrix& X, const TrigMatrix& Y) {
  if (X.rows != Y.rows || X.cols != Y.cols) throw std::invalid_argument("matrix sum: sizes differ");
  TrigMatrix out = X;
  for (size_t e = 0; e < out.data.size(); ++e) out.data[e] += Y.data[e];
  return out;
}

TrigMatrix operator-(const TrigMatrix& X, const TrigMatrix& Y) { return X + scaled(Y, -1); }

bool isZero(const TrigMatrix& X) {
  for (const auto& p : X.data)
    if (!p.isZero()) return false;
  return true;
}

namespace {

// det of the submatrix of rows [row, n) and the columns in `cols` (a bit mask), memoized on the mask.
TrigPoly minorDet(const TrigMatrix& X, int row, unsigned cols, std::map<unsigned, TrigPoly>& memo) {
  const int n = X.rows;
  if (row == n) return TrigPoly::constant(X.data.front().angles(), 1);
  auto it = memo.find(cols);
  if (it != memo.end()) return it->second;
  TrigPoly::Builder b(X.data.front().angles());
  int sign = 1;
  for (int j = 0; j < n; ++j) {
    if (!(cols & (1u << j))) continue;
    if (!X(row, j).isZero()) {
      TrigPoly sub = minorDet(X, row + 1, cols & ~(1u << j), memo);
      if (!sub.isZero()) b.add(X(row, j) * sub, sign);
    }
    sign = -sign;
  }
  return memo.emplace(cols, b.build()).first->second;
}

TrigMatrix withoutRowCol(const TrigMatrix& X, int r, int c) {
  TrigMatrix out(X.rows - 1, X.cols - 1, X.data.front().angles());
  for (int i = 0, oi = 0; i < X.rows; ++i) {
    if (i == r) continue;
    for (int j = 0, oj = 0; j < X.cols; ++j) {
      if (j == c) continue;
      out(oi, oj++) = X(i, j);
    }
    ++oi;
  }
  return out;
}

}  // namespace

TrigPoly determinant(const TrigMatrix& X) {
  if (X.rows != X.cols) throw std::invalid_argument("determinant: not square");
  if (X.rows > 12) throw std::invalid_argument("determinant: more than 12 rows");
  std::map<unsigned, TrigPoly> memo;
  return minorDet(X, 0, (1u << X.rows) - 1, memo);
}

TrigMatrix adjugate(const TrigMatrix& X) {
  const int n = X.rows;
  const int angles = X.data.front().angles();
  TrigMatrix out(n, n, angles);
  if (n == 1) {
    out(0, 0) = TrigPoly::constant(angles, 1);
    return out;
  }
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      TrigPoly m = determinant(withoutRowCol(X, j, i));
      out(i, j) = (i + j) % 2 ? -m : m;
    }
  return out;
}

TrigMatrix jacobian(const std::vector<TrigPoly>& h, const std::vector<bool>& inCoefficients) {
  const int n = static_cast<int>(inCoefficients.size());
  TrigMatrix out(static_cast<int>(h.size()), n, n);
  for (size_t i = 0; i < h.size(); ++i)
    for (int j = 0; j < n; ++j) out(static_cast<int>(i), j) = h[i].diff(j, q(j), inCoefficients[j]);
  return out;
}

TrigMatrix timeDerivative(const TrigMatrix& X, const std::vector<bool>& inCoefficients) {
  const int n = static_cast<int>(inCoefficients.size());
  TrigMatrix out(X.rows, X.cols, n);
  for (size_t e = 0; e < X.data.size(); ++e) {
    TrigPoly::Builder b(n);
    for (int k = 0; k < n; ++k) b.addTimesRate(X.data[e].diff(k, q(k), inCoefficients[k]), k);
    out.data[e] = b.build();
  }
  return out;
}

std::vector<TrigPoly> timesRates(const TrigMatrix& X) {
  const int n = X.data.front().angles();
  std::vector<TrigPoly> out;
  for (int i = 0; i < X.rows; ++i) {
    TrigPoly::Builder b(n);
    for (int j = 0; j < X.cols; ++j) b.addTimesRate(X(i, j), j);
    out.push_back(b.build());
  }
  return out;
}

}  // namespace robosolve::core
