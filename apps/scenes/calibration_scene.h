/**
 * @file calibration_scene.h
 * The calibration tests of a bonded-particle material (PHYSICS.md §6):
 *
 * - uniaxial compression: a rectangular (2D), prismatic or cylindrical (3D)
 *   specimen between two rigid platens moving toward each other along the
 *   specimen axis; gives the stress–strain record, the UCS (peak axial
 *   stress), Young's modulus (tangent over 10–50 % of the peak and secant at
 *   50 %) and Poisson's ratio from the lateral strain of the middle third;
 * - direct tension: the particles within Specimen/Grip thickness of both ends
 *   are grips (particles.fixed, prescribed velocity) pulled apart; gives the
 *   UTS and E.
 *
 * Strains: "platen" (or grip) strain = change of the platen (grip) distance
 * over the initial gauge length; "internal" strains = least-squares slopes of
 * the particle displacements against the initial positions in the middle
 * third of the specimen (the axial slope over the middle third, the lateral
 * slopes across it).  The internal stress is DEM::BondedAssembly::average_stress()
 * in a circle (sphere) at the centre, diameter 0.8 Width.  Signs in the output:
 * axial stress and strain are positive in the loading sense (compression for
 * UCS, tension for UTS).
 */
#pragma once

#include <apps/scenes/brazilian_scene.h>
#include <apps/scenes/packing_scene.h>

#include <functional>
#include <string>
#include <vector>

namespace dealii
{
  class ParameterHandler;
}

namespace Scenes
{
  struct CalibrationParameters
  {
    enum class Test
    {
      uniaxial_compression,
      direct_tension
    };
    Test test = Test::uniaxial_compression;
    /** Shared subsections: Disk/Thickness (2D), Packing, Material, DEM,
     *  Platens (Speed, Ramp time, Friction coefficient), Loading (Stop load
     *  fraction, Maximum platen strain (of the height), Maximum steps), Output. */
    BrazilianParameters shared;
    SpecimenParameters  specimen;

    /** Parse the entries of the scene named by @p scene ("uniaxial compression"
     *  or "direct tension"); relations are checked here. */
    void
    parse(dealii::ParameterHandler &prm, const std::string &scene);
  };

  struct CalibrationResult
  {
    std::size_t   n_particles = 0, n_bonds = 0, n_grip_particles = 0;
    DEM::PackingReport packing;
    double        time_step = 0.;
    std::uint64_t steps     = 0;
    double        wall_time = 0., genesis_wall_time = 0.;
    double        width = 0., height = 0., area = 0., gauge_length = 0.; ///< measured from the particles, m, m^2
    double        peak_stress = 0.;           ///< UCS or UTS, Pa
    double        peak_load = 0.;             ///< N
    double        strain_at_peak = 0.;        ///< platen (grip) strain
    double        youngs_modulus_tangent = 0.; ///< least squares over 10-50 % of the peak (platen strain), Pa
    double        youngs_modulus_secant  = 0.; ///< at 50 % of the peak (platen strain), Pa
    double        youngs_modulus_internal = 0.; ///< internal stress / internal axial strain over 10-50 %, Pa
    double        poisson_ratio = 0.;         ///< -d(lateral)/d(axial) internal strains over 10-50 %
    /** Direct tension: Voigt (affine-strain) estimate of the stress at which the
     *  first bond reaches sigma_bar_c, sum over bonds of sigma_c A L n_axis^4 / V, Pa. */
    double        affine_tensile_estimate = 0.;
    std::size_t   broken_at_peak = 0, broken_at_end = 0;
    bool          failed = false;
    double        energy_balance_error = 0.;
  };

  /** Uniaxial compression or direct tension of a bonded specimen. */
  template <int dim>
  class CalibrationScene
  {
  public:
    explicit CalibrationScene(const CalibrationParameters &parameters);
    /** Build the specimen, load it to failure and write the output directory
     *  (statistics.csv, results.h5, events.csv, summary.json, vtu/).  A
     *  checkpoint (checkpoint_file()) is written every Output/Checkpoint
     *  interval steps, when interrupted and at Loading/Maximum steps.
     *  @param[in] resume_from a checkpoint of this scene: continue from it
     *             (the specimen is not built again); empty: start afresh */
    CalibrationResult
    run(const std::string &resume_from = std::string());
    /** A check called every step; when it returns true the run stops with RunInterrupted. */
    void
    set_interrupt_check(std::function<bool()> check)
    {
      interrupted_ = std::move(check);
    }

  private:
    /** The time loop's state (calibration_scene.cc): specimen geometry, gauge, grips, the
     *  loop's numbers (checkpointed by name) and the outputs. */
    struct Loop;
    // the steps of run(), in order
    void
    set_up(Loop &loop);
    void
    restore(Loop &loop, const std::string &file);
    void
    open_outputs(Loop &loop);
    void
    advance(Loop &loop);
    void
    record(Loop &loop);
    bool
    check_stop(Loop &loop);
    /** The last row and frame, the strength and the elastic constants over 10-50 % of the peak. */
    void
    finish(Loop &loop);
    /** statistics.csv, results.h5, then summary.json. */
    void
    write_results(const Loop &loop) const;

    void
    add_record(Loop &loop);
    void
    write_frame(Loop &loop);
    void
    write_checkpoint(Loop &loop);
    void
    write_event(Loop &loop, const DEM::BondEvent<dim> &event, double strain, double stress);

    CalibrationParameters    prm_;
    std::function<bool()>    interrupted_;
    DEM::BondedAssembly<dim> assembly_;
  };

  /**
   * Least-squares slope of y against x (0 for fewer than two distinct x).
   */
  double
  least_squares_slope(const std::vector<double> &x, const std::vector<double> &y);
} // namespace Scenes
