// The small dense solves of engine/dense_lu.hpp and the block Thomas solve of
// engine/block_thomas.hpp against Eigen's dense decompositions.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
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

// A random block-tridiagonal system (diagonally dominant blocks) against a dense LU, in the
// twisted order at odd and even sizes (the meeting row nj / 2), from the tail only (meeting row
// 0) and from the head only (nj - 1, the one-sided order).
TEST(EngineDenseSolves, BlockThomasMatchesDenseSolve) {
  std::mt19937_64 rng(7);
  for (int nj : {1, 2, 3, 4, 10, 11})
    for (int meet : {nj / 2, 0, nj - 1}) {
      std::vector<Eigen::Matrix4d> diag, lower, upper;
      for (int j = 0; j < nj; ++j) {
        diag.push_back(Eigen::Matrix4d(random_matrix(rng, 4, 4)) +
                       6.0 * Eigen::Matrix4d::Identity());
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
      thomas.resize(nj, meet);
      ASSERT_EQ(thomas.meet(), meet);
      const Eigen::VectorXd b = random_matrix(rng, 4 * nj, 1);
      // Factored and forward-solved in one sweep (as the Newton step's joint impulses), then
      // solved again with the stored factors.
      std::vector<Eigen::Vector4d> y(static_cast<std::size_t>(nj));
      auto y_of = [&](int j) -> Eigen::Vector4d& { return y[static_cast<std::size_t>(j)]; };
      std::vector<int> order;
      thomas.for_each_row([&](int j, auto side) {
        constexpr int S = decltype(side)::value;
        order.push_back(j);
        Eigen::Matrix4d D = diag[j];
        if (j > 0) thomas.set_lower(j, lower[j]);
        if (j + 1 < nj) thomas.set_upper(j, upper[j]);
        thomas.eliminate(j, D, side);
        const Eigen::Matrix4d D_inv = pivoted_inverse4(D);
        thomas.set_pivot_inverse(j, D_inv);
        if constexpr (S == kHeadRow) thomas.set_X(j, D_inv, upper[j]);
        if constexpr (S == kTailRow) thomas.set_X(j, D_inv, lower[j]);
        y_of(j) = thomas.forward_row(j, D_inv, b.segment<4>(4 * j), y_of, side);
      });
      ASSERT_EQ(static_cast<int>(order.size()), nj);
      if (nj > 0) {
        EXPECT_EQ(order.back(), meet);
      }
      std::sort(order.begin(), order.end());
      for (int j = 0; j < nj; ++j) EXPECT_EQ(order[static_cast<std::size_t>(j)], j);
      thomas.back(y_of);
      Eigen::VectorXd x = b;
      auto block = [&](int j) { return x.segment<4>(4 * j); };
      thomas.solve([&](int j) -> Eigen::Vector4d { return block(j); }, block);
      const Eigen::VectorXd expected = A.partialPivLu().solve(b);
      EXPECT_LE((x - expected).norm(), 1e-12 * (1.0 + expected.norm())) << nj << " " << meet;
      for (int j = 0; j < nj; ++j)
        EXPECT_LE((y_of(j) - expected.segment<4>(4 * j)).norm(), 1e-12 * (1.0 + expected.norm()))
            << nj << " " << meet << " " << j;
    }
}

}  // namespace
}  // namespace snake
