/**
 * @file hybrid_disk.h
 * A hybrid Brazilian disk: particles only in the DEM region (DemRegion: the
 * loaded band and the crushed zones under the platens, or a central disk)
 * plus its overlap, an elastic FE far field of the whole disk carrying the
 * packing's own measured elastic constants, and a BridgingZone tying the two
 * in the overlap (DESIGN.md §3–4).
 *
 * Built from a generated all-particle disk: the elastic constants are
 * measured on it (coupling/elastic_calibration.h), then the particles with
 * alpha = 0 are removed with their bonds, the far field is meshed (a disk of
 * quadrilaterals without hanging nodes, plane stress with the disk thickness
 * in 2D) and weighted by 1 − alpha, and the multiplier system is factorised.
 * The platens act on the particles (the DEM region must reach the platen
 * contacts: DemRegion::band or whole_disk).
 */
#pragma once

#include <coupling/automatic_region.h>
#include <coupling/bridging_zone.h>
#include <coupling/dem_region.h>
#include <coupling/elastic_calibration.h>
#include <dem/state_arrays.h>

#include <nlohmann/json_fwd.hpp>

#include <dem/assembly.h>

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace DEM
{
  class PvdCollection;
}

namespace Coupling
{
  /** DEM region/Growth...: the region grown ahead of the damage during the run. */
  struct GrowthParameters
  {
    bool enabled = false; ///< DEM region/Growth
    /** A bond event (softening onset or break) within this distance of the
     *  DEM-only region's edge grows the region, mean particle diameters. */
    double trigger_distance = 3.;
    /** Radius of the disc added around each trigger, mean particle diameters
     *  (> trigger distance + 1: the grown edge is then farther from the event
     *  than the trigger distance). */
    double radius = 8.;
    /** The FE cells just outside the DEM-only region (within the overlap
     *  and the trigger distance beyond it) grow the region where the
     *  criterion index of the automatic region (coupling/automatic_region.h)
     *  of their current stress reaches this, in (0, 10]: 1 is the estimated
     *  first-onset strength T0 in tension. */
    double threshold = 1.;
    /** Steps between the FE checks (the bond events are checked every step). */
    unsigned int check_interval = 200;
    /** Steps of the relaxation of the particles that joined the DEM-only
     *  region (from the affine strain, with everything else held; 0: none). */
    unsigned int relaxation_steps = 0;

    /** @throws dealii::ExceptionBase naming the entry ("DEM region/Growth ..."),
     *  its value and the range. */
    void
    validate() const;
  };

  /** One growth event of the DEM region (HybridDisk::growth_events()). */
  struct GrowthEvent
  {
    std::uint64_t step = 0;
    double        time = 0.;            ///< s
    std::size_t   discs = 0;            ///< discs added (triggers)
    std::size_t   bond_triggers = 0;    ///< of which from bond events
    std::size_t   activated = 0;        ///< dormant particles activated
    std::size_t   new_bonds = 0;        ///< bonds activated with them
    std::size_t   active_after = 0;     ///< particles of the DEM after the event
    double        energy_change = 0.;   ///< of the coupled system, J (before the momentum correction: below)
    double        region_energy = 0.;   ///< strain + kinetic energy the far field gave up to the DEM, J
    double        momentum_change = 0.; ///< |dp| / (|p| + m v_ref) before the correction
    double        corrected_kinetic_change = 0.; ///< kinetic energy change of the momentum correction, J
    std::size_t   relaxed = 0;          ///< particles relaxed (joined the DEM-only region)
    double        relaxation_release = 0.; ///< energy the relaxation dissipated, J
    double        seconds = 0.;         ///< wall time of the event
  };

  /** DEM region and Far field subsections of a Brazilian scene. */
  struct HybridParameters
  {
    HybridParameters()
    {
      region.shape = DemRegion::Shape::whole_disk; // all particles unless a scene asks for a far field
    }
    DemRegion          region;           ///< shape whole_disk = no far field
    AutomaticRegionParameters automatic; ///< region.shape = automatic: its criterion
    PlatenLoading      platens;          ///< region.shape = automatic: the contact width
    BridgingConstraint constraint = BridgingConstraint::weak;
    unsigned int       refinements = 4;  ///< uniform refinements of the far-field disk mesh
    double             youngs_modulus = 0.; ///< 0: measured on the packing
    double             poisson_ratio  = -1.; ///< < 0: measured on the packing
    double             calibration_strain = 1e-4;
    /** Diameter of the central sub-disk of the packing on which E and nu are
     *  measured, in mean particle diameters; 0 or larger than the disk: the
     *  whole packing. The calibration costs about N^1.5, so a 40-diameter
     *  sub-disk of a 100-diameter disk is 15x cheaper, and its constants are
     *  those of the same packing statistics (BENCHMARKS.md). */
    double             calibration_diameter = 40.;
    bool               stop_on_damage = true;
    GrowthParameters   growth;          ///< region.shape = automatic: growth during the run

    bool
    enabled() const
    {
      return region.shape != DemRegion::Shape::whole_disk;
    }
  };

  template <int dim>
  class HybridDisk
  {
  public:
    /**
     * Measure the constants on @p assembly (the whole disk), cut it down to
     * the DEM region and overlap, and build the far field and the coupling.
     * Call after the platens are placed (assembly initialised, walls set).
     * @param porosity of the packing, for the far field's density rho (1 − n)
     * @throws dealii::ExceptionBase for bad entries (named), a DEM region that
     *         does not reach the platens, or a singular multiplier system.
     */
    HybridDisk(const HybridParameters &parameters, DEM::BondedAssembly<dim> &assembly, const double diameter,
               const double thickness, const double porosity, const double local_damping,
               const DEM::BondedAssembly<dim> *calibration_specimen = nullptr);

    /**
     * Continue from a checkpoint, first part: @p assembly holds the (cut)
     * particle set read from the checkpoint and @p checkpoint the arrays of
     * save_state().  The particles are put back into the configuration the
     * far field was built on (positions, unweighted masses and inertias
     * stored in the checkpoint) and the far field, the weights and the
     * multiplier system are built again on it exactly as in the run, with the
     * run's measured constants (no calibration).  Then read the checkpoint
     * into @p assembly again (the state it holds now is that setup's) and
     * call load_state().
     */
    HybridDisk(const HybridParameters &parameters, DEM::BondedAssembly<dim> &assembly, const double diameter,
               const double thickness, const double porosity, const double local_damping,
               const DEM::StateArrays &checkpoint);
    ~HybridDisk();

    /** Checkpoint: add the setup record (measured constants, sizes, the
     *  reference configuration of the particles), the energy accounting, the
     *  far field's state (FEM::ElasticSolid::save_state()) and the bridging
     *  zone's (arrays "hybrid_...", "far_field.", "bridging."). */
    void
    save_state(DEM::StateArrays &state) const;
    /** Continue from a checkpoint, second part (after the assembly was read
     *  again): restore the far field, the bridging zone and the energy
     *  accounting. */
    void
    load_state(const DEM::StateArrays &checkpoint);
    /** After a resume: list the VTU frames written before it (their times)
     *  in far_field.pvd again, without writing them. */
    void
    add_existing_frames(const std::string &directory, const std::vector<double> &times);

    /** One coupled step (DEM, FE, constraint projections, damage watch);
     *  @p forces(dt), if given, adds forces on the particles before their
     *  second half kick (FE platens: Coupling::FePlatens::advance_with()).
     *  With DEM region/Growth, then the growth check (check_growth()): the
     *  particle and bond lists may grow at the end of the step (appended:
     *  indices of the particles and bonds there before stay valid). */
    void
    step(const std::function<void(double)> &forces = {});

    /**
     * DEM region/Growth: the bond events since the last check within the
     * trigger distance of the DEM-only region's edge, and every check
     * interval the far field's stresses next to it; where either fires, grow
     * the region by discs (grow()).  Returns true if it grew.
     */
    bool
    check_growth();
    /**
     * Grow the DEM region by the discs (x, y, radius) of @p discs (m):
     * activate the dormant particles the grown region takes from the far
     * field's current displacement, velocity and spin (their bonds with a
     * state from the local FE strain: the opening and the shear displacement
     * of the displacement gradient, their contacts without shear history),
     * re-weight the particles and the far field (rebuilt on the same mesh
     * with the new weights, its state taken over), rebuild and factorise
     * the constraints on the current configuration, and correct the
     * activated particles' velocities by a rigid motion so that the coupled
     * system's linear and angular momentum are unchanged.  The energy change
     * is recorded (growth_events()) and taken into the balance.
     * @param bond_triggers how many of the discs came from bond events (for the record)
     */
    void
    grow(const std::vector<std::array<double, 3>> &discs, const std::size_t bond_triggers = 0);
    /** The growth events so far. */
    const std::vector<GrowthEvent> &
    growth_events() const
    {
      return growth_;
    }
    /** Linear (dim components) and angular (1 in 2D, 3 in 3D; about the
     *  origin) momentum of the coupled system: weighted particles (with
     *  their spins) and the far field's lumped nodal masses. */
    std::vector<double>
    momentum() const;
    /** The far field (tests, diagnostics). */
    const FEM::ElasticSolid<dim> &
    far_field() const
    {
      return *fe_;
    }
    /** The far field, to set its state (tests). */
    FEM::ElasticSolid<dim> &
    far_field()
    {
      return *fe_;
    }

    /** After the peak, once the load has fallen by Loading/Failure load drop:
     *  damage in the overlap from now on is recorded but no longer stops the
     *  run (the post-peak curve carries that error; the scene counts the events
     *  before and after P_f by their times, overlap_damage_times(), and stops
     *  the run if the load rises above the peak again after such an event). */
    void
    relax_damage_watch();
    /** Undo relax_damage_watch(): the load rose above the peak again with no
     *  damage in the overlap meanwhile (Far field/Stop on damage as given). */
    void
    arm_damage_watch();
    /** Times of the bond events in the overlap so far, s (a growing region:
     *  those it did not grow over at once, see n_absorbed_overlap_events()). */
    std::vector<double>
    overlap_damage_times() const;
    /** Growth: bond events in the overlap the region grew over at the end of
     *  their step (they count as DEM-only damage: the far field carried
     *  their share for one step). */
    std::size_t
    n_absorbed_overlap_events() const;
    /** The watch's message for the overlap events from the @p first -th on:
     *  where the first was and what the region must become. */
    std::string
    overlap_damage_message(const std::size_t first) const;

    /** Start the energy balance from now (after the DEM's own reset). */
    void
    reset_energy_accounting();

    /** |E0 + wall work − (coupled energy + dissipated)| / scale of the coupled
     *  system; with FE platens, @p platen_work is the work on the platens from
     *  outside (driven back faces) and @p platen_energy their kinetic, strain,
     *  contact and dissipated energy, J (FePlatens::energy_outside_assembly()). */
    double
    balance_error(const double platen_work = 0., const double platen_energy = 0.) const;

    /** Far-field fields as vtu/far_field_NNNN.pvtu with far_field.pvd. */
    void
    write_vtu(const std::string &directory, const double time);

    std::size_t
    n_dofs() const;
    std::size_t
    n_overlap_particles() const;
    /** Particles of the whole disk before the cut. */
    std::size_t
    n_particles_all() const
    {
      return n_all_;
    }
    const ElasticConstants &
    measured() const
    {
      return measured_;
    }
    double
    youngs_modulus() const
    {
      return E_;
    }
    double
    poisson_ratio() const
    {
      return nu_;
    }
    /** Empty, or the warning that given constants differ from the measured ones. */
    const std::string &
    warning() const
    {
      return warning_;
    }
    /** Empty, or the warning that the overlap has fewer than 3 FE cells across. */
    const std::string &
    resolution_warning() const
    {
      return resolution_warning_;
    }
    /** Its entries of summary.json, in order (the scene merges them; non-finite numbers
     *  become null there). */
    nlohmann::ordered_json
    summary() const;
    /** The DEM region used (Shape = automatic: with its map). */
    const DemRegion &
    region() const
    {
      return region_;
    }
    /** Shape = automatic: how the region was made. */
    const AutomaticRegion &
    automatic_region() const
    {
      return automatic_;
    }
    /** The kept particles where the far field was built on them: id, x, y,
     *  radius, alpha (CSV with a header), for the picture of the region and
     *  to place a run's bond events (events.csv id_a, id_b) in it. */
    void
    write_region_csv(const std::string &file) const;
    /** Wall time of the coupled steps: DEM, FE far field, constraints, s. */
    std::array<double, 3>
    timings() const;
    /** Wall time of the construction (calibration, cut, mesh, multipliers), s. */
    double
    setup_wall_time() const
    {
      return setup_seconds_;
    }

  private:
    /** The constructors' work; @p checkpoint: a resumed run. */
    void
    build(const double diameter, const double thickness, const double porosity, const double local_damping,
          const DEM::StateArrays *checkpoint, const DEM::BondedAssembly<dim> *calibration_specimen = nullptr);
    /** reference_ from the particles now (positions) and the whole packing (unweighted masses). */
    void
    record_reference();
    /** Checkpoint of the growth: the whole packing, the discs, the events. */
    void
    save_growth(DEM::StateArrays &state) const;
    /** Read what save_growth() wrote (none: a run without growth). */
    void
    load_growth(const DEM::StateArrays &state);
    /** The FE cell centres within the overlap and the trigger distance beyond the DEM-only region. */
    void
    find_growth_probe();

    /** The whole packing as the far field was first built on it (the
     *  dormant particles are activated from it); empty without growth. */
    struct WholePacking
    {
      std::vector<DEM::Vector<dim>> position;
      std::vector<double>           radius, mass, inertia;
      std::vector<std::uint32_t>    material;
      std::vector<std::uint64_t>    id;
      std::vector<std::uint8_t>     fixed;
      std::vector<DEM::Bond<dim>>   bonds;  ///< particle indices of the whole packing, state at the start
      std::vector<std::int64_t>     active; ///< per particle: its index in the DEM, -1 dormant
    };
    WholePacking                              whole_;
    std::vector<std::array<double, 3>>        growth_discs_; ///< every disc added so far (x, y, r), m
    std::vector<GrowthEvent>                  growth_;
    std::size_t                               growth_events_seen_ = 0; ///< DEM events checked
    std::vector<dealii::Point<dim>>           growth_probe_;  ///< FE cell centres next to the region
    double                                    diameter_ = 0., thickness_ = 0., porosity_ = 0., local_damping_ = 0.;
    std::array<double, 3>                     timings_before_{}; ///< of the zones replaced by growth
    bool                                      stop_on_damage_now_ = true; ///< the watch as armed now
    /** Growth: per bond event in the overlap (the zone's damage_events()),
     *  1 if the region grew over it at the end of its step (the bond is
     *  DEM-only from then on: the far field carried its share for that one
     *  step only), 0 if not (the watch's concern). */
    std::vector<std::uint8_t>                 absorbed_;
    /** The watch of a growing region (the zone's own stop is off): mark the
     *  zone's new overlap events absorbed or not, stop on one that is not. */
    void
    watch_growing_region();

    DEM::BondedAssembly<dim> &               dem_;
    HybridParameters                          prm_;
    DemRegion                                 region_;   ///< as built (automatic: with its map)
    AutomaticRegion                           automatic_;
    std::size_t                               n_kept_ = 0; ///< particles after the cut
    double                                    overlap_cells_across_ = 0.;
    std::string                               resolution_warning_;
    ElasticConstants                          measured_;
    double                                    E_ = 0., nu_ = 0.;
    std::string                               warning_;
    std::size_t                               n_all_ = 0;
    std::size_t                               n_calibration_ = 0; ///< particles of the calibration specimen
    std::unique_ptr<FEM::ElasticSolid<dim>>   fe_;
    std::unique_ptr<BridgingZone<dim>>        zone_;
    std::unique_ptr<DEM::PvdCollection>       pvd_;
    unsigned int                              n_frames_ = 0;
    double                                    initial_energy_ = 0., initial_wall_work_ = 0.;
    double                                    setup_seconds_ = 0.;
    double                                    mean_diameter_ = 0.; ///< of the whole disk, m
    /** The cut particles as the far field was built on them, for checkpoints:
     *  per particle position, unweighted mass and inertia. */
    std::vector<double>                       reference_;
  };

  /** Keep the particles with keep[i] != 0 and the bonds between them (indices remapped). */
  template <int dim>
  void
  keep_particles(DEM::BondedAssembly<dim> &assembly, const std::vector<std::uint8_t> &keep);
} // namespace Coupling
