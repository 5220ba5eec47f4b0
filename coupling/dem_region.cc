#include <coupling/dem_region.h>

#include <deal.II/base/exceptions.h>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace Coupling
{
  namespace
  {
    /** A length in m for a message. */
    std::string
    metres(const double x)
    {
      std::ostringstream s;
      s << x;
      return s.str();
    }
  } // namespace

  template <int dim>
  double
  DemRegion::distance(const dealii::Point<dim> &p) const
  {
    const double x = p[0], y = p[1];
    switch (shape)
      {
      case Shape::whole_disk:
        return 0.;
      case Shape::disk:
        return std::max(std::hypot(x, y) - zone_radius, 0.);
      case Shape::automatic:
        AssertThrow(map, dealii::ExcMessage("DemRegion: Shape = automatic before its region map was built "
                                            "(make_automatic_region())."));
        return map->distance(x, y);
      case Shape::band:
        {
          const double R      = 0.5 * disk_diameter;
          const double d_band = std::max(std::abs(x) - 0.5 * band_width, 0.);
          const double d_top  = std::max(std::hypot(x, y - R) - zone_radius, 0.);
          const double d_bot  = std::max(std::hypot(x, y + R) - zone_radius, 0.);
          return std::min({d_band, d_top, d_bot});
        }
      }
    return 0.;
  }

  template <int dim>
  double
  DemRegion::alpha(const dealii::Point<dim> &x) const
  {
    if (shape == Shape::whole_disk)
      return 1.;
    const double d = distance(x);
    if (d >= overlap_width)
      return 0.;
    const double s = 1. - d / overlap_width;
    return ramp == Ramp::linear ? s : s * s * (3. - 2. * s);
  }

  void
  DemRegion::check(const double mean_particle_diameter) const
  {
    AssertThrow(disk_diameter > 0.,
                dealii::ExcMessage("Disk diameter = " + metres(disk_diameter) + " m: must be > 0."));
    if (shape == Shape::whole_disk)
      return;
    const double minimum = minimum_overlap_diameters * mean_particle_diameter;
    AssertThrow(overlap_width >= minimum,
                dealii::ExcMessage("DEM region/Overlap width = " + metres(overlap_width) + " m is less than " +
                                   metres(minimum_overlap_diameters) + " mean particle diameters (" + metres(minimum) +
                                   " m); widen the overlap or refine the packing."));
    AssertThrow(zone_radius > 0. || shape == Shape::automatic,
                dealii::ExcMessage("DEM region/Zone radius = " + metres(zone_radius) + " m: must be > 0."));
    if (shape == Shape::automatic)
      return; // its size is checked when it is built (make_automatic_region())
    if (shape == Shape::band)
      {
        AssertThrow(band_width > 0. && band_width + 2. * overlap_width < disk_diameter,
                    dealii::ExcMessage("DEM region/Band width = " + metres(band_width) +
                                       " m: must be > 0 and leave room for the overlaps (Band width + 2 x "
                                       "Overlap width = " + metres(band_width + 2. * overlap_width) +
                                       " m must be < D = " + metres(disk_diameter) +
                                       " m); otherwise use the whole disk."));
        // the points (+-R, 0) are the farthest from both platen contacts (0, +-R)
        AssertThrow(zone_radius + overlap_width < std::sqrt(2.) * 0.5 * disk_diameter,
                    dealii::ExcMessage("DEM region/Zone radius = " + metres(zone_radius) +
                                       " m: the zones around the platen contacts and their overlap (Overlap width = " +
                                       metres(overlap_width) + " m) cover the whole disk (radius " +
                                       metres(0.5 * disk_diameter) + " m), leaving no far field; make Zone radius + "
                                       "Overlap width less than sqrt(2) R = " +
                                       metres(std::sqrt(2.) * 0.5 * disk_diameter) + " m, or use the whole disk."));
      }
    else
      {
        AssertThrow(zone_radius + overlap_width < 0.5 * disk_diameter,
                    dealii::ExcMessage("DEM region/Zone radius = " + metres(zone_radius) +
                                       " m: the DEM disk and its overlap must fit inside "
                                       "the disk (radius " +
                                       metres(0.5 * disk_diameter) + " m); otherwise use the whole disk."));
      }
  }

  template <int dim>
  std::string
  DemRegion::advice(const dealii::Point<dim> &p) const
  {
    // the region must contain the damaged point with a full overlap beyond it
    const double       margin = overlap_width;
    std::ostringstream s;
    s.precision(4);
    if (shape == Shape::band)
      {
        const double R     = 0.5 * disk_diameter;
        const double d_top = std::hypot(p[0], p[1] - R), d_bot = std::hypot(p[0], p[1] + R);
        const double w_need = 2. * (std::abs(p[0]) + margin);
        const double r_need = std::min(d_top, d_bot) + margin;
        s << "Widen 'DEM region/Band width' to at least " << w_need << " m (now " << band_width
          << " m) or, near a platen, 'DEM region/Zone radius' to at least " << r_need << " m (now " << zone_radius
          << " m).";
      }
    else if (shape == Shape::automatic)
      s << "The automatic DEM region does not reach (" << p[0] << ", " << p[1]
        << ") m: set 'DEM region/Growth = true' (the region then grows ahead of the damage; if it is on "
           "already, raise 'DEM region/Growth trigger distance'), or lower 'DEM region/Threshold', raise "
           "'DEM region/Strength ratio' toward the packing's UCS/UTS or 'DEM region/Margin'.";
    else if (shape == Shape::disk)
      s << "Enlarge 'DEM region/Zone radius' to at least " << std::hypot(p[0], p[1]) + margin << " m (now "
        << zone_radius << " m).";
    else
      s << "The whole disk is DEM already.";
    return s.str();
  }

  std::string
  far_field_constants_warning(const double E_given, const double nu_given, const double E_measured,
                              const double nu_measured, const double tolerance)
  {
    const double dE  = std::abs(E_given - E_measured) / E_measured;
    const double dnu = std::abs(nu_given - nu_measured) / std::max(std::abs(nu_measured), 0.05);
    if (dE <= tolerance && dnu <= tolerance)
      return "";
    std::ostringstream s;
    s.precision(4);
    s << "Far field: the given E = " << E_given << " Pa and nu = " << nu_given
      << " differ from those measured on the packing (E = " << E_measured << " Pa, nu = " << nu_measured
      << ") by " << 100. * dE << " % and " << 100. * dnu << " % (more than " << 100. * tolerance
      << " %); the overlap will reflect waves and distort stresses. Use the measured values.";
    return s.str();
  }

  template double
  DemRegion::distance<2>(const dealii::Point<2> &) const;
  template double
  DemRegion::distance<3>(const dealii::Point<3> &) const;
  template double
  DemRegion::alpha<2>(const dealii::Point<2> &) const;
  template double
  DemRegion::alpha<3>(const dealii::Point<3> &) const;
  template std::string
  DemRegion::advice<2>(const dealii::Point<2> &) const;
  template std::string
  DemRegion::advice<3>(const dealii::Point<3> &) const;
} // namespace Coupling
