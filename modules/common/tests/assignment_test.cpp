#include <algorithm>
#include <numeric>

#include <gtest/gtest.h>

#include "odamot/common/assignment.hpp"
#include "odamot/common/random.hpp"

namespace odamot {
namespace {

// Minimum over all injective maps of the smaller side into the larger one.
double bruteForceCost(const Eigen::MatrixXd& c) {
  const bool wide = c.rows() <= c.cols();
  const Eigen::MatrixXd a = wide ? c : Eigen::MatrixXd(c.transpose());
  std::vector<int> cols(a.cols());
  std::iota(cols.begin(), cols.end(), 0);
  double best = 1e300;
  do {
    double s = 0;
    for (int r = 0; r < a.rows(); ++r) s += a(r, cols[r]);
    best = std::min(best, s);
  } while (std::next_permutation(cols.begin(), cols.end()));
  return best;
}

TEST(Assignment, MatchesBruteForceOnRandomMatrices) {
  Rng rng(7);
  for (int trial = 0; trial < 300; ++trial) {
    const int rows = 1 + static_cast<int>(rng.below(6)), cols = 1 + static_cast<int>(rng.below(6));
    Eigen::MatrixXd c(rows, cols);
    for (int i = 0; i < c.size(); ++i) {
      // Coarse values make ties frequent.
      c.data()[i] = trial % 2 ? static_cast<double>(rng.below(4)) : rng.uniform() * 10 - 3;
    }
    const Assignment a = solveAssignment(c);
    EXPECT_NEAR(a.total_cost, bruteForceCost(c), 1e-9) << "trial " << trial;
    int assigned = 0;
    for (int r = 0; r < rows; ++r) {
      if (a.row_to_col[r] >= 0) {
        ++assigned;
        EXPECT_EQ(a.col_to_row[a.row_to_col[r]], r);
      }
    }
    EXPECT_EQ(assigned, std::min(rows, cols));
  }
}

TEST(Assignment, TiesAreBrokenTheSameWayEveryTime) {
  const Eigen::MatrixXd c = Eigen::MatrixXd::Ones(4, 4);
  const Assignment a = solveAssignment(c);
  const Assignment b = solveAssignment(c);
  EXPECT_EQ(a.row_to_col, b.row_to_col);
  EXPECT_EQ(a.row_to_col, (std::vector<int>{0, 1, 2, 3}));
}

TEST(Assignment, GatedMatchingMaximisesAllowedPairs) {
  // Greedy on the cheapest pair (0,0) would leave row 1 unmatched.
  Eigen::MatrixXd c(2, 2);
  c << 0.1, 0.4, 0.3, 0.9;
  const auto pairs = matchWithGate(c, 0.5);
  ASSERT_EQ(pairs.size(), 2u);
  EXPECT_EQ(pairs[0], std::make_pair(0, 1));
  EXPECT_EQ(pairs[1], std::make_pair(1, 0));
}

TEST(Assignment, GateRemovesForbiddenPairs) {
  Eigen::MatrixXd c(2, 3);
  c << 0.9, 0.8, 0.2, 0.7, 0.95, 0.99;
  const auto pairs = matchWithGate(c, 0.5);
  ASSERT_EQ(pairs.size(), 1u);
  EXPECT_EQ(pairs[0], std::make_pair(0, 2));
  EXPECT_TRUE(matchWithGate(Eigen::MatrixXd::Constant(3, 2, 1.0), 0.5).empty());
  EXPECT_TRUE(matchWithGate(Eigen::MatrixXd(0, 4), 0.5).empty());
}

TEST(Assignment, RejectsNonFiniteCosts) {
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(2, 2);
  c(1, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(solveAssignment(c), std::invalid_argument);
}

}  // namespace
}  // namespace odamot
