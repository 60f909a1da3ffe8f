// The prox functions of the contact laws (engine/prox.hpp): prox onto R+ and onto a disk.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "engine/prox.hpp"

namespace snake {
namespace {

// Prox functions: projections onto convex sets are idempotent and non-expansive, and fix the set.
TEST(Prox, RPlusIsIdempotentAndNonExpansive) {
  std::mt19937 rng(7);
  std::normal_distribution<double> N(0.0, 3.0);
  for (int k = 0; k < 1000; ++k) {
    const double x = N(rng), y = N(rng);
    EXPECT_EQ(prox_R_plus(prox_R_plus(x)), prox_R_plus(x));
    EXPECT_LE(std::abs(prox_R_plus(x) - prox_R_plus(y)), std::abs(x - y) + 1e-15);
    EXPECT_GE(prox_R_plus(x), 0.0);
  }
  EXPECT_EQ(prox_R_plus(-1.0), 0.0);
  EXPECT_EQ(prox_R_plus(2.5), 2.5);
}

TEST(Prox, DiskIsIdempotentNonExpansiveAndRadial) {
  std::mt19937 rng(8);
  std::normal_distribution<double> N(0.0, 3.0);
  for (int k = 0; k < 1000; ++k) {
    const Eigen::Vector2d x(N(rng), N(rng)), y(N(rng), N(rng));
    const double r = std::abs(N(rng));
    const Eigen::Vector2d px = prox_disk(x, r);
    EXPECT_LT((prox_disk(px, r) - px).norm(), 1e-14);
    EXPECT_LE((px - prox_disk(y, r)).norm(), (x - y).norm() + 1e-14);
    EXPECT_LE(px.norm(), r + 1e-14);
    if (x.norm() > r) {
      EXPECT_NEAR(px.normalized().dot(x.normalized()), 1.0, 1e-12);
    }
  }
  EXPECT_EQ(prox_disk(Eigen::Vector2d(3, 4), 0.0), Eigen::Vector2d::Zero());
  EXPECT_LT((prox_disk(Eigen::Vector2d(3, 4), 1.0) - Eigen::Vector2d(0.6, 0.8)).norm(), 1e-15);
}

// The branch prox_disk reports (the solver's contact modes, engine/solver.cpp, read it): the set
// {0} for a radius <= 0, inside when x is its own prox, the boundary when x was scaled onto it.
TEST(Prox, DiskReportsItsBranch) {
  std::mt19937 rng(9);
  std::normal_distribution<double> N(0.0, 3.0);
  for (int k = 0; k < 1000; ++k) {
    const Eigen::Vector2d x(N(rng), N(rng));
    const double r = N(rng);
    DiskBranch branch;
    const Eigen::Vector2d p = prox_disk(x, r, branch);
    EXPECT_EQ(p, prox_disk(x, r));
    if (r <= 0.0) {
      EXPECT_EQ(branch, kDiskEmpty);
    } else if (x.norm() <= r) {
      EXPECT_EQ(branch, kDiskInside);
      EXPECT_EQ(p, x);
    } else {
      EXPECT_EQ(branch, kDiskBoundary);
      EXPECT_NEAR(p.norm(), r, 1e-14 * r);
    }
  }
  DiskBranch branch;
  prox_disk(Eigen::Vector2d(0.6, 0.8), 1.0, branch);  // on the circle: inside (x is its prox)
  EXPECT_EQ(branch, kDiskInside);
}

}  // namespace
}  // namespace snake
