#include <deal.II/base/exceptions.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature_lib.h>

#include <deal.II/distributed/tria.h>

#include <deal.II/dofs/dof_handler.h>
#include <deal.II/dofs/dof_tools.h>

#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q.h>

#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/grid_tools_cache.h>

#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/petsc_sparse_matrix.h>
#include <deal.II/lac/petsc_vector.h>
#include <deal.II/lac/sparse_direct.h>
#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/sparsity_pattern.h>
#include <deal.II/lac/sparsity_tools.h>
#include <deal.II/lac/vector.h>

#include <deal.II/numerics/data_out.h>

#include <fem/elastic_solid.h>

#include <petscksp.h>

#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <sstream>

namespace FEM
{
  using namespace dealii;

  namespace
  {
    std::string
    str(const double x)
    {
      std::ostringstream s;
      s.precision(6);
      s << x;
      return s.str();
    }

    /** Largest ratio of the true residual to the right-hand side accepted from the direct solver. */
    constexpr double max_relative_residual = 1e-8;
    /** Relative tolerance of the parallel CG on the unpreconditioned residual ||b - K u|| / ||b||. */
    constexpr double parallel_cg_tolerance = 1e-10;

    /** In-place sum of @p n values over the ranks of @p communicator (nothing to do on one rank). */
    void
    sum_over_ranks(double *values, const std::size_t n, const MPI_Comm communicator)
    {
      if (n == 0 || Utilities::MPI::n_mpi_processes(communicator) == 1)
        return;
      const int ierr = MPI_Allreduce(MPI_IN_PLACE, values, static_cast<int>(n), MPI_DOUBLE, MPI_SUM, communicator);
      AssertThrowMPI(ierr);
    }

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

    /** The message of the features that need the whole mesh on one rank. */
    std::string
    one_rank_only(const std::string &what, const unsigned int n_ranks)
    {
      return "ElasticSolid::" + what + " is not available on more than one MPI rank (this run has " +
             std::to_string(n_ranks) + "): the bridging zone of the hybrid disk (DEM region/Shape = band) runs "
             "on one rank; start such scenes without mpirun.";
    }
  } // namespace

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
  class ElasticSolid<dim>::Implementation
  {
  public:
    Implementation(const ElasticSolidParameters &parameters, const MPI_Comm communicator);

    struct DisplacementCondition
    {
      types::boundary_id   boundary;
      std::vector<bool>    components;
      DisplacementFunction value;
    };
    struct PrescribedDof
    {
      types::global_dof_index index;
      unsigned int            component;
      Point<dim>              point;
      unsigned int            condition;
    };

    void
    assemble_stiffness();
    void
    assemble_lumped_mass();
    /** Unconstrained row-sum (weighted) mass of every DoF, kg. */
    void
    nodal_mass(Vector<double> &full) const;
    /** The bridging weight at @p x (1 without a weight function). */
    double
    weight_at(const Point<dim> &x) const
    {
      return weight ? weight(x) : 1.;
    }
    /** Tractions, body force and point forces at @p t (unconstrained), N. */
    void
    assemble_external_force(const double t, Vector<double> &f, const bool sum = true) const;
    /** Prescribed displacements at @p t on prescribed DoFs, hanging DoFs
     *  interpolated from them, zero elsewhere, m. */
    void
    prescribed_displacement(const double t, Vector<double> &g) const;
    /** f_ext(t), K u and the condensed net force at the current state. */
    void
    evaluate_forces(const double t);
    /** The first locally owned or ghost cell around @p point (false if there is none). */
    bool
    first_cell_around(const Point<dim> &                                                        point,
                      std::pair<typename Triangulation<dim>::active_cell_iterator, Point<dim>> &first) const;
    std::vector<std::pair<typename DoFHandler<dim>::active_cell_iterator, Point<dim>>>
    cells_around(const Point<dim> &point) const;
    SymmetricTensor<2, dim>
    stress_from_gradient(const Tensor<2, dim> &grad_u) const;
    Tensor<1, dim>
    evaluate_field(const Vector<double> &field, const Point<dim> &point) const;
    void
    kick(const double h);

    /** @name More than one MPI rank (see the class documentation in the header) */
    //@{
    /** Sum a replicated vector's per-rank contributions over the ranks (nothing on one rank). */
    void
    sum_over_ranks(Vector<double> &v) const
    {
      if (n_ranks > 1)
        FEM::sum_over_ranks(v.begin(), v.size(), communicator);
    }
    /**
     * Locally owned cells around @p point with the reference coordinates
     * (every active cell containing it within 1e-10); @p n_total receives their
     * number summed over the ranks. Collective.
     * @throws dealii::ExceptionBase (on every rank) if no rank finds the point.
     */
    std::vector<std::pair<typename DoFHandler<dim>::active_cell_iterator, Point<dim>>>
    owned_cells_around(const Point<dim> &point, double &n_total) const;
    /** Build the distributed condensed stiffness, CG + GAMG with rigid-body modes (once). */
    void
    setup_parallel_solver();
    /** Solve C^T K C w = @p rhs (condensed, replicated) on all ranks; returns ||b - K w|| / ||b||. */
    double
    parallel_solve(const Vector<double> &rhs, Vector<double> &w);

    /** The distributed static solver (more than one rank). */
    struct ParallelSolver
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
    unsigned int                    n_ranks   = 1;
    unsigned int                    this_rank = 0;
    std::unique_ptr<ParallelSolver> parallel;
    /** add_point_force() on more than one rank: this rank's part, summed with the tractions. */
    Vector<double> owned_point_forces;
    /** f_ext and K u of this rank, summed in one reduction (evaluate_forces()). */
    std::vector<double> reduction_buffer;
    //@}

    ElasticSolidParameters                    prm;
    MPI_Comm                                  communicator;
    parallel::distributed::Triangulation<dim> tria;
    FESystem<dim>                             fe;
    MappingQ<dim>                             mapping; // kept alive for the cache
    DoFHandler<dim>                           dof_handler;
    std::unique_ptr<GridTools::Cache<dim>>    cache;

    double lambda;           ///< effective first Lame constant (plane stress: lambda*), Pa
    double mu;               ///< shear modulus, Pa
    double thickness_factor; ///< t in 2D, 1 in 3D, m

    std::vector<DisplacementCondition>                          displacement_conditions;
    std::vector<std::pair<types::boundary_id, TractionFunction>> traction_conditions;
    BodyForceFunction                                           body_force;
    std::function<double(const Point<dim> &)>                   weight; ///< bridging weight w(x)

    std::vector<PrescribedDof> prescribed;
    std::vector<unsigned int>  dof_component;
    AffineConstraints<double>  hanging_constraints; ///< hanging nodes only
    AffineConstraints<double>  constraints;         ///< hanging nodes and prescribed DoFs, homogeneous
    SparsityPattern            sparsity;
    SparseMatrix<double>       stiffness;             ///< K without constraints, N/m
    SparseMatrix<double>       constrained_stiffness; ///< K condensed with the constraints, N/m
    SparseDirectUMFPACK        direct_solver;
    bool                       factorised = false;
    bool                       is_set_up  = false;
    bool                       dynamics   = false;
    double                     residual   = 0.;
    double                     h_min      = 0.;
    double                     current_time = 0.;

    Vector<double> solution;       ///< u, m
    Vector<double> velocity;       ///< v, m/s
    Vector<double> lumped_mass;    ///< row-sum mass condensed onto the free DoFs, kg
    Vector<double> external_force; ///< f_ext at the current time, N
    Vector<double> internal_force; ///< K u, N
    Vector<double> net_force;      ///< C^T (f_ext - K u), zero on constrained DoFs, N
    Vector<double> point_forces;   ///< from add_point_force(), N
    Vector<double> damping_offset; ///< set_damping_force_offsets(): empty or one per DoF, N
    Vector<double> prescribed_now; ///< g(t) at the current time, m
    double         step_dt = 0.;   ///< time step of the step begun by begin_step(), s
    bool           in_step = false;
    // state at the beginning of the current step, for the work of the step
    Vector<double> old_solution, old_external_force, old_reaction, old_prescribed;
    EnergyBalance  energy;
    /** DoFs of each driven boundary (driven_reaction() cache, cleared by setup()). */
    mutable std::map<types::boundary_id, std::vector<types::global_dof_index>> driven_dofs;
  };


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
  SymmetricTensor<2, dim>
  ElasticSolid<dim>::Implementation::stress_from_gradient(const Tensor<2, dim> &grad_u) const
  {
    const SymmetricTensor<2, dim> eps = symmetrize(grad_u);
    return lambda * trace(eps) * unit_symmetric_tensor<dim>() + 2. * mu * eps;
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
  ElasticSolid<dim>::Implementation::evaluate_forces(const double t)
  {
    if (n_ranks == 1)
      {
        assemble_external_force(t, external_force);
        stiffness.vmult(internal_force, solution);
      }
    else
      {
        // this rank's f_ext and K u summed in one MPI_Allreduce, then the
        // replicated facet forces: the arithmetic of assemble_external_force()
        assemble_external_force(t, external_force, false);
        stiffness.vmult(internal_force, solution);
        const std::size_t n = solution.size();
        reduction_buffer.resize(2 * n);
        std::copy(external_force.begin(), external_force.end(), reduction_buffer.begin());
        std::copy(internal_force.begin(), internal_force.end(), reduction_buffer.begin() + n);
        FEM::sum_over_ranks(reduction_buffer.data(), 2 * n, communicator);
        std::copy(reduction_buffer.begin(), reduction_buffer.begin() + n, external_force.begin());
        std::copy(reduction_buffer.begin() + n, reduction_buffer.end(), internal_force.begin());
        external_force += point_forces;
      }
    net_force = external_force;
    net_force -= internal_force;
    constraints.condense(net_force);
  }


  template <int dim>
  bool
  ElasticSolid<dim>::Implementation::first_cell_around(
    const Point<dim> &                                                        point,
    std::pair<typename Triangulation<dim>::active_cell_iterator, Point<dim>> &first) const
  {
    try
      {
        first = GridTools::find_active_cell_around_point(*cache, point);
        return first.first.state() == IteratorState::valid;
      }
    catch (...)
      {
        return false;
      }
  }


  template <int dim>
  std::vector<std::pair<typename DoFHandler<dim>::active_cell_iterator, Point<dim>>>
  ElasticSolid<dim>::Implementation::cells_around(const Point<dim> &point) const
  {
    AssertThrow(is_set_up, ExcMessage("ElasticSolid: call setup() before evaluating fields."));
    std::pair<typename Triangulation<dim>::active_cell_iterator, Point<dim>> first;
    const bool found = first_cell_around(point, first);
    std::ostringstream where;
    where << point;
    AssertThrow(found, ExcMessage("ElasticSolid: the point (" + where.str() +
                                  ") m is outside the finite-element mesh."));
    const auto all = GridTools::find_all_active_cells_around_point(mapping, tria, point, 1e-10, first);
    std::vector<std::pair<typename DoFHandler<dim>::active_cell_iterator, Point<dim>>> result;
    for (const auto &c : all)
      result.emplace_back(
        typename DoFHandler<dim>::active_cell_iterator(&tria, c.first->level(), c.first->index(), &dof_handler),
        c.second);
    if (result.empty())
      result.emplace_back(typename DoFHandler<dim>::active_cell_iterator(&tria, first.first->level(),
                                                                         first.first->index(), &dof_handler),
                          first.second);
    return result;
  }


  template <int dim>
  Tensor<1, dim>
  ElasticSolid<dim>::Implementation::evaluate_field(const Vector<double> &field, const Point<dim> &point) const
  {
    if (n_ranks > 1)
      {
        // the mean over the cells around the point, wherever they are owned
        double                               n_total = 0.;
        const auto                           cells   = owned_cells_around(point, n_total);
        std::vector<types::global_dof_index> dofs(fe.n_dofs_per_cell());
        double                               sum[dim] = {};
        for (const auto &[cell, reference] : cells)
          {
            cell->get_dof_indices(dofs);
            for (unsigned int i = 0; i < fe.n_dofs_per_cell(); ++i)
              sum[fe.system_to_component_index(i).first] += field[dofs[i]] * fe.shape_value(i, reference);
          }
        FEM::sum_over_ranks(sum, dim, communicator);
        Tensor<1, dim> value;
        for (unsigned int d = 0; d < dim; ++d)
          value[d] = sum[d] / n_total;
        return value;
      }
    const auto cells = cells_around(point);
    // a continuous field: the first cell suffices
    const auto &[cell, reference] = cells.front();
    std::vector<types::global_dof_index> dofs(fe.n_dofs_per_cell());
    cell->get_dof_indices(dofs);
    Tensor<1, dim> value;
    for (unsigned int i = 0; i < fe.n_dofs_per_cell(); ++i)
      {
        const unsigned int c = fe.system_to_component_index(i).first;
        value[c] += field[dofs[i]] * fe.shape_value(i, reference);
      }
    return value;
  }


  template <int dim>
  std::vector<std::pair<typename DoFHandler<dim>::active_cell_iterator, Point<dim>>>
  ElasticSolid<dim>::Implementation::owned_cells_around(const Point<dim> &point, double &n_total) const
  {
    AssertThrow(is_set_up, ExcMessage("ElasticSolid: call setup() before evaluating fields."));
    std::vector<std::pair<typename DoFHandler<dim>::active_cell_iterator, Point<dim>>> result;
    // a point in an artificial cell of this rank is not found here: its owner has it
    std::pair<typename Triangulation<dim>::active_cell_iterator, Point<dim>> first;
    const bool found = first_cell_around(point, first);
    if (found)
      {
        auto all = GridTools::find_all_active_cells_around_point(mapping, tria, point, 1e-10, first);
        if (all.empty())
          all.push_back(first);
        for (const auto &c : all)
          if (c.first->is_locally_owned())
            result.emplace_back(typename DoFHandler<dim>::active_cell_iterator(&tria, c.first->level(),
                                                                               c.first->index(), &dof_handler),
                                c.second);
      }
    n_total = Utilities::MPI::sum(static_cast<double>(result.size()), communicator);
    std::ostringstream where;
    where << point;
    AssertThrow(n_total > 0., ExcMessage("ElasticSolid: the point (" + where.str() +
                                         ") m is outside the finite-element mesh."));
    return result;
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
  void
  ElasticSolid<dim>::Implementation::kick(const double h)
  {
    // Half kick with PFC local damping per nodal component, F_d = -alpha |F| sign(v);
    // the damping work over the kick is F_d . (v0 + v1)/2 h.
    const double alpha   = prm.local_damping;
    const bool   offsets = damping_offset.size() == solution.size();
    for (types::global_dof_index i = 0; i < solution.size(); ++i)
      {
        if (constraints.is_constrained(i))
          continue;
        const double v0   = velocity[i];
        const double f    = net_force[i];
        const double sign = static_cast<double>((v0 > 0.) - (v0 < 0.));
        const double fd   = -alpha * std::abs(offsets ? f + damping_offset[i] : f) * sign;
        const double v1   = v0 + h * (f + fd) / lumped_mass[i];
        velocity[i]       = v1;
        energy.damping_work -= fd * 0.5 * (v0 + v1) * h;
      }
  }


  // ---------------------------------------------------------------------------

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
  Tensor<1, dim>
  ElasticSolid<dim>::displacement(const Point<dim> &point) const
  {
    return impl->evaluate_field(impl->solution, point);
  }

  template <int dim>
  Tensor<1, dim>
  ElasticSolid<dim>::velocity(const Point<dim> &point) const
  {
    return impl->evaluate_field(impl->velocity, point);
  }

  template <int dim>
  SymmetricTensor<2, dim>
  ElasticSolid<dim>::stress(const Point<dim> &point) const
  {
    const Implementation &m       = *impl;
    double                n_total = 0.;
    // one rank: every cell around the point; more: this rank's, summed below
    const auto cells = m.n_ranks == 1 ? m.cells_around(point) : m.owned_cells_around(point, n_total);
    std::vector<types::global_dof_index> dofs(m.fe.n_dofs_per_cell());
    SymmetricTensor<2, dim>              sum;
    for (const auto &[cell, reference] : cells)
      {
        cell->get_dof_indices(dofs);
        // gradient on the real cell: FEValues at the single reference point
        FEValues<dim>      fe_values(m.mapping, m.fe, Quadrature<dim>(reference), update_gradients);
        fe_values.reinit(cell);
        Tensor<2, dim> grad;
        for (unsigned int i = 0; i < m.fe.n_dofs_per_cell(); ++i)
          {
            const unsigned int c = m.fe.system_to_component_index(i).first;
            grad[c] += m.solution[dofs[i]] * fe_values.shape_grad_component(i, 0, c);
          }
        sum += m.stress_from_gradient(grad);
      }
    if (m.n_ranks > 1)
      {
        constexpr unsigned int n = SymmetricTensor<2, dim>::n_independent_components;
        double                 raw[n];
        for (unsigned int k = 0; k < n; ++k)
          raw[k] = sum.access_raw_entry(k);
        sum_over_ranks(raw, n, m.communicator);
        for (unsigned int k = 0; k < n; ++k)
          sum.access_raw_entry(k) = raw[k];
        return sum / n_total;
      }
    return sum / static_cast<double>(cells.size());
  }

  template <int dim>
  double
  ElasticSolid<dim>::critical_time_step() const
  {
    const Implementation &m = *impl;
    AssertThrow(m.is_set_up, ExcMessage("ElasticSolid::critical_time_step(): call setup() first."));
    const double p_wave_speed = std::sqrt((m.lambda + 2. * m.mu) / m.prm.density);
    // omega_max^2 of the 1D element with lumped mass: 4 c^2/h^2 (Q1), 24 c^2/h^2 (Q2)
    const double k = (m.prm.degree == 1 ? 1. : std::sqrt(6.));
    return m.h_min / (p_wave_speed * std::sqrt(static_cast<double>(dim)) * k);
  }

  template <int dim>
  double
  ElasticSolid<dim>::stable_time_step() const
  {
    return impl->prm.time_step_safety * critical_time_step();
  }

  template <int dim>
  void
  ElasticSolid<dim>::initialize_dynamics(const double time)
  {
    Implementation &m = *impl;
    AssertThrow(m.is_set_up, ExcMessage("ElasticSolid::initialize_dynamics(): call setup() first."));
    m.assemble_lumped_mass();
    m.current_time = time;
    m.velocity     = 0.;
    m.point_forces = 0.;
    if (m.owned_point_forces.size() > 0)
      m.owned_point_forces = 0.;
    m.prescribed_displacement(time, m.prescribed_now);
    for (const auto &d : m.prescribed)
      m.solution[d.index] = m.prescribed_now[d.index];
    m.hanging_constraints.distribute(m.solution);
    m.evaluate_forces(time);
    m.energy               = EnergyBalance();
    m.energy.strain        = 0.5 * (m.solution * m.internal_force);
    m.energy.external_work = m.energy.strain; // the balance starts from the current state
    m.dynamics             = true;
    m.in_step              = false;
  }

  template <int dim>
  void
  ElasticSolid<dim>::begin_step(const double dt)
  {
    Implementation &m = *impl;
    AssertThrow(m.dynamics, ExcMessage("ElasticSolid::begin_step(): call initialize_dynamics() first."));
    AssertThrow(!m.in_step, ExcMessage("ElasticSolid::begin_step(): the previous step was not finished by end_step()."));
    const double limit = critical_time_step();
    AssertThrow(dt > 0. && dt <= limit * (1. + 1e-12),
                ExcMessage("FEM time step = " + str(dt) + " s is not in (0, critical time step " + str(limit) +
                           " s] (smallest element " + str(m.h_min) +
                           " m over the P-wave speed); use at most the stable time step, Time step "
                           "safety factor x critical time step = " +
                           str(stable_time_step()) + " s."));
    m.old_solution       = m.solution;
    m.old_external_force = m.external_force;
    m.old_reaction       = m.internal_force;
    m.old_reaction -= m.external_force;
    m.old_prescribed = m.prescribed_now;
    m.step_dt        = dt;
    m.in_step        = true;

    // half kick, drift
    m.kick(0.5 * dt);
    for (types::global_dof_index i = 0; i < m.solution.size(); ++i)
      if (!m.constraints.is_constrained(i))
        m.solution[i] += dt * m.velocity[i];
    // prescribed DoFs at t + dt, their velocity by the difference over the step
    m.current_time += dt;
    m.prescribed_displacement(m.current_time, m.prescribed_now);
    for (const auto &d : m.prescribed)
      {
        m.solution[d.index] = m.prescribed_now[d.index];
        m.velocity[d.index] = (m.prescribed_now[d.index] - m.old_prescribed[d.index]) / dt;
      }
    m.hanging_constraints.distribute(m.solution);
    m.hanging_constraints.distribute(m.velocity);
  }

  template <int dim>
  void
  ElasticSolid<dim>::end_step()
  {
    Implementation &m = *impl;
    AssertThrow(m.in_step, ExcMessage("ElasticSolid::end_step(): call begin_step() first."));
    const double dt = m.step_dt;
    // forces at t + dt (with the point forces added since begin_step()), second half kick
    m.evaluate_forces(m.current_time);
    m.kick(0.5 * dt);
    m.hanging_constraints.distribute(m.velocity);
    m.point_forces = 0.;
    if (m.owned_point_forces.size() > 0)
      m.owned_point_forces = 0.;
    m.in_step      = false;

    // work over the step by the trapezoidal rule: external forces on all DoFs,
    // supports (K u - f) on the prescribed motion g
    Vector<double> du = m.solution, dg = m.prescribed_now, reaction = m.internal_force;
    du -= m.old_solution;
    dg -= m.old_prescribed;
    reaction -= m.external_force;
    reaction += m.old_reaction;
    Vector<double> f = m.external_force;
    f += m.old_external_force;
    m.energy.external_work += 0.5 * (f * du) + 0.5 * (reaction * dg);
    m.energy.strain  = 0.5 * (m.solution * m.internal_force);
    m.energy.kinetic = 0.;
    for (types::global_dof_index i = 0; i < m.solution.size(); ++i)
      if (!m.constraints.is_constrained(i))
        m.energy.kinetic += 0.5 * m.lumped_mass[i] * m.velocity[i] * m.velocity[i];
  }

  template <int dim>
  void
  ElasticSolid<dim>::advance(const double dt)
  {
    begin_step(dt);
    end_step();
  }

  template <int dim>
  void
  ElasticSolid<dim>::add_point_force(const Point<dim> &point, const Tensor<1, dim> &force)
  {
    Implementation &m = *impl;
    if (m.n_ranks > 1)
      {
        // collective: the lowest rank owning a cell around the point adds the
        // force to its part, summed over the ranks with the tractions
        double     n_total = 0.;
        const auto cells   = m.owned_cells_around(point, n_total);
        const auto adder   = Utilities::MPI::min(cells.empty() ? m.n_ranks : m.this_rank, m.communicator);
        if (adder != m.this_rank)
          return;
        const auto &[cell, reference] = cells.front();
        std::vector<types::global_dof_index> dofs(m.fe.n_dofs_per_cell());
        cell->get_dof_indices(dofs);
        for (unsigned int i = 0; i < m.fe.n_dofs_per_cell(); ++i)
          m.owned_point_forces[dofs[i]] += force[m.fe.system_to_component_index(i).first] * m.fe.shape_value(i, reference);
        return;
      }
    const auto cells = m.cells_around(point);
    const auto &[cell, reference] = cells.front();
    std::vector<types::global_dof_index> dofs(m.fe.n_dofs_per_cell());
    cell->get_dof_indices(dofs);
    for (unsigned int i = 0; i < m.fe.n_dofs_per_cell(); ++i)
      {
        const unsigned int c = m.fe.system_to_component_index(i).first;
        m.point_forces[dofs[i]] += force[c] * m.fe.shape_value(i, reference);
      }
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

  template <int dim>
  std::vector<double>
  ElasticSolid<dim>::lumped_mass() const
  {
    AssertThrow(impl->dynamics, ExcMessage("ElasticSolid::lumped_mass(): call initialize_dynamics() first."));
    return std::vector<double>(impl->lumped_mass.begin(), impl->lumped_mass.end());
  }

  template <int dim>
  std::vector<std::vector<typename ElasticSolid<dim>::ShapeValue>>
  ElasticSolid<dim>::shape_function_rows(const std::vector<Point<dim>> &points) const
  {
    const Implementation &m = *impl;
    AssertThrow(m.n_ranks == 1, ExcMessage(one_rank_only("shape_function_rows()", m.n_ranks)));
    std::vector<std::vector<ShapeValue>> rows(points.size());
    std::vector<types::global_dof_index> dofs(m.fe.n_dofs_per_cell());
    for (std::size_t p = 0; p < points.size(); ++p)
      {
        const auto  cells             = m.cells_around(points[p]);
        const auto &[cell, reference] = cells.front();
        cell->get_dof_indices(dofs);
        for (unsigned int i = 0; i < m.fe.n_dofs_per_cell(); ++i)
          {
            const double value = m.fe.shape_value(i, reference);
            if (std::abs(value) < 1e-14)
              continue; // the point lies on a face or vertex of the cell
            std::ostringstream where;
            where << points[p];
            AssertThrow(!m.hanging_constraints.is_constrained(dofs[i]),
                        ExcMessage("ElasticSolid::shape_function_rows(): the point (" + where.str() +
                                   ") m lies in a cell with hanging nodes; refine the FE mesh uniformly "
                                   "in the bridging zone."));
            rows[p].push_back({dofs[i], m.fe.system_to_component_index(i).first, value});
          }
      }
    return rows;
  }

  template <int dim>
  std::vector<typename ElasticSolid<dim>::SupportDof>
  ElasticSolid<dim>::dofs_in_region(const std::function<bool(const Point<dim> &)> &inside) const
  {
    const Implementation &m = *impl;
    AssertThrow(m.is_set_up, ExcMessage("ElasticSolid::dofs_in_region(): call setup() first."));
    AssertThrow(m.n_ranks == 1, ExcMessage(one_rank_only("dofs_in_region()", m.n_ranks)));
    std::map<types::global_dof_index, Point<dim>> support;
    DoFTools::map_dofs_to_support_points(m.mapping, m.dof_handler, support);
    std::vector<SupportDof> result;
    for (const auto &[dof, point] : support)
      if (inside(point))
        result.push_back({dof, m.dof_component[dof], point});
    return result;
  }

  namespace
  {
    void
    read_entries(const Vector<double> &field, const std::vector<types::global_dof_index> &dofs,
                 std::vector<double> &values)
    {
      AssertDimension(values.size(), dofs.size());
      for (std::size_t k = 0; k < dofs.size(); ++k)
        values[k] = field[dofs[k]];
    }

    void
    add_to_free_entries(Vector<double> &field, const AffineConstraints<double> &constraints,
                        const std::vector<types::global_dof_index> &dofs, const std::vector<double> &delta)
    {
      AssertDimension(delta.size(), dofs.size());
      for (std::size_t k = 0; k < dofs.size(); ++k)
        if (!constraints.is_constrained(dofs[k]))
          field[dofs[k]] += delta[k];
    }
  } // namespace

  template <int dim>
  void
  ElasticSolid<dim>::read_velocities(const std::vector<types::global_dof_index> &dofs,
                                     std::vector<double> &                       values) const
  {
    read_entries(impl->velocity, dofs, values);
  }

  template <int dim>
  void
  ElasticSolid<dim>::add_to_velocities(const std::vector<types::global_dof_index> &dofs,
                                       const std::vector<double> &                 delta)
  {
    add_to_free_entries(impl->velocity, impl->constraints, dofs, delta);
  }

  template <int dim>
  void
  ElasticSolid<dim>::set_damping_force_offsets(const std::vector<types::global_dof_index> &dofs,
                                               const std::vector<double>                   &offsets)
  {
    AssertThrow(dofs.size() == offsets.size(),
                ExcMessage("set_damping_force_offsets(): one offset per DoF is needed."));
    if (impl->damping_offset.size() != impl->solution.size())
      impl->damping_offset.reinit(impl->solution.size());
    for (std::size_t k = 0; k < dofs.size(); ++k)
      impl->damping_offset[dofs[k]] = offsets[k];
  }

  template <int dim>
  void
  ElasticSolid<dim>::read_displacements(const std::vector<types::global_dof_index> &dofs,
                                        std::vector<double> &                       values) const
  {
    read_entries(impl->solution, dofs, values);
  }

  template <int dim>
  void
  ElasticSolid<dim>::add_to_displacements(const std::vector<types::global_dof_index> &dofs,
                                          const std::vector<double> &                 delta)
  {
    add_to_free_entries(impl->solution, impl->constraints, dofs, delta);
  }

  template <int dim>
  double
  ElasticSolid<dim>::kinetic_energy() const
  {
    const Implementation &m = *impl;
    double                e = 0.;
    if (m.lumped_mass.size() != m.velocity.size())
      return 0.;
    for (types::global_dof_index i = 0; i < m.velocity.size(); ++i)
      if (!m.constraints.is_constrained(i))
        e += 0.5 * m.lumped_mass[i] * m.velocity[i] * m.velocity[i];
    return e;
  }

  template <int dim>
  double
  ElasticSolid<dim>::strain_energy() const
  {
    const Implementation &m = *impl;
    Vector<double>        ku(m.solution.size());
    m.stiffness.vmult(ku, m.solution);
    m.sum_over_ranks(ku);
    return 0.5 * (m.solution * ku);
  }

  template <int dim>
  double
  ElasticSolid<dim>::time() const
  {
    return impl->current_time;
  }

  template <int dim>
  const EnergyBalance &
  ElasticSolid<dim>::energy_balance() const
  {
    return impl->energy;
  }

  namespace
  {
    /** Layout of the "header" array of ElasticSolid::save_state(). */
    enum StateHeader : unsigned int
    {
      header_n_dofs,
      header_n_ranks,
      header_time,
      header_total_mass,
      header_kinetic,
      header_strain,
      header_external_work,
      header_damping_work,
      header_size
    };

    double
    total_mass(const Vector<double> &lumped_mass)
    {
      double m = 0.;
      for (const double x : lumped_mass)
        m += x;
      return m;
    }
  } // namespace

  template <int dim>
  void
  ElasticSolid<dim>::save_state(std::map<std::string, std::vector<double>> &state, const std::string &prefix) const
  {
    const Implementation &m = *impl;
    AssertThrow(m.dynamics && !m.in_step,
                ExcMessage("ElasticSolid::save_state(): only between steps of the explicit dynamics "
                           "(after initialize_dynamics() or end_step())."));
    AssertThrow(m.owned_point_forces.size() == 0 || m.owned_point_forces.linfty_norm() == 0.,
                ExcMessage("ElasticSolid::save_state(): point forces added on more than one rank are pending; "
                           "save the state after end_step()."));
    std::vector<double> &header = state[prefix + "header"];
    header.assign(header_size, 0.);
    header[header_n_dofs]        = static_cast<double>(m.solution.size());
    header[header_n_ranks]       = static_cast<double>(m.n_ranks);
    header[header_time]          = m.current_time;
    header[header_total_mass]    = total_mass(m.lumped_mass);
    header[header_kinetic]       = m.energy.kinetic;
    header[header_strain]        = m.energy.strain;
    header[header_external_work] = m.energy.external_work;
    header[header_damping_work]  = m.energy.damping_work;
    const std::pair<const char *, const Vector<double> *> vectors[] = {
      {"solution", &m.solution},           {"velocity", &m.velocity},
      {"external_force", &m.external_force}, {"internal_force", &m.internal_force},
      {"net_force", &m.net_force},         {"prescribed", &m.prescribed_now},
      {"point_forces", &m.point_forces},   {"damping_offset", &m.damping_offset}};
    for (const auto &v : vectors)
      state[prefix + v.first].assign(v.second->begin(), v.second->end());
  }

  template <int dim>
  void
  ElasticSolid<dim>::load_state(const std::map<std::string, std::vector<double>> &state, const std::string &prefix)
  {
    Implementation &m = *impl;
    AssertThrow(m.dynamics && !m.in_step,
                ExcMessage("ElasticSolid::load_state(): rebuild the solid and call initialize_dynamics() first."));
    const std::string fix = " Resume with the parameters of the run that wrote the checkpoint (its parameters.prm, "
                            "on as many MPI ranks), or rerun the scene from the start.";
    auto array = [&](const std::string &name) -> const std::vector<double> & {
      const auto it = state.find(prefix + name);
      AssertThrow(it != state.end(), ExcMessage("The checkpoint holds no FE state '" + prefix + name +
                                                "' (it was written by another scene or version)." + fix));
      return it->second;
    };
    const std::vector<double> &header = array("header");
    AssertThrow(header.size() == header_size,
                ExcMessage("The checkpoint's FE state '" + prefix + "header' is damaged." + fix));
    const std::size_t n = m.solution.size();
    AssertThrow(header[header_n_dofs] == static_cast<double>(n),
                ExcMessage("The checkpoint's FE state '" + prefix + "' has " + str(header[header_n_dofs]) +
                           " degrees of freedom, the mesh rebuilt from the parameters has " + str(n) +
                           ": the mesh or element entries differ from those of the run." + fix));
    AssertThrow(header[header_n_ranks] == static_cast<double>(m.n_ranks),
                ExcMessage("The checkpoint's FE state '" + prefix + "' was written on " + str(header[header_n_ranks]) +
                           " MPI rank(s), this run has " + str(m.n_ranks) +
                           " (the numbering of the degrees of freedom depends on it)." + fix));
    const double mass = total_mass(m.lumped_mass);
    AssertThrow(std::abs(header[header_total_mass] - mass) <= 1e-10 * std::abs(mass),
                ExcMessage("The checkpoint's FE state '" + prefix + "' has the total mass " +
                           str(header[header_total_mass]) + " kg, the solid rebuilt from the parameters " + str(mass) +
                           " kg: the mesh, density or weights differ from those of the run." + fix));
    const std::pair<const char *, Vector<double> *> vectors[] = {
      {"solution", &m.solution},             {"velocity", &m.velocity},
      {"external_force", &m.external_force}, {"internal_force", &m.internal_force},
      {"net_force", &m.net_force},           {"prescribed", &m.prescribed_now},
      {"point_forces", &m.point_forces},     {"damping_offset", &m.damping_offset}};
    for (const auto &v : vectors)
      {
        const std::vector<double> &values = array(v.first);
        const bool optional = std::string(v.first) == "damping_offset"; // empty unless a bridging zone set it
        AssertThrow(values.size() == n || (optional && values.empty()),
                    ExcMessage("The checkpoint's FE state '" + prefix + v.first + "' has " + str(values.size()) +
                               " values for " + str(n) + " degrees of freedom." + fix));
        v.second->reinit(values.size());
        std::copy(values.begin(), values.end(), v.second->begin());
      }
    m.current_time          = header[header_time];
    m.energy.kinetic        = header[header_kinetic];
    m.energy.strain         = header[header_strain];
    m.energy.external_work  = header[header_external_work];
    m.energy.damping_work   = header[header_damping_work];
  }

  template <int dim>
  double
  ElasticSolid<dim>::displacement_l2_error(const BodyForceFunction &exact) const
  {
    const Implementation &m = *impl;
    const QGauss<dim>     quadrature(m.fe.degree + 2);
    FEValues<dim>         fe_values(m.mapping, m.fe, quadrature,
                            update_values | update_quadrature_points | update_JxW_values);
    const FEValuesExtractors::Vector u(0);
    std::vector<Tensor<1, dim>>      values(quadrature.size());
    double                           sum = 0.;
    for (const auto &cell : m.dof_handler.active_cell_iterators())
      {
        if (!cell->is_locally_owned())
          continue;
        fe_values.reinit(cell);
        fe_values[u].get_function_values(m.solution, values);
        for (unsigned int q = 0; q < quadrature.size(); ++q)
          sum += (values[q] - exact(fe_values.quadrature_point(q))).norm_square() * fe_values.JxW(q);
      }
    sum_over_ranks(&sum, 1, m.communicator);
    return std::sqrt(sum);
  }

  template <int dim>
  std::string
  ElasticSolid<dim>::write_vtu(const std::string &directory, const std::string &name, const unsigned int counter) const
  {
    const Implementation &m = *impl;
    AssertThrow(m.is_set_up, ExcMessage("ElasticSolid::write_vtu(): call setup() first."));
    constexpr unsigned int n_stress = dim * (dim + 1) / 2;
    std::vector<Vector<double>> stress(n_stress, Vector<double>(m.tria.n_active_cells()));
    const QGauss<dim>           quadrature(m.fe.degree + 1);
    FEValues<dim>               fe_values(m.mapping, m.fe, quadrature, update_gradients | update_JxW_values);
    const FEValuesExtractors::Vector u(0);
    std::vector<Tensor<2, dim>>      gradients(quadrature.size());
    for (const auto &cell : m.dof_handler.active_cell_iterators())
      {
        if (!cell->is_locally_owned())
          continue;
        fe_values.reinit(cell);
        fe_values[u].get_function_gradients(m.solution, gradients);
        SymmetricTensor<2, dim> mean;
        double                  volume = 0.;
        for (unsigned int q = 0; q < quadrature.size(); ++q)
          {
            mean += m.stress_from_gradient(gradients[q]) * fe_values.JxW(q);
            volume += fe_values.JxW(q);
          }
        mean /= volume;
        for (unsigned int k = 0; k < n_stress; ++k)
          stress[k][cell->active_cell_index()] = mean.access_raw_entry(k);
      }
    DataOut<dim> data_out;
    data_out.attach_dof_handler(m.dof_handler);
    const std::vector<DataComponentInterpretation::DataComponentInterpretation> vector_kind(
      dim, DataComponentInterpretation::component_is_part_of_vector);
    data_out.add_data_vector(m.solution, std::vector<std::string>(dim, "displacement"),
                             DataOut<dim>::type_dof_data, vector_kind);
    data_out.add_data_vector(m.velocity, std::vector<std::string>(dim, "velocity"),
                             DataOut<dim>::type_dof_data, vector_kind);
    const char *axis = "xyz";
    for (unsigned int k = 0; k < n_stress; ++k)
      {
        const TableIndices<2> ij = SymmetricTensor<2, dim>::unrolled_to_component_indices(k);
        data_out.add_data_vector(stress[k], std::string("stress_") + axis[ij[0]] + axis[ij[1]],
                                 DataOut<dim>::type_cell_data);
      }
    data_out.build_patches(m.mapping, m.fe.degree, DataOut<dim>::curved_inner_cells);
    const std::string record =
      data_out.write_vtu_with_pvtu_record(directory + "/", name, counter, m.communicator, 4);
    return directory + "/" + record;
  }

  // --- Contact interface (FE platens) -----------------------------------------

  namespace
  {
    /** 1D Lagrange basis of degree p (1 or 2) on equidistant nodes of [0, 1], and derivatives. */
    void
    lagrange_1d(const unsigned int p, const double x, double *v, double *d)
    {
      if (p == 1)
        {
          v[0] = 1. - x;
          v[1] = x;
          d[0] = -1.;
          d[1] = 1.;
        }
      else
        {
          v[0] = (1. - x) * (1. - 2. * x);
          v[1] = 4. * x * (1. - x);
          v[2] = x * (2. * x - 1.);
          d[0] = 4. * x - 3.;
          d[1] = 4. - 8. * x;
          d[2] = 4. * x - 1.;
        }
    }
  } // namespace

  template <int dim>
  void
  ElasticSolid<dim>::face_shape_values(const unsigned int    degree,
                                       const Point<dim - 1> &xi,
                                       double *              values,
                                       Tensor<1, dim - 1> *  gradients)
  {
    Assert(degree == 1 || degree == 2, ExcMessage("face_shape_values: degree 1 or 2"));
    const unsigned int n1 = degree + 1;
    double             v0[3], d0[3];
    lagrange_1d(degree, xi[0], v0, d0);
    if constexpr (dim == 2)
      {
        for (unsigned int i = 0; i < n1; ++i)
          {
            values[i] = v0[i];
            if (gradients)
              gradients[i][0] = d0[i];
          }
      }
    else
      {
        double v1[3], d1[3];
        lagrange_1d(degree, xi[1], v1, d1);
        for (unsigned int j = 0; j < n1; ++j)
          for (unsigned int i = 0; i < n1; ++i)
            {
              values[j * n1 + i] = v0[i] * v1[j];
              if (gradients)
                {
                  gradients[j * n1 + i][0] = d0[i] * v1[j];
                  gradients[j * n1 + i][1] = v0[i] * d1[j];
                }
            }
      }
  }

  template <int dim>
  typename ElasticSolid<dim>::ContactSurface
  ElasticSolid<dim>::contact_surface(const types::boundary_id boundary) const
  {
    const Implementation &m = *impl;
    AssertThrow(m.is_set_up, ExcMessage("ElasticSolid::contact_surface(): call setup() first."));
    ContactSurface surface;
    surface.boundary        = boundary;
    surface.degree          = m.prm.degree;
    const unsigned int n1   = m.prm.degree + 1;
    surface.nodes_per_facet = (dim == 2 ? n1 : n1 * n1);

    std::map<types::global_dof_index, Point<dim>> support;
    DoFTools::map_dofs_to_support_points(m.mapping, m.dof_handler, support);
    const auto &base_points = m.fe.base_element(0).get_unit_face_support_points();
    // surface node of each first-component DoF, created on first sight
    std::map<types::global_dof_index, unsigned int> node_of_dof;
    std::vector<types::global_dof_index>            face_dofs(m.fe.n_dofs_per_face());
    std::vector<unsigned int>                       local(surface.nodes_per_facet);
    std::vector<std::array<types::global_dof_index, dim>> by_node(surface.nodes_per_facet);
    for (const auto &cell : m.dof_handler.active_cell_iterators())
      {
        if (!cell->is_locally_owned() || !cell->at_boundary())
          continue;
        for (const unsigned int f : cell->face_indices())
          {
            const auto face = cell->face(f);
            if (!face->at_boundary() || face->boundary_id() != boundary)
              continue;
            face->get_dof_indices(face_dofs);
            for (unsigned int i = 0; i < face_dofs.size(); ++i)
              {
                const auto         ci = m.fe.face_system_to_component_index(i);
                const Point<dim - 1> &p  = base_points[ci.second];
                unsigned int       lex = 0, stride = 1;
                for (unsigned int d = 0; d + 1 < dim; ++d, stride *= n1)
                  lex += static_cast<unsigned int>(std::lround(p[d] * (n1 - 1))) * stride;
                by_node[lex][ci.first] = face_dofs[i];
              }
            for (unsigned int k = 0; k < surface.nodes_per_facet; ++k)
              {
                const auto it = node_of_dof.find(by_node[k][0]);
                if (it != node_of_dof.end())
                  {
                    local[k] = it->second;
                    continue;
                  }
                const unsigned int node = surface.reference_position.size();
                node_of_dof.emplace(by_node[k][0], node);
                surface.reference_position.push_back(support.at(by_node[k][0]));
                surface.node_dofs.push_back(by_node[k]);
                local[k] = node;
              }
            // the corners in lexicographic order are the face's vertices (deal.II
            // numbers the vertices of a line and of a quad lexicographically)
            for (unsigned int v = 0; v < face->n_vertices(); ++v)
              {
                const unsigned int corner = (dim == 2 ? v * (n1 - 1) : (v % 2) * (n1 - 1) + (v / 2) * (n1 - 1) * n1);
                AssertThrow(surface.reference_position[local[corner]].distance(face->vertex(v)) <=
                              1e-9 * face->diameter(),
                            ExcMessage("ElasticSolid::contact_surface(): internal error ordering the face nodes."));
              }
            surface.facet_nodes.insert(surface.facet_nodes.end(), local.begin(), local.end());
          }
      }
    if (m.n_ranks > 1)
      {
        // every rank gets the facets of all ranks (the state vectors are
        // replicated, so every rank can evaluate every facet): per facet and
        // node its dim DoFs and its position, merged in rank order
        std::vector<double> mine;
        for (const unsigned int node : surface.facet_nodes)
          {
            for (unsigned int d = 0; d < dim; ++d)
              mine.push_back(static_cast<double>(surface.node_dofs[node][d]));
            for (unsigned int d = 0; d < dim; ++d)
              mine.push_back(surface.reference_position[node][d]);
          }
        surface.facet_nodes.clear();
        surface.reference_position.clear();
        surface.node_dofs.clear();
        node_of_dof.clear();
        for (const auto &theirs : Utilities::MPI::all_gather(m.communicator, mine))
          for (std::size_t k = 0; k < theirs.size(); k += 2 * dim)
            {
              std::array<types::global_dof_index, dim> node_dofs;
              Point<dim>                               x;
              for (unsigned int d = 0; d < dim; ++d)
                {
                  node_dofs[d] = static_cast<types::global_dof_index>(theirs[k + d]);
                  x[d]         = theirs[k + dim + d];
                }
              const auto it = node_of_dof.find(node_dofs[0]);
              if (it != node_of_dof.end())
                {
                  surface.facet_nodes.push_back(it->second);
                  continue;
                }
              const unsigned int node = surface.reference_position.size();
              node_of_dof.emplace(node_dofs[0], node);
              surface.reference_position.push_back(x);
              surface.node_dofs.push_back(node_dofs);
              surface.facet_nodes.push_back(node);
            }
      }
    AssertThrow(surface.n_facets() > 0,
                ExcMessage("ElasticSolid::contact_surface(): no boundary face has the boundary id " +
                           std::to_string(boundary) + "; check the mesh's boundary ids (physical groups)."));
    return surface;
  }

  template <int dim>
  void
  ElasticSolid<dim>::surface_state(const ContactSurface &       surface,
                                   std::vector<Point<dim>> &    positions,
                                   std::vector<Tensor<1, dim>> &velocities) const
  {
    const Implementation &m = *impl;
    const unsigned int    n = surface.n_nodes();
    positions.resize(n);
    velocities.resize(n);
    for (unsigned int k = 0; k < n; ++k)
      {
        Point<dim> x = surface.reference_position[k];
        for (unsigned int d = 0; d < dim; ++d)
          {
            x[d] += m.solution[surface.node_dofs[k][d]];
            velocities[k][d] = m.velocity[surface.node_dofs[k][d]];
          }
        positions[k] = x;
      }
  }

  template <int dim>
  void
  ElasticSolid<dim>::add_facet_force(const ContactSurface &surface,
                                     const unsigned int    facet,
                                     const Point<dim - 1> &xi,
                                     const Tensor<1, dim> &force)
  {
    Implementation &m = *impl;
    Assert(facet < surface.n_facets(), ExcIndexRange(facet, 0, surface.n_facets()));
    double N[9];
    face_shape_values(surface.degree, xi, N);
    const unsigned int *nodes = &surface.facet_nodes[facet * surface.nodes_per_facet];
    for (unsigned int k = 0; k < surface.nodes_per_facet; ++k)
      for (unsigned int d = 0; d < dim; ++d)
        m.point_forces[surface.node_dofs[nodes[k]][d]] += N[k] * force[d];
  }

  template <int dim>
  std::vector<double>
  ElasticSolid<dim>::surface_node_mass(const ContactSurface &surface) const
  {
    const Implementation &m = *impl;
    AssertThrow(m.lumped_mass.size() == m.solution.size(),
                ExcMessage("ElasticSolid::surface_node_mass(): call initialize_dynamics() first."));
    std::vector<double> mass(surface.n_nodes());
    for (unsigned int k = 0; k < surface.n_nodes(); ++k)
      {
        const auto i = surface.node_dofs[k][0];
        mass[k]      = m.constraints.is_constrained(i) ? std::numeric_limits<double>::infinity() : m.lumped_mass[i];
      }
    return mass;
  }

  template <int dim>
  Tensor<1, dim>
  ElasticSolid<dim>::driven_displacement(const Tensor<1, dim> &velocity, const double ramp_time, const double time)
  {
    if (time <= 0.)
      return Tensor<1, dim>();
    if (ramp_time <= 0. || time >= ramp_time)
      return velocity * (time - 0.5 * std::max(ramp_time, 0.));
    const double x = time / ramp_time;
    // integral of 3x^2 - 2x^3 over [0, x], times T
    return velocity * (ramp_time * x * x * x * (1. - 0.5 * x));
  }

  template <int dim>
  void
  ElasticSolid<dim>::drive_boundary(const types::boundary_id boundary,
                                    const Tensor<1, dim> &   velocity,
                                    const double             ramp_time)
  {
    AssertThrow(ramp_time >= 0. && std::isfinite(ramp_time),
                ExcMessage("ElasticSolid::drive_boundary(): ramp time = " + str(ramp_time) + " s must be >= 0."));
    prescribe_displacement(boundary, std::vector<bool>(dim, true),
                           [velocity, ramp_time](const Point<dim> &, const double t) {
                             return driven_displacement(velocity, ramp_time, t);
                           });
  }

  template <int dim>
  Tensor<1, dim>
  ElasticSolid<dim>::driven_reaction(const types::boundary_id boundary) const
  {
    const Implementation &m = *impl;
    AssertThrow(m.is_set_up, ExcMessage("ElasticSolid::driven_reaction(): call setup() first."));
    auto it = m.driven_dofs.find(boundary);
    if (it == m.driven_dofs.end())
      {
        // the DoFs prescribed by a condition on this boundary
        std::vector<types::global_dof_index> dofs;
        for (const auto &d : m.prescribed)
          if (m.displacement_conditions[d.condition].boundary == boundary)
            dofs.push_back(d.index);
        AssertThrow(!dofs.empty(), ExcMessage("ElasticSolid::driven_reaction(): boundary " + std::to_string(boundary) +
                                              " has no prescribed displacement (drive_boundary() before setup())."));
        it = m.driven_dofs.emplace(boundary, std::move(dofs)).first;
      }
    Tensor<1, dim> reaction;
    for (const auto i : it->second)
      reaction[m.dof_component[i]] += m.internal_force[i] - m.external_force[i];
    return reaction;
  }

  template class ElasticSolid<2>;
  template class ElasticSolid<3>;
} // namespace FEM
