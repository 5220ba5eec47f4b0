// FE cost on 1 or N MPI ranks (fem/elastic_solid.h, "MPI"): explicit step
// (begin_step + a point force + end_step) per DoF, and the static solve (first
// solve with the factorisation or the GAMG set-up, then the reused one) on a
// box fixed at one end and loaded by a traction at the other, 2D Q1 (plane
// stress) and 3D Q1, 1e4 to 1e5 DoFs.
//   fe_ranks_benchmark                 one rank (UMFPACK)
//   mpirun -n 2 fe_ranks_benchmark     two ranks (PETSc CG + GAMG)
// prints Markdown table rows (rank 0).
#include <deal.II/base/mpi.h>

#include <fem/elastic_solid.h>
#include <fem/meshes.h>

#include <cstdio>

#include "wall_clock.h"

namespace
{
  using Benchmarks::now;

  template <int dim>
  void
  measure(const std::vector<unsigned int> &cells, const unsigned int refinements)
  {
    const unsigned int n_ranks = dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD);
    FEM::ElasticSolidParameters p;
    p.youngs_modulus = 30e9;
    p.poisson_ratio  = 0.25;
    p.density        = 2650.;
    p.degree         = 1;
    p.plane_model    = FEM::Analytical::PlaneModel::plane_stress;
    p.thickness      = 0.01;
    p.local_damping  = 0.1;
    FEM::ElasticSolid<dim> solid(p);
    dealii::Point<dim>     upper;
    for (unsigned int d = 0; d < dim; ++d)
      upper[d] = 0.1 * cells[d] / cells[0];
    FEM::make_box<dim>(solid.triangulation(), dealii::Point<dim>(), upper, cells, refinements);
    solid.prescribe_displacement(0, std::vector<bool>(dim, true),
                                 [](const dealii::Point<dim> &, const double) { return dealii::Tensor<1, dim>(); });
    solid.prescribe_traction(1, [](const dealii::Point<dim> &, const dealii::Tensor<1, dim> &, const double t) {
      dealii::Tensor<1, dim> s;
      s[0] = 1e6 * t;
      s[1] = 2e5 * t;
      return s;
    });
    double t0 = now();
    solid.setup();
    const double t_setup = now() - t0;
    t0                   = now();
    solid.solve_static(1.);
    const double first = now() - t0;
    const unsigned int n_static = 5;
    t0                          = now();
    for (unsigned int k = 0; k < n_static; ++k)
      solid.solve_static(1. + k);
    const double t_static = (now() - t0) / n_static;
    solid.initialize_dynamics();
    const double       dt      = solid.stable_time_step();
    const unsigned int n_steps = 100;
    dealii::Point<dim> at;
    at[0] = 0.5 * upper[0];
    dealii::Tensor<1, dim> f;
    f[1] = 1e3;
    t0   = now();
    for (unsigned int k = 0; k < n_steps; ++k)
      {
        solid.begin_step(dt);
        solid.add_point_force(at, f);
        solid.end_step();
      }
    const double t_explicit = (now() - t0) / n_steps;
    const double n          = static_cast<double>(solid.n_dofs());
    if (dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
      std::printf("| %dD Q1 | %u | %8.0f | %.3g | %.3g | %.3g | %.3g | %.3g | %.2g |\n", dim, n_ranks, n, t_setup,
                  t_explicit, t_explicit / n, first, t_static, solid.relative_residual());
  }
} // namespace

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  if (dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
    std::printf("| element | ranks | DoFs | setup (s) | explicit step (s) | per DoF per step (s) | first static solve "
                "(s) | reused static solve (s) | ||b - Ku||/||b|| |\n|---|---|---|---|---|---|---|---|---|\n");
  measure<2>({64, 16}, 1);   // 8.5e3 DoFs
  measure<2>({128, 32}, 1);  // 3.3e4 DoFs
  measure<2>({256, 64}, 1);  // 1.3e5 DoFs
  measure<3>({16, 4, 4}, 1); // 7.4e3 DoFs
  measure<3>({32, 8, 8}, 1); // 5.6e4 DoFs
  return 0;
}
