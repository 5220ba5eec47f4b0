/**
 * @file elastic_solid_internal.h
 * Internal to the ElasticSolid units (elastic_solid.cc, elastic_solid_explicit.cc,
 * elastic_solid_fields.cc); no other module includes it. It holds the
 * definition of ElasticSolid<dim>::Implementation (the state behind the
 * public header's pointer) and the small helpers the three units share.
 *
 * Compile cost: every deal.II header included here is paid by all three
 * units, so only the headers the members' types need are included. The
 * distributed solver (PETSc) is only declared here and defined in
 * elastic_solid.cc, the one unit that creates, uses and destroys it (with the
 * Implementation itself); GridTools::Cache is only declared, its users
 * (elastic_solid.cc, elastic_solid_fields.cc) include grid_tools_cache.h.
 */
#pragma once

#include <deal.II/base/exceptions.h>
#include <deal.II/base/mpi.h>

#include <deal.II/distributed/tria.h>

#include <deal.II/dofs/dof_handler.h>

#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/mapping_q.h>

#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/sparse_direct.h>
#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/sparsity_pattern.h>
#include <deal.II/lac/vector.h>

#include <fem/elastic_solid.h>

#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace dealii
{
  namespace GridTools
  {
    template <int dim, int spacedim>
    class Cache;
  }
} // namespace dealii

namespace FEM
{
  using namespace dealii;

  /** Helpers shared by the ElasticSolid units. */
  namespace internal
  {
    inline std::string
    str(const double x)
    {
      std::ostringstream s;
      s.precision(6);
      s << x;
      return s.str();
    }

    /** In-place sum of @p n values over the ranks of @p communicator (nothing to do on one rank). */
    inline void
    sum_over_ranks(double *values, const std::size_t n, const MPI_Comm communicator)
    {
      if (n == 0 || Utilities::MPI::n_mpi_processes(communicator) == 1)
        return;
      const int ierr = MPI_Allreduce(MPI_IN_PLACE, values, static_cast<int>(n), MPI_DOUBLE, MPI_SUM, communicator);
      AssertThrowMPI(ierr);
    }

    /** The message of the features that need the whole mesh on one rank. */
    inline std::string
    one_rank_only(const std::string &what, const unsigned int n_ranks)
    {
      return "ElasticSolid::" + what + " is not available on more than one MPI rank (this run has " +
             std::to_string(n_ranks) + "): the bridging zone of the hybrid disk (DEM region/Shape = band) runs "
             "on one rank; start such scenes without mpirun.";
    }
  } // namespace internal
  // the units call them unqualified or as FEM::sum_over_ranks()
  using internal::one_rank_only;
  using internal::str;
  using internal::sum_over_ranks;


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

    /** The distributed static solver (more than one rank), defined in elastic_solid.cc. */
    struct ParallelSolver;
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
    std::unique_ptr<GridTools::Cache<dim, dim>> cache; ///< created by setup()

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
} // namespace FEM
