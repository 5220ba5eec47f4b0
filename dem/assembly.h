/**
 * @file assembly.h
 * A bonded-particle assembly and its explicit time integration.
 *
 * Owns the particles, bonds, walls and the persistent contact list, and
 * advances them with velocity Verlet (PHYSICS.md §3.1) under PFC-style local
 * damping (§3.4).  One step:
 *   1. half kick with the forces of the previous step;
 *   2. drift particles and walls;
 *   3. neighbour-list update (cell list + Verlet skin) when some particle or
 *      wall has moved more than half the skin; contact history carried over;
 *   4. forces: point contacts and bonds computed per pair in parallel into
 *      per-pair buffers, then gathered per particle through a CSR adjacency in
 *      a fixed order, so the result does not depend on the number of threads;
 *      then particle–wall contacts (serial, few);
 *   5. second half kick.
 * Energies are accumulated in fixed-size chunks summed in a fixed order, for
 * the same reason.  Stability is watched every few steps (NaN, a particle
 * moving a sizeable part of its radius in one step, a prescribed time step
 * above the current stable one) and a violation throws with a diagnostic.
 */
#pragma once

#include <dem/bonds.h>
#include <dem/contact_law.h>
#include <dem/material.h>
#include <dem/neighbor_list.h>
#include <dem/particles.h>
#include <dem/walls.h>

#include <deal.II/base/tensor.h>

#include <array>
#include <map>
#include <string>
#include <cstdint>
#include <vector>

namespace DEM
{
  /** One entry of the bond-event log (PHYSICS.md §4.5). */
  template <int dim>
  struct BondEvent
  {
    std::uint64_t step = 0;
    double        time = 0.;           ///< s
    std::uint32_t bond = 0;            ///< index in the bond list
    BondEventType type = BondEventType::soft_onset;
    Vector<dim>   position;            ///< contact point, m
    Vector<dim>   normal;              ///< unit normal a -> b
    double        radius = 0.;         ///< bond radius R_bar, m
    std::uint64_t id_a = 0, id_b = 0;  ///< global particle ids
  };

  /** Energy budget since the start, J (PHYSICS.md: balance check). */
  struct EnergyBudget
  {
    double kinetic          = 0.; ///< translational + rotational, now
    double stored_contacts  = 0.; ///< elastic energy in point contacts (incl. walls), now
    double stored_bonds     = 0.; ///< recoverable elastic energy in bonds, now
    double boundary_work    = 0.; ///< work done by the walls and prescribed particles on the assembly
    double local_damping    = 0.; ///< dissipated by local damping
    double viscous_damping  = 0.; ///< dissipated by contact dashpots
    double friction         = 0.; ///< dissipated by sliding (and shear force released at separation)
    double bond_damage      = 0.; ///< dissipated by softening and released at breaks
    double initial          = 0.; ///< kinetic + stored at the start of the accounting

    double
    total_dissipated() const
    {
      return local_damping + viscous_damping + friction + bond_damage;
    }
    /** |initial + work - (kinetic + stored + dissipated)| / scale, scale = the largest term. */
    double
    balance_error() const;
  };

  struct BondCounts
  {
    std::size_t intact = 0, softening = 0, broken = 0;
  };

  template <int dim>
  class BondedAssembly
  {
  public:
    struct Settings
    {
      double       thickness          = 1.;  ///< 2D out-of-plane thickness t, m (ignored in 3D)
      double       local_damping      = 0.7; ///< alpha of PFC local damping, [0, 1)
      double       time_step_safety   = 0.8; ///< f_s in dt = f_s min sqrt(m/k), (0, 1]
      double       skin_fraction      = 0.2; ///< Verlet skin / mean particle radius
      unsigned int check_interval     = 50;  ///< steps between stability checks and dt updates
      /** Below this many particles, pairs and bonds the loops run on one thread
       *  (thread start-up costs more than the work); results do not depend on it. */
      std::size_t  min_parallel_size  = 4096;
    };

    BondedAssembly(const Settings &settings, const std::vector<Material> &materials);

    ParticleStore<dim>     particles;
    BondStore<dim>         bonds;
    std::vector<Wall<dim>> walls;

    const Settings &
    settings() const
    {
      return settings_;
    }
    /** Change the PFC local damping coefficient (Settings::local_damping) from
     *  the next step on, e.g. for a quasi-static relaxation of a copy of a
     *  dynamic assembly. @throws if @p alpha is outside [0, 1). */
    void
    set_local_damping(const double alpha);
    /** Forces not in particles.force that act on the particles all the same,
     *  per particle, N: local damping uses |force + offset| as the unbalanced
     *  force (the offset itself is not applied).  A bridging zone sets its
     *  constraint forces here, so that a particle held in equilibrium by the
     *  multipliers is not damped as if its internal force were unbalanced.
     *  Empty (the default): no offsets.  Resize to particles.size() to use. */
    std::vector<Vector<dim>> &
    damping_force_offsets()
    {
      return damping_offset_;
    }
    std::vector<Material> &
    materials()
    {
      return materials_;
    }
    const std::vector<Material> &
    materials() const
    {
      return materials_;
    }

    /** Set up contact search and forces for the current particles (call after
     *  adding or moving particles by hand, or changing radii). */
    void
    initialize();

    /**
     * initialize() in the middle of a run whose particle set changed by
     * appending (a hybrid disk's region growing, coupling/hybrid_disk.h: the
     * first particles keep their indices, the new ones follow): rebuild the
     * contact search and evaluate the forces of the current state, keeping
     * the shear history of every point contact and wall contact whose pair
     * persists, and without advancing any history (the forces are evaluated
     * with a zero increment: the velocities of this step were already
     * integrated).  The time step is recomputed if it is automatic.
     * @throws dealii::ExceptionBase with reference overlaps
     *         (set_contact_reference_overlaps()): they are not carried.
     */
    void
    initialize_keeping_history();

    /**
     * Let the particles with free[i] != 0 relax under their bonds and
     * contacts while everything else holds still (the other particles and
     * the walls; a hybrid disk's particles activated from the far field's
     * affine strain, which a random packing's relaxed state does not have):
     * @p steps steps of the velocity Verlet scheme from rest with local
     * damping @p damping, the bond and contact histories following the
     * motion, the clock not advancing.  The velocities are then put back as
     * they were (the relaxation moves positions only).  Returns the energy
     * the relaxation dissipated (counted as local damping) and, in
     * @p kinetic_left if given, the kinetic energy of the free particles at
     * its end (dropped when the velocities are put back), J.
     */
    double
    relax(const std::vector<std::uint8_t> &free, const unsigned int steps, const double damping,
          double *kinetic_left = nullptr);

    /** Bond every pair whose gap is below @p gap_tolerance times the smaller
     *  radius (new bonds carry no force: reference state = now); returns the
     *  number of bonds.  Replaces existing bonds. */
    std::size_t
    install_bonds(const double gap_tolerance);

    /** min over particles of sqrt(m/k_tran), sqrt(I/k_rot), with k summed over
     *  the bonds and all candidate contacts (PHYSICS.md §3.2), s: the
     *  particles' own limit, without safety factor or coupling cap. */
    double
    critical_time_step() const;
    /** Settings::time_step_safety * critical_time_step(), capped by
     *  set_time_step_limit() if one is set, s. */
    double
    stable_time_step() const;

    /** Use a prescribed time step (s); it is checked against the stable step
     *  now and at every stability check.  0 selects the automatic step. */
    void
    set_time_step(const double dt);
    double
    time_step() const
    {
      return dt_;
    }
    bool
    automatic_time_step() const
    {
      return automatic_dt_;
    }

    /** Advance one step: begin_step() then end_step(). */
    void
    step();

    /**
     * First part of a step, for coupled schemes: half kick with the forces of
     * the last step, drift, neighbour update and the forces at t + dt (bonds,
     * contacts, walls) in particles.force / particles.torque.  Between
     * begin_step() and end_step() a coupling may add forces (e.g. from FE
     * platen faces) to particles.force and particles.torque; they act in both
     * half kicks like the assembly's own forces.  Their work must be reported
     * with add_boundary_work() for the energy balance to close.
     */
    void
    begin_step();

    /** Second part of a step: boundary work of the walls, second half kick,
     *  clock, and every check_interval steps the stability check. */
    void
    end_step();

    /**
     * The two parts of begin_step(), for couplings that correct positions
     * between the drift and the force evaluation (bridging-zone position
     * projection): begin_motion() = half kick + drift; begin_forces() =
     * neighbour update + forces at t + dt.  begin_step() calls both.
     */
    void
    begin_motion();
    /** See begin_motion(). */
    void
    begin_forces();

    /** @name Bridging weights (Arlequin / bridging domain, DESIGN.md §4)
     *
     * A per-particle weight alpha_p in [minimum_bridging_weight, 1] scales the
     * particle's mass and inertia, raised to the largest weight of its bonds
     * (see below); a per-pair weight
     * w_ab = (alpha_a + alpha_b) / 2 scales the force, torque, stored energy
     * and dissipation of every bond and point contact (a particle–wall contact
     * takes alpha_p).  The mean of the two weights is alpha at the middle of
     * the bond for a linear ramp (the bridging-domain weight of an
     * interaction, Xiao & Belytschko 2004), needs no geometry and costs an add
     * and a multiply per pair.  The laws run on the unweighted state (so
     * strengths, friction limits and softening are those of the full
     * material, and a bond in the overlap breaks at the same opening); only
     * what they return is weighted.  The mass weight max(alpha_p, w_ab over
     * the particle's bonds) keeps every particle's weighted stiffness per
     * weighted mass at or below the unweighted one, so the stable time step is
     * not cut (with alpha_p alone a particle at the floor bonded to one at
     * alpha = 0.1 gets 5.5x the stiffness per mass, and the hybrid Brazilian
     * disk needed 1.5x the steps); the overlap then carries up to half a
     * weight step of extra mass, which only the dynamics sees.  Without weights (the default)
     * every weight is exactly 1 and results are bit-identical to an
     * unweighted assembly.  Weights are not written to checkpoints (masses
     * are, weighted): a coupled scene re-creates them from its geometry.
     */
    //@{
    /** Smallest allowed particle weight: the mass of a particle at the FE-side
     *  edge of the overlap stays >= 1 % of its own (no vanishing masses, no
     *  vanishing stable time step). */
    static constexpr double minimum_bridging_weight = 1e-2;

    /** Set the weights (size particles.size(), each in
     *  [minimum_bridging_weight, 1]); masses and inertias are rescaled by
     *  alpha_new / alpha_old.  An empty vector removes the weights.  The
     *  forces of the current step are not recomputed: call initialize()
     *  afterwards (BridgingZone::initialize() does). */
    void
    set_bridging_weights(const std::vector<double> &alpha);
    /** Per-particle weights (empty: none). */
    const std::vector<double> &
    bridging_weights() const
    {
      return weight_;
    }
    //@}

    /** Add work done on the assembly by an external agent (a coupling), J. */
    void
    add_boundary_work(const double work)
    {
      energy_.boundary_work += work;
    }

    /**
     * Upper bound (s) on the automatic time step set by a coupling (e.g. the FE
     * stable step, or the stiffness of particle–FE-face contacts); 0 removes it.
     * It is applied by stable_time_step() and therefore also checked against
     * a prescribed time step.
     */
    void
    set_time_step_limit(const double limit);
    double
    time_step_limit() const
    {
      return time_step_limit_;
    }

    double
    time() const
    {
      return time_;
    }
    std::uint64_t
    step_number() const
    {
      return step_;
    }

    /** Start a new stage: time and step count back to zero, event log emptied
     *  (e.g. after genesis, before loading). */
    void
    reset_clock()
    {
      time_ = 0.;
      step_ = 0;
      events_.clear();
    }

    /** Current energies (computes the stored energies, O(N)). */
    EnergyBudget
    energy() const;
    /** Start the energy accounting afresh from the current state. */
    void
    reset_energy_accounting();

    const std::vector<BondEvent<dim>> &
    events() const
    {
      return events_;
    }
    BondCounts
    bond_counts() const;

    /** Number of touching contacts (particle–particle and particle–wall) of each particle. */
    std::vector<unsigned int>
    coordination() const;
    /** Mean number of touching contacts per particle. */
    double
    mean_coordination() const;
    /** Touching particle–particle contacts. */
    std::size_t
    n_contacts() const;
    /** Candidate pairs in the neighbour list. */
    std::size_t
    n_candidate_pairs() const
    {
      return neighbors_.pairs().size();
    }
    std::size_t
    n_neighbor_builds() const
    {
      return neighbors_.n_builds();
    }

    /** Average stress (tension positive) in the circle (2D, thickness t) or sphere
     *  of @p radius around @p center: -(1/V) sum F (x) L over contacts and bonds
     *  whose contact point lies inside (PHYSICS.md §4.1), symmetric part, Pa. */
    dealii::Tensor<2, dim>
    average_stress(const Vector<dim> &center, const double radius) const;
    /** Touching particle–particle contacts and their contact-law forces (K_n times
     *  the overlap beyond any reference overlap, and the stored shear force;
     *  dashpots left out, not weighted by a bridging weight), for the
     *  contact network output; O(candidate pairs). */
    std::vector<ContactForce<dim>>
    contact_forces() const;
    /** Touching particle–wall contacts: contact point x + (R + g/2) n (n from the
     *  particle toward the wall, g < 0 the gap) and normal force K_n |g|. */
    std::vector<WallContactPoint<dim>>
    wall_contacts() const;
    /** average_stress() for many circles (spheres) of one @p radius at once, in one
     *  pass over the contacts and bonds: O(pairs x circles) arithmetic, one memory pass. */
    std::vector<dealii::Tensor<2, dim>>
    average_stresses(const std::vector<Vector<dim>> &centers, const double radius) const;
    /** Per-particle (Love–Weber) stress, symmetric part, Pa (PHYSICS.md §4.2). */
    std::vector<dealii::Tensor<2, dim>>
    particle_stress() const;

    /** Contact history, aligned with the candidate pairs (for checkpoints). */
    const std::vector<ParticlePair> &
    contact_pairs() const
    {
      return neighbors_.pairs();
    }
    std::vector<PointContactState<dim>> &
    contact_states()
    {
      return contact_state_;
    }

    /** @name Reference overlaps of imported packings (Packing/Imported overlaps = stress free)
     *
     * Law: the normal force of a point contact is K_n max(0, delta - delta_0)
     * (compressive), delta = R_a + R_b - d the overlap and delta_0 >= 0 the
     * pair's reference overlap; the shear force and friction act only while
     * that force is non-zero.  delta_0 is the overlap of the pair when
     * set_contact_reference_overlaps() was called (a packing made by another
     * program, whose small overlaps would otherwise be locked-in contact
     * forces: the contact is force free at the imported configuration, as
     * PFC's linear parallel bond model with a gap/overlap reference).  It is
     * remembered per particle pair while the pair stays in contact (d <
     * R_a + R_b, force or not) and is set to 0 when the pair separates: a
     * pair that re-contacts later is an ordinary contact (delta_0 = 0).  The
     * force is continuous throughout (zero at delta = delta_0 and at
     * separation), so the energy balance holds.  Kept across neighbour-list
     * rebuilds, initialize() (while the number of particles is unchanged) and
     * checkpoints.  Without references (the default) the vector is empty and
     * the force loop tests one pointer per pair: results are bit-identical
     * to an assembly without this feature.
     */
    //@{
    /** Store every current overlap max(0, -gap) as its pair's reference
     *  delta_0 (call after initialize() or install_bonds()); returns the
     *  number of pairs with delta_0 > 0 (none: the references are removed). */
    std::size_t
    set_contact_reference_overlaps();
    /** Reference overlaps delta_0 (m), aligned with contact_pairs(); empty: none. */
    const std::vector<double> &
    contact_reference_overlaps() const
    {
      return contact_reference_overlap_;
    }
    //@}

    /**
     * Checkpoint: write everything needed to continue this run exactly —
     * particles (with forces), bonds, walls, contact list and history, the
     * neighbour list's reference, clock, time step, energy budget and event
     * log — to @p filename (HDF5), plus named arrays @p extra of the caller
     * (scene state).  Written to a temporary file and renamed, so an
     * interrupted write leaves the previous checkpoint intact.
     */
    void
    save_state(const std::string &filename, const std::map<std::string, std::vector<double>> &extra = {}) const;
    /** Continue from a checkpoint written by save_state() with the same
     *  materials and settings; returns the caller's arrays. */
    std::map<std::string, std::vector<double>>
    load_state(const std::string &filename);

    /** Bytes held per particle and per bond by the engine. */
    std::size_t
    memory_consumption() const;

  private:
    struct WallCandidate
    {
      std::uint32_t wall, particle;
    };

    /** Half kick by @p h; with @p drift_h != 0 the particles then drift by
     *  drift_h in the same pass (begin_motion(): one pass instead of two). */
    void
    kick(const double h, const double drift_h = 0.);
    /** Drift the walls by @p h (and the particles unless @p walls_only). */
    void
    drift(const double h, const bool walls_only = false);
    void
    update_neighbors(const bool force_rebuild);
    /** Cut the force loop into @p n_parts partitions for the threads (see
     *  compute_forces()): contact and bond chunks, the owner of each particle,
     *  the routes of the pairs and bonds and the gather lists of the particles
     *  with pairs in two partitions. */
    void
    build_partition(const unsigned int n_parts);
    /** Call f(a, b, force on b) for every touching contact and intact bond. */
    template <typename F>
    void
    for_each_pair_force(F &&f) const;
    void
    compute_forces();
    /** 3D: take every bond's current axis as the one its stored moment was
     *  last updated with (after initialize() or a checkpoint load, the state
     *  belongs to the current configuration).  2D: nothing to keep. */
    void
    reset_bond_normals();
    void
    check_stability();

    Settings              settings_;
    std::vector<Vector<dim>> damping_offset_; ///< see damping_force_offsets()
    std::vector<Material> materials_;
    double                dt_           = 0.;
    double                time_step_limit_ = 0.;
    bool                  automatic_dt_ = true;
    double                time_         = 0.;
    std::uint64_t         step_         = 0;

    NeighborList<dim>                   neighbors_;
    std::vector<PointContactState<dim>> contact_state_;
    /** delta_0 per candidate pair (see set_contact_reference_overlaps()); empty: none. */
    std::vector<double> contact_reference_overlap_;
    /** Gap that the normal force sees: gap + delta_0 of pair @p k (@p gap without references). */
    double
    force_gap(const std::size_t k, const double gap) const
    {
      return contact_reference_overlap_.empty() ? gap : gap + contact_reference_overlap_[k];
    }
    /** The force loop on several threads (build_partition(), compute_forces()):
     *  partition t holds the contact chunks [contact_split_[t], contact_split_[t+1])
     *  and the bond chunks [bond_split_[t], bond_split_[t+1]).  A particle whose
     *  pairs and bonds all lie in one partition is scattered onto by that
     *  partition's thread; the others ("shared") gather their pairs' buffered
     *  forces after the loop.  Route of a pair or bond: 0 if both its particles
     *  are scattered onto, else its buffer slot and which side is shared. */
    std::vector<std::size_t>                       contact_split_, bond_split_;
    std::vector<std::uint32_t>                     contact_route_, bond_route_;
    std::vector<std::uint32_t>                     shared_particles_, shared_offsets_, shared_entries_;
    /** Buffered force on b and torques on a and b of the routed pairs and bonds
     *  (only with several threads).  Measurements rebuild forces from the states. */
    std::vector<Vector<dim>>                       route_force_;
    std::vector<std::array<AngularVector<dim>, 2>> route_torque_;
    unsigned int                                   partition_parts_ = 0;
    bool                                           partition_valid_ = false;
    /** 3D: unit normal a -> b of each bond at its last update, the axis of its
     *  stored twist (empty in 2D); see reset_bond_normals(). */
    std::vector<Vector<dim>>                       bond_normal_;
    std::vector<std::uint8_t>           bond_flags_;

    std::vector<WallCandidate>          wall_candidates_;
    std::vector<PointContactState<dim>> wall_state_;
    std::vector<Vector<dim>>            wall_reference_point_;

    std::vector<std::array<double, 4>>  chunk_sums_;
    std::vector<double>                 bond_chunk_sums_;
    std::vector<std::uint32_t>          chunk_events_;

    EnergyBudget                energy_;
    std::vector<BondEvent<dim>> events_;

    /** Bridging weights alpha_p (empty: all 1). */
    std::vector<double> weight_;
    /** Weights of the masses and inertias: max(alpha_p, weights of the
     *  particle's bonds) (empty: all 1). */
    std::vector<double> mass_weight_;
    /** Weight of the pair (a, b), or of particle a against a wall (b = a). */
    double
    pair_weight(const std::uint32_t a, const std::uint32_t b) const
    {
      return weight_.empty() ? 1. : 0.5 * (weight_[a] + weight_[b]);
    }
  };
} // namespace DEM
