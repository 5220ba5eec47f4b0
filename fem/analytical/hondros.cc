#include <deal.II/base/exceptions.h>

#include <fem/analytical/hondros.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

namespace FEM::Analytical
{
  namespace
  {
    std::string
    to_text(const double value)
    {
      std::ostringstream out;
      out.precision(10);
      out << value;
      return out.str();
    }

    /** Throws unless @p value is finite and > 0; @p what names it with its unit. */
    void
    check_positive(const double value, const std::string &what, const std::string &unit)
    {
      AssertThrow(std::isfinite(value) && value > 0.,
                  dealii::ExcMessage("Hondros: " + what + " is " + to_text(value) + " " + unit +
                                     "; it must be positive and finite."));
    }

    void
    check_half_angle(const double half_angle)
    {
      AssertThrow(half_angle > 0. && half_angle < M_PI / 2.,
                  dealii::ExcMessage("Hondros: contact half-angle alpha is " + to_text(half_angle) +
                                     " rad; it must lie in (0, pi/2) = (0, 1.5707963) rad. "
                                     "For alpha -> 0 use point_load_stress()."));
    }

    void
    check_diameter_position(const double rho, const char *diameter)
    {
      AssertThrow(std::abs(rho) <= 1.,
                  dealii::ExcMessage(std::string("Hondros: position on the ") + diameter +
                                     " diameter is rho = " + to_text(rho) +
                                     "; it must lie in [-1, 1] (inside the disk)."));
    }

    /**
     * n-point Gauss–Legendre rule on [-1, 1] (nodes by Newton's method on the
     * Legendre recurrence) applied adaptively: an interval is accepted when the
     * rule on it and the sum over its two halves agree to the tolerance.
     */
    class AdaptiveGauss
    {
    public:
      explicit AdaptiveGauss(const unsigned int n_points)
          : nodes(n_points)
          , weights(n_points)
      {
        const unsigned int n = n_points;
        for (unsigned int i = 0; i < n; ++i)
          {
            // Tricomi's initial guess for the i-th root, then Newton.
            double x          = std::cos(M_PI * (i + 0.75) / (n + 0.5));
            double derivative = 1.;
            for (unsigned int iteration = 0; iteration < 100; ++iteration)
              {
                double p_previous = 1., p_current = x;
                for (unsigned int k = 2; k <= n; ++k)
                  {
                    const double p_next =
                        ((2. * k - 1.) * x * p_current - (k - 1.) * p_previous) / k;
                    p_previous = p_current;
                    p_current  = p_next;
                  }
                derivative        = n * (x * p_current - p_previous) / (x * x - 1.);
                const double step = p_current / derivative;
                x -= step;
                if (std::abs(step) < 1e-16)
                  break;
              }
            nodes[i]   = x;
            weights[i] = 2. / ((1. - x * x) * derivative * derivative);
          }
      }

      template <typename Function>
      double
      integrate(const Function &f, const double a, const double b, const double tolerance) const
      {
        return refine(f, a, b, apply(f, a, b), tolerance, 0);
      }

    private:
      static constexpr unsigned int max_depth = 60;

      template <typename Function>
      double
      apply(const Function &f, const double a, const double b) const
      {
        const double half = 0.5 * (b - a), middle = 0.5 * (a + b);
        double       sum = 0.;
        for (unsigned int q = 0; q < nodes.size(); ++q)
          sum += weights[q] * f(middle + half * nodes[q]);
        return half * sum;
      }

      template <typename Function>
      double
      refine(const Function &f,
             const double    a,
             const double    b,
             const double    whole,
             const double    tolerance,
             const unsigned  depth) const
      {
        const double middle = 0.5 * (a + b);
        const double left = apply(f, a, middle), right = apply(f, middle, b);
        const double both = left + right;
        // The floor keeps round-off from forcing endless bisection.
        if (std::abs(both - whole) <= std::max(tolerance, 1e-15 * std::abs(both)))
          return both;
        AssertThrow(depth < max_depth,
                    dealii::ExcMessage("Hondros: adaptive quadrature of the diametral strain did "
                                       "not converge on [" +
                                       to_text(a) + ", " + to_text(b) +
                                       "] (rho); the integrand is not smooth enough there."));
        return refine(f, a, middle, left, 0.5 * tolerance, depth + 1) +
               refine(f, middle, b, right, 0.5 * tolerance, depth + 1);
      }

      std::vector<double> nodes, weights;
    };

    /** Points of the Gauss rule used for the diametral integrals. */
    constexpr unsigned int n_gauss_points = 10;
    /** Accuracy of the diametral integrals relative to sigma0/E'. */
    constexpr double integral_tolerance = 1e-12;
  } // namespace


  Hondros::Hondros(const double radius,
                   const double thickness,
                   const double half_angle,
                   const double arc_pressure)
      : R(radius)
      , t(thickness)
      , alpha(half_angle)
      , p(arc_pressure)
  {
    check_positive(radius, "radius R", "m");
    check_positive(thickness, "thickness t", "m");
    check_half_angle(half_angle);
    check_positive(arc_pressure, "arc pressure p", "Pa (compressive)");
  }


  Hondros
  Hondros::from_arc_pressure(const double radius,
                             const double thickness,
                             const double half_angle,
                             const double arc_pressure)
  {
    return Hondros(radius, thickness, half_angle, arc_pressure);
  }


  Hondros
  Hondros::from_load(const double radius,
                     const double thickness,
                     const double half_angle,
                     const double load)
  {
    check_positive(radius, "radius R", "m");
    check_positive(thickness, "thickness t", "m");
    check_half_angle(half_angle);
    check_positive(load, "load P", "N (compressive)");
    // Hondros' definition P = 2 p alpha R t (PHYSICS.md §5.1).
    return Hondros(radius, thickness, half_angle, load / (2. * half_angle * radius * thickness));
  }


  double
  Hondros::load() const
  {
    return 2. * p * alpha * R * t;
  }


  double
  Hondros::resultant() const
  {
    return 2. * p * R * t * std::sin(alpha);
  }


  double
  Hondros::sigma0() const
  {
    return 2. * alpha * p / M_PI;
  }


  unsigned int
  Hondros::n_series_terms(const double rho, const double tolerance)
  {
    AssertThrow(std::isfinite(tolerance) && tolerance > 0.,
                dealii::ExcMessage("Hondros: series tolerance is " + to_text(tolerance) +
                                   " (relative to p); it must be positive."));
    AssertThrow(rho >= 0. && rho <= 1.,
                dealii::ExcMessage("Hondros: radius ratio rho = r/R is " + to_text(rho) +
                                   "; it must lie in [0, 1]."));
    constexpr unsigned int never = std::numeric_limits<unsigned int>::max();
    if (rho == 0.)
      return 1;
    if (rho == 1.)
      return never;
    // Smallest N with (2/pi) rho^(2N) / (1 - rho^2) <= tolerance.
    const double one_minus_rho2 = (1. - rho) * (1. + rho);
    const double n = std::log(0.5 * M_PI * tolerance * one_minus_rho2) / (2. * std::log(rho));
    if (!(n < static_cast<double>(never)))
      return never;
    return std::max(1u, static_cast<unsigned int>(std::ceil(n)));
  }


  PolarStress
  Hondros::polar_stress(const dealii::Point<2> &point,
                        const double            tolerance,
                        const unsigned int      max_terms) const
  {
    const double rho = point.norm() / R;
    AssertThrow(rho <= 1., dealii::ExcMessage("Hondros: point (" + to_text(point[0]) + ", " +
                                              to_text(point[1]) +
                                              ") m is outside the disk: r/R = " + to_text(rho) +
                                              " > 1 (R = " + to_text(R) + " m)."));
    AssertThrow(
        max_terms >= 1,
        dealii::ExcMessage("Hondros: the cap on series terms is 0; it must be at least 1."));
    const unsigned int n_terms = n_series_terms(rho, tolerance);
    AssertThrow(n_terms <= max_terms,
                dealii::ExcMessage(
                    "Hondros: the series does not converge to the tolerance " + to_text(tolerance) +
                    " p within " + std::to_string(max_terms) + " terms at r/R = " + to_text(rho) +
                    (rho < 1. ? " (about " + std::to_string(n_terms) + " terms needed)"
                              : " (on the rim the series converges only conditionally)") +
                    "; move the point away from the rim, loosen the tolerance, raise the cap, or "
                    "use the closed forms on the diameters."));

    // theta from the load axis (+y) towards +x (PHYSICS.md §5.1).
    const double theta = std::atan2(point[0], point[1]);
    const double rho2  = rho * rho;

    // PHYSICS.md §5.2: sums over n of the bracketed series.
    double sum_rr = 0., sum_tt = 0., sum_rt = 0.;
    double power = 1.; // rho^(2n-2)
    for (unsigned int n = 1; n <= n_terms; ++n)
      {
        const double two_n = 2. * n;
        const double a     = power * std::sin(two_n * alpha);
        const double c     = std::cos(two_n * theta);
        const double inv_n = 1. / n;
        sum_rr += (1. - (1. - inv_n) * rho2) * a * c;
        sum_tt += (1. - (1. + inv_n) * rho2) * a * c;
        sum_rt += a * std::sin(two_n * theta);
        power *= rho2;
      }

    const double k = 2. * p / M_PI;
    return {-k * (alpha + sum_rr), -k * (alpha - sum_tt), k * (1. - rho) * (1. + rho) * sum_rt};
  }


  dealii::SymmetricTensor<2, 2>
  Hondros::stress(const dealii::Point<2> &point,
                  const double            tolerance,
                  const unsigned int      max_terms) const
  {
    const PolarStress polar = polar_stress(point, tolerance, max_terms);
    // In the load frame (a, b) = (y, x) = r (cos theta, sin theta), PHYSICS.md §5.2.
    const double theta = std::atan2(point[0], point[1]);
    const double c = std::cos(theta), s = std::sin(theta);

    dealii::SymmetricTensor<2, 2> sigma;
    sigma[1][1] = polar.rr * c * c + polar.theta * s * s - 2. * polar.r_theta * s * c;
    sigma[0][0] = polar.rr * s * s + polar.theta * c * c + 2. * polar.r_theta * s * c;
    sigma[0][1] = (polar.rr - polar.theta) * s * c + polar.r_theta * (c * c - s * s);
    return sigma;
  }


  DiameterStress
  Hondros::loaded_diameter_stress(const double rho) const
  {
    check_diameter_position(rho, "loaded");
    const double rho2           = rho * rho;
    const double one_minus_rho2 = (1. - std::abs(rho)) * (1. + std::abs(rho));
    // 1 - 2 rho^2 cos 2alpha + rho^4 written without cancellation near the arc.
    const double denominator =
        one_minus_rho2 * one_minus_rho2 + 4. * rho2 * std::sin(alpha) * std::sin(alpha);
    const double fraction = one_minus_rho2 * std::sin(2. * alpha) / denominator;
    // atan2 gives pi/2 at the arc centre rho = 1.
    const double angle = std::atan2((1. + rho2) * std::tan(alpha), one_minus_rho2);
    const double k     = 2. * p / M_PI;
    return {k * (fraction - angle), -k * (fraction + angle)};
  }


  DiameterStress
  Hondros::horizontal_diameter_stress(const double rho) const
  {
    check_diameter_position(rho, "horizontal");
    const double rho2           = rho * rho;
    const double one_minus_rho2 = (1. - std::abs(rho)) * (1. + std::abs(rho));
    // 1 + 2 rho^2 cos 2alpha + rho^4
    const double denominator =
        one_minus_rho2 * one_minus_rho2 + 4. * rho2 * std::cos(alpha) * std::cos(alpha);
    const double fraction = one_minus_rho2 * std::sin(2. * alpha) / denominator;
    const double angle    = std::atan2(one_minus_rho2 * std::tan(alpha), 1. + rho2);
    const double k        = 2. * p / M_PI;
    return {k * (fraction - angle), -k * (fraction + angle)};
  }


  DiameterStress
  Hondros::centre_stress() const
  {
    const double ratio = std::sin(2. * alpha) / alpha;
    return {sigma0() * (ratio - 1.), -sigma0() * (ratio + 1.)};
  }


  double
  Hondros::horizontal_extension(const double     youngs_modulus,
                                const double     poisson_ratio,
                                const PlaneModel model) const
  {
    const InPlaneElasticity elastic = in_plane_elasticity(youngs_modulus, poisson_ratio, model);
    const auto              strain  = [&](const double rho) {
      const DiameterStress s = horizontal_diameter_stress(rho);
      return (s.transverse - elastic.poisson_ratio * s.axial) / elastic.youngs_modulus;
    };
    const AdaptiveGauss gauss(n_gauss_points);
    // Even integrand: twice the integral over [0, R], with dx = R drho.
    return 2. * R *
           gauss.integrate(strain, 0., 1., integral_tolerance * sigma0() / elastic.youngs_modulus);
  }


  double
  Hondros::loaded_diameter_shortening(const double     youngs_modulus,
                                      const double     poisson_ratio,
                                      const PlaneModel model) const
  {
    const InPlaneElasticity elastic = in_plane_elasticity(youngs_modulus, poisson_ratio, model);
    const auto              strain  = [&](const double rho) {
      const DiameterStress s = loaded_diameter_stress(rho);
      return (s.axial - elastic.poisson_ratio * s.transverse) / elastic.youngs_modulus;
    };
    // The integrand changes over a length ~alpha R next to the arc; the
    // adaptive bisection resolves it.
    const AdaptiveGauss gauss(n_gauss_points);
    return -2. * R *
           gauss.integrate(strain, 0., 1., integral_tolerance * sigma0() / elastic.youngs_modulus);
  }


  dealii::SymmetricTensor<2, 2>
  point_load_stress(const double            radius,
                    const double            thickness,
                    const double            load,
                    const dealii::Point<2> &point)
  {
    check_positive(radius, "radius R", "m");
    check_positive(thickness, "thickness t", "m");
    check_positive(load, "point load P", "N (compressive)");
    const double x = point[0], y = point[1];
    AssertThrow(point.norm() <= radius,
                dealii::ExcMessage("Point-loaded disk: point (" + to_text(x) + ", " + to_text(y) +
                                   ") m is outside the disk of radius " + to_text(radius) + " m."));
    const double r1_squared = x * x + (radius - y) * (radius - y);
    const double r2_squared = x * x + (radius + y) * (radius + y);
    AssertThrow(r1_squared > 0. && r2_squared > 0.,
                dealii::ExcMessage("Point-loaded disk: the stress is singular at the load points "
                                   "(0, +-R); choose a point inside the disk."));
    const double r1_4 = r1_squared * r1_squared, r2_4 = r2_squared * r2_squared;
    const double k = 2. * load / (M_PI * thickness);
    const double a = radius - y, b = radius + y, inv_d = 1. / (2. * radius);

    // PHYSICS.md §5.4 (tension positive).
    dealii::SymmetricTensor<2, 2> sigma;
    sigma[0][0] = -k * (x * x * a / r1_4 + x * x * b / r2_4 - inv_d);
    sigma[1][1] = -k * (a * a * a / r1_4 + b * b * b / r2_4 - inv_d);
    sigma[0][1] = k * (a * a * x / r1_4 - b * b * x / r2_4);
    return sigma;
  }


  double
  point_load_horizontal_extension(const double     thickness,
                                  const double     load,
                                  const double     youngs_modulus,
                                  const double     poisson_ratio,
                                  const PlaneModel model)
  {
    check_positive(thickness, "thickness t", "m");
    check_positive(load, "point load P", "N (compressive)");
    const InPlaneElasticity elastic = in_plane_elasticity(youngs_modulus, poisson_ratio, model);
    return load / (M_PI * elastic.youngs_modulus * thickness) *
           (4. - M_PI + M_PI * elastic.poisson_ratio);
  }
  DiameterStress
  circle_average_stress(const Hondros &hondros, const dealii::Point<2> &centre, const double radius)
  {
    AssertThrow(radius > 0. && centre.norm() + radius < hondros.radius(),
                dealii::ExcMessage("Hondros circle average: the circle of radius " + std::to_string(radius) +
                                   " m around a point " + std::to_string(centre.norm()) +
                                   " m from the centre leaves the disk of radius " +
                                   std::to_string(hondros.radius()) + " m; choose a smaller measurement circle."));
    // Gauss–Legendre on [0, 1] (8 points)
    static constexpr double x[8] = {0.0198550717512319, 0.1016667612931866, 0.2372337950418355, 0.4082826787521751,
                                    0.5917173212478249, 0.7627662049581645, 0.8983332387068134, 0.9801449282487681};
    static constexpr double w[8] = {0.0506142681451881, 0.1111905172266872, 0.1568533229389436, 0.1813418916891810,
                                    0.1813418916891810, 0.1568533229389436, 0.1111905172266872, 0.0506142681451881};
    constexpr unsigned int  n_angles = 32;
    double                  sxx = 0., syy = 0., weight = 0.;
    for (unsigned int i = 0; i < 8; ++i)
      for (unsigned int k = 0; k < n_angles; ++k)
        {
          const double r  = radius * x[i];
          const double th = 2. * M_PI * (k + 0.5) / n_angles;
          const auto   s  = hondros.stress(centre + dealii::Point<2>(r * std::cos(th), r * std::sin(th)));
          const double wk = w[i] * x[i]; // area element r dr dtheta, up to constants
          sxx += wk * s[0][0];
          syy += wk * s[1][1];
          weight += wk;
        }
    return {sxx / weight, syy / weight};
  }

} // namespace FEM::Analytical
