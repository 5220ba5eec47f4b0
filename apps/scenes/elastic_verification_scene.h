/**
 * @file elastic_verification_scene.h
 * The `elastic verification` scene: the Hondros (1959) arc pressure
 * (PHYSICS.md §5.1–5.5) — a uniform radial pressure p on the two arcs of
 * half-angle alpha around ±y — applied to a 2D disk modelled by
 *
 * - FE: FEM::ElasticSolid on FEM::make_disk (a quarter disk with symmetry
 *   planes; traction -p e_r on the top arc), one static solve; stresses are
 *   point values of the FE field;
 * - DEM: the bonded disk of the Packing subsection, the arc pressure applied
 *   as external forces on the outermost particles under the arcs (one
 *   particle per arc segment of about one mean diameter, force = p t times the
 *   segment's chord, radial), ramped up smoothly and held while local damping
 *   relaxes the disk to equilibrium; stresses are DEM average stresses in
 *   measurement circles (radius Elastic verification/DEM/Measurement radius)
 *   and are compared with the Hondros stress averaged over the same circle.
 *
 * Output: profiles.csv (sigma_xx, sigma_yy along the loaded and the
 * horizontal diameter with the Hondros values side by side) and summary.json
 * with the maximum error on each diameter, normalised by
 * sigma0 = 2P/(pi D t), P = 2 p alpha R t (Hondros' load), for rho <= 0.5 and
 * over the whole profile.
 *
 * - hybrid: a DEM core (DEM region/Shape = disk of radius Zone radius, plus
 *   its overlap) cut from the same bonded disk as the DEM model, inside an
 *   FE far field of the whole disk with the packing's measured constants
 *   (coupling/hybrid_setup.h) that carries the arc pressure as a traction on
 *   its rim arcs (ramped like the DEM model's forces), coupled by the
 *   bridging zone (Far field subsection) and relaxed to equilibrium by
 *   kinetic damping (all velocities set to zero whenever the total kinetic
 *   energy passes a peak; the free disk's rigid-body motion is removed at
 *   each check).  Local damping is not used: in the coupled step it acts on
 *   the unbalanced forces without the multipliers' share and left a
 *   kinetic-energy floor (~1e-4 of the stored energy, no equilibrium).  The
 *   elastic calibration of the far field relaxes the whole disk with the DEM
 *   subsection's local damping as usual.  Equilibrium: the largest kinetic
 *   energy between two checks (statistics.csv kinetic_J for this model)
 *   below the tolerance times the stored energy; the energy taken out by the
 *   relaxation is booked as dissipated_J.
 *   Profile points whose measurement circle lies inside the
 *   DEM-only core are DEM circle averages (as in the DEM model, same
 *   circles); points in the FE-only part (alpha = 0) are FE point stresses
 *   against Hondros at the point; points between (overlap) are left out.
 *   profiles.csv says which model measured each point (column "model").
 */
#pragma once

#include <apps/scenes/brazilian_scene.h>

#include <functional>
#include <string>
#include <vector>

namespace dealii
{
  class ParameterHandler;
}

namespace Scenes
{
  struct ElasticVerificationParameters
  {
    /** The disk model. */
    enum class Model
    {
      fe,
      dem,
      hybrid ///< DEM core in an FE far field (DEM region, Far field)
    };
    Model  model        = Model::fe;
    BrazilianParameters shared; ///< Disk, Packing, Material, DEM, DEM region, Far field, Output (Platens/Loading unused)
    double half_angle   = 0.1745329251994330; ///< alpha, rad
    double arc_pressure = 5e6;   ///< p, Pa
    unsigned int n_points = 11;  ///< profile points per half diameter
    double       max_rho  = 0.9; ///< last profile point (DEM: also limited by the measurement circle)

    // FE
    double       youngs_modulus = 30e9;
    double       poisson_ratio  = 0.25;
    bool         plane_stress   = true;
    unsigned int degree         = 2;
    unsigned int refinements    = 4;
    unsigned int elements_per_arc = 10;

    // DEM
    double        measurement_radius = 5.;    ///< in mean particle diameters
    double        ramp_time          = 2e-4;  ///< s
    double        equilibrium_tolerance = 1e-5; ///< kinetic / stored energy at equilibrium
    std::uint64_t max_steps          = 500000;

    static void
    declare(dealii::ParameterHandler &prm);
    void
    parse(dealii::ParameterHandler &prm);
    /** The checks that need the mean particle diameter @p d_mean (m): the loaded arc wider than a
     *  particle, the measurement circles inside the disk (and the hybrid core).  parse() runs them
     *  with the Packing entries' size; a packing read from a file runs them with its own. */
    void
    check_particle_size(double d_mean) const;
  };

  /** One point of a stress profile. */
  struct ProfilePoint
  {
    bool   loaded_diameter; ///< true: x = 0, y = rho R; false: x = rho R, y = 0
    double rho;
    double sigma_xx, sigma_yy;                 ///< measured, Pa
    double hondros_xx, hondros_yy;             ///< Hondros at the point, Pa
    double hondros_avg_xx, hondros_avg_yy;     ///< Hondros averaged over the measurement circle (FE: = point), Pa
    /** DEM: half the difference between the circles at +rho and -rho (the
     *  measured value is their mean), a direct estimate of the measurement
     *  noise (Hondros is symmetric); FE: 0. */
    double noise_xx = 0., noise_yy = 0.;
    /** True: a DEM measurement circle; false: an FE point value (FE model, hybrid far field). */
    bool dem = false;
  };

  struct ElasticVerificationResult
  {
    std::vector<ProfilePoint> profile;
    double sigma0 = 0.;
    /** max over the points with rho <= 0.5 of max(|d sigma_xx|, |d sigma_yy|)/sigma0, against the reference
     *  (FE: the point value; DEM: the circle average). */
    double max_error_loaded = 0., max_error_horizontal = 0.;
    double max_error_loaded_all = 0., max_error_horizontal_all = 0.; ///< the same over the whole profile
    /** max over rho <= 0.5 of max(noise_xx, noise_yy)/sigma0 on each diameter. */
    double noise_loaded = 0., noise_horizontal = 0.;
    std::size_t n_particles = 0, n_bonds = 0, n_fe_dofs = 0, n_loaded_particles = 0;
    std::size_t broken_bonds = 0;
    std::uint64_t steps = 0;
    double time_step = 0., wall_time = 0., energy_balance_error = 0.;
    double kinetic_over_stored = 0.; ///< DEM: at the end (equilibrium check)
    bool   equilibrium = true;
    double applied_resultant = 0.;   ///< DEM: sum of the vertical arc forces on the top arc, N
    double measurement_radius = 0.;  ///< m (FE: 0)
    /** DEM and hybrid: the overlaps of a packing read from a file (unchecked for a generated one) */
    DEM::ImportedOverlapStatistics imported;

    // hybrid
    std::size_t n_particles_whole_disk = 0; ///< before the cut (DEM: = n_particles)
    std::size_t n_overlap_particles    = 0;
    double far_field_youngs_modulus = 0., far_field_poisson_ratio = 0.; ///< used, Pa and -
    double measured_youngs_modulus = 0., measured_poisson_ratio = 0.;   ///< on the whole packing
    std::string far_field_warning; ///< given constants far from the measured ones (else empty)
  };

  /** Hondros arc pressure on an FE, DEM or hybrid disk (2D: Hondros is a plane solution). */
  class ElasticVerification
  {
  public:
    explicit ElasticVerification(const ElasticVerificationParameters &parameters);
    /** Solve (FE) or relax (DEM), write profiles.csv, statistics (DEM) and summary.json. */
    ElasticVerificationResult
    run();
    /** A check polled every step of the DEM and hybrid relaxations; when it
     *  returns true the run stops with RunInterrupted (no checkpoint: the
     *  relaxation is short, run it again). */
    void
    set_interrupt_check(std::function<bool()> check)
    {
      interrupted_ = std::move(check);
    }

  private:
    ElasticVerificationResult
    run_fe();
    ElasticVerificationResult
    run_dem();
    ElasticVerificationResult
    run_hybrid();

    ElasticVerificationParameters prm_;
    std::function<bool()>         interrupted_;
  };
} // namespace Scenes
