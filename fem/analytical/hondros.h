/**
 * @file hondros.h
 * Elastic stresses and diametral deformations of a disk compressed by uniform
 * radial pressure on two opposite arcs: the Brazilian test solution of
 * Hondros (1959), with the point-load limit (Hertz 1883; Frocht). Formulas as
 * re-derived in PHYSICS.md §5.1–5.4 and §5.7.
 *
 * Frame used throughout: origin at the disk centre, y along the load axis, x
 * transverse; polar angle theta measured from the +y (load) axis towards +x;
 * rho = r/R. Stresses are tension positive, in Pa.
 */
#pragma once

#include <deal.II/base/point.h>
#include <deal.II/base/symmetric_tensor.h>

#include <fem/analytical/plane_model.h>

namespace FEM::Analytical
{
  /** Stress components at a point of one of the two diameters, Pa, tension positive. */
  struct DiameterStress
  {
    double transverse; ///< sigma_xx, perpendicular to the load axis ("sigma_bb"), Pa
    double axial;      ///< sigma_yy, parallel to the load axis ("sigma_aa"), Pa
  };

  /** Polar stress components, theta from the load axis (+y) towards +x, Pa. */
  struct PolarStress
  {
    double rr;      ///< sigma_rr, Pa
    double theta;   ///< sigma_theta_theta, Pa
    double r_theta; ///< sigma_r_theta, Pa
  };

  /**
   * Hondros (1959) solution for a disk of radius R and thickness t loaded by a
   * uniform radial pressure p on the two arcs |theta| <= alpha and
   * |theta - pi| <= alpha (PHYSICS.md §5.1).
   *
   * Hondros' load is P = 2 p alpha R t (arc length times pressure times
   * thickness); the exact resultant of the radial pressure is 2 p R t sin(alpha),
   * see resultant(). The reference stress is sigma0 = 2P/(pi D t) = 2 alpha p / pi.
   *
   * The stress field at an arbitrary point is the Fourier series of §5.2; on the
   * two diameters closed forms (§5.3) are provided, which also hold on the rim.
   * Diametral deformations (§5.7) integrate Hooke's-law strains of the closed
   * forms along the diameters.
   *
   * Create objects with from_arc_pressure() or from_load().
   */
  class Hondros
  {
  public:
    /** Default tolerance of the series: bound on the truncation error of each
     *  polar component, relative to the arc pressure p. */
    static constexpr double default_tolerance = 1e-12;
    /** Default cap on the number of series terms (enough for rho <~ 0.9998 at the
     *  default tolerance). */
    static constexpr unsigned int default_max_terms = 100000;

    /**
     * Disk loaded by a given arc pressure.
     * @param[in] radius R, m, > 0
     * @param[in] thickness t, m, > 0
     * @param[in] half_angle contact half-angle alpha, rad, in (0, pi/2)
     * @param[in] arc_pressure p, Pa, > 0 (compressive)
     * @throws dealii::ExceptionBase naming the quantity out of range.
     */
    static Hondros
    from_arc_pressure(const double radius,
                      const double thickness,
                      const double half_angle,
                      const double arc_pressure);

    /**
     * Disk loaded by a given Hondros load P = 2 p alpha R t, i.e.
     * p = P/(2 alpha R t).
     * @param[in] radius R, m, > 0
     * @param[in] thickness t, m, > 0
     * @param[in] half_angle contact half-angle alpha, rad, in (0, pi/2)
     * @param[in] load Hondros load P, N, > 0 (compressive)
     * @throws dealii::ExceptionBase naming the quantity out of range.
     */
    static Hondros
    from_load(const double radius,
              const double thickness,
              const double half_angle,
              const double load);

    double
    radius() const
    {
      return R;
    } ///< R, m
    double
    diameter() const
    {
      return 2. * R;
    } ///< D, m
    double
    thickness() const
    {
      return t;
    } ///< t, m
    double
    half_angle() const
    {
      return alpha;
    } ///< alpha, rad
    double
    arc_pressure() const
    {
      return p;
    } ///< p, Pa
    /** Hondros load P = 2 p alpha R t, N. */
    double
    load() const;
    /** Exact resultant of the radial arc pressure, 2 p R t sin(alpha), N. */
    double
    resultant() const;
    /** Reference (nominal tensile) stress sigma0 = 2P/(pi D t) = 2 alpha p/pi, Pa. */
    double
    sigma0() const;

    /**
     * Stress at a point by the series of PHYSICS.md §5.2.
     *
     * Terms are summed until a bound on the remainder of each polar component,
     * (2/pi) rho^(2N) / (1 - rho^2) times p, is at most @p tolerance times p
     * (each term is bounded by (2p/pi) rho^(2n-2)); Cartesian components then
     * carry at most twice that error. Near the rim the number of terms grows
     * like 1/(1 - rho); on the diameters prefer the closed forms.
     *
     * @param[in] point (x, y), m, with |point| <= R; x transverse, y along the load
     * @param[in] tolerance truncation tolerance relative to p, > 0
     * @param[in] max_terms cap on the number of terms, >= 1
     * @return Cartesian stress, [0][0] = sigma_xx, [1][1] = sigma_yy,
     *         [0][1] = sigma_xy, Pa, tension positive
     * @throws dealii::ExceptionBase if the point is outside the disk, or if
     *         more than @p max_terms terms would be needed (always at rho = 1).
     */
    dealii::SymmetricTensor<2, 2>
    stress(const dealii::Point<2> &point,
           const double            tolerance = default_tolerance,
           const unsigned int      max_terms = default_max_terms) const;

    /**
     * Polar components of the series stress at @p point (see stress() for the
     * arguments, tolerance and exceptions). At the centre theta = 0 is used.
     */
    PolarStress
    polar_stress(const dealii::Point<2> &point,
                 const double            tolerance = default_tolerance,
                 const unsigned int      max_terms = default_max_terms) const;

    /**
     * Number of series terms stress() sums at radius ratio @p rho for
     * @p tolerance (see stress()); independent of the load and the arc.
     * @param[in] rho r/R, in [0, 1)
     * @param[in] tolerance relative to p, > 0
     * @return N >= 1; the largest unsigned int if the bound cannot be met
     */
    static unsigned int
    n_series_terms(const double rho, const double tolerance = default_tolerance);

    /**
     * Closed form on the loaded diameter x = 0 (PHYSICS.md §5.3), valid up to and
     * including the arc centres, where both components equal -p.
     * @param[in] rho y/R, in [-1, 1] (the field is even in rho)
     * @return (sigma_xx, sigma_yy), Pa
     */
    DiameterStress
    loaded_diameter_stress(const double rho) const;

    /**
     * Closed form on the horizontal diameter y = 0 (PHYSICS.md §5.3), valid up
     * to and including the free rim, where both components vanish.
     * @param[in] rho x/R, in [-1, 1] (the field is even in rho)
     * @return (sigma_xx, sigma_yy), Pa
     */
    DiameterStress
    horizontal_diameter_stress(const double rho) const;

    /**
     * Centre stresses: sigma_xx = sigma0 (sin 2alpha/alpha - 1),
     * sigma_yy = -sigma0 (sin 2alpha/alpha + 1), Pa.
     */
    DiameterStress
    centre_stress() const;

    /**
     * Extension of the horizontal diameter, Delta D_h = integral over
     * -R <= x <= R of eps_xx(x, 0) (PHYSICS.md §5.7), by adaptive Gauss
     * quadrature of the closed form to ~1e-12 relative accuracy.
     * @param[in] youngs_modulus E, Pa, > 0
     * @param[in] poisson_ratio nu, -, in (-1, 0.5)
     * @param[in] model plane stress or plane strain (E -> E/(1-nu^2),
     *            nu -> nu/(1-nu))
     * @return Delta D_h, m, positive for an extension
     */
    double
    horizontal_extension(const double     youngs_modulus,
                         const double     poisson_ratio,
                         const PlaneModel model) const;

    /**
     * Shortening of the loaded diameter between the arc centres,
     * Delta D_v = -integral over -R <= y <= R of eps_yy(0, y) (PHYSICS.md §5.7).
     * It grows like (4/pi) ln(1/alpha) P/(E t) as alpha -> 0 (contact compliance).
     * Arguments as for horizontal_extension().
     * @return Delta D_v, m, positive for a shortening
     */
    double
    loaded_diameter_shortening(const double     youngs_modulus,
                               const double     poisson_ratio,
                               const PlaneModel model) const;

  private:
    Hondros(const double radius,
            const double thickness,
            const double half_angle,
            const double arc_pressure);

    double R;     ///< radius, m
    double t;     ///< thickness, m
    double alpha; ///< contact half-angle, rad
    double p;     ///< arc pressure, Pa
  };

  /**
   * Point-load limit alpha -> 0 (Hertz 1883; Frocht): loads P at (0, +-R) of a
   * disk of radius R and thickness t (PHYSICS.md §5.4).
   * @param[in] radius R, m, > 0
   * @param[in] thickness t, m, > 0
   * @param[in] load P, N, > 0 (compressive)
   * @param[in] point (x, y), m, inside the disk and not at a load point;
   *            x transverse, y along the load
   * @return Cartesian stress, Pa, tension positive
   */
  dealii::SymmetricTensor<2, 2>
  point_load_stress(const double            radius,
                    const double            thickness,
                    const double            load,
                    const dealii::Point<2> &point);

  /**
   * Mean of the Hondros stress over the circle of @p radius around @p centre, as a
   * particle model measures it (the average stress in a measurement circle): Gauss–
   * Legendre in r (8 points, weight r) times 32 equal angles (exact for the
   * trigonometric terms up to order 31 of the series); the circle must lie inside
   * the disk.  For a circle much smaller than R it tends to the point value.
   * @return (sigma_xx, sigma_yy), Pa, tension positive
   * @throws dealii::ExceptionBase if the circle leaves the disk
   */
  DiameterStress
  circle_average_stress(const Hondros &hondros, const dealii::Point<2> &centre, const double radius);

  /**
   * Horizontal-diameter extension of the point-loaded disk,
   * Delta D_h = P/(pi E' t) (4 - pi + pi nu') (PHYSICS.md §5.7), with (E', nu')
   * from in_plane_elasticity(). Independent of the radius.
   * @param[in] thickness t, m, > 0
   * @param[in] load P, N, > 0
   * @param[in] youngs_modulus E, Pa, > 0
   * @param[in] poisson_ratio nu, -, in (-1, 0.5)
   * @param[in] model plane stress or plane strain
   * @return Delta D_h, m
   */
  double
  point_load_horizontal_extension(const double     thickness,
                                  const double     load,
                                  const double     youngs_modulus,
                                  const double     poisson_ratio,
                                  const PlaneModel model);
} // namespace FEM::Analytical
