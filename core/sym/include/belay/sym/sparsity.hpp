// belay::sym::Sparsity — the structural nonzero pattern of a matrix.
//
// The one sparse format used throughout belay: compressed column storage
// (CCS). colind has cols+1 entries; the nonzeros of column j are
// row[colind[j]] .. row[colind[j+1]-1], rows strictly increasing within a
// column. A sparse value is a pattern plus its nonzeros in this order, so a
// dense pattern is simply column-major storage. Triplets (row_of_nz(),
// col_of_nz()) give the same order for solvers that want coordinates.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace belay::sym {

class Sparsity {
 public:
  // 0 x 0.
  Sparsity() : colind_{0} {}
  // Validated CCS; throws std::invalid_argument on inconsistent data.
  Sparsity(int rows, int cols, std::vector<int> colind, std::vector<int> row);

  static Sparsity dense(int rows, int cols);
  static Sparsity dense_vector(int n) { return dense(n, 1); }
  // rows x cols with no nonzeros.
  static Sparsity empty(int rows, int cols);
  // Dense lower triangle (diagonal included) of an n x n matrix.
  static Sparsity lower(int n);
  // From coordinates in any order; duplicates are merged.
  static Sparsity from_triplets(int rows, int cols, const std::vector<int>& r,
                                const std::vector<int>& c);

  int rows() const noexcept { return rows_; }
  int cols() const noexcept { return cols_; }
  int nnz() const noexcept { return static_cast<int>(row_.size()); }
  long numel() const noexcept { return static_cast<long>(rows_) * cols_; }
  bool is_dense() const noexcept { return nnz() == numel(); }
  bool is_vector() const noexcept { return cols_ == 1; }

  const std::vector<int>& colind() const noexcept { return colind_; }
  const std::vector<int>& row() const noexcept { return row_; }
  // Coordinates of each nonzero, in storage order.
  std::vector<int> row_of_nz() const { return row_; }
  std::vector<int> col_of_nz() const;

  // Index of entry (r, c) in the nonzeros, or -1 if structurally zero.
  int find(int r, int c) const;
  bool has(int r, int c) const { return find(r, c) >= 0; }

  Sparsity transpose() const;
  // The entries on or below the diagonal.
  Sparsity lower_part() const;
  // Union of two patterns of the same shape.
  Sparsity unite(const Sparsity& other) const;

  bool operator==(const Sparsity& other) const = default;

  // "rows x cols, nnz" plus, for small patterns, a picture with '*' and '.'.
  std::string str() const;

 private:
  int rows_ = 0;
  int cols_ = 0;
  std::vector<int> colind_;
  std::vector<int> row_;
};

}  // namespace belay::sym
