// The small dense solves of engine/dense_lu.hpp and the block Thomas solve of
// engine/block_thomas.hpp against Eigen's dense decompositions.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>
#include <vector>

#include "engine/block_thomas.hpp"
#include "engine/dense_lu.hpp"

namespace snake {
namespace {

Eigen::MatrixXd random_matrix(std::mt19937_64& rng, int r, int c) {
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  Eigen::MatrixXd A(r, c);
  for (int j = 0; j < c; ++j)
    for (int i = 0; i < r; ++i) A(i, j) = U(rng);
  return A;
}

TEST(EngineDenseSolves, LuSolvesWithPartialPivoting) {
  std::mt19937_64 rng(3);
  for (int m : {1, 2, 5, 12}) {
    const int lda = m + 3;  // a leading dimension larger than m
    Eigen::MatrixXd A = random_matrix(rng, m, m);
    if (m > 1) A(0, 0) = 0.0;  // needs a row swap
    Eigen::MatrixXd store = Eigen::MatrixXd::Zero(lda, m);
    store.topRows(m) = A;
    std::vector<int> piv(static_cast<std::size_t>(m));
    ASSERT_TRUE(lu_factor(store.data(), lda, m, piv.data())) << m;
    const Eigen::VectorXd b = random_matrix(rng, m, 1);
    Eigen::VectorXd x = b;
    lu_solve(store.data(), lda, m, piv.data(), x.data());
    EXPECT_LE((A * x - b).norm(), 1e-12 * (1.0 + b.norm())) << m;
  }
  Eigen::Matrix2d singular;
  singular << 1.0, 2.0, 2.0, 4.0;
  int piv[2];
  EXPECT_FALSE(lu_factor(singular.data(), 2, 2, piv));
}

TEST(EngineDenseSolves, FourByFourInverses) {
  std::mt19937_64 rng(5);
  for (int trial = 0; trial < 100; ++trial) {
    Eigen::Matrix4d D = random_matrix(rng, 4, 4);
    D(0, 0) = 0.0;  // Gauss-Jordan without pivoting would divide by zero
    EXPECT_LE((pivoted_inverse4(D) * D - Eigen::Matrix4d::Identity()).norm(), 1e-9 * D.norm());
    const Eigen::Matrix4d B = random_matrix(rng, 4, 4);
    const Eigen::Matrix4d S = B * B.transpose() + 0.1 * Eigen::Matrix4d::Identity();
    EXPECT_LE((spd_inverse4(S) * S - Eigen::Matrix4d::Identity()).norm(), 1e-9);
  }
}

// A random block-tridiagonal system (diagonally dominant blocks) against a dense LU.
TEST(EngineDenseSolves, BlockThomasMatchesDenseSolve) {
  std::mt19937_64 rng(7);
  for (int nj : {1, 2, 3, 10}) {
    std::vector<Eigen::Matrix4d> diag, lower, upper;
    for (int j = 0; j < nj; ++j) {
      diag.push_back(Eigen::Matrix4d(random_matrix(rng, 4, 4)) + 6.0 * Eigen::Matrix4d::Identity());
      lower.push_back(random_matrix(rng, 4, 4));  // A_(j,j-1), unused for j = 0
      upper.push_back(random_matrix(rng, 4, 4));  // A_(j,j+1), unused for the last
    }
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(4 * nj, 4 * nj);
    for (int j = 0; j < nj; ++j) {
      A.block<4, 4>(4 * j, 4 * j) = diag[j];
      if (j > 0) A.block<4, 4>(4 * j, 4 * (j - 1)) = lower[j];
      if (j + 1 < nj) A.block<4, 4>(4 * j, 4 * (j + 1)) = upper[j];
    }
    BlockThomas4 thomas;
    thomas.resize(nj);
    for (int j = 0; j < nj; ++j) {
      Eigen::Matrix4d D = diag[j];
      if (j > 0) thomas.set_lower(j, lower[j]);
      thomas.eliminate(j, D);
      const Eigen::Matrix4d D_inv = pivoted_inverse4(D);
      thomas.set_pivot_inverse(j, D_inv);
      if (j + 1 < nj) thomas.set_upper(j, D_inv, upper[j]);
    }
    const Eigen::VectorXd b = random_matrix(rng, 4 * nj, 1);
    Eigen::VectorXd x = b;
    auto block = [&](int j) { return x.segment<4>(4 * j); };
    thomas.solve(
        nj, [&](int j) -> Eigen::Vector4d { return block(j); }, block);
    const Eigen::VectorXd expected = A.partialPivLu().solve(b);
    EXPECT_LE((x - expected).norm(), 1e-12 * (1.0 + expected.norm())) << nj;
  }
}

}  // namespace
}  // namespace snake
