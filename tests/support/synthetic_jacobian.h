// Random sparse Jacobians with the block structure of the Gauss-Lobatto transcription
// (paper Sec. 5.5, Fig. 10): per segment 26 rows coupled to that segment's 28 variables and
// the next node's 9 (state 6 + control 3), plus 6 + 6 boundary rows. For tests and benches.
#pragma once

#include <Eigen/SparseCore>
#include <random>
#include <vector>

#include "sailtraj/solver/nonlinear_system.h"

namespace sailtraj {

struct SyntheticJacobianShape {
  static constexpr int kRowsPerSegment = 26;
  static constexpr int kVariablesPerSegment = 28;
  static constexpr int kNodeVariables = 9;
  static constexpr int kBoundaryRows = 6;  // at each end
  static int Rows(int segments) { return kRowsPerSegment * segments + 2 * kBoundaryRows; }
  static int Cols(int segments) { return kVariablesPerSegment * segments + kNodeVariables; }
};

// fill: probability that an entry of a coupling block is non-zero (paper: 26,959 non-zeros
// at 50 nodes ~ 0.57). Each row also gets one dominant entry on its own variable, the own
// variables all distinct (a matching), so J has full row rank for generic values.
// segments >= 2 (one segment has more rows than variables).
inline SparseMatrixd MakeSyntheticTranscriptionJacobian(int segments, double fill, unsigned seed) {
  using Shape = SyntheticJacobianShape;
  const int rows = Shape::Rows(segments);
  const int cols = Shape::Cols(segments);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> value(-1.0, 1.0);
  std::bernoulli_distribution present(fill);
  std::vector<Eigen::Triplet<double>> triplets;
  auto add_row = [&](int row, int col_begin, int col_count, int own_col) {
    for (int c = col_begin; c < col_begin + col_count; ++c) {
      if (c == own_col) {
        triplets.emplace_back(row, c, 2.0 + value(rng));  // |own| in [1, 3]
      } else if (present(rng)) {
        triplets.emplace_back(row, c, value(rng));
      }
    }
  };
  // Departure constraints c_1 on the first node (first 9 variables).
  for (int k = 0; k < Shape::kBoundaryRows; ++k) add_row(k, 0, Shape::kNodeVariables, k);
  for (int s = 0; s < segments; ++s) {
    const int row0 = Shape::kBoundaryRows + s * Shape::kRowsPerSegment;
    const int col0 = s * Shape::kVariablesPerSegment;
    // Own variables: c_1 owns the first node's 0..5; segment s owns its variables 6..31
    // (into the next node), the last segment 4..29 so that c_n can own the last node's 2..7.
    const int offset = s == segments - 1 ? 4 : 6;
    for (int k = 0; k < Shape::kRowsPerSegment; ++k) {
      add_row(row0 + k, col0, Shape::kVariablesPerSegment + Shape::kNodeVariables,
              col0 + offset + k);
    }
  }
  // Arrival constraints c_n on the last node.
  const int last_row0 = Shape::kBoundaryRows + segments * Shape::kRowsPerSegment;
  const int last_col0 = segments * Shape::kVariablesPerSegment;
  for (int k = 0; k < Shape::kBoundaryRows; ++k) {
    add_row(last_row0 + k, last_col0, Shape::kNodeVariables, last_col0 + 2 + k);
  }
  SparseMatrixd j(rows, cols);
  j.setFromTriplets(triplets.begin(), triplets.end());
  j.makeCompressed();
  return j;
}

}  // namespace sailtraj
