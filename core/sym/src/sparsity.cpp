#include "belay/sym/sparsity.hpp"

#include <algorithm>
#include <numeric>
#include <sstream>
#include <stdexcept>

namespace belay::sym {

Sparsity::Sparsity(int rows, int cols, std::vector<int> colind, std::vector<int> row)
    : rows_(rows), cols_(cols), colind_(std::move(colind)), row_(std::move(row)) {
  auto fail = [&](const std::string& why) {
    throw std::invalid_argument("sym::Sparsity(" + std::to_string(rows) + "x" +
                                std::to_string(cols) + "): " + why);
  };
  if (rows < 0 || cols < 0) fail("negative dimension");
  if (static_cast<int>(colind_.size()) != cols + 1) fail("colind must have cols+1 entries");
  if (colind_.front() != 0 || colind_.back() != static_cast<int>(row_.size()))
    fail("colind must start at 0 and end at nnz");
  // colind first, entirely: the row loop below trusts it to stay inside row_.
  for (int j = 0; j < cols; ++j)
    if (colind_[j + 1] < colind_[j]) fail("colind decreases at column " + std::to_string(j));
  for (int j = 0; j < cols; ++j) {
    for (int k = colind_[j]; k < colind_[j + 1]; ++k) {
      if (row_[k] < 0 || row_[k] >= rows)
        fail("row index out of range in column " + std::to_string(j));
      if (k > colind_[j] && row_[k] <= row_[k - 1])
        fail("rows not strictly increasing in column " + std::to_string(j));
    }
  }
}

Sparsity Sparsity::dense(int rows, int cols) {
  std::vector<int> colind(cols + 1), row(static_cast<std::size_t>(rows) * cols);
  for (int j = 0; j <= cols; ++j) colind[j] = j * rows;
  for (int j = 0; j < cols; ++j)
    for (int i = 0; i < rows; ++i) row[static_cast<std::size_t>(j) * rows + i] = i;
  return Sparsity(rows, cols, std::move(colind), std::move(row));
}

Sparsity Sparsity::empty(int rows, int cols) {
  return Sparsity(rows, cols, std::vector<int>(cols + 1, 0), {});
}

Sparsity Sparsity::lower(int n) {
  std::vector<int> colind{0}, row;
  for (int j = 0; j < n; ++j) {
    for (int i = j; i < n; ++i) row.push_back(i);
    colind.push_back(static_cast<int>(row.size()));
  }
  return Sparsity(n, n, std::move(colind), std::move(row));
}

Sparsity Sparsity::from_triplets(int rows, int cols, const std::vector<int>& r,
                                 const std::vector<int>& c) {
  if (r.size() != c.size())
    throw std::invalid_argument("sym::Sparsity::from_triplets: r and c differ in length");
  std::vector<std::pair<int, int>> e(r.size());
  for (std::size_t k = 0; k < r.size(); ++k) {
    if (r[k] < 0 || r[k] >= rows || c[k] < 0 || c[k] >= cols)
      throw std::invalid_argument("sym::Sparsity::from_triplets: entry (" + std::to_string(r[k]) +
                                  "," + std::to_string(c[k]) + ") outside " + std::to_string(rows) +
                                  "x" + std::to_string(cols));
    e[k] = {c[k], r[k]};
  }
  std::sort(e.begin(), e.end());
  e.erase(std::unique(e.begin(), e.end()), e.end());
  std::vector<int> colind(cols + 1, 0), row;
  row.reserve(e.size());
  for (auto& [cc, rr] : e) {
    ++colind[cc + 1];
    row.push_back(rr);
  }
  std::partial_sum(colind.begin(), colind.end(), colind.begin());
  return Sparsity(rows, cols, std::move(colind), std::move(row));
}

std::vector<int> Sparsity::col_of_nz() const {
  std::vector<int> c(row_.size());
  for (int j = 0; j < cols_; ++j)
    for (int k = colind_[j]; k < colind_[j + 1]; ++k) c[k] = j;
  return c;
}

int Sparsity::find(int r, int c) const {
  if (r < 0 || r >= rows_ || c < 0 || c >= cols_) return -1;
  auto b = row_.begin() + colind_[c], e = row_.begin() + colind_[c + 1];
  auto it = std::lower_bound(b, e, r);
  return (it != e && *it == r) ? static_cast<int>(it - row_.begin()) : -1;
}

Sparsity Sparsity::transpose() const {
  return from_triplets(cols_, rows_, col_of_nz(), row_);
}

Sparsity Sparsity::lower_part() const {
  std::vector<int> r, c;
  auto cols = col_of_nz();
  for (std::size_t k = 0; k < row_.size(); ++k)
    if (row_[k] >= cols[k]) {
      r.push_back(row_[k]);
      c.push_back(cols[k]);
    }
  return from_triplets(rows_, cols_, r, c);
}

Sparsity Sparsity::unite(const Sparsity& other) const {
  if (rows_ != other.rows_ || cols_ != other.cols_)
    throw std::invalid_argument("sym::Sparsity::unite: shapes differ");
  auto r = row_, c = col_of_nz();
  auto c2 = other.col_of_nz();
  r.insert(r.end(), other.row_.begin(), other.row_.end());
  c.insert(c.end(), c2.begin(), c2.end());
  return from_triplets(rows_, cols_, r, c);
}

std::string Sparsity::str() const {
  std::ostringstream os;
  os << rows_ << "x" << cols_ << ", nnz " << nnz();
  if (rows_ <= 40 && cols_ <= 80) {
    for (int i = 0; i < rows_; ++i) {
      os << "\n";
      for (int j = 0; j < cols_; ++j) os << (has(i, j) ? '*' : '.');
    }
  }
  return os.str();
}

}  // namespace belay::sym
