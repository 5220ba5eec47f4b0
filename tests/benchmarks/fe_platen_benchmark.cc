// FE cost per degree of freedom per step of an FE platen (FEM::ElasticSolid,
// 2D plane stress Q1 and Q2, 3D Q1), explicit (begin_step + one facet force +
// end_step) and quasi-static (solve_static with the factorisation reused), on
// the built-in flat platen block at several mesh sizes.
//   fe_platen_benchmark            prints a Markdown table
#include <deal.II/base/mpi.h>

#include <fem/elastic_solid.h>
#include <fem/platen_meshes.h>

#include <cstdio>

#include "wall_clock.h"

namespace
{
  using Benchmarks::now;

  template <int dim>
  void
  measure(const unsigned int degree, const double h)
  {
    FEM::ElasticSolidParameters p;
    p.youngs_modulus = 200e9;
    p.poisson_ratio  = 0.3;
    p.density        = 7850.;
    p.degree         = degree;
    p.plane_model    = FEM::Analytical::PlaneModel::plane_stress;
    p.thickness      = 0.025;
    FEM::ElasticSolid<dim>    solid(p);
    FEM::PlatenMeshParameters mp;
    mp.width        = 0.05;
    mp.height       = 0.01;
    mp.thickness    = 0.025;
    mp.contact_size = h;
    mp.max_size     = 4. * h;
    mp.fine_half_width = 0.0075;
    FEM::make_platen<dim>(solid.triangulation(), mp);
    solid.drive_boundary(FEM::PlatenBoundary::back, dealii::Tensor<1, dim>(), 0.);
    solid.setup();
    const auto surface = solid.contact_surface(FEM::PlatenBoundary::contact);
    dealii::Tensor<1, dim> f;
    f[1] = 1e3;
    dealii::Point<dim - 1> xi;
    for (int d = 0; d + 1 < dim; ++d)
      xi[d] = 0.5;
    // quasi-static: first solve factorises, then repeated solves
    double t0 = now();
    solid.add_facet_force(surface, surface.n_facets() / 2, xi, f);
    solid.solve_static();
    const double factorise = now() - t0;
    const unsigned int n_static = 20;
    t0 = now();
    for (unsigned int k = 0; k < n_static; ++k)
      {
        solid.add_facet_force(surface, surface.n_facets() / 2, xi, f);
        solid.solve_static();
      }
    const double t_static = (now() - t0) / n_static;
    // explicit
    solid.initialize_dynamics();
    const double dt = solid.stable_time_step();
    const unsigned int n_steps = 200;
    t0 = now();
    for (unsigned int k = 0; k < n_steps; ++k)
      {
        solid.begin_step(dt);
        solid.add_facet_force(surface, surface.n_facets() / 2, xi, f);
        solid.end_step();
      }
    const double t_explicit = (now() - t0) / n_steps;
    const double n          = static_cast<double>(solid.n_dofs());
    std::printf("| %dD Q%u | %.2g | %8.0f | %.3g | %.3g | %.3g | %.3g | %.3g |\n", dim, degree, h, n, t_explicit,
                t_explicit / n, factorise, t_static, t_static / n);
  }
} // namespace

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  std::printf("| element | h at contact (m) | DoFs | explicit step (s) | per DoF per step (s) | first static "
              "solve incl. factorisation (s) | static solve (s) | per DoF per solve (s) |\n|---|---|---|---|---|---|---|---|\n");
  for (const double h : {2e-3, 1e-3, 0.5e-3, 0.25e-3})
    measure<2>(1, h);
  for (const double h : {2e-3, 1e-3, 0.5e-3})
    measure<2>(2, h);
  for (const double h : {4e-3, 2e-3, 1e-3})
    measure<3>(1, h);
  return 0;
}
