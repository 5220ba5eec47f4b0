/**
 * @file elastic_solid.cc
 * ElasticSolid, part 1 of 3: construction and parameter checks, set-up (DoFs,
 * hanging-node and prescribed constraints, sparsity), assembly (stiffness,
 * lumped mass, external forces, prescribed displacements) and the static
 * solve on one rank (UMFPACK) and on several (PETSc CG + GAMG), reactions.
 *
 * The Implementation (fem/elastic_solid_internal.h) is created, and destroyed,
 * here: this is the one unit that sees the complete ParallelSolver (PETSc).
 * It calls nothing of the other two units; elastic_solid_explicit.cc calls
 * its assembly (external force, lumped mass, prescribed displacement), whose
 * instantiations come from the explicit instantiation of ElasticSolid<2> and
 * <3> at the end of this file.
 *
 * Why three units and this one the largest (issue 13): every unit that sees
 * the Implementation pays about 9 s CPU for the deal.II headers its members
 * need (triangulation, DoFHandler, FESystem, ...) before any code of its own;
 * the one-file unit cost 29 s CPU, the three cost 23 + 11 + 20 s. So the
 * seams are grouped by the heavy headers they use, not split further: the
 * set-up, the assemblies and the static solvers (one rank and several) all
 * need DoFTools and FEValues, and the PETSc solver, and stay together here.
 */
#include <deal.II/base/quadrature_lib.h>

#include <deal.II/dofs/dof_tools.h>

#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_values.h>

#include <deal.II/grid/grid_tools_cache.h>

#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/petsc_sparse_matrix.h>
#include <deal.II/lac/petsc_vector.h>
#include <deal.II/lac/sparsity_tools.h>

#include <fem/elastic_solid_internal.h>

#include <petscksp.h>

#include <cmath>
#include <limits>
#include <map>
#include <set>

namespace FEM
{
  namespace
  {
    /** Largest ratio of the true residual to the right-hand side accepted from the direct solver. */
    constexpr double max_relative_residual = 1e-8;
    /** Relative tolerance of the parallel CG on the unpreconditioned residual ||b - K u|| / ||b||. */
    constexpr double parallel_cg_tolerance = 1e-10;

    /**
     * Make @p constraints (not closed yet) hold the union of the lines known on
     * every rank. On a distributed mesh each rank computes the hanging-node
     * constraints of its owned and ghost cells only; the replicated vectors of
     * ElasticSolid (see the header) need all of them. Identical lines from
     * several ranks are taken once; close() then sorts lines and entries, so
     * every rank ends with the same object.
     */
    void
    merge_constraints_over_ranks(AffineConstraints<double> &constraints, const MPI_Comm communicator)
    {
      if (Utilities::MPI::n_mpi_processes(communicator) == 1)
        return;
      using Entries = std::vector<std::pair<types::global_dof_index, double>>;
      std::vector<std::pair<types::global_dof_index, std::pair<Entries, double>>> mine;
      for (const auto &line : constraints.get_lines())
        mine.push_back({line.index, {Entries(line.entries.begin(), line.entries.end()), line.inhomogeneity}});
      const auto all = Utilities::MPI::all_gather(communicator, mine);
      for (const auto &lines : all)
        for (const auto &[index, line] : lines)
          if (!constraints.is_constrained(index))
            {
              constraints.add_line(index);
              constraints.add_entries(index, line.first);
              constraints.set_inhomogeneity(index, line.second);
            }
    }
  } // namespace


  /** The distributed static solver (more than one rank). */
  template <int dim>
  struct ElasticSolid<dim>::Implementation::ParallelSolver
  {
    IndexSet                         owned, relevant;
    PETScWrappers::MPI::SparseMatrix matrix; ///< C^T K C, rows by owner
    KSP                              ksp        = nullptr;
    unsigned int                     iterations = 0; ///< of the last solve
    ~ParallelSolver()
    {
      if (ksp != nullptr)
        KSPDestroy(&ksp);
    }
  };


  void
  ElasticSolidParameters::validate() const
  {
    AssertThrow(youngs_modulus > 0. && std::isfinite(youngs_modulus),
                ExcMessage("FEM/Young's modulus = " + str(youngs_modulus) +
                           " Pa is not allowed: it must be > 0 (and finite)."));
    AssertThrow(poisson_ratio > -1. && poisson_ratio < 0.5,
                ExcMessage("FEM/Poisson's ratio = " + str(poisson_ratio) +
                           " is outside the allowed range (-1, 0.5); 0.5 is incompressible, "
                           "which a displacement-only element cannot represent."));
    AssertThrow(density > 0. && std::isfinite(density),
                ExcMessage("FEM/Density = " + str(density) + " kg/m^3 is not allowed: it must be > 0."));
    AssertThrow(degree == 1 || degree == 2,
                ExcMessage("FEM/Polynomial degree = " + std::to_string(degree) +
                           " is not supported: allowed values are 1 and 2."));
    AssertThrow(thickness > 0. && std::isfinite(thickness),
                ExcMessage("FEM/Thickness = " + str(thickness) + " m is not allowed: it must be > 0."));
    AssertThrow(local_damping >= 0. && local_damping < 1.,
                ExcMessage("FEM/Local damping = " + str(local_damping) +
                           " is outside the allowed range [0, 1)."));
    AssertThrow(time_step_safety > 0. && time_step_safety <= 1.,
                ExcMessage("FEM/Time step safety factor = " + str(time_step_safety) +
                           " is outside the allowed range (0, 1]."));
  }

  template <int dim>
  ElasticSolid<dim>::Implementation::Implementation(const ElasticSolidParameters &parameters,
                                                    const MPI_Comm                communicator)
    : n_ranks(Utilities::MPI::n_mpi_processes(communicator))
    , this_rank(Utilities::MPI::this_mpi_process(communicator))
    , prm(parameters)
    , communicator(communicator)
    , tria(communicator)
    , fe(FE_Q<dim>(std::max(parameters.degree, 1u)), dim)
    , mapping(std::max(parameters.degree, 1u))
  {
    const double E = prm.youngs_modulus, nu = prm.poisson_ratio;
    mu     = E / (2. * (1. + nu));
    lambda = E * nu / ((1. + nu) * (1. - 2. * nu));
    if (dim == 2 && prm.plane_model == Analytical::PlaneModel::plane_stress)
      lambda = 2. * lambda * mu / (lambda + 2. * mu); // sigma_zz = 0 eliminates eps_zz
    thickness_factor = (dim == 2 ? prm.thickness : 1.);
  }

  template <int dim>
  void
  ElasticSolid<dim>::Implementation::assemble_stiffness()
  {
    const QGauss<dim>  quadrature(fe.degree + 1);
    FEValues<dim>      fe_values(mapping, fe, quadrature,
                            update_gradients | update_JxW_values | update_quadrature_points);
    const unsigned int n = fe.n_dofs_per_cell();
    FullMatrix<double> cell_matrix(n, n);
    std::vector<types::global_dof_index> dofs(n);
    std::vector<SymmetricTensor<2, dim>> eps(n);
    std::vector<double>                  div(n);
    const FEValuesExtractors::Vector     u(0);

    stiffness = 0.;
    if (parallel)
      parallel->matrix = 0.;
    else
      constrained_stiffness = 0.;
    for (const auto &cell : dof_handler.active_cell_iterators())
      {
        if (!cell->is_locally_owned())
          continue;
        fe_values.reinit(cell);
        cell_matrix = 0.;
        for (unsigned int q = 0; q < quadrature.size(); ++q)
          {
            for (unsigned int i = 0; i < n; ++i)
              {
                eps[i] = fe_values[u].symmetric_gradient(i, q);
                div[i] = fe_values[u].divergence(i, q);
              }
            const double w = fe_values.JxW(q) * thickness_factor * weight_at(fe_values.quadrature_point(q));
            for (unsigned int i = 0; i < n; ++i)
              for (unsigned int j = 0; j <= i; ++j)
                cell_matrix(i, j) += (2. * mu * (eps[i] * eps[j]) + lambda * div[i] * div[j]) * w;
          }
        for (unsigned int i = 0; i < n; ++i)
          for (unsigned int j = i + 1; j < n; ++j)
            cell_matrix(i, j) = cell_matrix(j, i);
        cell->get_dof_indices(dofs);
        stiffness.add(dofs, cell_matrix);
        if (parallel)
          constraints.distribute_local_to_global(cell_matrix, dofs, parallel->matrix);
        else
          constraints.distribute_local_to_global(cell_matrix, dofs, constrained_stiffness);
      }
    if (parallel)
      parallel->matrix.compress(VectorOperation::add);
  }

  template <int dim>
  void
  ElasticSolid<dim>::Implementation::assemble_lumped_mass()
  {
    Vector<double> full;
    nodal_mass(full);
    // Hanging DoFs pass their mass to their masters (C^T M 1, the row sum of
    // the condensed mass matrix); constrained rows become zero.
    lumped_mass = full;
    constraints.condense(lumped_mass);
  }

  template <int dim>
  void
  ElasticSolid<dim>::Implementation::nodal_mass(Vector<double> &full) const
  {
    // Row-sum lumping: m_i = integral of w rho phi_i, positive for FE_Q(1, 2)
    // (tensor products of the 1D weights 1/2 and 1/6, 2/3, 1/6) and w = 1.
    const QGauss<dim>  quadrature(fe.degree + 1);
    FEValues<dim>      fe_values(mapping, fe, quadrature, update_values | update_JxW_values | update_quadrature_points);
    const unsigned int n = fe.n_dofs_per_cell();
    std::vector<types::global_dof_index> dofs(n);
    full.reinit(dof_handler.n_dofs());
    for (const auto &cell : dof_handler.active_cell_iterators())
      {
        if (!cell->is_locally_owned())
          continue;
        fe_values.reinit(cell);
        cell->get_dof_indices(dofs);
        for (unsigned int i = 0; i < n; ++i)
          {
            const unsigned int c = fe.system_to_component_index(i).first;
            double             m = 0.;
            for (unsigned int q = 0; q < quadrature.size(); ++q)
              {
                const double w = weight_at(fe_values.quadrature_point(q));
                AssertThrow(w >= 0. && w <= 1.,
                            ExcMessage("ElasticSolid: the bridging weight is " + str(w) +
                                       " at a quadrature point, outside [0, 1]."));
                m += fe_values.shape_value_component(i, q, c) * fe_values.JxW(q) * w;
              }
            full[dofs[i]] += prm.density * thickness_factor * m;
          }
      }
    sum_over_ranks(full);
  }

  template <int dim>
  void
  ElasticSolid<dim>::Implementation::assemble_external_force(const double t, Vector<double> &f, const bool sum) const
  {
    f.reinit(dof_handler.n_dofs());
    const unsigned int n = fe.n_dofs_per_cell();
    std::vector<types::global_dof_index> dofs(n);
    if (body_force)
      {
        const QGauss<dim> quadrature(fe.degree + 1);
        FEValues<dim>     fe_values(mapping, fe, quadrature,
                                update_values | update_quadrature_points | update_JxW_values);
        for (const auto &cell : dof_handler.active_cell_iterators())
          {
            if (!cell->is_locally_owned())
              continue;
            fe_values.reinit(cell);
            cell->get_dof_indices(dofs);
            for (unsigned int q = 0; q < quadrature.size(); ++q)
              {
                const Tensor<1, dim> b = body_force(fe_values.quadrature_point(q));
                const double         w = fe_values.JxW(q) * thickness_factor;
                for (unsigned int i = 0; i < n; ++i)
                  {
                    const unsigned int c = fe.system_to_component_index(i).first;
                    f[dofs[i]] += b[c] * fe_values.shape_value_component(i, q, c) * w;
                  }
              }
          }
      }
    if (!traction_conditions.empty())
      {
        const QGauss<dim - 1> quadrature(fe.degree + 1);
        FEFaceValues<dim>     fe_face_values(mapping, fe, quadrature,
                                         update_values | update_quadrature_points |
                                           update_normal_vectors | update_JxW_values);
        for (const auto &cell : dof_handler.active_cell_iterators())
          {
            if (!cell->is_locally_owned() || !cell->at_boundary())
              continue;
            for (const unsigned int face : cell->face_indices())
              {
                if (!cell->face(face)->at_boundary())
                  continue;
                const types::boundary_id id = cell->face(face)->boundary_id();
                bool                     reinit_done = false;
                for (const auto &condition : traction_conditions)
                  {
                    if (condition.first != id)
                      continue;
                    if (!reinit_done)
                      {
                        fe_face_values.reinit(cell, face);
                        cell->get_dof_indices(dofs);
                        reinit_done = true;
                      }
                    for (unsigned int q = 0; q < quadrature.size(); ++q)
                      {
                        const Tensor<1, dim> traction =
                          condition.second(fe_face_values.quadrature_point(q),
                                           fe_face_values.normal_vector(q), t);
                        const double w = fe_face_values.JxW(q) * thickness_factor;
                        for (unsigned int i = 0; i < n; ++i)
                          {
                            const unsigned int c = fe.system_to_component_index(i).first;
                            f[dofs[i]] += traction[c] * fe_face_values.shape_value_component(i, q, c) * w;
                          }
                      }
                  }
              }
          }
      }
    if (n_ranks > 1)
      {
        // this rank's cells and point forces, then the replicated facet forces
        if (owned_point_forces.size() == f.size())
          f += owned_point_forces;
        if (!sum)
          return; // the caller sums and adds point_forces (evaluate_forces())
        sum_over_ranks(f);
      }
    if (point_forces.size() == f.size())
      f += point_forces;
  }

  template <int dim>
  void
  ElasticSolid<dim>::Implementation::prescribed_displacement(const double t, Vector<double> &g) const
  {
    g.reinit(dof_handler.n_dofs());
    for (const PrescribedDof &d : prescribed)
      g[d.index] = displacement_conditions[d.condition].value(d.point, t)[d.component];
    hanging_constraints.distribute(g);
  }

  template <int dim>
  void
  ElasticSolid<dim>::Implementation::setup_parallel_solver()
  {
    parallel        = std::make_unique<ParallelSolver>();
    ParallelSolver &ps = *parallel;
    ps.owned           = dof_handler.locally_owned_dofs();
    DoFTools::extract_locally_relevant_dofs(dof_handler, ps.relevant);
    AssertThrow(ps.owned.is_contiguous(),
                ExcMessage("ElasticSolid: internal error, the locally owned DoFs are not contiguous."));
    DynamicSparsityPattern dsp(ps.relevant);
    DoFTools::make_sparsity_pattern(dof_handler, dsp, constraints, false);
    SparsityTools::distribute_sparsity_pattern(dsp, ps.owned, communicator, ps.relevant);
    ps.matrix.reinit(ps.owned, ps.owned, dsp, communicator);
  }

  template <int dim>
  double
  ElasticSolid<dim>::Implementation::parallel_solve(const Vector<double> &rhs, Vector<double> &w)
  {
    ParallelSolver &ps    = *parallel;
    const auto      check = [](const PetscErrorCode ierr, const char *call) {
      AssertThrow(ierr == 0, ExcMessage(std::string("ElasticSolid::solve_static(): PETSc ") + call +
                                        " failed with error code " + std::to_string(ierr) + "."));
    };
    if (ps.ksp == nullptr)
      {
        // CG on the unpreconditioned residual (PETSc's default norm is the
        // preconditioned one, which can stop far from equilibrium) with GAMG,
        // given the rigid-body modes as near-null space; set up once, reused.
        check(KSPCreate(communicator, &ps.ksp), "KSPCreate");
        check(KSPSetOperators(ps.ksp, ps.matrix, ps.matrix), "KSPSetOperators");
        check(KSPSetType(ps.ksp, KSPCG), "KSPSetType");
        check(KSPSetNormType(ps.ksp, KSP_NORM_UNPRECONDITIONED), "KSPSetNormType");
        check(KSPSetTolerances(ps.ksp, parallel_cg_tolerance, 0., PETSC_DEFAULT, 10000), "KSPSetTolerances");
        PC pc;
        check(KSPGetPC(ps.ksp, &pc), "KSPGetPC");
        check(PCSetType(pc, PCGAMG), "PCSetType");

        std::map<types::global_dof_index, Point<dim>> support;
        DoFTools::map_dofs_to_support_points(mapping, dof_handler, support);
        const unsigned int                      n_modes = (dim == 2 ? 3 : 6);
        std::vector<PETScWrappers::MPI::Vector> modes(n_modes);
        for (auto &v : modes)
          v.reinit(ps.owned, communicator);
        std::vector<PetscScalar *> a(n_modes);
        for (unsigned int k = 0; k < n_modes; ++k)
          check(VecGetArray(modes[k], &a[k]), "VecGetArray");
        std::size_t j = 0;
        for (const auto i : ps.owned)
          {
            if (!constraints.is_constrained(i))
              {
                const Point<dim> &x = support.at(i);
                const unsigned    c = dof_component[i];
                a[c][j]             = 1.; // translations
                if constexpr (dim == 2)
                  a[2][j] = (c == 0 ? -x[1] : x[0]);
                else
                  {
                    a[3][j] = (c == 0 ? -x[1] : c == 1 ? x[0] : 0.); // about z
                    a[4][j] = (c == 1 ? -x[2] : c == 2 ? x[1] : 0.); // about x
                    a[5][j] = (c == 2 ? -x[0] : c == 0 ? x[2] : 0.); // about y
                  }
              }
            ++j;
          }
        for (unsigned int k = 0; k < n_modes; ++k)
          check(VecRestoreArray(modes[k], &a[k]), "VecRestoreArray");
        // PETSc wants an orthonormal basis: modified Gram-Schmidt
        std::vector<Vec> vecs;
        for (unsigned int k = 0; k < n_modes; ++k)
          {
            for (unsigned int l = 0; l < k; ++l)
              modes[k].add(-(modes[k] * modes[l]), modes[l]);
            const double norm = modes[k].l2_norm();
            if (norm > 0.)
              {
                modes[k] /= norm;
                vecs.push_back(modes[k]);
              }
          }
        MatNullSpace near_null;
        check(MatNullSpaceCreate(communicator, PETSC_FALSE, vecs.size(), vecs.data(), &near_null),
              "MatNullSpaceCreate");
        check(MatSetNearNullSpace(ps.matrix, near_null), "MatSetNearNullSpace");
        check(MatNullSpaceDestroy(&near_null), "MatNullSpaceDestroy");
        check(KSPSetUp(ps.ksp), "KSPSetUp");
      }

    PETScWrappers::MPI::Vector b(ps.owned, communicator), x(ps.owned, communicator), r(ps.owned, communicator);
    {
      PetscScalar *v;
      check(VecGetArray(b, &v), "VecGetArray");
      std::size_t k = 0;
      for (const auto i : ps.owned)
        v[k++] = rhs[i];
      check(VecRestoreArray(b, &v), "VecRestoreArray");
    }
    check(KSPSolve(ps.ksp, b, x), "KSPSolve");
    PetscInt its = 0;
    check(KSPGetIterationNumber(ps.ksp, &its), "KSPGetIterationNumber");
    ps.iterations = static_cast<unsigned int>(its);
    const double norm_r = ps.matrix.residual(r, x, b);
    const double norm_b = b.l2_norm();

    w.reinit(dof_handler.n_dofs());
    {
      const PetscScalar *v;
      check(VecGetArrayRead(x, &v), "VecGetArrayRead");
      std::size_t k = 0;
      for (const auto i : ps.owned)
        w[i] = v[k++];
      check(VecRestoreArrayRead(x, &v), "VecRestoreArrayRead");
    }
    sum_over_ranks(w);
    return norm_b > 0. ? norm_r / norm_b : norm_r;
  }

  template <int dim>
  ElasticSolid<dim>::ElasticSolid(const ElasticSolidParameters &parameters, const MPI_Comm communicator)
  {
    parameters.validate();
    impl = std::make_unique<Implementation>(parameters, communicator);
  }

  template <int dim>
  ElasticSolid<dim>::~ElasticSolid() = default;

  template <int dim>
  Triangulation<dim, dim> &
  ElasticSolid<dim>::triangulation()
  {
    return impl->tria;
  }

  template <int dim>
  const Triangulation<dim, dim> &
  ElasticSolid<dim>::triangulation() const
  {
    return impl->tria;
  }

  template <int dim>
  const ElasticSolidParameters &
  ElasticSolid<dim>::parameters() const
  {
    return impl->prm;
  }

  template <int dim>
  void
  ElasticSolid<dim>::prescribe_displacement(const types::boundary_id    boundary,
                                            const std::vector<bool> &   components,
                                            const DisplacementFunction &displacement)
  {
    AssertThrow(components.size() == dim,
                ExcMessage("ElasticSolid::prescribe_displacement: the component mask has " +
                           std::to_string(components.size()) + " entries, expected " + std::to_string(dim) + "."));
    AssertThrow(static_cast<bool>(displacement),
                ExcMessage("ElasticSolid::prescribe_displacement: empty displacement function."));
    impl->displacement_conditions.push_back({boundary, components, displacement});
    impl->is_set_up = false;
  }

  template <int dim>
  void
  ElasticSolid<dim>::prescribe_traction(const types::boundary_id boundary, const TractionFunction &traction)
  {
    AssertThrow(static_cast<bool>(traction),
                ExcMessage("ElasticSolid::prescribe_traction: empty traction function."));
    impl->traction_conditions.emplace_back(boundary, traction);
  }

  template <int dim>
  void
  ElasticSolid<dim>::set_body_force(const BodyForceFunction &body_force)
  {
    impl->body_force = body_force;
  }

  template <int dim>
  void
  ElasticSolid<dim>::setup()
  {
    Implementation &m = *impl;
    AssertThrow(m.tria.n_active_cells() > 0,
                ExcMessage("ElasticSolid::setup(): the triangulation is empty; build the mesh first."));
    m.dof_handler.reinit(m.tria);
    m.dof_handler.distribute_dofs(m.fe);
    const types::global_dof_index n_dofs = m.dof_handler.n_dofs();

    m.hanging_constraints.clear();
    DoFTools::make_hanging_node_constraints(m.dof_handler, m.hanging_constraints);
    merge_constraints_over_ranks(m.hanging_constraints, m.communicator);
    m.hanging_constraints.close();

    // Prescribed DoFs with their support points (on the mapped geometry) and
    // components; later conditions override earlier ones on shared DoFs.
    std::map<types::global_dof_index, typename Implementation::PrescribedDof> prescribed;
    m.dof_component.assign(n_dofs, 0);
    const unsigned int                   n = m.fe.n_dofs_per_cell();
    std::vector<types::global_dof_index> dofs(n), face_dofs(m.fe.n_dofs_per_face());
    const Quadrature<dim - 1>            support(m.fe.get_unit_face_support_points());
    FEFaceValues<dim>                    support_values(m.mapping, m.fe, support, update_quadrature_points);
    m.h_min = std::numeric_limits<double>::max();
    for (const auto &cell : m.dof_handler.active_cell_iterators())
      {
        if (!cell->is_locally_owned())
          continue;
        m.h_min = std::min(m.h_min, cell->minimum_vertex_distance());
        cell->get_dof_indices(dofs);
        for (unsigned int i = 0; i < n; ++i)
          m.dof_component[dofs[i]] = m.fe.system_to_component_index(i).first;
        for (const unsigned int face : cell->face_indices())
          {
            if (!cell->face(face)->at_boundary())
              continue;
            const types::boundary_id id = cell->face(face)->boundary_id();
            bool                     reinit_done = false;
            for (unsigned int k = 0; k < m.displacement_conditions.size(); ++k)
              {
                const auto &condition = m.displacement_conditions[k];
                if (condition.boundary != id)
                  continue;
                if (!reinit_done)
                  {
                    support_values.reinit(cell, face);
                    cell->face(face)->get_dof_indices(face_dofs);
                    reinit_done = true;
                  }
                for (unsigned int i = 0; i < face_dofs.size(); ++i)
                  {
                    const unsigned int c = m.fe.face_system_to_component_index(i).first;
                    if (!condition.components[c] || m.hanging_constraints.is_constrained(face_dofs[i]))
                      continue;
                    prescribed[face_dofs[i]] = {face_dofs[i], c, support_values.quadrature_point(i), k};
                  }
              }
          }
      }
    if (m.n_ranks > 1)
      {
        // every rank found the prescribed DoFs of its own cells: take the union
        // (a DoF on two prescribed boundaries keeps the condition declared last),
        // the DoF components and the smallest cell over all ranks
        std::vector<double> mine;
        for (const auto &entry : prescribed)
          {
            const auto &d = entry.second;
            mine.insert(mine.end(), {static_cast<double>(d.index), static_cast<double>(d.component),
                                     static_cast<double>(d.condition)});
            for (unsigned int e = 0; e < dim; ++e)
              mine.push_back(d.point[e]);
          }
        for (const auto &theirs : Utilities::MPI::all_gather(m.communicator, mine))
          for (std::size_t k = 0; k < theirs.size(); k += 3 + dim)
            {
              typename Implementation::PrescribedDof d;
              d.index     = static_cast<types::global_dof_index>(theirs[k]);
              d.component = static_cast<unsigned int>(theirs[k + 1]);
              d.condition = static_cast<unsigned int>(theirs[k + 2]);
              for (unsigned int e = 0; e < dim; ++e)
                d.point[e] = theirs[k + 3 + e];
              const auto it = prescribed.find(d.index);
              if (it == prescribed.end() || it->second.condition < d.condition)
                prescribed[d.index] = d;
            }
        const int ierr = MPI_Allreduce(MPI_IN_PLACE, m.dof_component.data(), static_cast<int>(n_dofs), MPI_UNSIGNED,
                                       MPI_MAX, m.communicator);
        AssertThrowMPI(ierr);
        m.h_min = Utilities::MPI::min(m.h_min, m.communicator);
      }
    m.prescribed.clear();
    for (const auto &entry : prescribed)
      m.prescribed.push_back(entry.second);

    m.constraints.clear();
    DoFTools::make_hanging_node_constraints(m.dof_handler, m.constraints);
    merge_constraints_over_ranks(m.constraints, m.communicator);
    for (const auto &d : m.prescribed)
      if (!m.constraints.is_constrained(d.index))
        m.constraints.add_line(d.index);
    if (m.weight)
      {
        // bridging weight: DoFs with zero weighted mass (inside the DEM-only
        // region) have zero stiffness too; fix them (see the header)
        Vector<double> mass;
        m.nodal_mass(mass);
        for (types::global_dof_index i = 0; i < n_dofs; ++i)
          if (mass[i] <= 0. && !m.constraints.is_constrained(i))
            m.constraints.add_line(i);
      }
    m.constraints.close();

    // K of this rank's cells (all cells on one rank; DoFTools only visits
    // locally owned cells of a distributed mesh)
    DynamicSparsityPattern dsp(n_dofs);
    DoFTools::make_sparsity_pattern(m.dof_handler, dsp);
    m.parallel.reset();
    m.constrained_stiffness.clear();
    if (m.n_ranks == 1)
      m.constraints.condense(dsp); // room for the fill-in of the condensed matrix
    m.sparsity.copy_from(dsp);
    m.stiffness.reinit(m.sparsity);
    if (m.n_ranks == 1)
      m.constrained_stiffness.reinit(m.sparsity);
    else
      m.setup_parallel_solver();
    m.assemble_stiffness();
    m.factorised = false;

    m.solution.reinit(n_dofs);
    m.velocity.reinit(n_dofs);
    m.point_forces.reinit(n_dofs);
    m.owned_point_forces.reinit(m.n_ranks > 1 ? n_dofs : 0);
    m.external_force.reinit(n_dofs);
    m.internal_force.reinit(n_dofs);
    m.net_force.reinit(n_dofs);
    m.prescribed_now.reinit(n_dofs);
    m.lumped_mass.reinit(0);
    m.cache        = std::make_unique<GridTools::Cache<dim>>(m.tria, m.mapping);
    m.current_time = 0.;
    m.dynamics     = false;
    m.in_step      = false;
    m.is_set_up    = true;
    m.driven_dofs.clear();
  }

  template <int dim>
  types::global_dof_index
  ElasticSolid<dim>::n_dofs() const
  {
    return impl->dof_handler.n_dofs();
  }

  template <int dim>
  double
  ElasticSolid<dim>::minimum_cell_size() const
  {
    AssertThrow(impl->is_set_up, ExcMessage("ElasticSolid: call setup() first."));
    return impl->h_min;
  }

  template <int dim>
  void
  ElasticSolid<dim>::solve_static(const double time)
  {
    Implementation &m = *impl;
    AssertThrow(m.is_set_up, ExcMessage("ElasticSolid::solve_static(): call setup() first."));
    if (!m.factorised && m.n_ranks == 1)
      m.direct_solver.initialize(m.constrained_stiffness);
    m.factorised = true;
    // u = w + g: g carries the prescribed values, w solves the condensed system
    // C^T K C w = C^T (f - K g) with homogeneous constraints.
    Vector<double> g, rhs(m.solution.size()), w;
    m.prescribed_displacement(time, g);
    m.assemble_external_force(time, m.external_force);
    m.point_forces = 0.; // used by this solve only
    if (m.owned_point_forces.size() > 0)
      m.owned_point_forces = 0.;
    m.stiffness.vmult(rhs, g);
    m.sum_over_ranks(rhs);
    rhs.sadd(-1., 1., m.external_force);
    m.constraints.condense(rhs);
    if (m.n_ranks == 1)
      {
        w = rhs;
        m.direct_solver.solve(w);
        Vector<double> r(rhs.size());
        m.constrained_stiffness.vmult(r, w);
        r.sadd(-1., 1., rhs);
        const double norm_rhs = rhs.l2_norm();
        m.residual            = (norm_rhs > 0. ? r.l2_norm() / norm_rhs : r.l2_norm());
      }
    else
      m.residual = m.parallel_solve(rhs, w);
    AssertThrow(m.residual <= max_relative_residual,
                ExcMessage("ElasticSolid::solve_static(): the " +
                           std::string(m.n_ranks == 1 ? "direct solver" :
                                                        "parallel CG + GAMG (" +
                                                          std::to_string(m.parallel->iterations) + " iterations)") +
                           " left a relative residual "
                           "||b - K u||/||b|| = " + str(m.residual) + " > " + str(max_relative_residual) +
                           "; the system is singular or ill-conditioned (missing supports against "
                           "rigid-body motion?)."));
    m.constraints.distribute(w);
    m.solution = w;
    m.solution += g;
    m.prescribed_now = g;
    m.stiffness.vmult(m.internal_force, m.solution);
    m.sum_over_ranks(m.internal_force);
    m.current_time = time;
  }

  template <int dim>
  double
  ElasticSolid<dim>::relative_residual() const
  {
    return impl->residual;
  }

  template <int dim>
  Tensor<1, dim>
  ElasticSolid<dim>::reaction_force(const types::boundary_id boundary) const
  {
    const Implementation &m = *impl;
    AssertThrow(m.is_set_up, ExcMessage("ElasticSolid::reaction_force(): call setup() first."));
    std::set<types::global_dof_index>    on_boundary;
    std::vector<types::global_dof_index> face_dofs(m.fe.n_dofs_per_face());
    for (const auto &cell : m.dof_handler.active_cell_iterators())
      if (cell->is_locally_owned() && cell->at_boundary())
        for (const unsigned int face : cell->face_indices())
          if (cell->face(face)->at_boundary() && cell->face(face)->boundary_id() == boundary)
            {
              cell->face(face)->get_dof_indices(face_dofs);
              on_boundary.insert(face_dofs.begin(), face_dofs.end());
            }
    if (m.n_ranks > 1)
      {
        // the boundary's DoFs seen by any rank; the force vectors are replicated
        const std::vector<types::global_dof_index> mine(on_boundary.begin(), on_boundary.end());
        for (const auto &theirs : Utilities::MPI::all_gather(m.communicator, mine))
          on_boundary.insert(theirs.begin(), theirs.end());
      }
    Tensor<1, dim> reaction;
    for (const auto i : on_boundary)
      reaction[m.dof_component[i]] += m.internal_force[i] - m.external_force[i];
    return reaction;
  }

  template <int dim>
  void
  ElasticSolid<dim>::set_weight_function(const std::function<double(const Point<dim> &)> &weight)
  {
    AssertThrow(impl->n_ranks == 1 || !weight, ExcMessage(one_rank_only("set_weight_function()", impl->n_ranks)));
    impl->weight    = weight;
    impl->is_set_up = false;
  }

  template <int dim>
  bool
  ElasticSolid<dim>::is_constrained(const types::global_dof_index dof) const
  {
    return impl->constraints.is_constrained(dof);
  }

  template class ElasticSolid<2>;
  template class ElasticSolid<3>;
} // namespace FEM
