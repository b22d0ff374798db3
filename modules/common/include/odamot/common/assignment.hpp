#pragma once

#include <utility>
#include <vector>

#include <Eigen/Core>

namespace odamot {

// Result of a rectangular linear assignment: min(rows, cols) pairs.
struct Assignment {
  std::vector<int> row_to_col;  // -1 for an unassigned row
  std::vector<int> col_to_row;  // -1 for an unassigned column
  double total_cost = 0;
};

// Minimum-cost assignment (Kuhn-Munkres with shortest augmenting paths,
// O(n^2 m)). Every row is assigned when rows <= cols, every column otherwise.
// Ties are broken towards the lowest column index, then the lowest row index,
// so equal inputs always give equal outputs. Costs must be finite.
Assignment solveAssignment(const Eigen::MatrixXd& cost);

// Gated matching: pairs with cost > max_cost are forbidden. Maximises the
// number of allowed pairs, then minimises their total cost (as the KITTI
// devkit's munkres with a 1e9 cost for forbidden pairs does). Returns
// (row, col) pairs sorted by row.
std::vector<std::pair<int, int>> matchWithGate(const Eigen::MatrixXd& cost, double max_cost);

}  // namespace odamot
