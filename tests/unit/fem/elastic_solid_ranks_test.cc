/**
 * FEM::ElasticSolid on several MPI ranks (fem/elastic_solid.h, "MPI"). Each
 * test builds the same problem twice in every process: on MPI_COMM_WORLD
 * (distributed over the ranks of the run) and on MPI_COMM_SELF (the serial
 * reference: one rank, UMFPACK), and compares fields at points, reactions,
 * energies and contact facets. Run by ctest as part of fem_tests (one rank:
 * both solids take the serial path, so the numbers must agree exactly) and
 * again under `mpirun -np 2` (ElasticSolidRanks.* only, test fem_tests_np2),
 * where the distributed assembly, the replicated vectors, the merged
 * hanging-node constraints and the PETSc CG + GAMG solve are exercised.
 *
 * The meshes are refined locally (cells with x < 0.3 once more) so that
 * hanging-node constraints lie on the interface between the ranks.
 */
#include <deal.II/base/mpi.h>

#include <deal.II/grid/tria.h>

#include <fem/elastic_solid.h>
#include <fem/meshes.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

using dealii::Point;
using dealii::Tensor;
using FEM::ElasticSolid;
using FEM::ElasticSolidParameters;

namespace
{
  unsigned int
  n_ranks()
  {
    return dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD);
  }

  ElasticSolidParameters
  parameters(const unsigned int degree, const double damping)
  {
    ElasticSolidParameters p;
    p.youngs_modulus = 30e9;
    p.poisson_ratio  = 0.25;
    p.density        = 2650.;
    p.degree         = degree;
    p.thickness      = 0.01;
    p.local_damping  = damping;
    return p;
  }

  /**
   * Box [0, 1] x [0, 0.25] (x [0, 0.25]) fixed at x = 0 (id 0), pulled and
   * sheared by a traction on x = 1 (id 1), with gravity; locally refined.
   */
  template <int dim>
  std::unique_ptr<ElasticSolid<dim>>
  make_bar(const MPI_Comm     communicator,
           const unsigned int degree,
           const bool         traction = true,
           const double       damping  = 0.)
  {
    auto solid = std::make_unique<ElasticSolid<dim>>(parameters(degree, damping), communicator);
    auto &             tria  = solid->triangulation();
    Point<dim>         upper;
    std::vector<unsigned int> cells(dim, 2);
    upper[0] = 1.;
    cells[0] = (dim == 2 ? 16 : 8);
    for (unsigned int d = 1; d < dim; ++d)
      upper[d] = 0.25;
    FEM::make_box<dim>(tria, Point<dim>(), upper, cells, dim == 2 ? 1 : 0);
    for (const auto &cell : tria.active_cell_iterators())
      if (cell->is_locally_owned() && cell->center()[0] < 0.3)
        cell->set_refine_flag();
    tria.execute_coarsening_and_refinement();
    solid->prescribe_displacement(0, std::vector<bool>(dim, true),
                                  [](const Point<dim> &, const double) { return Tensor<1, dim>(); });
    if (traction)
      solid->prescribe_traction(1, [](const Point<dim> &x, const Tensor<1, dim> &, const double t) {
        Tensor<1, dim> s;
        s[0] = 2e6 * t * (1. + x[1]);
        s[1] = -0.5e6 * t;
        return s;
      });
    solid->set_body_force([](const Point<dim> &) {
      Tensor<1, dim> b;
      b[1] = -2650. * 9.81;
      return b;
    });
    return solid;
  }

  template <int dim>
  std::vector<Point<dim>>
  probe_points()
  {
    std::vector<Point<dim>> points;
    // inside cells, on faces between cells of both refinement levels, at a vertex
    for (const double x : {0.0313, 0.25, 0.3, 0.5, 0.7777, 1.})
      {
        Point<dim> p;
        p[0] = x;
        for (unsigned int d = 1; d < dim; ++d)
          p[d] = (d == 1 ? 0.125 : 0.0719);
        points.push_back(p);
      }
    return points;
  }

  /** Largest |a - b| over the probe points of a vector field, and the largest |b|. */
  template <int dim, typename F, typename G>
  std::pair<double, double>
  field_difference(const F &a, const G &b)
  {
    double diff = 0., scale = 0.;
    for (const auto &p : probe_points<dim>())
      {
        const Tensor<1, dim> u = a(p), v = b(p);
        diff  = std::max(diff, (u - v).norm());
        scale = std::max(scale, v.norm());
      }
    return {diff, scale};
  }

  template <int dim>
  void
  static_solve_matches_the_serial_solver(const unsigned int degree)
  {
    auto distributed = make_bar<dim>(MPI_COMM_WORLD, degree);
    auto serial      = make_bar<dim>(MPI_COMM_SELF, degree);
    distributed->setup();
    serial->setup();
    ASSERT_EQ(distributed->n_dofs(), serial->n_dofs());
    if (n_ranks() > 1)
      {
        // the mesh is really partitioned
        unsigned int owned = 0;
        for (const auto &cell : distributed->triangulation().active_cell_iterators())
          owned += cell->is_locally_owned() ? 1 : 0;
        EXPECT_LT(owned, distributed->triangulation().n_global_active_cells());
      }
    // a point force acts in one solve (collective on the distributed solid)
    Point<dim> at;
    at[0] = 0.6123;
    at[1] = 0.2;
    Tensor<1, dim> force;
    force[1] = -3e3;
    for (const double t : {1., 2.})
      {
        distributed->add_point_force(at, force);
        serial->add_point_force(at, force);
        distributed->solve_static(t);
        serial->solve_static(t);
        EXPECT_LT(distributed->relative_residual(), 1e-8);
        EXPECT_LT(serial->relative_residual(), 1e-8);
        // CG to ||r||/||b|| = 1e-10 against the direct solve: the displacement
        // error is bounded by cond(K) 1e-10 (cond ~ 1e4 here); 1e-7 relative
        const auto u = field_difference<dim>(
          [&](const Point<dim> &p) { return distributed->displacement(p); },
          [&](const Point<dim> &p) { return serial->displacement(p); });
        EXPECT_LT(u.first, 1e-7 * u.second) << "t = " << t;
        for (const auto &p : probe_points<dim>())
          {
            const auto a = distributed->stress(p), b = serial->stress(p);
            EXPECT_LT((a - b).norm(), 1e-6 * b.norm()) << p;
          }
        // reactions of the support, summed over the ranks, against the serial ones
        const Tensor<1, dim> ra = distributed->reaction_force(0), rb = serial->reaction_force(0);
        EXPECT_LT((ra - rb).norm(), 1e-7 * rb.norm());
        EXPECT_NEAR(distributed->strain_energy(), serial->strain_energy(), 1e-7 * serial->strain_energy());
      }
    // outside the mesh: every rank throws
    Point<dim> outside;
    outside[0] = 2.;
    EXPECT_ANY_THROW(distributed->stress(outside));
  }

  template <int dim>
  void
  explicit_steps_match_the_serial_run(const double damping)
  {
    std::unique_ptr<ElasticSolid<dim>> solid[2] = {make_bar<dim>(MPI_COMM_WORLD, 1, false, damping),
                                                   make_bar<dim>(MPI_COMM_SELF, 1, false, damping)};
    Tensor<1, dim> speed;
    speed[0] = 0.05; // m/s
    speed[1] = -0.02;
    for (auto &s : solid)
      {
        s->drive_boundary(1, speed, 2e-5);
        s->setup();
        s->initialize_dynamics(0.);
      }
    const double dt = std::min(solid[0]->stable_time_step(), solid[1]->stable_time_step());
    EXPECT_DOUBLE_EQ(solid[0]->critical_time_step(), solid[1]->critical_time_step()); // global minimum
    double mass[2] = {0., 0.};
    for (unsigned int k = 0; k < 2; ++k)
      for (const double m : solid[k]->lumped_mass())
        mass[k] += m;
    EXPECT_NEAR(mass[0], mass[1], 1e-12 * mass[1]);
    Point<dim> at;
    at[0] = 0.4321;
    at[1] = 0.1;
    for (unsigned int step = 0; step < 300; ++step)
      for (auto &s : solid)
        {
          s->begin_step(dt);
          Tensor<1, dim> f;
          f[1] = 500. * std::sin(1e5 * s->time());
          s->add_point_force(at, f);
          s->end_step();
        }
    // The same arithmetic up to the order of the sums over the ranks (round-off).
    // Undamped the scheme is linear and these differences stay at round-off
    // (measured 1e-13); local damping -alpha |F| sign(v) switches with the sign
    // of v, and a round-off change of a near-zero nodal velocity flips it, so a
    // damped run agrees only to the effect of such flips (measured 1.4e-3 on the
    // velocity, 2e-5 on the energies after 300 steps with alpha = 0.2).
    const double tol = (damping == 0. ? 1e-9 : 1e-2);
    const auto u = field_difference<dim>([&](const Point<dim> &p) { return solid[0]->displacement(p); },
                                         [&](const Point<dim> &p) { return solid[1]->displacement(p); });
    const auto v = field_difference<dim>([&](const Point<dim> &p) { return solid[0]->velocity(p); },
                                         [&](const Point<dim> &p) { return solid[1]->velocity(p); });
    EXPECT_GT(u.second, 0.);
    EXPECT_LT(u.first, 0.1 * tol * u.second);
    EXPECT_LT(v.first, tol * v.second);
    const auto &ea = solid[0]->energy_balance(), &eb = solid[1]->energy_balance();
    EXPECT_NEAR(ea.kinetic, eb.kinetic, 0.1 * tol * eb.kinetic);
    EXPECT_NEAR(ea.strain, eb.strain, 0.1 * tol * eb.strain);
    EXPECT_NEAR(ea.external_work, eb.external_work, 0.1 * tol * eb.external_work);
    EXPECT_NEAR(ea.damping_work, eb.damping_work, 0.1 * tol * eb.damping_work);
    if (damping > 0.)
      {
        EXPECT_GT(ea.damping_work, 0.);
      }
    // and the distributed balance closes by itself
    EXPECT_LT(std::abs(ea.error()), 2e-3 * ea.external_work);
    const Tensor<1, dim> ra = solid[0]->driven_reaction(1), rb = solid[1]->driven_reaction(1);
    EXPECT_LT((ra - rb).norm(), 0.1 * tol * rb.norm());
  }
} // namespace

TEST(ElasticSolidRanks, StaticSolveMatchesTheSerialSolverQ1In2D)
{
  static_solve_matches_the_serial_solver<2>(1);
}

TEST(ElasticSolidRanks, StaticSolveMatchesTheSerialSolverQ2In2D)
{
  static_solve_matches_the_serial_solver<2>(2);
}

TEST(ElasticSolidRanks, StaticSolveMatchesTheSerialSolverQ1In3D)
{
  static_solve_matches_the_serial_solver<3>(1);
}

TEST(ElasticSolidRanks, ExplicitStepsMatchTheSerialRun2D)
{
  explicit_steps_match_the_serial_run<2>(0.);
}

TEST(ElasticSolidRanks, DampedExplicitStepsMatchTheSerialRun2D)
{
  explicit_steps_match_the_serial_run<2>(0.2);
}

TEST(ElasticSolidRanks, ExplicitStepsMatchTheSerialRun3D)
{
  explicit_steps_match_the_serial_run<3>(0.);
}

TEST(ElasticSolidRanks, EveryRankHasEveryContactFacet)
{
  auto distributed = make_bar<2>(MPI_COMM_WORLD, 2);
  auto serial      = make_bar<2>(MPI_COMM_SELF, 2);
  distributed->setup();
  serial->setup();
  const auto a = distributed->contact_surface(3), b = serial->contact_surface(3); // y = 0.25
  ASSERT_EQ(a.n_facets(), b.n_facets());
  ASSERT_EQ(a.n_nodes(), b.n_nodes());
  // the same facets (as sets of node positions) in any order
  auto facets = [](const typename ElasticSolid<2>::ContactSurface &s) {
    std::vector<std::vector<double>> out;
    for (unsigned int f = 0; f < s.n_facets(); ++f)
      {
        std::vector<double> x;
        for (unsigned int k = 0; k < s.nodes_per_facet; ++k)
          for (unsigned int d = 0; d < 2; ++d)
            x.push_back(s.reference_position[s.facet_nodes[f * s.nodes_per_facet + k]][d]);
        out.push_back(x);
      }
    std::sort(out.begin(), out.end());
    return out;
  };
  EXPECT_EQ(facets(a), facets(b));
  // a node's DoFs hold its own displacement: after a solve the surface state
  // agrees with the point query at the node
  distributed->solve_static(1.);
  std::vector<Point<2>>     x;
  std::vector<Tensor<1, 2>> v;
  distributed->surface_state(a, x, v);
  for (unsigned int k = 0; k < a.n_nodes(); k += 3)
    {
      const Tensor<1, 2> u = distributed->displacement(a.reference_position[k]);
      EXPECT_LT((x[k] - a.reference_position[k] - u).norm(), 1e-9 * (u.norm() + 1e-12));
    }
}

TEST(ElasticSolidRanks, BridgingAccessRefusesSeveralRanks)
{
  if (n_ranks() == 1)
    GTEST_SKIP() << "checked under mpirun (fem_tests_np2)";
  auto solid = make_bar<2>(MPI_COMM_WORLD, 1);
  try
    {
      solid->set_weight_function([](const Point<2> &) { return 1.; });
      FAIL() << "set_weight_function() accepted " << n_ranks() << " ranks";
    }
  catch (const std::exception &e)
    {
      EXPECT_NE(std::string(e.what()).find("set_weight_function()"), std::string::npos) << e.what();
    }
}
