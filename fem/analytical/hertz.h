/**
 * @file hertz.h
 * Hertz line contact of the disk on a platen: contact half-width, peak
 * pressure and the equivalent Hondros half-angle (Hertz 1882; Johnson 1985,
 * Contact Mechanics; formulas as in PHYSICS.md §5.9).
 */
#pragma once

#include <fem/analytical/plane_model.h>

namespace FEM::Analytical
{
  /**
   * Compliance of one body in a Hertz line contact, k = (1 - nu^2)/E in plane
   * strain; k = 1/E for a thin disk in plane stress (an approximation,
   * PHYSICS.md §5.9).
   * @param[in] youngs_modulus E, Pa, > 0
   * @param[in] poisson_ratio nu, -, in (-1, 0.5)
   * @param[in] model plane strain (platens, thick disks) or plane stress (thin disk)
   * @return k, 1/Pa
   */
  double
  line_contact_compliance(const double     youngs_modulus,
                          const double     poisson_ratio,
                          const PlaneModel model);

  /** Result of hertz_line_contact(). */
  struct HertzLineContact
  {
    double half_width;    ///< b, m
    double peak_pressure; ///< p0 = 2q/(pi b), Pa (the pressure is p0 sqrt(1 - s^2/b^2))
    double half_angle;    ///< alpha = arcsin(b/R), rad
  };

  /**
   * Hertz contact of a cylinder of radius R on a flat (PHYSICS.md §5.9):
   * b = sqrt(4 q R (k1 + k2) / pi), p0 = 2q/(pi b), alpha = arcsin(b/R).
   *
   * For a concave jaw of radius R_j > R (ISRM), pass the relative radius
   * R R_j/(R_j - R) as @p radius; the half-angle then refers to that radius too.
   *
   * @param[in] load_per_thickness q = P/t, N/m, > 0
   * @param[in] radius R (relative radius of curvature), m, > 0
   * @param[in] compliance_sum k1 + k2 of disk and platen
   *            (line_contact_compliance()), 1/Pa, > 0
   * @return half-width b (m), peak pressure p0 (Pa), half-angle alpha (rad)
   * @throws dealii::ExceptionBase if an input is out of range or b > R.
   */
  HertzLineContact
  hertz_line_contact(const double load_per_thickness,
                     const double radius,
                     const double compliance_sum);
} // namespace FEM::Analytical
