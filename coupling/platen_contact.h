/**
 * @file platen_contact.h
 * Contact between the particles of a DEM assembly and the contact facets of
 * an FE platen (FEM::ElasticSolid): penalty normal force with the DEM's
 * ball–rigid-wall stiffness rule, Coulomb friction with shear history, and
 * the equal and opposite reaction spread to the facet's nodes through the
 * face shape functions.
 *
 * Geometry. A facet is the trace of the FE element on the contact boundary in
 * the current configuration, x(xi) = sum_k N_k(xi) x_k (a segment or a
 * parabola in 2D, a bilinear or biquadratic quad in 3D). Each particle has at
 * most one contact with a platen: with the facet whose closest point is
 * nearest to its centre (found by a Gauss–Newton projection in the facet's
 * coordinates, clamped to [0, 1]^(dim-1)). The gap is d - r with d the
 * distance from the centre to that point (negative inside the platen), the
 * normal points from the particle to the facet. One contact per particle is
 * exact for a flat or convex face and for concave faces whose radius of
 * curvature exceeds the particle radius (the ISRM jaw: 1.5 R >> r).
 *
 * Law (PHYSICS.md §1.2, dem/contact_law.h): K_n = contact_stiffness(E_c, r,
 * infinity, t) (2D: 2 t E_c; 3D: 4 r E_c, the same rule as the rigid walls),
 * K_s = K_n / kappa, friction coefficient of the platen. The shear history is
 * kept per particle and carried over when the particle slides onto a
 * neighbouring facet (rotated into the new tangent plane, magnitude kept).
 *
 * Search. Candidate (particle, facet) pairs are found with a uniform bin grid
 * over the facets' bounding boxes (inflated by the largest radius and a skin)
 * and kept until the particles and the facet nodes together have moved more
 * than the skin; a step then costs O(candidate pairs), and the rebuild check
 * one pass over the particle positions.
 *
 * Energy. The contact's elastic energy, the friction dissipation and the
 * work done on the particles and on the platen nodes (trapezoidal rule, as
 * for the DEM walls) are accounted here; the particle work is also reported
 * to the assembly (add_boundary_work()), so that the DEM balance closes by
 * itself and the combined DEM + FE + contact balance closes with
 * work_on_platen().
 */
#pragma once

#include <dem/assembly.h>
#include <dem/contact_law.h>
#include <dem/state_arrays.h>

#include <fem/elastic_solid.h>

#include <cstdint>
#include <vector>

namespace Coupling
{
  /**
   * Particle–facet contact with one FE platen.
   * @tparam dim 2 or 3
   */
  template <int dim>
  class PlatenContact
  {
  public:
    using Surface = typename FEM::ElasticSolid<dim>::ContactSurface;

    /** One active contact, for measurements and tests. */
    struct Contact
    {
      std::uint32_t          particle = 0;
      std::uint32_t          facet    = 0;
      dealii::Point<dim - 1> xi;               ///< face coordinates of the contact point
      dealii::Point<dim>     point;            ///< contact point on the facet, m
      dealii::Tensor<1, dim> normal;           ///< unit normal particle -> facet
      double                 gap          = 0; ///< m, < 0
      double                 normal_force = 0; ///< F_n, tension positive (< 0), N
      dealii::Tensor<1, dim> shear_force;      ///< on the facet, N
      dealii::Tensor<1, dim> force;            ///< total force on the facet, N
    };

    /**
     * @param[in] solid the platen (set up, with dynamics initialised before the
     *            first add_forces()); kept by reference
     * @param[in] contact_boundary boundary id of the contact face
     * @param[in] friction Coulomb coefficient particle–platen, >= 0
     * @param[in] thickness 2D out-of-plane thickness t (the DEM's), m
     * @param[in] outward a vector pointing from the platen toward the
     *            specimen; it orients the facet normals (a facet's normal
     *            has a positive component along it)
     * @param[in] skin search skin, m (> 0)
     */
    PlatenContact(FEM::ElasticSolid<dim> &        solid,
                  const dealii::types::boundary_id contact_boundary,
                  const double                    friction,
                  const double                    thickness,
                  const dealii::Tensor<1, dim> &  outward,
                  const double                    skin);

    /**
     * Contact forces of the current state, to be called between
     * assembly.begin_step() + solid.begin_step(dt) and solid.end_step() +
     * assembly.end_step(): adds the contact forces and torques to
     * assembly.particles.force/torque and the reactions to the platen
     * (ElasticSolid::add_facet_force()), updates the shear history and the
     * energies and reports the work on the particles to the assembly.
     * @param[in] dt the step being taken (the assembly's), s
     */
    void
    add_forces(DEM::BondedAssembly<dim> &assembly, const double dt);

    /**
     * Largest stable time step of the coupled system as far as the contacts
     * are concerned, s: the smaller of
     *  - particles: f_s / sqrt((f_s / dt_dem)^2 + max_i K_n,i / m_i), i.e. the
     *    DEM bound with one more facet contact per particle (eigenvalues add,
     *    Weyl), where @p dem_step is the DEM's own stable step (with its
     *    safety factor f_s = @p dem_safety) without any coupling limit;
     *  - platen nodes: f_FE 2 / sqrt(4 / dt_FE^2 + n_k K_n L / m_k) per contact node k,
     *    with dt_FE the FE critical step, m_k its lumped mass, n_k the most
     *    particles that fit on the facets around it (their extent over the
     *    smallest particle diameter, plus one, to the power dim - 1) and L the
     *    largest sum of |N_j| of the face shape functions (1 for Q1, 1.25^(dim-1)
     *    for Q2): a Gershgorin bound on the contact stiffness seen by the node.
     * Requires the platen's dynamics to be initialised (lumped masses).
     */
    double
    critical_time_step(const DEM::BondedAssembly<dim> &assembly,
                       const double                    dem_step,
                       const double                    dem_safety) const;

    const Surface &
    surface() const
    {
      return surface_;
    }
    /** Contacts of the last add_forces(). */
    const std::vector<Contact> &
    contacts() const
    {
      return contacts_;
    }
    /** Sum of the contact forces on the platen in the last add_forces(), N. */
    const dealii::Tensor<1, dim> &
    force_on_platen() const
    {
      return force_on_platen_;
    }
    /** Sum of the contact forces on the particles in the last add_forces(), N. */
    const dealii::Tensor<1, dim> &
    force_on_particles() const
    {
      return force_on_particles_;
    }
    /** Elastic energy stored in the active contacts, J. */
    double
    stored_energy() const;
    /** Energy dissipated by sliding (and shear energy released at separation), J. */
    double
    friction_dissipation() const
    {
      return friction_work_;
    }
    /** Work of the contact forces on the particles since the start, J. */
    double
    work_on_particles() const
    {
      return work_particles_;
    }
    /** Work of the contact forces on the platen's nodes since the start, J. */
    double
    work_on_platen() const
    {
      return work_platen_;
    }
    /** Number of candidate-list rebuilds so far. */
    std::size_t
    n_rebuilds() const
    {
      return n_rebuilds_;
    }
    /** Current number of candidate (particle, facet) pairs. */
    std::size_t
    n_candidates() const
    {
      return candidate_facets_.size();
    }

    /**
     * Checkpoint: add the contact state carried from one add_forces() to the
     * next (per-particle shear history, last forces and torques, the active
     * list, the nodal contact forces, the candidate list with its reference
     * positions, the energy accumulators) as arrays @p prefix + "...".
     */
    void
    save_state(DEM::StateArrays &state, const std::string &prefix) const;
    /** Restore what save_state() wrote under @p prefix (same platen mesh and
     *  particle set). @throws dealii::ExceptionBase naming the array if one
     *  is missing or does not fit. */
    void
    load_state(const DEM::StateArrays &state, const std::string &prefix);

  private:
    struct State
    {
      DEM::PointContactState<dim> history;        ///< shear force on the facet
      dealii::Tensor<1, dim>      force_on_particle; ///< at the last step
      DEM::AngularVector<dim>     torque_on_particle{};
      bool                        active = false;
      std::uint64_t               stamp  = 0; ///< add_forces() call of the last contact
    };

    void
    rebuild(const DEM::BondedAssembly<dim> &assembly);
    /** Closest point of facet @p f to @p c: face coordinates and point; returns the signed
     *  distance along the facet's outward normal in @p side. */
    void
    closest_point(const unsigned int        f,
                  const dealii::Point<dim> &c,
                  dealii::Point<dim - 1> &  xi,
                  dealii::Point<dim> &      x,
                  dealii::Tensor<1, dim> &  outward_normal) const;

    FEM::ElasticSolid<dim> &   solid_;
    Surface                    surface_;
    double                     friction_;
    double                     thickness_;
    dealii::Tensor<1, dim>     outward_;
    double                     skin_;

    // current node state
    std::vector<dealii::Point<dim>>     node_x_;
    std::vector<dealii::Tensor<1, dim>> node_v_;
    std::vector<dealii::Tensor<1, dim>> node_force_, node_force_old_;

    // candidates: particles in candidate_particles_, facets in CSR
    std::vector<std::uint32_t>      candidate_particles_;
    std::vector<std::uint32_t>      candidate_offsets_;
    std::vector<std::uint32_t>      candidate_facets_;
    std::vector<DEM::Vector<dim>>   particle_reference_; ///< positions at the last rebuild (all particles)
    std::vector<dealii::Point<dim>> node_reference_;
    bool                            built_ = false;
    std::size_t                     n_rebuilds_ = 0;
    std::uint64_t                   n_calls_    = 0;

    std::vector<State>         state_;           ///< per particle
    std::vector<std::uint32_t> active_, active_old_; ///< particles in contact now / at the last step
    std::vector<Contact>       contacts_;

    dealii::Tensor<1, dim> force_on_platen_, force_on_particles_;
    double                 friction_work_  = 0.;
    double                 work_particles_ = 0.;
    double                 work_platen_    = 0.;
    std::vector<DEM::ContactStiffness> stiffness_cache_; ///< per contact (for stored_energy())
  };
} // namespace Coupling
