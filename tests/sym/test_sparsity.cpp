// Sparsity: construction, validation, queries and pattern algebra.
#include <catch2/catch.hpp>

#include <random>
#include <set>
#include <stdexcept>
#include <utility>
#include <vector>

#include "belay/sym/sparsity.hpp"

using belay::sym::Sparsity;

namespace {
std::set<std::pair<int, int>> entries(const Sparsity& sp) {
  std::set<std::pair<int, int>> s;
  const auto r = sp.row_of_nz();
  const auto c = sp.col_of_nz();
  REQUIRE(r.size() == c.size());
  REQUIRE(static_cast<int>(r.size()) == sp.nnz());
  for (std::size_t k = 0; k < r.size(); ++k) s.insert({r[k], c[k]});
  return s;
}

// Checks the CCS invariants directly.
void check_valid(const Sparsity& sp) {
  REQUIRE(static_cast<int>(sp.colind().size()) == sp.cols() + 1);
  CHECK(sp.colind().front() == 0);
  CHECK(sp.colind().back() == sp.nnz());
  for (int c = 0; c < sp.cols(); ++c) {
    const int b = sp.colind()[static_cast<std::size_t>(c)],
              e = sp.colind()[static_cast<std::size_t>(c) + 1];
    CHECK(b <= e);
    for (int k = b; k < e; ++k) {
      const int r = sp.row()[static_cast<std::size_t>(k)];
      CHECK(r >= 0);
      CHECK(r < sp.rows());
      if (k > b) CHECK(sp.row()[static_cast<std::size_t>(k) - 1] < r);
    }
  }
}
}  // namespace

TEST_CASE("default, dense, empty and lower patterns", "[sparsity]") {
  Sparsity z;
  CHECK(z.rows() == 0);
  CHECK(z.cols() == 0);
  CHECK(z.nnz() == 0);
  CHECK(z.colind() == std::vector<int>{0});

  Sparsity d = Sparsity::dense(3, 2);
  check_valid(d);
  CHECK(d.nnz() == 6);
  CHECK(d.numel() == 6);
  CHECK(d.is_dense());
  CHECK_FALSE(d.is_vector());
  CHECK(d.colind() == std::vector<int>{0, 3, 6});
  CHECK(d.row() == std::vector<int>{0, 1, 2, 0, 1, 2});
  // Dense is column-major: nonzero k is (k % rows, k / rows).
  for (int k = 0; k < 6; ++k) CHECK(d.find(k % 3, k / 3) == k);

  Sparsity v = Sparsity::dense_vector(4);
  CHECK(v.is_vector());
  CHECK(v == Sparsity::dense(4, 1));

  Sparsity e = Sparsity::empty(3, 4);
  check_valid(e);
  CHECK(e.rows() == 3);
  CHECK(e.cols() == 4);
  CHECK(e.nnz() == 0);
  CHECK_FALSE(e.is_dense());
  CHECK_FALSE(e.has(0, 0));

  Sparsity l = Sparsity::lower(3);
  check_valid(l);
  CHECK(l.nnz() == 6);
  CHECK(l.colind() == std::vector<int>{0, 3, 5, 6});
  CHECK(l.row() == std::vector<int>{0, 1, 2, 1, 2, 2});
  CHECK(l.has(2, 0));
  CHECK_FALSE(l.has(0, 2));
  CHECK(Sparsity::dense(3, 3).lower_part() == l);
}

TEST_CASE("explicit CCS construction and validation", "[sparsity]") {
  // [* . *]
  // [. * .]
  Sparsity sp(2, 3, {0, 1, 2, 3}, {0, 1, 0});
  check_valid(sp);
  CHECK(sp.nnz() == 3);
  CHECK(sp.find(0, 0) == 0);
  CHECK(sp.find(1, 1) == 1);
  CHECK(sp.find(0, 2) == 2);
  CHECK(sp.find(1, 0) == -1);
  CHECK(sp.find(0, 1) == -1);
  CHECK(sp.col_of_nz() == std::vector<int>{0, 1, 2});
  CHECK(sp.row_of_nz() == std::vector<int>{0, 1, 0});

  using IA = std::invalid_argument;
  CHECK_THROWS_AS(Sparsity(2, 3, {0, 1, 2}, {0, 1}), IA);         // colind too short
  CHECK_THROWS_AS(Sparsity(2, 3, {1, 1, 2, 3}, {0, 1, 0}), IA);   // does not start at 0
  CHECK_THROWS_AS(Sparsity(2, 3, {0, 2, 1, 3}, {0, 1, 0}), IA);   // decreasing
  CHECK_THROWS_AS(Sparsity(2, 3, {0, 1, 2, 4}, {0, 1, 0}), IA);   // end != nnz
  CHECK_THROWS_AS(Sparsity(2, 3, {0, 1, 2, 3}, {0, 2, 0}), IA);   // row out of range
  CHECK_THROWS_AS(Sparsity(2, 3, {0, 1, 2, 3}, {0, -1, 0}), IA);  // negative row
  CHECK_THROWS_AS(Sparsity(2, 1, {0, 2}, {1, 0}), IA);            // rows not increasing
  CHECK_THROWS_AS(Sparsity(2, 1, {0, 2}, {1, 1}), IA);            // duplicate row
  CHECK_THROWS_AS(Sparsity(-1, 1, {0, 0}, {}), IA);               // negative size
  // colind overshooting nnz in the middle (must be rejected before rows are read).
  CHECK_THROWS_AS(Sparsity(3, 2, {0, 5, 3}, {0, 1, 2}), IA);
  CHECK_THROWS_AS(Sparsity(3, 2, {0, -1, 3}, {0, 1, 2}), IA);
  CHECK_NOTHROW(Sparsity(0, 2, {0, 0, 0}, {}));
}

TEST_CASE("from_triplets sorts and merges duplicates", "[sparsity]") {
  Sparsity sp = Sparsity::from_triplets(3, 3, {2, 0, 1, 2, 0}, {0, 2, 1, 0, 0});
  check_valid(sp);
  CHECK(sp.nnz() == 4);
  CHECK(sp.colind() == std::vector<int>{0, 2, 3, 4});
  CHECK(sp.row() == std::vector<int>{0, 2, 1, 0});
  CHECK(entries(sp) == std::set<std::pair<int, int>>{{0, 0}, {2, 0}, {1, 1}, {0, 2}});
  CHECK(Sparsity::from_triplets(2, 2, {}, {}) == Sparsity::empty(2, 2));
  CHECK_THROWS_AS(Sparsity::from_triplets(2, 2, {0, 1}, {0}), std::invalid_argument);
  CHECK_THROWS_AS(Sparsity::from_triplets(2, 2, {2}, {0}), std::invalid_argument);
  CHECK_THROWS_AS(Sparsity::from_triplets(2, 2, {0}, {-1}), std::invalid_argument);
}

TEST_CASE("transpose, lower_part and unite against a brute-force reference", "[sparsity]") {
  std::mt19937 rng(7);
  std::bernoulli_distribution coin(0.3);
  for (int trial = 0; trial < 20; ++trial) {
    const int rows = 1 + static_cast<int>(rng() % 7), cols = 1 + static_cast<int>(rng() % 7);
    std::vector<int> r1, c1, r2, c2;
    std::set<std::pair<int, int>> s1, s2;
    for (int c = 0; c < cols; ++c)
      for (int r = 0; r < rows; ++r) {
        if (coin(rng)) r1.push_back(r), c1.push_back(c), s1.insert({r, c});
        if (coin(rng)) r2.push_back(r), c2.push_back(c), s2.insert({r, c});
      }
    const Sparsity a = Sparsity::from_triplets(rows, cols, r1, c1);
    const Sparsity b = Sparsity::from_triplets(rows, cols, r2, c2);
    check_valid(a);
    CHECK(entries(a) == s1);
    for (int c = 0; c < cols; ++c)
      for (int r = 0; r < rows; ++r) CHECK(a.has(r, c) == (s1.count({r, c}) == 1));

    const Sparsity at = a.transpose();
    check_valid(at);
    CHECK(at.rows() == cols);
    CHECK(at.cols() == rows);
    std::set<std::pair<int, int>> st;
    for (auto [r, c] : s1) st.insert({c, r});
    CHECK(entries(at) == st);
    CHECK(at.transpose() == a);

    const Sparsity u = a.unite(b);
    check_valid(u);
    std::set<std::pair<int, int>> su = s1;
    su.insert(s2.begin(), s2.end());
    CHECK(entries(u) == su);
    CHECK(u == b.unite(a));

    if (rows == cols) {
      const Sparsity lo = a.lower_part();
      check_valid(lo);
      std::set<std::pair<int, int>> sl;
      for (auto [r, c] : s1)
        if (r >= c) sl.insert({r, c});
      CHECK(entries(lo) == sl);
    }
  }
  CHECK_THROWS_AS(Sparsity::dense(2, 3).unite(Sparsity::dense(3, 2)), std::invalid_argument);
}

TEST_CASE("equality and printing", "[sparsity]") {
  CHECK(Sparsity::dense(2, 2) == Sparsity(2, 2, {0, 2, 4}, {0, 1, 0, 1}));
  CHECK_FALSE(Sparsity::dense(2, 2) == Sparsity::lower(2));
  CHECK_FALSE(Sparsity::empty(2, 3) == Sparsity::empty(3, 2));
  const std::string s = Sparsity::lower(3).str();
  CHECK_THAT(s, Catch::Contains("3") && Catch::Contains("x"));
  CHECK_THAT(s, Catch::Contains("6"));
  CHECK_THAT(s, Catch::Contains("*"));
  CHECK_THAT(s, Catch::Contains("."));
}
