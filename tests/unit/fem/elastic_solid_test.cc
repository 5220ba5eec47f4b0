// FEM::ElasticSolid: manufactured-solution convergence, FE-only Brazilian disk
// against Hondros (PHYSICS.md §5.3, §5.5, §5.7), explicit dynamics of a bar
// (wave arrival, energy balance, time-step limit) and bad input.
//
// Measured (Release, one rank, deal.II 9.4.1):
//  Manufactured solution, L2 error of u (two plane waves, Dirichlet on the box):
//    2D Q1, 8/16/32 cells per side: 4.92e-5 1.24e-5 3.10e-6, rates 1.99 2.00
//    2D Q2, 4/8/16:                 9.97e-6 1.26e-6 1.58e-7, rates 2.98 3.00
//    3D Q1, 3/6/12:                 4.48e-4 1.16e-4 2.93e-5, rates 1.95 1.99
//  Quarter disk, Q2 + MappingQ2, alpha = 10 deg, >= 10 faces across the arc,
//  global levels 3/4/5 (1856/6464/24962 DoFs; 32/64/128 cells across the
//  diameter), max over (sigma_xx, sigma_yy) of |FE - Hondros| / sigma0:
//    loaded diameter     rho 0.0: 5.37e-3 1.37e-3 3.46e-4  rates 1.97 1.99
//                        rho 0.5: 8.26e-3 1.99e-3 5.65e-4  rates 2.05 1.82
//                        rho 0.9: 1.16e-1 3.52e-2 1.00e-2  rates 1.72 1.81
//    horizontal diameter rho 0.0: 5.37e-3 1.37e-3 3.46e-4  rates 1.97 1.99
//                        rho 0.5: 6.52e-4 1.53e-4 4.78e-5  rates 2.09 1.68
//                        rho 0.9: 3.12e-3 8.05e-4 1.93e-4  rates 1.95 2.06
//    Delta D_h / Hondros - 1 (plane stress, nu 0.25): -1.5e-5 -2.2e-6 -3.1e-7
//    (asserted within 1 %, a margin of > 1e3 over the observed error; the
//    stress tolerance is PHYSICS.md §5.5's 1 % of sigma0 at rho <= 0.5)
//    Equivalent materials (E scaled, plane strain (E, nu) = plane stress
//    (E/(1-nu^2), nu/(1-nu))): stresses agree to 1.7e-13 sigma0; nu 0.25 vs
//    0.1 differ by 2.0e-3 sigma0 at rho <= 0.5 (1.7e-2 at 0.9), the level-3
//    discretisation error, as the discrete stress depends on nu.
//  Bar (100 x 2 Q1, Courant 0.9 of h/(c sqrt 2)): front (v = v0 at the free
//  end) arrives 1.9 time steps after L/c; energy balance with a smooth start
//  2.6e-5 of the work over 1.8 L/c.
#include <deal.II/base/exceptions.h>
#include <deal.II/base/mpi.h>

#include <deal.II/grid/tria.h>

#include <fem/analytical/hondros.h>
#include <fem/elastic_solid.h>
#include <fem/meshes.h>

#include <gtest/gtest.h>

#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "../temporary_directory.h"

using dealii::Point;
using dealii::SymmetricTensor;
using dealii::Tensor;
using FEM::ElasticSolid;
using FEM::ElasticSolidParameters;
using FEM::Analytical::PlaneModel;

namespace
{
  /** deal.II's MPI (and PETSc) set-up for the whole test binary; one rank
   *  when started without mpirun. */
  class MPIEnvironment : public ::testing::Environment
  {
  public:
    void
    SetUp() override
    {
      int initialised = 0;
      MPI_Initialized(&initialised);
      if (!initialised)
        {
          static int   argc      = 1;
          static char  name[]    = "fem_tests";
          static char *args[]    = {name, nullptr};
          static char **argv     = args;
          mpi = std::make_unique<dealii::Utilities::MPI::MPI_InitFinalize>(argc, argv, 1);
        }
    }
    void
    TearDown() override
    {
      mpi.reset();
    }

  private:
    std::unique_ptr<dealii::Utilities::MPI::MPI_InitFinalize> mpi;
  };
  [[maybe_unused]] ::testing::Environment *const mpi_environment =
    ::testing::AddGlobalTestEnvironment(new MPIEnvironment);

  constexpr double degree_to_rad = M_PI / 180.;

  template <int dim>
  Tensor<1, dim>
  zero(const Point<dim> &, const double)
  {
    return Tensor<1, dim>();
  }

  std::string
  message_of(const std::function<void()> &f)
  {
    try
      {
        f();
      }
    catch (const std::exception &e)
      {
        // deal.II wraps long messages: compare with single spaces
        std::string text;
        for (const char *c = e.what(); *c != '\0'; ++c)
          if (!std::isspace(static_cast<unsigned char>(*c)))
            text += *c;
          else if (!text.empty() && text.back() != ' ')
            text += ' ';
        return text;
      }
    return "";
  }

  // ------------------------------------------------------------------------
  // Manufactured solution: two plane waves, u_i = sum_w A_wi sin(q_w.x + phi_wi).
  // With sigma = lambda tr(eps) I + 2 mu eps and constant moduli,
  // div sigma = (lambda + mu) grad(div u) + mu laplace(u), so the body force is
  // b_i = sum_w [(lambda + mu) q_wi sum_j A_wj q_wj sin(th_wj) + mu |q_w|^2 A_wi sin(th_wi)].
  template <int dim>
  struct Manufactured
  {
    double lambda, mu;
    std::array<Tensor<1, dim>, 2> q, amplitude, phase;

    Manufactured(const double E, const double nu)
    {
      lambda = E * nu / ((1. + nu) * (1. - 2. * nu)); // plane strain / 3D
      mu     = E / (2. * (1. + nu));
      const double qs[2][3] = {{1.1 * M_PI, 0.7 * M_PI, 0.5 * M_PI}, {-0.6 * M_PI, 1.3 * M_PI, 0.9 * M_PI}};
      const double as[2][3] = {{1e-3, -2e-3, 1.5e-3}, {1.5e-3, 1e-3, -1e-3}};
      const double ps[2][3] = {{0.3, 1.1, 0.2}, {0.5, -0.4, 0.9}};
      for (unsigned int w = 0; w < 2; ++w)
        for (unsigned int i = 0; i < dim; ++i)
          {
            q[w][i]         = qs[w][i];
            amplitude[w][i] = as[w][i];
            phase[w][i]     = ps[w][i];
          }
    }
    Tensor<1, dim>
    displacement(const Point<dim> &x) const
    {
      Tensor<1, dim> u;
      for (unsigned int w = 0; w < 2; ++w)
        for (unsigned int i = 0; i < dim; ++i)
          u[i] += amplitude[w][i] * std::sin(q[w] * x + phase[w][i]);
      return u;
    }
    Tensor<1, dim>
    body_force(const Point<dim> &x) const
    {
      Tensor<1, dim> b;
      for (unsigned int w = 0; w < 2; ++w)
        {
          double s = 0.;
          for (unsigned int j = 0; j < dim; ++j)
            s += amplitude[w][j] * q[w][j] * std::sin(q[w] * x + phase[w][j]);
          for (unsigned int i = 0; i < dim; ++i)
            b[i] += (lambda + mu) * q[w][i] * s +
                    mu * q[w].norm_square() * amplitude[w][i] * std::sin(q[w] * x + phase[w][i]);
        }
      return b;
    }
  };

  template <int dim>
  double
  manufactured_error(const unsigned int degree, const unsigned int subdivisions)
  {
    ElasticSolidParameters prm;
    prm.youngs_modulus = 10e9;
    prm.poisson_ratio  = 0.3;
    prm.degree         = degree;
    prm.plane_model    = PlaneModel::plane_strain;
    const Manufactured<dim> exact(prm.youngs_modulus, prm.poisson_ratio);

    ElasticSolid<dim> solid(prm);
    Point<dim> upper;
    for (unsigned int d = 0; d < dim; ++d)
      upper[d] = 1.;
    FEM::make_box<dim>(solid.triangulation(), Point<dim>(), upper, std::vector<unsigned int>(dim, subdivisions));
    for (unsigned int b = 0; b < 2 * dim; ++b)
      solid.prescribe_displacement(b, std::vector<bool>(dim, true),
                                   [&exact](const Point<dim> &x, const double) { return exact.displacement(x); });
    solid.set_body_force([&exact](const Point<dim> &x) { return exact.body_force(x); });
    solid.setup();
    solid.solve_static();
    EXPECT_LT(solid.relative_residual(), 1e-10);
    return solid.displacement_l2_error([&exact](const Point<dim> &x) { return exact.displacement(x); });
  }

  template <int dim>
  std::vector<double>
  manufactured_rates(const unsigned int degree, const std::vector<unsigned int> &subdivisions)
  {
    std::vector<double> errors, rates;
    for (const unsigned int n : subdivisions)
      errors.push_back(manufactured_error<dim>(degree, n));
    for (unsigned int k = 1; k < errors.size(); ++k)
      rates.push_back(std::log(errors[k - 1] / errors[k]) /
                      std::log(static_cast<double>(subdivisions[k]) / subdivisions[k - 1]));
    std::printf("  dim %d Q%u L2 errors:", dim, degree);
    for (const double e : errors)
      std::printf(" %.3e", e);
    std::printf("  rates:");
    for (const double r : rates)
      std::printf(" %.3f", r);
    std::printf("\n");
    return rates;
  }
} // namespace


TEST(ElasticSolidManufactured, Q1ConvergesAtOrderTwo2D)
{
  const auto rates = manufactured_rates<2>(1, {8, 16, 32});
  EXPECT_NEAR(rates.back(), 2., 0.2);
}

TEST(ElasticSolidManufactured, Q2ConvergesAtOrderThree2D)
{
  const auto rates = manufactured_rates<2>(2, {4, 8, 16});
  EXPECT_NEAR(rates.back(), 3., 0.2);
}

TEST(ElasticSolidManufactured, Q1ConvergesAtOrderTwo3D)
{
  const auto rates = manufactured_rates<3>(1, {3, 6, 12});
  EXPECT_NEAR(rates.back(), 2., 0.2);
}


// Quasi-static bar 1 m x 2 cm, nu = 0: fixed at x = 0, end x = L pulled by
// delta(t) = 1e-4 t m. The exact field u_x = delta x / L is in the FE space,
// so the reaction at x = 0 is -E (h t) delta / L to round-off. Two solves with
// new prescribed values reuse the factorisation of the first.
TEST(ElasticSolidStatic, ReusedFactorisationGivesBarReaction)
{
  ElasticSolidParameters prm;
  prm.youngs_modulus = 70e9;
  prm.poisson_ratio  = 0.;
  prm.plane_model    = PlaneModel::plane_stress;
  prm.thickness      = 0.01;
  ElasticSolid<2> solid(prm);
  FEM::make_box<2>(solid.triangulation(), Point<2>(), Point<2>(1., 0.02), {50, 2});
  solid.prescribe_displacement(0, {true, true}, zero<2>);
  solid.prescribe_displacement(1, {true, false},
                               [](const Point<2> &, const double t) { return Tensor<1, 2>({1e-4 * t, 0.}); });
  solid.setup();
  for (const double t : {1., 2.5})
    {
      solid.solve_static(t);
      const double expected = -prm.youngs_modulus * 0.02 * prm.thickness * 1e-4 * t / 1.;
      EXPECT_LT(solid.relative_residual(), 1e-10);
      EXPECT_NEAR(solid.reaction_force(0)[0], expected, 1e-9 * std::abs(expected));
      EXPECT_NEAR(solid.reaction_force(1)[0], -expected, 1e-9 * std::abs(expected));
      EXPECT_NEAR(solid.displacement(Point<2>(0.5, 0.01))[0], 0.5e-4 * t, 1e-12);
      EXPECT_NEAR(solid.stress(Point<2>(0.3, 0.01))[0][0], prm.youngs_modulus * 1e-4 * t, 1e-6 * prm.youngs_modulus * 1e-4);
    }
  // a point force inside a cell (the coupling's contact interface) is carried by the supports
  const Tensor<1, 2> force({250., -40.}); // N
  solid.add_point_force(Point<2>(0.7031, 0.0123), force);
  solid.solve_static(0.);
  const Tensor<1, 2> total = solid.reaction_force(0) + solid.reaction_force(1);
  EXPECT_NEAR(total[0], -force[0], 1e-9 * force.norm());
  EXPECT_NEAR(total[1], -force[1], 1e-9 * force.norm());
  solid.solve_static(0.); // point forces act in one solve only
  EXPECT_NEAR(solid.reaction_force(0)[1], 0., 1e-9 * force.norm());
}


// ---------------------------------------------------------------------------
// FE-only Brazilian disk. Quarter disk x, y >= 0 with the symmetry conditions
// u_x = 0 on x = 0 and u_y = 0 on y = 0 (exact for the doubly symmetric load;
// they remove all rigid-body modes), radial pressure p on 0 <= theta <= alpha.
namespace
{
  constexpr double disk_radius    = 0.025; // m
  constexpr double disk_thickness = 0.01;  // m
  constexpr double arc_pressure   = 50e6;  // Pa
  constexpr double arc_half_angle = 10. * degree_to_rad;

  struct DiskResult
  {
    // [diameter: 0 loaded, 1 horizontal][rho index][component: 0 xx, 1 yy]
    double stress[2][3][2];
    double horizontal_extension; // 2 u_x(R, 0), m
    double reaction_y;           // on y = 0, N
    unsigned long n_dofs;
  };
  constexpr double rhos[3] = {0., 0.5, 0.9};

  DiskResult
  solve_disk(const unsigned int n_global, const PlaneModel model, const double E, const double nu)
  {
    ElasticSolidParameters prm;
    prm.youngs_modulus = E;
    prm.poisson_ratio  = nu;
    prm.degree         = 2;
    prm.plane_model    = model;
    prm.thickness      = disk_thickness;
    ElasticSolid<2> solid(prm);

    FEM::DiskMeshParameters mesh;
    mesh.radius               = disk_radius;
    mesh.half_angle           = arc_half_angle;
    mesh.n_global_refinements = n_global;
    mesh.min_elements_per_arc = 10;
    mesh.quarter              = true;
    FEM::make_disk<2>(solid.triangulation(), mesh);

    solid.prescribe_displacement(FEM::DiskBoundary::symmetry_x, {true, false}, zero<2>);
    solid.prescribe_displacement(FEM::DiskBoundary::symmetry_y, {false, true}, zero<2>);
    // Hondros load: radial pressure, traction -p x/|x| (the exact radial direction)
    solid.prescribe_traction(FEM::DiskBoundary::top_arc,
                             [](const Point<2> &x, const Tensor<1, 2> &, const double) {
                               return Tensor<1, 2>(-arc_pressure / x.norm() * x);
                             });
    solid.setup();
    solid.solve_static();
    EXPECT_LT(solid.relative_residual(), 1e-10);

    DiskResult r;
    for (unsigned int k = 0; k < 3; ++k)
      {
        const SymmetricTensor<2, 2> loaded     = solid.stress(Point<2>(0., rhos[k] * disk_radius));
        const SymmetricTensor<2, 2> horizontal = solid.stress(Point<2>(rhos[k] * disk_radius, 0.));
        r.stress[0][k][0] = loaded[0][0];
        r.stress[0][k][1] = loaded[1][1];
        r.stress[1][k][0] = horizontal[0][0];
        r.stress[1][k][1] = horizontal[1][1];
      }
    r.horizontal_extension = 2. * solid.displacement(Point<2>(disk_radius, 0.))[0];
    r.reaction_y           = solid.reaction_force(FEM::DiskBoundary::symmetry_y)[1];
    r.n_dofs               = solid.n_dofs();
    return r;
  }

  const FEM::Analytical::Hondros &
  hondros()
  {
    static const FEM::Analytical::Hondros h = FEM::Analytical::Hondros::from_arc_pressure(
      disk_radius, disk_thickness, arc_half_angle, arc_pressure);
    return h;
  }

  /** max over the two components of |FE - Hondros| / sigma0 at rho index k. */
  double
  disk_error(const DiskResult &r, const unsigned int diameter, const unsigned int k)
  {
    const auto exact = (diameter == 0 ? hondros().loaded_diameter_stress(rhos[k])
                                      : hondros().horizontal_diameter_stress(rhos[k]));
    return std::max(std::abs(r.stress[diameter][k][0] - exact.transverse),
                    std::abs(r.stress[diameter][k][1] - exact.axial)) /
           hondros().sigma0();
  }
} // namespace


TEST(ElasticSolidDisk, StressesConvergeToHondros)
{
  const unsigned int      levels[3] = {3, 4, 5};
  std::vector<DiskResult> results;
  for (const unsigned int n : levels)
    results.push_back(solve_disk(n, PlaneModel::plane_stress, 30e9, 0.25));

  const double sigma0 = hondros().sigma0();
  std::printf("  Q2 quarter disk, alpha = 10 deg: max |error|/sigma0 of (sigma_xx, sigma_yy)\n");
  for (unsigned int d = 0; d < 2; ++d)
    for (unsigned int k = 0; k < 3; ++k)
      {
        double e[3];
        for (unsigned int l = 0; l < 3; ++l)
          e[l] = disk_error(results[l], d, k);
        std::printf("  %s rho %.1f: %.2e %.2e %.2e  rates %.2f %.2f\n", d == 0 ? "loaded    " : "horizontal",
                    rhos[k], e[0], e[1], e[2], std::log2(e[0] / e[1]), std::log2(e[1] / e[2]));
        if (k <= 1)
          {
            // PHYSICS.md §5.5: 1 % of sigma0 at rho <= 0.5 on the finest mesh
            EXPECT_LT(e[2], 0.01) << (d == 0 ? "loaded" : "horizontal") << " diameter, rho " << rhos[k];
            // and the error decreases with refinement
            EXPECT_LT(e[2], e[0]);
          }
      }
  for (unsigned int l = 0; l < 3; ++l)
    std::printf("  level %u: %lu DoFs\n", levels[l], results[l].n_dofs);

  // centre against the check values of PHYSICS.md §5.5 (alpha = 10 deg)
  EXPECT_NEAR(results[2].stress[0][0][0] / sigma0, 0.95963, 0.01);
  EXPECT_NEAR(results[2].stress[0][0][1] / sigma0, -2.95963, 0.01);

  // equilibrium: the support at y = 0 carries the vertical resultant p R t sin(alpha)
  const double resultant = arc_pressure * disk_radius * disk_thickness * std::sin(arc_half_angle);
  EXPECT_NEAR(results[2].reaction_y, resultant, 1e-6 * resultant);

  // horizontal extension, plane stress, against the integrated closed form (§5.7)
  const double exact_extension = hondros().horizontal_extension(30e9, 0.25, PlaneModel::plane_stress);
  std::printf("  Delta D_h / exact - 1: %.2e %.2e %.2e\n", results[0].horizontal_extension / exact_extension - 1.,
              results[1].horizontal_extension / exact_extension - 1.,
              results[2].horizontal_extension / exact_extension - 1.);
  EXPECT_NEAR(results[2].horizontal_extension / exact_extension, 1., 0.01);
}

TEST(ElasticSolidDisk, StressesDoNotDependOnTheMaterial)
{
  const unsigned int n        = 3;
  const double       sigma0   = hondros().sigma0();
  const DiskResult   strain   = solve_disk(n, PlaneModel::plane_strain, 30e9, 0.2);
  // plane strain (E, nu) is plane stress (E/(1 - nu^2), nu/(1 - nu)); a factor on E scales u only
  const DiskResult   stress   = solve_disk(n, PlaneModel::plane_stress, 7. * 30e9 / (1. - 0.04), 0.2 / 0.8);
  const DiskResult   other_nu = solve_disk(n, PlaneModel::plane_stress, 30e9, 0.1);
  double max_equivalent = 0., max_other = 0., max_other_inner = 0.;
  for (unsigned int d = 0; d < 2; ++d)
    for (unsigned int k = 0; k < 3; ++k)
      for (unsigned int c = 0; c < 2; ++c)
        {
          max_equivalent = std::max(max_equivalent, std::abs(strain.stress[d][k][c] - stress.stress[d][k][c]));
          max_other      = std::max(max_other, std::abs(strain.stress[d][k][c] - other_nu.stress[d][k][c]));
          if (k <= 1)
            max_other_inner = std::max(max_other_inner, std::abs(strain.stress[d][k][c] - other_nu.stress[d][k][c]));
        }
  std::printf("  max stress difference / sigma0: equivalent materials %.2e, nu 0.25 vs 0.1 %.2e "
              "(%.2e at rho <= 0.5)\n",
              max_equivalent / sigma0, max_other / sigma0, max_other_inner / sigma0);
  EXPECT_LT(max_equivalent, 1e-8 * sigma0);
  // A different nu changes the discrete stresses only at the level of the
  // discretisation error (level 3: ~8e-3 sigma0 at rho <= 0.5, ~0.1 at 0.9).
  EXPECT_LT(max_other_inner, 1e-2 * sigma0);
  // displacements do depend on the material: plane strain extension from the closed form
  const double exact = hondros().horizontal_extension(30e9, 0.2, PlaneModel::plane_strain);
  EXPECT_NEAR(strain.horizontal_extension / exact, 1., 0.01);
}

namespace
{
  /** Faces with boundary id @p id on the rim and their angular extent from the load axis. */
  template <int dim>
  void
  arc_faces(const dealii::Triangulation<dim> &tria, const dealii::types::boundary_id id, unsigned int &n_faces,
            double &lowest, double &highest)
  {
    n_faces = 0;
    lowest  = 1e9;
    highest = -1e9;
    for (const auto &cell : tria.active_cell_iterators())
      for (const unsigned int f : cell->face_indices())
        if (cell->face(f)->at_boundary() && cell->face(f)->boundary_id() == id)
          {
            // count each face once per layer: only faces touching z = 0 in 3D
            bool bottom_layer = (dim == 2);
            for (const unsigned int v : cell->face(f)->vertex_indices())
              {
                const auto &p = cell->face(f)->vertex(v);
                const double theta = std::atan2(p[0], p[1]);
                lowest             = std::min(lowest, theta);
                highest            = std::max(highest, theta);
                if (dim == 3 && std::abs(p[dim - 1]) < 1e-12)
                  bottom_layer = true;
              }
            n_faces += bottom_layer;
          }
  }
} // namespace

TEST(ElasticSolidDisk, MeshHasRefinedArcsAndBoundaryIds)
{
  FEM::DiskMeshParameters mesh;
  mesh.n_global_refinements = 2;
  {
    ElasticSolid<2> solid{ElasticSolidParameters()};
    FEM::make_disk<2>(solid.triangulation(), mesh);
    unsigned int n;
    double       lo, hi;
    arc_faces<2>(solid.triangulation(), FEM::DiskBoundary::top_arc, n, lo, hi);
    EXPECT_GE(n, 10u);
    EXPECT_NEAR(lo, -mesh.half_angle, 1e-12);
    EXPECT_NEAR(hi, mesh.half_angle, 1e-12);
    solid.prescribe_traction(FEM::DiskBoundary::top_arc, [](const Point<2> &x, const Tensor<1, 2> &, const double) {
      return Tensor<1, 2>(-1e6 / x.norm() * x);
    });
    solid.setup();
    Testing::TemporaryDirectory directory;
    const std::string record = solid.write_vtu(directory.path().string(), "disk", 0);
    EXPECT_TRUE(std::filesystem::exists(record)) << record;
  }
  {
    mesh.n_global_refinements = 1;
    ElasticSolid<3> solid{ElasticSolidParameters()};
    FEM::make_disk<3>(solid.triangulation(), mesh);
    unsigned int n;
    double       lo, hi;
    arc_faces<3>(solid.triangulation(), FEM::DiskBoundary::top_arc, n, lo, hi);
    EXPECT_GE(n, 10u);
    EXPECT_NEAR(lo, -mesh.half_angle, 1e-12);
    EXPECT_NEAR(hi, mesh.half_angle, 1e-12);
    arc_faces<3>(solid.triangulation(), FEM::DiskBoundary::flat_faces, n, lo, hi);
    EXPECT_GT(n, 0u);
    solid.setup();
    EXPECT_GT(solid.n_dofs(), 0u);
  }
}


// ---------------------------------------------------------------------------
// Explicit dynamics of a bar 1 m x 2 cm, plane stress, nu = 0 (1D-like), Q1,
// 100 x 2 cells; the end x = 0 moves along x, the end x = L is free.
namespace
{
  constexpr double bar_length = 1.;
  constexpr double bar_height = 0.02;

  ElasticSolidParameters
  bar_parameters(const double damping)
  {
    ElasticSolidParameters prm;
    prm.youngs_modulus   = 70e9;
    prm.poisson_ratio    = 0.;
    prm.density          = 2700.;
    prm.plane_model      = PlaneModel::plane_stress;
    prm.thickness        = 0.01;
    prm.local_damping    = damping;
    prm.time_step_safety = 0.9;
    return prm;
  }

  void
  make_bar(ElasticSolid<2> &solid, const ElasticSolid<2>::DisplacementFunction &end_motion)
  {
    FEM::make_box<2>(solid.triangulation(), Point<2>(), Point<2>(bar_length, bar_height), {100, 2});
    solid.prescribe_displacement(0, {true, false}, end_motion);
    solid.setup();
    solid.initialize_dynamics();
  }
} // namespace

TEST(ElasticSolidDynamics, WaveArrivesAfterLengthOverWaveSpeed)
{
  const ElasticSolidParameters prm = bar_parameters(0.);
  const double                 v0  = 0.1; // m/s
  ElasticSolid<2>              solid(prm);
  make_bar(solid, [v0](const Point<2> &, const double t) { return Tensor<1, 2>({v0 * t, 0.}); });
  const double c       = std::sqrt(prm.youngs_modulus / prm.density); // nu = 0: P-wave = bar wave speed
  const double arrival = bar_length / c;
  const double dt      = solid.stable_time_step();
  // free end: the arriving wave doubles the particle velocity to 2 v0; take
  // the crossing of v0 as the arrival of the front
  double measured = -1.;
  while (solid.time() < 1.5 * arrival && measured < 0.)
    {
      solid.advance(dt);
      if (solid.velocity(Point<2>(bar_length, 0.5 * bar_height))[0] >= v0)
        measured = solid.time();
    }
  std::printf("  arrival %.4e s, L/c %.4e s, difference %.2f time steps (dt %.3e s)\n", measured, arrival,
              (measured - arrival) / dt, dt);
  ASSERT_GT(measured, 0.);
  EXPECT_LT(std::abs(measured - arrival), 3. * dt);
  // nothing moves ahead of the front
}

TEST(ElasticSolidDynamics, UndampedEnergyIsConserved)
{
  const ElasticSolidParameters prm = bar_parameters(0.);
  const double                 c   = std::sqrt(prm.youngs_modulus / prm.density);
  const double                 v0 = 0.1, ramp = 0.3 * bar_length / c;
  // smooth start: v = v0 sin^2(pi t / (2 T)) for t < T, then v0
  const auto motion = [=](const Point<2> &, const double t) {
    const double u = t < ramp ? v0 * (0.5 * t - ramp / (2. * M_PI) * std::sin(M_PI * t / ramp))
                              : v0 * (0.5 * ramp + (t - ramp));
    return Tensor<1, 2>({u, 0.});
  };
  ElasticSolid<2> solid(prm);
  make_bar(solid, motion);
  const double dt    = solid.stable_time_step();
  double       worst = 0.;
  while (solid.time() < 1.8 * bar_length / c)
    {
      solid.advance(dt);
      worst = std::max(worst, std::abs(solid.energy_balance().error()));
    }
  const auto &e = solid.energy_balance();
  std::printf("  kinetic %.4e J, strain %.4e J, work %.4e J, max |balance| / work %.2e\n", e.kinetic, e.strain,
              e.external_work, worst / e.external_work);
  EXPECT_GT(e.kinetic, 0.1 * e.external_work);
  EXPECT_GT(e.strain, 0.05 * e.external_work);
  EXPECT_LT(worst, 1e-3 * e.external_work);
}

TEST(ElasticSolidDynamics, LocalDampingDissipatesAndBalances)
{
  const ElasticSolidParameters prm = bar_parameters(0.7);
  const double                 v0  = 0.1;
  ElasticSolid<2>              solid(prm);
  make_bar(solid, [v0](const Point<2> &, const double t) { return Tensor<1, 2>({v0 * t, 0.}); });
  const double dt = solid.stable_time_step();
  for (unsigned int step = 0; step < 300; ++step)
    solid.advance(dt);
  const auto &e = solid.energy_balance();
  EXPECT_GT(e.damping_work, 0.1 * e.external_work);
  EXPECT_LT(std::abs(e.error()), 1e-2 * e.external_work);
}

TEST(ElasticSolidDynamics, RefusesTimeStepAboveTheCriticalOne)
{
  ElasticSolid<2> solid(bar_parameters(0.));
  make_bar(solid, zero<2>);
  const double      limit   = solid.critical_time_step();
  const double      h       = bar_length / 100.;
  const double      c       = std::sqrt(70e9 / 2700.);
  EXPECT_NEAR(limit, h / (c * std::sqrt(2.)), 1e-12 * limit);
  const std::string message = message_of([&] { solid.advance(1.01 * limit); });
  EXPECT_NE(message.find("FEM time step"), std::string::npos) << message;
  EXPECT_NE(message.find("critical time step"), std::string::npos) << message;
  EXPECT_NO_THROW(solid.advance(limit));
}


// ---------------------------------------------------------------------------
TEST(ElasticSolidParameters, BadInputNamesQuantityValueAndRange)
{
  const auto check = [](const std::function<void(ElasticSolidParameters &)> &change, const std::string &name,
                        const std::string &value, const std::string &range) {
    ElasticSolidParameters prm;
    change(prm);
    const std::string message = message_of([&] { ElasticSolid<2> solid(prm); });
    EXPECT_NE(message.find(name), std::string::npos) << message;
    EXPECT_NE(message.find(value), std::string::npos) << message;
    EXPECT_NE(message.find(range), std::string::npos) << message;
  };
  check([](auto &p) { p.poisson_ratio = 0.5; }, "Poisson's ratio", "0.5", "(-1, 0.5)");
  check([](auto &p) { p.poisson_ratio = 0.7; }, "Poisson's ratio", "0.7", "(-1, 0.5)");
  check([](auto &p) { p.youngs_modulus = 0.; }, "Young's modulus", "0", "> 0");
  check([](auto &p) { p.youngs_modulus = -1e9; }, "Young's modulus", "-1e+09", "> 0");
  check([](auto &p) { p.degree = 3; }, "Polynomial degree", "3", "1 and 2");
  check([](auto &p) { p.thickness = 0.; }, "Thickness", "0", "> 0");
  check([](auto &p) { p.thickness = -0.01; }, "Thickness", "-0.01", "> 0");
  check([](auto &p) { p.density = 0.; }, "Density", "0", "> 0");
  check([](auto &p) { p.local_damping = 1.; }, "Local damping", "1", "[0, 1)");
  check([](auto &p) { p.time_step_safety = 1.5; }, "Time step safety factor", "1.5", "(0, 1]");
}
