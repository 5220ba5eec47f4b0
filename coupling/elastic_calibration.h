/**
 * @file elastic_calibration.h
 * The elastic constants of a bonded packing, measured by small homogeneous
 * strain tests on the packing itself: what an FE region standing in for the
 * same material (the far field of a hybrid disk, an elastic verification)
 * must use, so that the interface neither reflects waves nor distorts stresses
 * (DESIGN.md §4).
 *
 * Method (kinematic boundary conditions, Hill–Mandel): a copy of the specimen
 * is displaced by the affine field u = ε (X − X_c); the particles farther than
 * R_free from the centroid X_c are held there (a boundary layer of prescribed
 * particles), the interior relaxes with local damping to equilibrium, and the
 * average stress (PHYSICS.md §4.1) is measured in a circle (sphere) of radius
 * R_meas < R_free. Each strain component is applied with +ε and −ε and the
 * stiffness column is (σ(+ε) − σ(−ε)) / 2ε, which cancels the residual stress
 * of the packing and the first-order effect of contacts that are just closed.
 *
 * Isotropic fit: with C11 the mean of the normal stiffnesses and C12 the mean
 * of the off-diagonal ones,
 *   2D (plane stress, the idealisation of a disk of thickness t):
 *       ν = C12 / C11,  E = C11 (1 − ν²);
 *   3D: ν = C12 / (C11 + C12),  E = C11 (1 + ν)(1 − 2ν) / (1 − ν).
 * The measured shear stiffness is compared with the isotropic value
 * (C11 − C12)/2 and the normal stiffnesses with each other: both deviations
 * are reported, since a packing is only statistically isotropic.
 */
#pragma once

#include <dem/assembly.h>

#include <array>
#include <cstdint>
#include <string>

namespace Coupling
{
  struct ElasticCalibrationParameters
  {
    /** Amplitude ε of each imposed strain component, in (0, 1e-3]: small enough
     *  that no bond softens (σ ~ E ε far below the bond strength), large
     *  against the contact overlaps of the packing (δ/d ~ 1e-6 at the genesis
     *  stress), so that contacts that are touching open under +ε and press
     *  under −ε alike and the secant (σ(+ε) − σ(−ε))/2ε does not depend on ε:
     *  a bonded packing with contacts is stiffer in compression than in
     *  tension (see ElasticConstants::tension_compression_ratio). */
    double strain = 1e-4;
    /** Thickness of the prescribed boundary layer, mean particle diameters, >= 1. */
    double boundary_layer = 2.;
    /** R_meas / R_free, in (0, 1): the measurement circle stays clear of the layer. */
    double measurement_fraction = 0.6;
    /** Relaxation ends when the measured stress changes by less than this
     *  fraction of the largest stiffness times ε over 200 steps, in (0, 0.1]. */
    double tolerance = 1e-4;
    /** Hard limit on the relaxation steps of one strain case. */
    std::uint64_t max_steps = 200000;
    /** PFC local damping of the relaxations, in [0, 1): the calibration is
     *  quasi-static whatever damping the specimen's own run uses (a dynamic
     *  run with little damping would not settle). */
    double local_damping = 0.7;

    /** @throws dealii::ExceptionBase naming the entry, the value and the range. */
    void
    validate() const;
  };

  /** Elastic constants of a bonded packing (Pa, tension positive). */
  struct ElasticConstants
  {
    double youngs_modulus = 0.; ///< E, Pa (2D: plane stress)
    double poisson_ratio  = 0.; ///< ν (2D: plane stress)
    /** Measured stiffness matrix in Voigt order (2D: xx, yy, xy; 3D: xx, yy, zz,
     *  yz, xz, xy; shear columns per engineering strain γ), Pa. */
    std::array<std::array<double, 6>, 6> stiffness{};
    double c11 = 0., c12 = 0.; ///< isotropic fit, Pa
    double shear_modulus = 0.; ///< mean measured shear stiffness, Pa
    /** max |C_ii − C11| / C11 over the normal directions. */
    double normal_anisotropy = 0.;
    /** |G − (C11 − C12)/2| / ((C11 − C12)/2). */
    double shear_mismatch = 0.;
    /** Bimodularity: C11 in tension over C11 in compression, (σ(+ε) − σ(0)) /
     *  (σ(0) − σ(−ε)) of the xx case (one more relaxation at zero strain).
     *  1 for bonds alone; below 1 when touching contacts stiffen compression.
     *  A linear far field uses the mean (the secant above). */
    double tension_compression_ratio = 1.;
    double measurement_radius = 0.; ///< R_meas, m
    std::size_t   n_free = 0, n_prescribed = 0;
    std::uint64_t steps  = 0; ///< relaxation steps, all cases
    /** One line for reports: E, ν and the isotropy measures. */
    std::string
    summary() const;
  };

  /**
   * Measure the elastic constants of @p specimen (copied; the original is not
   * changed). Walls are removed in the copy; bonds and contacts are used as
   * they are. The specimen's smallest half-extent must leave a free region of
   * at least 3 mean particle diameters inside the boundary layer.
   * @throws dealii::ExceptionBase if the specimen is too small, a bond
   *         softens or breaks during the test, or a relaxation does not converge.
   */
  template <int dim>
  ElasticConstants
  measure_elastic_constants(const DEM::BondedAssembly<dim> &specimen,
                            const ElasticCalibrationParameters &parameters = {});

  /**
   * Compare user-given far-field constants with measured ones: an empty string
   * if E and ν each agree within the relative @p tolerance, otherwise a warning
   * naming both pairs of values.
   */
  std::string
  compare_elastic_constants(const double youngs_modulus, const double poisson_ratio,
                            const ElasticConstants &measured, const double tolerance = 0.05);
} // namespace Coupling
