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
#include <deal.II/lac/sparse_direct.h>
#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/sparsity_pattern.h>
#include <deal.II/lac/vector.h>

#include <deal.II/numerics/data_out.h>

#include <fem/elastic_solid.h>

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
    assemble_external_force(const double t, Vector<double> &f) const;
    /** Prescribed displacements at @p t on prescribed DoFs, hanging DoFs
     *  interpolated from them, zero elsewhere, m. */
    void
    prescribed_displacement(const double t, Vector<double> &g) const;
    /** f_ext(t), K u and the condensed net force at the current state. */
    void
    evaluate_forces(const double t);
    std::vector<std::pair<typename DoFHandler<dim>::active_cell_iterator, Point<dim>>>
    cells_around(const Point<dim> &point) const;
    SymmetricTensor<2, dim>
    stress_from_gradient(const Tensor<2, dim> &grad_u) const;
    Tensor<1, dim>
    evaluate_field(const Vector<double> &field, const Point<dim> &point) const;
    void
    kick(const double h);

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
    : prm(parameters)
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

    stiffness             = 0.;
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
        constraints.distribute_local_to_global(cell_matrix, dofs, constrained_stiffness);
      }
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
  }


  template <int dim>
  void
  ElasticSolid<dim>::Implementation::assemble_external_force(const double t, Vector<double> &f) const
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
    assemble_external_force(t, external_force);
    stiffness.vmult(internal_force, solution);
    net_force = external_force;
    net_force -= internal_force;
    constraints.condense(net_force);
  }


  template <int dim>
  std::vector<std::pair<typename DoFHandler<dim>::active_cell_iterator, Point<dim>>>
  ElasticSolid<dim>::Implementation::cells_around(const Point<dim> &point) const
  {
    AssertThrow(is_set_up, ExcMessage("ElasticSolid: call setup() before evaluating fields."));
    std::pair<typename Triangulation<dim>::active_cell_iterator, Point<dim>> first;
    bool                                                                     found = false;
    try
      {
        first = GridTools::find_active_cell_around_point(*cache, point);
        found = (first.first.state() == IteratorState::valid);
      }
    catch (...)
      {
        found = false;
      }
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
    const unsigned int n_ranks = Utilities::MPI::n_mpi_processes(communicator);
    AssertThrow(n_ranks == 1,
                ExcMessage("FEM::ElasticSolid uses serial linear algebra and runs on one MPI rank; "
                           "it was started on " +
                           std::to_string(n_ranks) + " ranks. Run the FE part without mpirun."));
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
    m.prescribed.clear();
    for (const auto &entry : prescribed)
      m.prescribed.push_back(entry.second);

    m.constraints.clear();
    DoFTools::make_hanging_node_constraints(m.dof_handler, m.constraints);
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

    DynamicSparsityPattern dsp(n_dofs);
    DoFTools::make_sparsity_pattern(m.dof_handler, dsp);
    m.constraints.condense(dsp); // room for the fill-in of the condensed matrix
    m.sparsity.copy_from(dsp);
    m.stiffness.reinit(m.sparsity);
    m.constrained_stiffness.reinit(m.sparsity);
    m.assemble_stiffness();
    m.factorised = false;

    m.solution.reinit(n_dofs);
    m.velocity.reinit(n_dofs);
    m.point_forces.reinit(n_dofs);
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
    if (!m.factorised)
      {
        m.direct_solver.initialize(m.constrained_stiffness);
        m.factorised = true;
      }
    // u = w + g: g carries the prescribed values, w solves the condensed system
    // C^T K C w = C^T (f - K g) with homogeneous constraints.
    Vector<double> g, rhs(m.solution.size()), w;
    m.prescribed_displacement(time, g);
    m.assemble_external_force(time, m.external_force);
    m.point_forces = 0.; // used by this solve only
    m.stiffness.vmult(rhs, g);
    rhs.sadd(-1., 1., m.external_force);
    m.constraints.condense(rhs);
    w = rhs;
    m.direct_solver.solve(w);

    Vector<double> r(rhs.size());
    m.constrained_stiffness.vmult(r, w);
    r.sadd(-1., 1., rhs);
    const double norm_rhs = rhs.l2_norm();
    m.residual            = (norm_rhs > 0. ? r.l2_norm() / norm_rhs : r.l2_norm());
    AssertThrow(m.residual <= max_relative_residual,
                ExcMessage("ElasticSolid::solve_static(): the direct solver left a relative residual "
                           "||b - K u||/||b|| = " + str(m.residual) + " > " + str(max_relative_residual) +
                           "; the system is singular or ill-conditioned (missing supports against "
                           "rigid-body motion?)."));
    m.constraints.distribute(w);
    m.solution = w;
    m.solution += g;
    m.prescribed_now = g;
    m.stiffness.vmult(m.internal_force, m.solution);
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
    const Implementation &m     = *impl;
    const auto            cells = m.cells_around(point);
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
    Implementation &m     = *impl;
    const auto      cells = m.cells_around(point);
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
    const Implementation &               m = *impl;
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
