/**
 * @file dem_region.h
 * Where a hybrid scene keeps particles: the DEM-only region R (bridging
 * weight alpha = 1), the overlap of width W around it (alpha ramps to 0) and
 * the FE-only rest (DESIGN.md §4, §6).  Geometry in the disk's plane (x, y),
 * centre at the origin, loaded diameter along y; in 3D the same in every
 * cross-section z = const.
 *
 * 3D (a cylinder of axis z between platens moving along y): the region is the
 * extrusion of the 2D one through the whole thickness, i.e. the band is the
 * slab |x| <= w/2 and the crushed zones are cylinders of radius r (axis z)
 * around the platen contact lines (0, +-D/2, z), not spheres: a flat platen
 * touches the cylinder along a generator, and the crushing and the splitting
 * crack run through the thickness, so no cross-section differs from another.
 * distance(), alpha(), has_particles() and advice() therefore use (x, y) only.
 */
#pragma once

#include <coupling/region_map.h>

#include <deal.II/base/point.h>

#include <memory>
#include <string>

namespace Coupling
{
  struct DemRegion
  {
    enum class Shape
    {
      whole_disk, ///< particles everywhere, no far field
      band,       ///< |x| <= w/2, joined to disks of radius r around the platen
                  ///< contacts (0, +-D/2)
      disk,       ///< |(x, y)| <= r
      automatic   ///< wherever a stress criterion fires (coupling/automatic_region.h):
                  ///< the node set of @p map
    };
    enum class Ramp
    {
      linear, ///< alpha = s
      cubic   ///< alpha = 3 s^2 - 2 s^3 (zero slope at both edges)
    };
    Shape  shape         = Shape::band;
    Ramp   ramp          = Ramp::cubic;
    double disk_diameter = 0.05;  ///< D, m
    double band_width    = 0.01;  ///< w, m (band)
    double zone_radius   = 0.005; ///< r: crushed zones (band) or the DEM disk (disk), m
    double overlap_width = 0.004; ///< W, m
    /** Shape automatic: the region, built by make_automatic_region() once the
     *  packing's constants are known (shared by the copies of the region). */
    std::shared_ptr<const RegionMap> map;
    /** Smallest overlap width in mean particle diameters accepted by check(). */
    static constexpr double minimum_overlap_diameters = 3.;

    /** Distance (m) from @p x to the DEM-only region R (0 inside). */
    template <int dim>
    double
    distance(const dealii::Point<dim> &x) const;

    /** The bridging weight: 1 in R, ramp(1 - distance/W) in the overlap, 0
     * beyond. */
    template <int dim>
    double
    alpha(const dealii::Point<dim> &x) const;

    /** True where particles are kept: alpha(x) > 0. */
    template <int dim>
    bool
    has_particles(const dealii::Point<dim> &x) const
    {
      return alpha(x) > 0.;
    }

    /**
     * Check the entries against the packing: positive sizes, the overlap at
     * least minimum_overlap_diameters mean particle diameters wide, the
     * region inside the disk.
     * @throws dealii::ExceptionBase naming the entry ("DEM region/..."), its
     *         value, the limit and the fix.
     */
    void
    check(const double mean_particle_diameter) const;

    /** What the region must become to contain damage at @p x (for the
     *  bridging zone's damage message). */
    template <int dim>
    std::string
    advice(const dealii::Point<dim> &x) const;
  };
  /**
   * The far field must carry the packing's own elastic constants (DESIGN.md
   * §4). Compare user-given E (Pa) and nu with the ones measured on the
   * packing (e.g. by coupling/elastic_calibration): a warning text naming
   * both when either differs by more than @p tolerance (relative; nu by
   * |nu_given - nu_measured| / max(|nu_measured|, 0.05)), empty otherwise.
   */
  std::string
  far_field_constants_warning(const double youngs_modulus_given, const double poisson_ratio_given,
                              const double youngs_modulus_measured, const double poisson_ratio_measured,
                              const double tolerance = 0.05);
} // namespace Coupling
