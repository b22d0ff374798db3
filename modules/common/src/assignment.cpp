#include "odamot/common/assignment.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace odamot {
namespace {

// Shortest-augmenting-path Hungarian for n <= m (rows <= cols), with
// potentials u (rows) and v (cols). 1-based internally; column 0 is the root.
Assignment solveWide(const Eigen::MatrixXd& a) {
  const int n = static_cast<int>(a.rows()), m = static_cast<int>(a.cols());
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> u(n + 1, 0), v(m + 1, 0), minv(m + 1);
  std::vector<int> p(m + 1, 0), way(m + 1, 0);
  std::vector<char> used(m + 1);
  for (int i = 1; i <= n; ++i) {
    p[0] = i;
    int j0 = 0;
    std::fill(minv.begin(), minv.end(), inf);
    std::fill(used.begin(), used.end(), 0);
    do {
      used[j0] = 1;
      const int i0 = p[j0];
      double delta = inf;
      int j1 = 0;
      for (int j = 1; j <= m; ++j) {
        if (used[j]) continue;
        const double cur = a(i0 - 1, j - 1) - u[i0] - v[j];
        if (cur < minv[j]) {
          minv[j] = cur;
          way[j] = j0;
        }
        if (minv[j] < delta) {  // strict: the lowest column wins ties
          delta = minv[j];
          j1 = j;
        }
      }
      for (int j = 0; j <= m; ++j) {
        if (used[j]) {
          u[p[j]] += delta;
          v[j] -= delta;
        } else {
          minv[j] -= delta;
        }
      }
      j0 = j1;
    } while (p[j0] != 0);
    do {
      const int j1 = way[j0];
      p[j0] = p[j1];
      j0 = j1;
    } while (j0 != 0);
  }
  Assignment result;
  result.row_to_col.assign(n, -1);
  result.col_to_row.assign(m, -1);
  for (int j = 1; j <= m; ++j) {
    if (p[j] != 0) {
      result.row_to_col[p[j] - 1] = j - 1;
      result.col_to_row[j - 1] = p[j] - 1;
      result.total_cost += a(p[j] - 1, j - 1);
    }
  }
  return result;
}

}  // namespace

Assignment solveAssignment(const Eigen::MatrixXd& cost) {
  if (!cost.allFinite()) {
    throw std::invalid_argument("solveAssignment: the cost matrix has non-finite entries");
  }
  if (cost.rows() == 0 || cost.cols() == 0) {
    Assignment empty;
    empty.row_to_col.assign(cost.rows(), -1);
    empty.col_to_row.assign(cost.cols(), -1);
    return empty;
  }
  if (cost.rows() <= cost.cols()) return solveWide(cost);
  Assignment t = solveWide(cost.transpose());
  return {t.col_to_row, t.row_to_col, t.total_cost};
}

std::vector<std::pair<int, int>> matchWithGate(const Eigen::MatrixXd& cost, double max_cost) {
  if (!cost.allFinite()) {
    throw std::invalid_argument("matchWithGate: the cost matrix has non-finite entries");
  }
  std::vector<std::pair<int, int>> pairs;
  if (cost.size() == 0) return pairs;
  const Eigen::Array<bool, Eigen::Dynamic, Eigen::Dynamic> allowed = cost.array() <= max_cost;
  if (!allowed.any()) return pairs;
  // A forbidden cost larger than any sum of allowed costs makes the solver
  // first minimise the number of forbidden pairs, i.e. maximise allowed ones.
  const double span = (cost.array().abs() * allowed.cast<double>()).maxCoeff() + 1.0;
  const double forbidden = span * 2.0 * (static_cast<double>(std::min(cost.rows(), cost.cols())) + 1.0);
  const Eigen::MatrixXd gated = allowed.select(cost, forbidden);
  const Assignment a = solveAssignment(gated);
  for (int r = 0; r < static_cast<int>(a.row_to_col.size()); ++r) {
    const int c = a.row_to_col[r];
    if (c >= 0 && allowed(r, c)) pairs.emplace_back(r, c);
  }
  return pairs;
}

}  // namespace odamot
