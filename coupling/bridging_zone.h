/**
 * @file bridging_zone.h
 * The bridging zone: a bonded DEM assembly and an FE solid that both represent
 * the same body in an overlap, with velocities tied by Lagrange multipliers
 * (bridging domain / Arlequin method: Xiao & Belytschko 2004; Ben Dhia 1998;
 * DESIGN.md §3-4).
 */
#pragma once

#include <dem/state_arrays.h>
#include <dem/assembly.h>
#include <fem/elastic_solid.h>

#include <deal.II/base/point.h>

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace Coupling
{
  /** How the two velocity fields are tied in the overlap. */
  enum class BridgingConstraint
  {
    /** One constraint per overlap particle p and component:
     *  v_p - sum_I N_I(X_p) v_I = 0. */
    strong,
    /** One multiplier per FE node I in the overlap and component, the
     *  particle-quadrature L2 form of the velocity mismatch:
     *  sum_p V_p N_I(X_p) (sum_J N_J(X_p) v_J - v_p) = 0
     *  (V_p the particle volume).  It ties the particles to the FE field only
     *  on average over each node's support, so particle motion shorter than
     *  the FE mesh is not constrained (and not reflected). */
    weak
  };

  /**
   * Coupled explicit time stepping of a DEM assembly and an FE solid with a
   * bridging zone (DESIGN.md §3-4).
   *
   * Weights: alpha(x) in [0, 1] is 1 in the DEM-only region and 0 in the
   * FE-only region.  Particle masses and pair forces are weighted by alpha
   * (DEM::BondedAssembly::set_bridging_weights(), floored at
   * DEM::BondedAssembly::minimum_bridging_weight), FE mass and stiffness by
   * w = 1 - alpha (FEM::ElasticSolid::set_weight_function()).
   *
   * Constraints: with G the constraint matrix at the reference positions
   * (particle positions and FE mesh at initialize()), M the weighted masses
   * (particles, lumped FE) and H = G M^-1 G^T (assembled and factorised once
   * per component with a sparse LDL^T), each step projects in the mass metric
   * onto G q = 0:
   *   q <- q - M^-1 G^T lambda,  H lambda = G q.
   * The projection is applied to the displacements after the drift (before
   * the forces at t + dt are evaluated) and to the velocities after the
   * second half kick.  For linear constraints this is RATTLE (Andersen 1983):
   * symplectic, so the energy of the coupled system does not drift, and the
   * two displacement fields stay compatible (G u = 0 to round-off).  A
   * velocity-only correction would let them drift apart by
   * dt^2/2 G M^-1 F per step, which does not vanish at static equilibrium
   * (the multipliers carry the load across the overlap).
   * Prescribed FE DoFs and fixed particles act as infinite masses.
   *
   * Local damping: PFC damping acts on the unbalanced force, and for a tied
   * DoF that is F + F_c with F_c the constraint force, not F alone (in
   * quasi-static loading the multipliers carry the load across the overlap,
   * so F alone is large at equilibrium).  Each projection's constraint force
   * m dv/(h/2) is handed to the next half kick of both solids
   * (DEM::BondedAssembly::damping_force_offsets(),
   * FEM::ElasticSolid::set_damping_force_offsets()).  Damping |F| alone
   * dragged the overlap like a viscous glue: on the 2D Brazilian disk
   * (D = 50 mm, band 30 mm) the energy balance error grew to 2.8e-3 in 2e4
   * steps (9.5 % at failure) and the disk was held against rigid rotation;
   * with the constraint forces it is 3e-6, as without damping.
   *
   * One step (step()):
   *   dem.begin_motion(); fe.begin_step(dt);  position projection;
   *   dem.begin_forces(); dem.end_step(); fe.end_step();  velocity projection;
   *   damage watch.
   * Cost per step: two sparse solves per component with the stored
   * factorisation, O(overlap DoFs), no allocation.
   *
   * Damage watch: a bond with a particle in the overlap that starts softening
   * or breaks invalidates the coupling (the FE far field is elastic); it is
   * recorded in damage_events() and, by default, stops the run with a message
   * saying how large the DEM region must be.
   *
   * Use: construct (sets the FE weight function: before fe.setup()), build
   * the FE (setup(), initialize_dynamics()), then initialize() (sets the DEM
   * weights, builds and factorises the constraint system, caps the DEM time
   * step at the FE stable step, or keeps a smaller cap set before, e.g. by
   * FE platens), then step() repeatedly.
   *
   * @tparam dim 2 or 3
   */
  template <int dim> class BridgingZone
  {
  public:
    /** alpha(x), x in m, values in [0, 1]. */
    using WeightFunction = std::function<double(const dealii::Point<dim> &)>;
    /** Advice for a damage event at @p x (m): how large the DEM region must be.
     */
    using AdviceFunction = std::function<std::string(const dealii::Point<dim> &)>;

    struct Settings
    {
      BridgingConstraint constraint = BridgingConstraint::weak;
      /** Stop (throw) when a bond in the overlap softens or breaks. */
      bool stop_on_damage = true;
      /** initialize() in the middle of a run (a grown DEM region): the DEM
       *  keeps its contact history and advances nothing
       *  (DEM::BondedAssembly::initialize_keeping_history()); the
       *  constraint then ties the displacements from now on. */
      bool keep_dem_history = false;
    };

    /** A bond event inside the overlap. */
    struct DamageEvent
    {
      double             time = 0.; ///< s
      dealii::Point<dim> position;  ///< contact point, m
      bool               broke = false;
    };

    /**
     * @param[in] alpha the weight; particles with alpha(X_p) < 1 are the overlap
     *            particles (alpha is floored for them at the DEM minimum)
     * @param[in] advice optional text for the damage message
     * Sets the FE weight function 1 - alpha: construct before fe.setup().
     */
    BridgingZone(const Settings &settings, DEM::BondedAssembly<dim> &dem, FEM::ElasticSolid<dim> &fe,
                 const WeightFunction &alpha, const AdviceFunction &advice = AdviceFunction());
    ~BridgingZone();

    /** Weights, constraint matrix and factorisation, time-step cap (after
     *  fe.initialize_dynamics() and with the particles in their reference
     *  positions).  Multiplier rows implied by the others (a vanishing pivot
     *  of the LDL^T: weak constraints with few particles per FE node) are
     *  dropped, up to half of them.  @throws if no particle is in the overlap
     *  or more rows are dependent. */
    void
    initialize();

    /** One coupled step of the DEM's current time step; returns it, s. */
    double
    step();
    /**
     * The same with @p forces(dt) called once the particles' internal forces
     * of the new positions are known and before the DEM's second half kick
     * (FE platens: their own step and the contact forces on the particles,
     * Coupling::FePlatens::advance_with()).
     */
    double
    step(const std::function<void(double)> &forces);

    /** Project the current velocities onto the constraint (also done by step()).
     */
    void
    project_velocities();
    /** Project the current displacements onto the constraint (also done by
     * step()). */
    void
    project_displacements();

    /** Take the particle positions and FE displacements now as the
     *  constraint's references (after a grown region's far field took over
     *  the displaced state of the one it replaces: the constraint then ties
     *  the displacements from now on, and they are compatible now). */
    void
    reset_references();

    /** Max over components of |G v| / (sum |G| |v|) for the velocities now. */
    double
    velocity_mismatch() const;
    /** Same for the displacements from the reference state. */
    double
    displacement_mismatch() const;

    /** Energy of the coupled system now: weighted DEM kinetic + stored,
     *  weighted FE kinetic + strain, J. */
    double
    total_energy() const;
    /** Energy dissipated since the accounting started: DEM friction, dashpots,
     *  local damping and bond damage, FE local damping, J.  Without boundary
     *  work, total_energy() + dissipated_energy() is conserved. */
    double
    dissipated_energy() const;

    std::size_t
    n_overlap_particles() const;
    /** Multiplier rows found implied by the others (weak constraints with few
     *  particles per FE node) and dropped at initialize(). */
    std::size_t
    n_redundant_multipliers() const;
    /** Number of multipliers (all components). */
    std::size_t
    n_multipliers() const;
    const std::vector<DamageEvent> &
    damage_events() const;
    /** Switch the damage watch's stop on or off (Settings::stop_on_damage);
     *  the events are recorded either way. */
    void
    set_stop_on_damage(const bool stop);
    /** Wall time spent in step() so far: DEM, FE, constraint projections and
     *  damage watch, s. */
    std::array<double, 3>
    timings() const;

    /** Checkpoint: add the state the zone carries between steps besides the
     *  DEM's and the FE's own (the damage log, and the reference
     *  displacements of the constraint: the particle positions and FE
     *  displacements at initialize(); the constraint forces for the local
     *  damping are in both solids' states) as arrays @p prefix + "...".
     *  The constraint system is not written: a resumed run rebuilds it with
     *  initialize() on the reference configuration, and load_state() puts
     *  the references back (an FE rebuilt for a resume starts at u = 0, the
     *  zone of a grown region was initialised on a displaced one). */
    void
    save_state(DEM::StateArrays &state, const std::string &prefix) const;
    /** Restore what save_state() wrote under @p prefix (after initialize()). */
    void
    load_state(const DEM::StateArrays &state, const std::string &prefix);

  private:
    class Implementation;
    std::unique_ptr<Implementation> impl;
  };
} // namespace Coupling
