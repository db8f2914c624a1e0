#include <geometry/sparse_ldlt.hpp>

#include <gtest/gtest.h>

#include <Eigen/SparseCholesky>

#include <algorithm>
#include <random>
#include <stdexcept>
#include <vector>

#include "test_meshes.hpp"

namespace msk::geometry {
namespace {

/// The graph Laplacian of a mesh's edges plus `shift` on the diagonal (positive definite for
/// shift > 0), as the deformation assembles it.
Eigen::SparseMatrix<double> shifted_laplacian(const TriangleMesh& mesh, double shift) {
  std::vector<Eigen::Triplet<double>> t;
  for (Eigen::Index f = 0; f < mesh.triangles.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = mesh.triangles(f, k), b = mesh.triangles(f, (k + 1) % 3);
      // Each edge is met from both of its triangles: half a weight from each.
      t.emplace_back(a, a, 0.5);
      t.emplace_back(b, b, 0.5);
      t.emplace_back(a, b, -0.5);
      t.emplace_back(b, a, -0.5);
    }
  for (Eigen::Index i = 0; i < mesh.vertex_count(); ++i) t.emplace_back(i, i, shift * double(i % 7 + 1));
  Eigen::SparseMatrix<double> a(mesh.vertex_count(), mesh.vertex_count());
  a.setFromTriplets(t.begin(), t.end());
  return a;
}

VertexMatrix random_block(Eigen::Index rows, unsigned seed) {
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  VertexMatrix b(rows, 3);
  for (Eigen::Index i = 0; i < rows; ++i)
    for (int c = 0; c < 3; ++c) b(i, c) = u(random);
  return b;
}

TEST(SparseLdlt, SolvesAsEigensLdltDoes) {
  const TriangleMesh mesh = test::torus(2.0, 1.0, 40, 24);
  const auto a = shifted_laplacian(mesh, 1e-3);
  const SparseLdlt ldlt(a);
  EXPECT_EQ(ldlt.size(), mesh.vertex_count());
  EXPECT_GT(ldlt.factor_entries(), 0);
  const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> reference(a);
  for (unsigned seed = 1; seed <= 3; ++seed) {
    const VertexMatrix b = random_block(a.rows(), seed);
    const VertexMatrix x = ldlt.solve(b);
    const Eigen::MatrixXd expected = reference.solve(Eigen::MatrixXd(b));
    EXPECT_LE((Eigen::MatrixXd(x) - expected).norm(), 1e-10 * expected.norm()) << "seed " << seed;
    EXPECT_LE((Eigen::MatrixXd(a * Eigen::MatrixXd(x)) - Eigen::MatrixXd(b)).norm(), 1e-9 * b.norm());
  }
  const VertexMatrix b = random_block(a.rows(), 9);
  EXPECT_EQ(solve_spd(a, b), ldlt.solve(b));
}

TEST(SparseLdlt, ASubmatrixInTheFullFactorsOrderSolvesAsGiven) {
  const TriangleMesh mesh = test::torus(2.0, 1.0, 40, 24);
  const auto a = shifted_laplacian(mesh, 1e-3);
  const SparseLdlt full(a);
  std::vector<char> seen(static_cast<size_t>(a.rows()), 0);
  for (Eigen::Index i = 0; i < a.rows(); ++i) {
    const int32_t p = full.elimination_position(i);
    ASSERT_GE(p, 0);
    ASSERT_LT(p, a.rows());
    EXPECT_EQ(seen[static_cast<size_t>(p)]++, 0) << "position " << p << " taken twice";
  }
  // The first 300 vertices, numbered by where the full factor eliminates them.
  std::vector<Eigen::Index> part(300);
  for (Eigen::Index i = 0; i < 300; ++i) part[static_cast<size_t>(i)] = i;
  std::sort(part.begin(), part.end(),
            [&](Eigen::Index p, Eigen::Index q) { return full.elimination_position(p) < full.elimination_position(q); });
  Eigen::SparseMatrix<double> sub(300, 300);
  std::vector<Eigen::Triplet<double>> t;
  for (Eigen::Index r = 0; r < 300; ++r)
    for (Eigen::Index c = 0; c < 300; ++c)
      if (const double v = a.coeff(part[static_cast<size_t>(r)], part[static_cast<size_t>(c)]); v != 0)
        t.emplace_back(r, c, v);
  sub.setFromTriplets(t.begin(), t.end());
  const VertexMatrix b = random_block(300, 4);
  const VertexMatrix given = solve_spd(sub, b, SparseLdlt::Ordering::as_given);
  const VertexMatrix amd = solve_spd(sub, b);
  EXPECT_LE((given - amd).norm(), 1e-10 * amd.norm());
  EXPECT_LE((Eigen::MatrixXd(sub * Eigen::MatrixXd(given)) - Eigen::MatrixXd(b)).norm(), 1e-9 * b.norm());
  // Its own row order is kept: the elimination positions are the rows.
  const SparseLdlt as_given(sub, SparseLdlt::Ordering::as_given);
  for (Eigen::Index i = 0; i < 300; ++i) EXPECT_EQ(as_given.elimination_position(i), i);
}

TEST(SparseLdlt, RefusesWhatItCannotFactorise) {
  Eigen::SparseMatrix<double> wide(3, 4);
  EXPECT_THROW(SparseLdlt{wide}, std::invalid_argument);
  Eigen::SparseMatrix<double> indefinite(2, 2);
  indefinite.insert(0, 0) = 1;
  indefinite.insert(1, 1) = 0;
  EXPECT_THROW(SparseLdlt{indefinite}, std::runtime_error);
  const SparseLdlt ldlt(shifted_laplacian(test::cube(), 1.0));
  try {
    (void)ldlt.solve(VertexMatrix::Zero(3, 3));
    FAIL() << "a 3-row block was solved against an 8-row system";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("3 rows for a 8-row system"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace msk::geometry
