#include "sailtraj/solver/internal/normal_matrix.h"

#include <algorithm>
#include <cstring>

namespace sailtraj {

void RowOrderMap::Build(const SparseMatrixd& jacobian) {
  rows = static_cast<int>(jacobian.rows());
  cols = static_cast<int>(jacobian.cols());
  const int nnz = static_cast<int>(jacobian.nonZeros());
  const int* outer = jacobian.outerIndexPtr();
  const int* inner = jacobian.innerIndexPtr();
  row_ptr.assign(rows + 1, 0);
  for (int p = 0; p < nnz; ++p) ++row_ptr[inner[p] + 1];
  for (int r = 0; r < rows; ++r) row_ptr[r + 1] += row_ptr[r];
  col_index.resize(nnz);
  csc_position.resize(nnz);
  std::vector<int> next(row_ptr.begin(), row_ptr.end() - 1);
  // Columns visited in increasing order, so each row's entries come out sorted
  // by column.
  for (int c = 0; c < cols; ++c) {
    for (int p = outer[c]; p < outer[c + 1]; ++p) {
      const int k = next[inner[p]]++;
      col_index[k] = c;
      csc_position[k] = p;
    }
  }
}

bool SamePattern(const SparseMatrixd& a, const SparseMatrixd& b) {
  if (a.rows() != b.rows() || a.cols() != b.cols() || a.nonZeros() != b.nonZeros()) {
    return false;
  }
  if (!a.isCompressed() || !b.isCompressed()) return false;
  const size_t outer_bytes = sizeof(int) * (a.outerSize() + 1);
  const size_t inner_bytes = sizeof(int) * a.nonZeros();
  return std::memcmp(a.outerIndexPtr(), b.outerIndexPtr(), outer_bytes) == 0 &&
         std::memcmp(a.innerIndexPtr(), b.innerIndexPtr(), inner_bytes) == 0;
}

void NormalMatrixBuilder::Analyze(const SparseMatrixd& jacobian, Storage storage) {
  storage_ = storage;
  size_ = static_cast<int>(jacobian.rows());
  row_order_.Build(jacobian);
  const int m = size_;
  const int nnz = static_cast<int>(jacobian.nonZeros());
  const int* outer = jacobian.outerIndexPtr();
  const int* inner = jacobian.innerIndexPtr();

  col_end_.resize(nnz);
  for (int k = 0; k < nnz; ++k) col_end_[k] = outer[row_order_.col_index[k] + 1];

  // Lower triangle: column i of A holds rows r >= i sharing a column of J with
  // row i. In column c of J (rows sorted), the entries at or below row i start
  // at csc_position[k].
  lower_col_ptr_.assign(m + 1, 0);
  lower_row_index_.clear();
  std::vector<int> marker(m, -1);
  for (int i = 0; i < m; ++i) {
    const size_t start = lower_row_index_.size();
    for (int k = row_order_.row_ptr[i]; k < row_order_.row_ptr[i + 1]; ++k) {
      for (int q = row_order_.csc_position[k]; q < col_end_[k]; ++q) {
        const int r = inner[q];
        if (marker[r] != i) {
          marker[r] = i;
          lower_row_index_.push_back(r);
        }
      }
    }
    std::sort(lower_row_index_.begin() + start, lower_row_index_.end());
    lower_col_ptr_[i + 1] = static_cast<int>(lower_row_index_.size());
  }
  work_.assign(m, 0.0);

  if (storage_ == Storage::kLower) {
    col_ptr_ = lower_col_ptr_;
    row_index_ = lower_row_index_;
    values_.assign(row_index_.size(), 0.0);
    lower_values_.clear();
    full_from_lower_.clear();
    return;
  }
  lower_values_.assign(lower_row_index_.size(), 0.0);
  // Full storage: lower entry (r, i) also appears at (i, r) when r != i. Column
  // c of the full matrix gets rows i < c from lower columns i < c (visited in
  // increasing i), then its own lower column, so row indices come out sorted.
  std::vector<int> count(m, 0);
  for (int i = 0; i < m; ++i) {
    for (int p = lower_col_ptr_[i]; p < lower_col_ptr_[i + 1]; ++p) {
      const int r = lower_row_index_[p];
      ++count[i];
      if (r != i) ++count[r];
    }
  }
  col_ptr_.assign(m + 1, 0);
  for (int c = 0; c < m; ++c) col_ptr_[c + 1] = col_ptr_[c] + count[c];
  row_index_.assign(col_ptr_[m], 0);
  full_from_lower_.assign(col_ptr_[m], 0);
  std::vector<int> next(col_ptr_.begin(), col_ptr_.end() - 1);
  // Upper parts first (rows i < c), in increasing i, then append lower parts
  // afterwards.
  for (int i = 0; i < m; ++i) {
    for (int p = lower_col_ptr_[i]; p < lower_col_ptr_[i + 1]; ++p) {
      const int r = lower_row_index_[p];
      if (r == i) continue;
      const int t = next[r]++;  // entry (i, r): column r, row i < r
      row_index_[t] = i;
      full_from_lower_[t] = p;
    }
    // Column i's upper entries come only from lower columns i' < i, all visited
    // already.
    for (int p = lower_col_ptr_[i]; p < lower_col_ptr_[i + 1]; ++p) {
      const int t = next[i]++;
      row_index_[t] = lower_row_index_[p];
      full_from_lower_[t] = p;
    }
  }
  values_.assign(row_index_.size(), 0.0);
}

void NormalMatrixBuilder::Compute(const SparseMatrixd& jacobian) {
  const double* jx = jacobian.valuePtr();
  const int* inner = jacobian.innerIndexPtr();
  const int m = size_;
  double* w = work_.data();
  // kLower writes straight into the output; kFull goes through the lower
  // triangle.
  double* lower = storage_ == Storage::kLower ? values_.data() : lower_values_.data();
  for (int i = 0; i < m; ++i) {
    // Column i of the lower triangle: sum over J's columns c in row i of J(i,c)
    // * J(r>=i, c).
    for (int k = row_order_.row_ptr[i]; k < row_order_.row_ptr[i + 1]; ++k) {
      const int p = row_order_.csc_position[k];
      const double v = jx[p];
      const int end = col_end_[k];
      for (int q = p; q < end; ++q) w[inner[q]] += v * jx[q];
    }
    for (int t = lower_col_ptr_[i]; t < lower_col_ptr_[i + 1]; ++t) {
      const int r = lower_row_index_[t];
      lower[t] = w[r];
      w[r] = 0.0;
    }
  }
  if (storage_ == Storage::kFull) {
    const int n = static_cast<int>(values_.size());
    for (int t = 0; t < n; ++t) values_[t] = lower_values_[full_from_lower_[t]];
  }
}

SparseMatrixd NormalMatrixBuilder::ToSparse() const {
  SparseMatrixd a(size_, size_);
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(values_.size());
  for (int c = 0; c < size_; ++c) {
    for (int p = col_ptr_[c]; p < col_ptr_[c + 1]; ++p) {
      triplets.emplace_back(row_index_[p], c, values_[p]);
    }
  }
  a.setFromTriplets(triplets.begin(), triplets.end());
  return a;
}

}  // namespace sailtraj
