/**
 * @file automatic_region.h
 * DEM region/Shape = automatic: the DEM region of a hybrid Brazilian disk
 * chosen from the elastic stresses of the specimen, not guessed (issue 14).
 *
 * 1. Trial peak load P_t: the load at which the centre of the elastic disk
 *    reaches the packing's tensile strength T0 (Hondros centre stress,
 *    PHYSICS.md §5.3), with the contact half-width b of the platens from the
 *    Hertz line contact at that load (§5.9; flat platens, or a concave jaw by
 *    its relative radius), at least half a mean particle diameter (the DEM
 *    contact is at least one particle wide).  P_t and b are found together by
 *    a fixed-point iteration.
 * 2. The stress field: Hondros' series for the disk under two arcs of
 *    half-angle alpha = arcsin(b/R) carrying P_t.  For every specimen Carneiro
 *    builds (a disk, or a cylinder under line loads, whose cross-sections are
 *    all the same) this is the elastic solution an FE solve of the whole
 *    specimen would approximate (in the plane the stress does not depend on
 *    E, nu, plane stress or plane strain, §5.4), without its discretisation
 *    error near the arcs and at no cost.
 * 3. The criterion: Mohr–Coulomb with a tension cut-off in the in-plane
 *    principal stresses s1 >= s2 (tension +), f = max(s1/T0, s1/T0 − s2/C0),
 *    C0 = m T0 (§5.6); the DEM region holds every point with f >= threshold,
 *    plus discs of radius 2b + (crushed zone) d̄ around the platen contacts
 *    (the crushed zones: particles touching a platen are never weighted), grown
 *    by a margin; the overlap is added outside it.
 *
 * The region is a RegionMap (a node set on a grid of spacing h with its
 * distance field), so DemRegion::alpha() costs the same as for the band.
 */
#pragma once

#include <coupling/region_map.h>

#include <deal.II/base/symmetric_tensor.h>

#include <memory>
#include <string>

namespace Coupling
{
  /** Entries of DEM region for Shape = automatic. */
  struct AutomaticRegionParameters
  {
    /** The region holds the points whose criterion index f reaches this
     *  fraction of its limit at the trial load, in (0, 10]. */
    double threshold = 0.5;
    /** m = C0/T0 of the Mohr–Coulomb part, in [1, 1e6] (8: Griffith's UCS/UTS,
     *  PHYSICS.md §5.6; use the packing's measured UCS/UTS when known). */
    double strength_ratio = 8.;
    /** T0, Pa; 0: estimated from the packing, T0 = sigma_bar_c E / E_bar_c
     *  (the macroscopic uniaxial stress at which an affine strain brings a
     *  bond along the load to its tensile strength: the first-onset stress). */
    double tensile_strength = 0.;
    /** Growth of the criterion's region, mean particle diameters, >= 0 (a bond
     *  is about one diameter long; 2: the damage-extent measure of BENCHMARKS.md). */
    double margin = 2.;
    /** Radius of the crushed zones around the platen contacts beyond 2b, mean
     *  particle diameters, in [1, 50]. 6: the damage along the rim under flat
     *  platens of the 100 d̄ disks (3 packings, BENCHMARKS.md "Automatic DEM
     *  region") reaches 7.3 d̄ from the contact before the peak and 9.6 d̄
     *  until the load has fallen to 0.8 P_f, beyond the Hondros stresses of an
     *  arc of half-width b; 2b + 6 d̄ plus the margin holds it. */
    double crushed_zone = 6.;
    /** Node spacing of the region map, mean particle diameters, in [0.01, 1]. */
    double grid_spacing = 1. / 3.;
    /** Contact half-angle alpha, rad; 0: from the Hertz estimate (tests set it). */
    double contact_half_angle = 0.;

    /** @throws dealii::ExceptionBase naming the entry ("DEM region/..."),
     *  its value and the range. */
    void
    validate() const;
  };

  /** What loads the disk, for the Hertz contact width. */
  struct PlatenLoading
  {
    /** Jaw face radius / disk radius (> 1); 0: flat platens. */
    double jaw_radius_ratio = 0.;
    /** Compliance k = (1 − nu^2)/E of the platen, 1/Pa; 0: rigid. */
    double compliance = 0.;
  };

  /** The automatic region and what it was made of. */
  struct AutomaticRegion
  {
    std::shared_ptr<const RegionMap> map;
    double tensile_strength   = 0.; ///< T0 used, Pa
    bool   strength_estimated = false; ///< T0 = sigma_bar_c E / E_bar_c
    double trial_load         = 0.; ///< P_t, N
    double contact_half_width = 0.; ///< b, m
    double half_angle         = 0.; ///< alpha, rad
    double crushed_zone_radius = 0.; ///< radius of the discs at the contacts, m
    double area_fraction      = 0.; ///< of the disk: the DEM-only region
    double area_fraction_with_overlap = 0.; ///< of the disk: region and overlap (particles)
    /** One line for the log. */
    std::string
    summary() const;
  };

  /** The criterion index f = max(s1/T0, s1/T0 − s2/C0) of a plane stress
   *  (tension +; s1 >= s2 its principal values). */
  double
  criterion_index(const dealii::SymmetricTensor<2, 2> &stress, const double tensile_strength,
                  const double compressive_strength);

  /**
   * Build the automatic region of a disk (2D) or cylinder (3D: the same in
   * every cross-section).
   * @param radius R of the disk, m; @param thickness t, m
   * @param mean_particle_diameter d̄, m
   * @param youngs_modulus, poisson_ratio of the packing (measured)
   * @param plane_stress 2D disks (the disk's compliance 1/E), else plane
   *        strain (1 − nu^2)/E
   * @param bond_tensile_strength sigma_bar_c, @param bond_modulus E_bar_c, Pa
   *        (for the estimate of T0)
   * @param overlap_width W, m (for the reported fraction with the overlap)
   * @throws dealii::ExceptionBase for entries out of range, or when the
   *         region with its overlap would cover the whole disk.
   */
  AutomaticRegion
  make_automatic_region(const AutomaticRegionParameters &parameters, const PlatenLoading &loading,
                        const double radius, const double thickness, const double mean_particle_diameter,
                        const double youngs_modulus, const double poisson_ratio, const bool plane_stress,
                        const double bond_tensile_strength, const double bond_modulus, const double overlap_width);
} // namespace Coupling
