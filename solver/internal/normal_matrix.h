// Forms J J^T for a Jacobian J whose pattern is fixed: the pattern of J J^T and
// the maps are built once per pattern of J (Analyze), each iteration only
// refills values (Compute). Gustavson's row-by-row product driven by a
// precomputed row-order map of J (no search).
#pragma once

#include <vector>

#include "sailtraj/solver/nonlinear_system.h"

namespace sailtraj {

// J's entries in row-major order: row_ptr / col_index describe J as CSR
// (equivalently J^T as CSC) and csc_position[k] is the index into J.valuePtr()
// of the k-th row-major entry.
struct RowOrderMap {
  int rows = 0;
  int cols = 0;
  std::vector<int> row_ptr;       // size rows + 1
  std::vector<int> col_index;     // size nnz
  std::vector<int> csc_position;  // size nnz
  void Build(const SparseMatrixd& jacobian);
};

// True when a and b (both compressed) have identical dimensions and sparsity
// patterns.
bool SamePattern(const SparseMatrixd& a, const SparseMatrixd& b);

class NormalMatrixBuilder {
 public:
  enum class Storage {
    kLower,  // lower triangle incl. diagonal (CHOLMOD stype = -1)
    kFull,   // both triangles (UMFPACK)
  };

  // Builds the pattern of A = J J^T (rows x rows, compressed column storage
  // with sorted row indices) and the value maps for J's pattern. Values of J
  // are ignored.
  void Analyze(const SparseMatrixd& jacobian, Storage storage);
  // Refills A's values from J's values; J must have the analysed pattern.
  void Compute(const SparseMatrixd& jacobian);

  Storage storage() const { return storage_; }
  int size() const { return size_; }
  int nonzeros() const { return static_cast<int>(row_index_.size()); }
  // Compressed column arrays of A (mutable pointers for C backends that take
  // non-const).
  int* col_ptr() { return col_ptr_.data(); }
  int* row_index() { return row_index_.data(); }
  double* values() { return values_.data(); }
  const RowOrderMap& row_order() const { return row_order_; }
  // A as an Eigen sparse matrix (a copy; for tests).
  SparseMatrixd ToSparse() const;

 private:
  Storage storage_ = Storage::kLower;
  int size_ = 0;
  RowOrderMap row_order_;
  std::vector<int> col_end_;  // per row-major entry k: J.outerIndexPtr()[col_index[k] + 1]
  // Lower triangle of A (always computed).
  std::vector<int> lower_col_ptr_;
  std::vector<int> lower_row_index_;
  std::vector<double> lower_values_;
  // Output A (aliases the lower arrays' content when storage_ == kLower).
  std::vector<int> col_ptr_;
  std::vector<int> row_index_;
  std::vector<double> values_;
  std::vector<int> full_from_lower_;  // kFull: values_[p] =
                                      // lower_values_[full_from_lower_[p]]
  std::vector<double> work_;          // dense accumulator, size rows, kept zero between rows
};

}  // namespace sailtraj
