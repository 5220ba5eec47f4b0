#include <coupling/automatic_region.h>

#include <fem/analytical/hertz.h>
#include <fem/analytical/hondros.h>

#include <deal.II/base/exceptions.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

namespace Coupling
{
  namespace
  {
    std::string
    number(const double x)
    {
      std::ostringstream s;
      s << x;
      return s.str();
    }

    void
    require(const bool ok, const std::string &entry, const double value, const std::string &range)
    {
      AssertThrow(ok, dealii::ExcMessage("DEM region/" + entry + " = " + number(value) + " is out of range: " +
                                         range + "."));
    }
  } // namespace

  void
  AutomaticRegionParameters::validate() const
  {
    require(threshold > 0. && threshold <= 10., "Threshold", threshold,
            "a fraction of the criterion's limit in (0, 10] (0.5: half the tensile strength)");
    require(strength_ratio >= 1. && strength_ratio <= 1e6, "Strength ratio", strength_ratio,
            "UCS/UTS must be >= 1 (8: Griffith; the packing's measured ratio when known)");
    require(tensile_strength >= 0., "Tensile strength", tensile_strength,
            "a stress in Pa, > 0, or 0 to estimate it from the packing");
    require(margin >= 0. && margin <= 50., "Margin", margin, "mean particle diameters in [0, 50]");
    require(crushed_zone >= 1. && crushed_zone <= 50., "Crushed zone", crushed_zone,
            "mean particle diameters in [1, 50] (the particles touching a platen must be in the region)");
    require(grid_spacing >= 0.01 && grid_spacing <= 1., "Grid spacing", grid_spacing,
            "mean particle diameters in [0.01, 1]");
    require(contact_half_angle >= 0. && contact_half_angle < 0.5 * M_PI, "Contact half angle", contact_half_angle,
            "radians in [0, pi/2), 0 for the Hertz estimate");
  }

  double
  criterion_index(const dealii::SymmetricTensor<2, 2> &s, const double T0, const double C0)
  {
    const double mean = 0.5 * (s[0][0] + s[1][1]);
    const double rad  = std::hypot(0.5 * (s[0][0] - s[1][1]), s[0][1]);
    const double s1 = mean + rad, s2 = mean - rad;
    return std::max(s1 / T0, s1 / T0 - s2 / C0);
  }

  std::string
  AutomaticRegion::summary() const
  {
    std::ostringstream s;
    s.precision(4);
    s << "automatic DEM region: " << 100. * area_fraction << " % of the disk (" << 100. * area_fraction_with_overlap
      << " % with the overlap) at the trial load P_t = " << trial_load << " N (T0 = " << tensile_strength << " Pa"
      << (strength_estimated ? ", estimated sigma_bar_c E/E_bar_c" : "") << "; contact half-width b = "
      << contact_half_width << " m, alpha = " << half_angle * 180. / M_PI << " deg; crushed zones of radius "
      << crushed_zone_radius << " m)";
    return s.str();
  }

  AutomaticRegion
  make_automatic_region(const AutomaticRegionParameters &prm, const PlatenLoading &loading, const double R,
                        const double t, const double d, const double E, const double nu, const bool plane_stress,
                        const double bond_strength, const double bond_modulus, const double overlap_width)
  {
    prm.validate();
    AssertThrow(R > 0. && t > 0. && d > 0. && E > 0. && d < R,
                dealii::ExcMessage("automatic DEM region: radius " + number(R) + " m, thickness " + number(t) +
                                   " m, mean particle diameter " + number(d) + " m and E = " + number(E) +
                                   " Pa must be positive, the particles smaller than the disk."));
    AutomaticRegion out;
    out.strength_estimated = !(prm.tensile_strength > 0.);
    out.tensile_strength   = out.strength_estimated ? bond_strength * E / bond_modulus : prm.tensile_strength;
    const double T0 = out.tensile_strength, C0 = prm.strength_ratio * T0;
    AssertThrow(T0 > 0., dealii::ExcMessage("automatic DEM region: the tensile strength estimate sigma_bar_c E / "
                                            "E_bar_c = " + number(T0) + " Pa is not positive; set DEM region/Tensile "
                                            "strength."));

    // 1. trial load and contact width together: P_t = pi D t T0 / (2 c(alpha)),
    //    c = sin(2 alpha)/alpha - 1 (Hondros centre), alpha from Hertz at P_t
    const double k_disk = plane_stress ? 1. / E : (1. - nu * nu) / E;
    const double relative_radius =
      loading.jaw_radius_ratio > 1. ? R * loading.jaw_radius_ratio / (loading.jaw_radius_ratio - 1.) : R;
    const double b_min = 0.5 * d;
    auto         centre_factor = [](const double a) { return std::sin(2. * a) / a - 1.; };
    double       alpha = std::asin(std::min(b_min / R, 0.5)), P = 0.;
    for (int it = 0; it < 50; ++it)
      {
        if (prm.contact_half_angle > 0.)
          alpha = prm.contact_half_angle;
        P = M_PI * 2. * R * t * T0 / (2. * centre_factor(alpha));
        if (prm.contact_half_angle > 0.)
          break;
        const auto   hertz = FEM::Analytical::hertz_line_contact(P / t, relative_radius, k_disk + loading.compliance);
        const double b     = std::max(hertz.half_width, b_min);
        const double next  = std::asin(std::min(b / R, 0.9));
        AssertThrow(next < 0.6, dealii::ExcMessage("automatic DEM region: the Hertz contact at the trial load " +
                                                   number(P) + " N is " + number(2. * b) + " m wide, more than "
                                                   "half the disk; T0 = " + number(T0) + " Pa against E = " +
                                                   number(E) + " Pa is not a Brazilian test. Check DEM "
                                                   "region/Tensile strength."));
        const bool done = std::abs(next - alpha) < 1e-12 * alpha;
        alpha           = next;
        if (done)
          break;
      }
    P                      = M_PI * 2. * R * t * T0 / (2. * centre_factor(alpha));
    out.trial_load         = P;
    out.half_angle         = alpha;
    out.contact_half_width = R * std::sin(alpha);
    out.crushed_zone_radius = 2. * out.contact_half_width + prm.crushed_zone * d;

    // 2.–3. the criterion at the grid nodes of one quadrant (the field is even in x and y)
    const auto   hondros = FEM::Analytical::Hondros::from_load(R, t, alpha, P);
    const double h       = prm.grid_spacing * d;
    const double L       = R + 0.5 * out.crushed_zone_radius; // the discs reach beyond the rim
    const auto   n       = static_cast<long>(std::ceil(2. * L / h) + 1.);
    AssertThrow(n <= 2048,
                dealii::ExcMessage("DEM region/Grid spacing = " + number(prm.grid_spacing) + " mean particle diameters (" +
                                   number(h) + " m) needs " + std::to_string(n) + " map nodes across the disk, more "
                                   "than 2048; raise it to at least " + number(2. * L / 2047. / d) + "."));
    const double x0      = -0.5 * (n - 1) * h;
    const long   half    = n / 2; // nodes i and n-1-i mirror each other
    std::vector<signed char> quadrant(std::size_t(half + 1) * (half + 1), -1);
    const double             rho_max = 1. - 0.25 * h / R; // the series diverges at the rim
    const double             rc      = out.crushed_zone_radius;
    auto inside = [&](const double x, const double y) {
      const double ax = std::abs(x), ay = std::abs(y);
      if (ax * ax + (ay - R) * (ay - R) <= rc * rc)
        return true;
      const double r = std::hypot(x, y);
      if (r > R)
        return false;
      const long i = std::min(std::lround((x - x0) / h), n - 1 - std::lround((x - x0) / h));
      const long j = std::min(std::lround((y - x0) / h), n - 1 - std::lround((y - x0) / h));
      signed char &c = quadrant[std::size_t(j) * (half + 1) + i];
      if (c < 0)
        {
          const double     scale = r > rho_max * R ? rho_max * R / r : 1.;
          dealii::Point<2> p(ax * scale, ay * scale);
          c = criterion_index(hondros.stress(p, 1e-6), T0, C0) >= prm.threshold ? 1 : 0;
        }
      return c == 1;
    };
    out.map = std::make_shared<const RegionMap>(L, h, prm.margin * d, inside);
    out.area_fraction              = out.map->area_fraction(R);
    out.area_fraction_with_overlap = out.map->area_fraction_within(R, overlap_width);
    AssertThrow(out.area_fraction_with_overlap < 0.999,
                dealii::ExcMessage("automatic DEM region: the region and its overlap cover the whole disk (" +
                                   number(100. * out.area_fraction_with_overlap) +
                                   " %) at DEM region/Threshold = " + number(prm.threshold) +
                                   "; there is no far field to gain. Raise the threshold, or use DEM region/Shape = "
                                   "whole disk."));
    return out;
  }
} // namespace Coupling
