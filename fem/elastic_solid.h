/**
 * @file elastic_solid.h
 * Isotropic linear elastic solid on a distributed triangulation: quasi-static
 * solves with a factorisation reused across load steps, explicit
 * central-difference dynamics with lumped mass and PFC-style local damping,
 * point queries (displacement, velocity, stress), reactions and VTU output.
 *
 * Only light deal.II base headers are included here; the finite-element
 * machinery lives behind a pointer to an implementation (elastic_solid.cc),
 * so modules including this header do not pay for deal.II's FE headers.
 */
#pragma once

#include <mpi.h>
#include <deal.II/base/point.h>
#include <deal.II/base/symmetric_tensor.h>
#include <deal.II/base/tensor.h>
#include <deal.II/base/types.h>

#include <fem/analytical/plane_model.h>


#include <array>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace dealii
{
  template <int dim, int spacedim>
  class Triangulation;
}

namespace FEM
{
  /**
   * Material and discretisation of an ElasticSolid. All entries are checked by
   * validate() (called by the ElasticSolid constructor).
   */
  struct ElasticSolidParameters
  {
    double       youngs_modulus = 30e9; ///< E, Pa, > 0
    double       poisson_ratio  = 0.25; ///< nu, -, in (-1, 0.5)
    double       density        = 2650.; ///< rho, kg/m^3, > 0
    unsigned int degree         = 1;    ///< polynomial degree of FE_Q, 1 or 2
    /** 2D idealisation (ignored in 3D). */
    Analytical::PlaneModel plane_model = Analytical::PlaneModel::plane_strain;
    /** Out-of-plane thickness t, m, > 0 (2D only; forces and energies are
     *  per model, i.e. integrated over the thickness). */
    double thickness = 1.;
    /** PFC local damping coefficient alpha, -, in [0, 1) (dynamics only). */
    double local_damping = 0.;
    /** Fraction of the critical time step used by stable_time_step(), in (0, 1]. */
    double time_step_safety = 0.5;

    /** @throws dealii::ExceptionBase naming the entry, its value and the allowed range. */
    void
    validate() const;
  };

  /** Energies of the explicit dynamics since initialize_dynamics(), J (per model). */
  struct EnergyBalance
  {
    double kinetic        = 0.; ///< 1/2 sum m v^2 over the free degrees of freedom, J
    double strain         = 0.; ///< 1/2 u^T K u, J
    double external_work  = 0.; ///< work of tractions, body and point forces and prescribed boundaries, J
    double damping_work   = 0.; ///< energy removed by local damping (>= 0), J
    /** kinetic + strain + damping - external work: zero for exact integration, J. */
    double
    error() const
    {
      return kinetic + strain + damping_work - external_work;
    }
  };

  /**
   * Isotropic linear elasticity, sigma = lambda tr(eps) I + 2 mu eps, with a
   * vector FE_Q(degree) element on a parallel::distributed::Triangulation.
   * In 2D, plane strain uses (lambda, mu) and plane stress
   * lambda* = 2 lambda mu / (lambda + 2 mu); all volume integrals are multiplied
   * by the thickness t, so forces (N), stiffness (N/m) and energies (J) are per
   * model. Tractions are in Pa, body forces in N/m^3.
   *
   * Use: create, build the mesh in triangulation(), declare boundary
   * conditions (by boundary id; faces with no condition are traction free),
   * call setup(), then solve_static() (any number of times: the stiffness is
   * assembled and factorised once) and/or initialize_dynamics() and advance().
   *
   * Linear solver: SparseDirectUMFPACK on the constrained stiffness, factorised
   * once in the first solve_static() and reused; each solve checks the true
   * residual ||b - K u|| / ||b|| (relative_residual()). For the mesh sizes of
   * the FE far field of a Brazilian test (<= 1e5 DoFs) this is faster than an
   * iterative solver over a load history.
   *
   * MPI. MPI must be initialised (e.g. by dealii::Utilities::MPI::MPI_InitFinalize);
   * a program started without mpirun is one rank. On N > 1 ranks the mesh is
   * partitioned by p4est and every rank assembles, multiplies (K u) and
   * integrates over its locally owned cells only; the DoF vectors (u, v, the
   * forces, the lumped mass) are replicated, i.e. every rank holds all n_dofs
   * entries, and the per-rank parts of K u, f_ext and the mass are summed by one
   * MPI_Allreduce of n_dofs values per force evaluation. The kicks and drifts
   * then run identically on every rank, so the state stays the same on all
   * ranks, global DoF indices keep their meaning and a replicated DEM can read
   * any platen node (see coupling/fe_platens.h). The static solve uses a
   * distributed PETSc matrix (rows by owner) with CG on the unpreconditioned
   * residual and GAMG given the rigid-body modes, set up once and reused. On
   * one rank every operation is the serial one (identical results). Memory
   * and the vector updates are O(n_dofs) per rank: the design suits the FE
   * parts of this program (<= 1e6 DoFs on a few ranks), not large clusters.
   * On more than one rank, setup(), solve_static(), the point queries
   * (displacement(), velocity(), stress(), add_point_force()),
   * reaction_force(), strain_energy(), displacement_l2_error(),
   * contact_surface() and write_vtu() are collective: every rank calls them in
   * the same order. The bridging-zone access (set_weight_function(),
   * shape_function_rows(), dofs_in_region()) refuses more than one rank.
   *
   * Constraints: hanging nodes of locally refined meshes and prescribed
   * displacements, both by dealii::AffineConstraints. A degree of freedom on
   * two prescribed boundaries takes the value of the one declared last.
   *
   * @tparam dim 2 or 3
   */
  template <int dim>
  class ElasticSolid
  {
  public:
    /** Prescribed displacement u(x, t), m, of a boundary point x (m) at time t (s). */
    using DisplacementFunction =
        std::function<dealii::Tensor<1, dim>(const dealii::Point<dim> &, const double time)>;
    /** Traction (force per area, Pa) at boundary point x (m) with outward unit
     *  normal n, at time t (s). A pressure p is -p n. */
    using TractionFunction = std::function<dealii::Tensor<1, dim>(
        const dealii::Point<dim> &, const dealii::Tensor<1, dim> &normal, const double time)>;
    /** Body force per volume, N/m^3, at point x (m). */
    using BodyForceFunction = std::function<dealii::Tensor<1, dim>(const dealii::Point<dim> &)>;

    /**
     * @param[in] parameters material and discretisation (validated here)
     * @param[in] communicator MPI communicator of the triangulation (any number of ranks)
     * @throws dealii::ExceptionBase for bad parameters.
     */
    explicit ElasticSolid(const ElasticSolidParameters &parameters,
                          const MPI_Comm                communicator = MPI_COMM_WORLD);
    ~ElasticSolid();
    ElasticSolid(const ElasticSolid &) = delete;
    ElasticSolid &
    operator=(const ElasticSolid &) = delete;

    /** The mesh (a parallel::distributed::Triangulation); build it before setup(). */
    dealii::Triangulation<dim, dim> &
    triangulation();
    const dealii::Triangulation<dim, dim> &
    triangulation() const;

    const ElasticSolidParameters &
    parameters() const;

    /**
     * Prescribe the displacement components selected by @p components
     * (size dim) on faces with boundary id @p boundary.
     */
    void
    prescribe_displacement(const dealii::types::boundary_id boundary,
                           const std::vector<bool> &        components,
                           const DisplacementFunction &     displacement);

    /** Prescribe the traction on faces with boundary id @p boundary (added to any earlier one). */
    void
    prescribe_traction(const dealii::types::boundary_id boundary, const TractionFunction &traction);

    /** Body force, N/m^3 (e.g. -div sigma of a manufactured solution, or gravity rho g). */
    void
    set_body_force(const BodyForceFunction &body_force);

    /**
     * Distribute the degrees of freedom and set up constraints, matrices and the
     * point-location cache on the current mesh; resets displacement, velocity
     * and time to zero. Call after the mesh and the boundary conditions are set.
     */
    void
    setup();

    /** Number of degrees of freedom. */
    dealii::types::global_dof_index
    n_dofs() const;

    /**
     * L2 norm over the mesh of u - @p exact (m^(1 + dim/2); not multiplied by
     * the thickness): the verification hook of manufactured solutions.
     */
    double
    displacement_l2_error(const BodyForceFunction &exact) const;

    /** Smallest edge length (minimum vertex distance) over the active cells, m. */
    double
    minimum_cell_size() const;

    /**
     * Quasi-static equilibrium at time @p time: prescribed displacements,
     * tractions and the body force are evaluated at @p time; the stiffness is
     * assembled and factorised on the first call only.
     * @throws dealii::ExceptionBase if the true relative residual exceeds 1e-8.
     */
    void
    solve_static(const double time = 0.);

    /** ||b - K u|| / ||b|| of the last static solve (constrained system; on more
     *  than one rank the true residual of the parallel CG, computed after it). */
    double
    relative_residual() const;

    /**
     * Force exerted on the solid by the supports of boundary @p boundary,
     * sum over its DoFs of (K u - f)_i, N (per model). Valid after
     * solve_static() (static equilibrium) and, without inertia, after advance().
     */
    dealii::Tensor<1, dim>
    reaction_force(const dealii::types::boundary_id boundary) const;

    /** Displacement at @p point (m), m. @throws if the point is outside the mesh. */
    dealii::Tensor<1, dim>
    displacement(const dealii::Point<dim> &point) const;

    /** Velocity at @p point (m), m/s (dynamics). */
    dealii::Tensor<1, dim>
    velocity(const dealii::Point<dim> &point) const;

    /** Displacement, velocity and their gradients at a point. */
    struct FieldSample
    {
      dealii::Tensor<1, dim> displacement;          ///< m
      dealii::Tensor<1, dim> velocity;              ///< m/s
      dealii::Tensor<2, dim> displacement_gradient; ///< d u_i / d x_j
      dealii::Tensor<2, dim> velocity_gradient;     ///< d v_i / d x_j, 1/s
    };
    /** The fields at @p point (m), averaged over the cells that contain it
     *  (as stress()), for particles activated from the FE state (a growing
     *  hybrid region).  One MPI rank only.
     *  @throws if the point is outside the mesh or on more than one rank. */
    FieldSample
    sample(const dealii::Point<dim> &point) const;

    /**
     * Stress at @p point, Pa, tension positive: sigma(grad u) evaluated at the
     * point in every active cell that contains it (within 1e-10 in reference
     * coordinates) and averaged over those cells, so that points on cell faces
     * and vertices get the mean of the one-sided values (on more than one rank
     * over the cells of all ranks: collective).
     * In 2D the in-plane components; @throws if the point is outside the mesh.
     */
    dealii::SymmetricTensor<2, dim>
    stress(const dealii::Point<dim> &point) const;

    /**
     * Critical time step of the central-difference scheme with lumped mass,
     * h_min / (c_p sqrt(dim) k), with the P-wave speed c_p = sqrt(M/rho)
     * (M = lambda + 2 mu, plane stress: E/(1 - nu^2)) and k = 1 (Q1) or sqrt(6)
     * (Q2: the 1D element with Simpson-lumped mass has omega_max^2 = 24 c^2/h^2), s.
     */
    double
    critical_time_step() const;

    /** time_step_safety times critical_time_step(), s. */
    double
    stable_time_step() const;

    /**
     * Start explicit dynamics from the current displacement (zero after setup(),
     * the equilibrium after solve_static()) with zero velocity at time @p time.
     * Builds the row-sum lumped mass matrix; resets the energy balance.
     */
    void
    initialize_dynamics(const double time = 0.);

    /**
     * One velocity-Verlet (central-difference) step of length @p dt:
     * begin_step(dt) then end_step().
     * @throws dealii::ExceptionBase if @p dt exceeds critical_time_step().
     */
    void
    advance(const double dt);

    /**
     * First part of a step: half kick with the forces of the end of the last
     * step, drift of the free DoFs, prescribed displacements at t + dt (their
     * velocity is the difference quotient over the step). Local damping
     * F_d = -alpha |F_i| sign(v_i) acts per nodal component in each half kick.
     * Between begin_step() and end_step() the displacement is that of t + dt:
     * the coupling reads positions and adds contact forces (add_point_force()).
     * @throws dealii::ExceptionBase naming the limit if @p dt exceeds
     *         critical_time_step().
     */
    void
    begin_step(const double dt);

    /** Second part of a step: forces at t + dt (including point forces added
     *  since begin_step(), then cleared), second half kick, energy balance. */
    void
    end_step();

    /**
     * Add a force (N, per model: not multiplied by the thickness) at @p point
     * (m), spread to the nodes by the shape functions. It acts in the next
     * end_step() or solve_static() only. On more than one rank collective: every
     * rank passes the same force, the lowest rank owning a cell at the point
     * adds it.
     */
    void
    add_point_force(const dealii::Point<dim> &point, const dealii::Tensor<1, dim> &force);

    /** @name Bridging-zone access (coupling/bridging_zone.h, DESIGN.md §4)
     *
     * A weight w(x) in [0, 1] (w = 1 - alpha of the bridging zone) multiplies
     * the integrands of the stiffness (hence the internal force and the strain
     * energy) and of the lumped mass at the quadrature points. Degrees of
     * freedom whose weighted mass is zero (all their cells lie where w = 0,
     * i.e. inside the DEM-only region) carry no mass and no stiffness: setup()
     * constrains them to zero displacement. They are exactly decoupled from
     * the rest (their stiffness rows vanish), so this changes nothing else,
     * keeps the mesh, its boundary ids and point location intact, and keeps
     * the lumped mass and the static stiffness non-singular. Tractions, body
     * and point forces are not weighted.
     *
     * A DoF index below is a global one (0..n_dofs()-1); "free" means not
     * constrained (neither prescribed, hanging nor in the DEM-only region).
     */
    //@{
    /** One nonzero of a shape-function row: N_dof(X) for a DoF of component @p component. */
    struct ShapeValue
    {
      dealii::types::global_dof_index dof;
      unsigned int                    component;
      double                          value;
    };
    /** A DoF with its vector component and support point (reference configuration, m). */
    struct SupportDof
    {
      dealii::types::global_dof_index dof;
      unsigned int                    component;
      dealii::Point<dim>              point;
    };

    /** Set the weight function (values in [0, 1]; checked at the quadrature
     *  points in setup()). Call before setup(); an empty function removes it. */
    void
    set_weight_function(const std::function<double(const dealii::Point<dim> &)> &weight);

    /** True if DoF @p dof is constrained (prescribed, hanging or zero-mass). */
    bool
    is_constrained(const dealii::types::global_dof_index dof) const;

    /** Lumped (weighted) mass of every DoF, 0 on constrained DoFs, kg (per
     *  model); valid after initialize_dynamics(). */
    std::vector<double>
    lumped_mass() const;

    /**
     * The nonzero shape-function values N_I(X) at each reference point of
     * @p points (m): one sparse row per point, all components.
     * @throws if a point is outside the mesh or a row touches a hanging DoF.
     */
    std::vector<std::vector<ShapeValue>>
    shape_function_rows(const std::vector<dealii::Point<dim>> &points) const;

    /** DoFs whose support point satisfies @p inside, in increasing DoF order. */
    std::vector<SupportDof>
    dofs_in_region(const std::function<bool(const dealii::Point<dim> &)> &inside) const;

    /** values[k] = v[dofs[k]], m/s (values has the size of dofs). No allocation. */
    void
    read_velocities(const std::vector<dealii::types::global_dof_index> &dofs, std::vector<double> &values) const;
    /** v[dofs[k]] += delta[k] on free DoFs (constrained ones are left alone), m/s. */
    void
    add_to_velocities(const std::vector<dealii::types::global_dof_index> &dofs, const std::vector<double> &delta);
    /** Forces acting on DoFs dofs[k] outside this solid (constraint forces of a
     *  bridging zone), N: from now on the local damping of those DoFs uses
     *  |F + offset| as the unbalanced force (the offset is not applied).  The
     *  first call allocates one entry per DoF (zero elsewhere); no allocation
     *  after that. */
    void
    set_damping_force_offsets(const std::vector<dealii::types::global_dof_index> &dofs,
                              const std::vector<double>                           &offsets);
    /** values[k] = u[dofs[k]], m. */
    void
    read_displacements(const std::vector<dealii::types::global_dof_index> &dofs,
                       std::vector<double> &                               values) const;
    /** u[dofs[k]] += delta[k] on free DoFs, m: between begin_step() and
     *  end_step(), so that end_step() evaluates the forces at the corrected
     *  displacement. */
    void
    add_to_displacements(const std::vector<dealii::types::global_dof_index> &dofs, const std::vector<double> &delta);
    /** 1/2 sum m_i v_i^2 over the free DoFs now (after any correction), J. */
    double
    kinetic_energy() const;
    /** 1/2 u^T K u now (weighted stiffness), J. */
    double
    strain_energy() const;
    //@}

    /** Current time, s. */
    double
    time() const;

    /** Energies of the dynamics since initialize_dynamics(). */
    const EnergyBalance &
    energy_balance() const;

    /** @name Checkpoints of the explicit dynamics
     *
     * The state the explicit dynamics carries from one step to the next:
     * displacement, velocity, the external, internal and net forces of the
     * end of the last step (the next half kick uses them), the prescribed
     * displacements, pending point forces, the damping force offsets, the
     * time and the energy balance, as named arrays of doubles (the caller
     * writes them, e.g. into the /extra group of
     * DEM::BondedAssembly::save_state()). The mesh, the boundary conditions,
     * the weights and the lumped mass are not written: the caller rebuilds the
     * solid from its parameters (the same mesh, setup(), initialize_dynamics())
     * and then calls load_state(), which checks that the rebuilt solid matches
     * (number of DoFs, number of MPI ranks: the DoF numbering depends on it,
     * total lumped mass). Both work between steps only and are not collective
     * (the vectors are replicated on every rank).
     */
    //@{
    /** Add the arrays @p prefix + "header", "solution", "velocity",
     *  "external_force", "internal_force", "net_force", "prescribed",
     *  "point_forces" and "damping_offset" to @p state.
     *  @throws dealii::ExceptionBase inside a step or before initialize_dynamics(). */
    void
    save_state(std::map<std::string, std::vector<double>> &state, const std::string &prefix) const;
    /** Restore what save_state() wrote under @p prefix.
     *  @throws dealii::ExceptionBase naming the arrays and the fix if one is
     *  missing or the rebuilt solid does not match the one that was saved. */
    void
    load_state(const std::map<std::string, std::vector<double>> &state, const std::string &prefix);
    /**
     * Take over the state of the same solid with other weights (a hybrid
     * disk whose DEM region grew: the solid was rebuilt on the same mesh with
     * the new weight function, setup(), initialize_dynamics()): restore what
     * save_state() wrote under @p prefix without the check of the total
     * mass, set the displacement and velocity of the DoFs constrained now
     * and not prescribed (the zero-mass DoFs of the grown DEM-only region)
     * to zero, and evaluate the forces of the current displacement with the
     * new stiffness (the next half kick uses them).  The energy balance goes
     * on: its external work takes the change of the strain and kinetic
     * energy, which is returned (J; the caller accounts for it).
     */
    double
    load_state_reweighted(const std::map<std::string, std::vector<double>> &state, const std::string &prefix);
    //@}

    /**
     * Write displacement, velocity and cell-averaged stress as
     * @p directory/@p name_NNNN.pvtu (+ .vtu pieces); the directory must exist.
     * @return the path of the .pvtu record
     */
    std::string
    write_vtu(const std::string &directory, const std::string &name, const unsigned int counter) const;


    // --- Contact interface (FE platens): contact facets, nodal access, driven faces ---

    /**
     * The boundary faces with one boundary id, as contact facets: segments in
     * 2D (2 nodes for Q1, 3 for Q2) and quadrilaterals in 3D (4 or 9 nodes).
     * Each facet lists its surface nodes in lexicographic order of the face's
     * reference coordinates xi in [0, 1]^(dim-1) (2D Q2: xi = 0, 1/2, 1), so
     * that face_shape_values() evaluates the trace of the FE field on it:
     * x(xi) = sum_k N_k(xi) x_k. A surface node is a support point shared by
     * the facets around it, with its dim DoF indices.
     */
    struct ContactSurface
    {
      dealii::types::boundary_id boundary        = 0;
      unsigned int               degree          = 1; ///< polynomial degree of the element
      unsigned int               nodes_per_facet = 0; ///< (degree + 1)^(dim - 1)
      /** Surface-node indices, nodes_per_facet per facet. */
      std::vector<unsigned int> facet_nodes;
      /** Reference (undeformed) position of each surface node, m. */
      std::vector<dealii::Point<dim>> reference_position;
      /** Global DoF index of each component of each surface node. */
      std::vector<std::array<dealii::types::global_dof_index, dim>> node_dofs;

      unsigned int
      n_facets() const
      {
        return nodes_per_facet == 0 ? 0 : facet_nodes.size() / nodes_per_facet;
      }
      unsigned int
      n_nodes() const
      {
        return reference_position.size();
      }
    };

    /**
     * The contact facets on boundary @p boundary (call after setup(); the DoF
     * numbering is fixed until the next setup()). On more than one rank every
     * rank gets all facets (collective), in rank order of their owners.
     * @throws dealii::ExceptionBase if no face has this boundary id.
     */
    ContactSurface
    contact_surface(const dealii::types::boundary_id boundary) const;

    /**
     * Lagrange shape functions of a contact facet of degree @p degree (1 or 2)
     * at face coordinates @p xi in [0, 1]^(dim-1), lexicographic node order;
     * optionally their derivatives d N_k / d xi_j in @p gradients. The arrays
     * must hold (degree + 1)^(dim - 1) entries. Pure function, no FE access.
     */
    static void
    face_shape_values(const unsigned int          degree,
                      const dealii::Point<dim - 1> &xi,
                      double *                    values,
                      dealii::Tensor<1, dim - 1> *gradients = nullptr);

    /**
     * Current positions (reference + displacement, m) and velocities (m/s) of
     * the surface nodes of @p surface, in node order; O(surface nodes), no
     * allocation once the vectors have the right size. Between begin_step()
     * and end_step() these are the displacement at t + dt and the mid-step
     * velocity of the central-difference scheme.
     */
    void
    surface_state(const ContactSurface &             surface,
                  std::vector<dealii::Point<dim>> &   positions,
                  std::vector<dealii::Tensor<1, dim>> &velocities) const;

    /**
     * Add the force @p force (N, per model) acting at face coordinates @p xi of
     * facet @p facet of @p surface to that facet's DoFs through the face shape
     * functions (sum over the nodes = @p force exactly, since sum_k N_k = 1).
     * No point search: O(nodes per facet). It acts in the next end_step() or
     * solve_static() only, like add_point_force(). On more than one rank every
     * rank adds the same facet forces (the replicated contact computation of
     * coupling/platen_contact.h), which are not summed over the ranks.
     */
    void
    add_facet_force(const ContactSurface &        surface,
                    const unsigned int            facet,
                    const dealii::Point<dim - 1> &xi,
                    const dealii::Tensor<1, dim> &force);

    /**
     * Lumped mass of each surface node (per component, kg) as used by the
     * explicit dynamics; valid after initialize_dynamics(). A constrained
     * (prescribed or hanging) node gets +infinity.
     */
    std::vector<double>
    surface_node_mass(const ContactSurface &surface) const;

    /**
     * Driven face: boundary @p boundary moves rigidly with velocity
     * @p velocity (m/s) reached after the smooth start of length @p ramp_time
     * (s), v(t) = velocity s(t/T), s(x) = 3x^2 - 2x^3 (as the DEM walls), i.e.
     * the prescribed displacement u(t) = velocity T (x^3 - x^4/2) for t < T
     * and velocity (t - T/2) after. All components are prescribed. Call
     * before setup().
     */
    void
    drive_boundary(const dealii::types::boundary_id boundary,
                   const dealii::Tensor<1, dim> &   velocity,
                   const double                     ramp_time);

    /** Displacement of a driven face at time @p time (see drive_boundary()), m. */
    static dealii::Tensor<1, dim>
    driven_displacement(const dealii::Tensor<1, dim> &velocity, const double ramp_time, const double time);

    /**
     * Force exerted on the solid by the support of the driven boundary
     * @p boundary (same as reaction_force(), with the DoF set cached on the
     * first call, so O(DoFs of the face) afterwards), N. In the dynamics
     * it is the nodal force (K u - f) on the prescribed DoFs, which is the
     * support force since those DoFs carry no inertia of their own.
     */
    dealii::Tensor<1, dim>
    driven_reaction(const dealii::types::boundary_id boundary) const;

  private:
    class Implementation;
    std::unique_ptr<Implementation> impl;
  };
} // namespace FEM
