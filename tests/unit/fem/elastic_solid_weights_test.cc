// Bridging-zone access of FEM::ElasticSolid (fem/elastic_solid.h): weight
// function on stiffness and lumped mass, zero-mass DoFs constrained, nodal
// access.  (MPI comes from the environment of elastic_solid_test.cc.)
#include <fem/elastic_solid.h>
#include <fem/meshes.h>

#include <gtest/gtest.h>

#include <numeric>

using dealii::Point;

namespace
{
  /** A 4 x 1 m plane-stress bar, 8 x 2 cells, u_x = 1e-3 x prescribed at both ends. */
  void
  build(FEM::ElasticSolid<2> &solid)
  {
    FEM::make_box<2>(solid.triangulation(), Point<2>(0., 0.), Point<2>(4., 1.), {8, 2});
    auto u = [](const Point<2> &x, const double) {
      dealii::Tensor<1, 2> r;
      r[0] = 1e-3 * x[0];
      return r;
    };
    solid.prescribe_displacement(0, {true, true}, u);
    solid.prescribe_displacement(1, {true, false}, u);
  }

  FEM::ElasticSolidParameters
  parameters()
  {
    FEM::ElasticSolidParameters p;
    p.youngs_modulus = 1e9;
    p.poisson_ratio  = 0.;
    p.density        = 1000.;
    p.plane_model    = FEM::Analytical::PlaneModel::plane_stress;
    p.thickness      = 0.1;
    return p;
  }
} // namespace

// A uniform weight w scales stiffness and mass: the same static solution,
// w times the reaction (E A eps = 1e9 * (1 m * 0.1 m) * 1e-3 N at w = 1) and w times
// the total lumped mass (rho V per component).
TEST(ElasticSolidWeights, UniformWeightScalesReactionAndMass)
{
  FEM::ElasticSolid<2> solid(parameters());
  build(solid);
  const double w = 0.3;
  solid.set_weight_function([w](const Point<2> &) { return w; });
  solid.setup();
  solid.solve_static();
  EXPECT_NEAR(solid.displacement(Point<2>(2.1, 0.4))[0], 2.1e-3, 1e-12);
  EXPECT_NEAR(solid.reaction_force(1)[0], w * 1e9 * 0.1 * 1e-3, 1e-6 * 1e5); // the support pulls: +x
  solid.initialize_dynamics();
  const auto   m     = solid.lumped_mass();
  const auto   free  = solid.dofs_in_region([](const Point<2> &x) { return x[0] > 1e-9 && x[0] < 4. - 1e-9; });
  double       total = std::accumulate(m.begin(), m.end(), 0.);
  const double full  = 1000. * 4. * 0.1 * 2; // two components
  EXPECT_LT(total, w * full);                // prescribed DoFs carry no mass
  EXPECT_GT(total, 0.7 * w * full);
  for (const auto &d : free)
    EXPECT_GT(m[d.dof], 0.);
}

// Cells where the weight is 0 (x < 1.5 m, three columns of 0.5 m cells)
// carry no mass and no stiffness: their DoFs are constrained (zero lumped
// mass), those of the weighted cells are not; shape-function rows form a
// partition of unity per component.
TEST(ElasticSolidWeights, ZeroWeightDofsAreConstrained)
{
  FEM::ElasticSolid<2> solid(parameters());
  build(solid);
  solid.set_weight_function([](const Point<2> &x) { return x[0] < 1.5 ? 0. : 1.; });
  solid.setup();
  const auto inside  = solid.dofs_in_region([](const Point<2> &x) { return x[0] < 0.9; });
  const auto outside = solid.dofs_in_region([](const Point<2> &x) { return x[0] > 2.1 && x[0] < 3.9; });
  ASSERT_FALSE(inside.empty());
  for (const auto &d : inside)
    EXPECT_TRUE(solid.is_constrained(d.dof)) << d.point;
  for (const auto &d : outside)
    EXPECT_FALSE(solid.is_constrained(d.dof)) << d.point;
  solid.initialize_dynamics();
  const auto m = solid.lumped_mass();
  for (const auto &d : inside)
    EXPECT_EQ(m[d.dof], 0.);
  // shape-function rows: partition of unity per component at any point
  const auto rows = solid.shape_function_rows({Point<2>(2.3, 0.3), Point<2>(3.0, 0.5)});
  for (const auto &row : rows)
    {
      double sum[2] = {0., 0.};
      for (const auto &s : row)
        sum[s.component] += s.value;
      EXPECT_NEAR(sum[0], 1., 1e-12);
      EXPECT_NEAR(sum[1], 1., 1e-12);
    }
}
