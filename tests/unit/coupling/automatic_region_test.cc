// DEM region/Shape = automatic (coupling/automatic_region.h) and the region
// map it is made of (coupling/region_map.h).
#include <coupling/automatic_region.h>
#include <coupling/dem_region.h>
#include <coupling/region_map.h>

#include <fem/analytical/hondros.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

using namespace Coupling;

// The 1D squared distance transform equals the brute-force minimum
// min_p f[p] + (q - p)^2 exactly (integers), with and without features.
TEST(RegionMap, DistanceTransform1dIsExact)
{
  std::mt19937                          rng(3);
  std::uniform_int_distribution<int>    pick(0, 4);
  const double                          inf = std::numeric_limits<double>::infinity();
  std::vector<unsigned int>             v;
  std::vector<double>                   z;
  for (int trial = 0; trial < 200; ++trial)
    {
      const unsigned int  n = 1 + trial % 37;
      std::vector<double> f(n), out(n);
      for (auto &x : f)
        x = pick(rng) == 0 ? double(pick(rng) * pick(rng)) : inf; // features with offsets, or none
      distance_transform_1d(f.data(), out.data(), n, 1, v, z);
      for (unsigned int q = 0; q < n; ++q)
        {
          double best = inf;
          for (unsigned int p = 0; p < n; ++p)
            best = std::min(best, f[p] + (double(q) - p) * (double(q) - p));
          EXPECT_EQ(out[q], best) << "n " << n << " q " << q;
        }
    }
}

// The map of a disk of radius r0, with and without a margin m, against the
// exact distance max(|x| - r0 - m, 0): the node set is within h/sqrt(2) of
// the disk and bilinear interpolation of a 1-Lipschitz field adds at most
// h/sqrt(2), so the error is at most sqrt(2) h (region_map.h).
TEST(RegionMap, DiskDistanceWithinTheGridBound)
{
  const double h = 0.01, r0 = 0.3;
  for (const double margin : {0., 0.05})
    {
      const RegionMap map(1., h, margin, [&](double x, double y) { return x * x + y * y <= r0 * r0; });
      std::mt19937                           rng(7);
      std::uniform_real_distribution<double> u(-1.2, 1.2); // also outside the grid
      double                                 worst = 0.;
      for (int k = 0; k < 20000; ++k)
        {
          const double x = u(rng), y = u(rng);
          const double exact = std::max(std::hypot(x, y) - r0 - margin, 0.);
          if (std::abs(x) <= 1. && std::abs(y) <= 1.)
            worst = std::max(worst, std::abs(map.distance(x, y) - exact));
          else // beyond the grid: distance to the nearest edge point plus the gap, an upper bound
            EXPECT_GE(map.distance(x, y), exact - std::sqrt(2.) * h);
        }
      EXPECT_LE(worst, std::sqrt(2.) * h) << "margin " << margin;
      // the area fraction of the region in the unit disk: (r0 + m)^2, to the boundary cells
      const double exact_fraction = std::pow(r0 + margin, 2);
      EXPECT_NEAR(map.area_fraction(1.), exact_fraction, 2. * M_PI * (r0 + margin) * 2. * h / M_PI);
      EXPECT_NEAR(map.area_fraction_within(1., 0.1), std::pow(r0 + margin + 0.1, 2),
                  2. * M_PI * (r0 + margin + 0.1) * 2. * h / M_PI);
    }
  EXPECT_THROW(RegionMap(1., h, 0., [](double, double) { return false; }), std::exception);
  EXPECT_THROW(RegionMap(1., 1e-4, 0., [](double, double) { return true; }), std::exception);
}

// The criterion of PHYSICS.md §5.6 on stress states whose index is known:
// uniaxial tension T reaches 1 at T0, uniaxial compression at C0, pure shear
// tau at tau (1/T0 + 1/C0).
TEST(AutomaticRegion, CriterionIndexOnElementaryStates)
{
  const double T0 = 10e6, C0 = 80e6;
  dealii::SymmetricTensor<2, 2> s;
  s[0][0] = T0;
  EXPECT_NEAR(criterion_index(s, T0, C0), 1., 1e-14);
  s[0][0] = -C0;
  EXPECT_NEAR(criterion_index(s, T0, C0), 1., 1e-14);
  s       = dealii::SymmetricTensor<2, 2>();
  s[0][1] = 4e6;
  EXPECT_NEAR(criterion_index(s, T0, C0), 4e6 / T0 + 4e6 / C0, 1e-14);
  s[0][0] = s[1][1] = 5e6; // biaxial tension: the larger principal stress only
  s[0][1] = 0.;
  EXPECT_NEAR(criterion_index(s, T0, C0), 0.5, 1e-14);
}

// The nominal strength at first failure of PHYSICS.md §5.6 (Mohr–Coulomb with
// a tension cut-off, computed there independently): with sigma0 = T0 the
// largest index on the loaded diameter is 1 / (that strength).  The table's
// three digits bound the comparison (half a unit of the last digit, plus the
// scan's resolution of the maximum, which is flat to second order).
TEST(AutomaticRegion, CriterionReproducesTheFirstFailureTable)
{
  struct Row
  {
    double alpha_deg, m, strength, rho;
  };
  for (const Row row : {Row{10., 4., 0.520, 0.63}, Row{10., 8., 0.736, 0.46}, Row{5., 12., 0.730, 0.69},
                        Row{15., 4., 0.601, 0.38}, Row{10., 20., 0.903, 0.}})
    {
      const double alpha = row.alpha_deg * M_PI / 180., R = 0.05, t = 0.02;
      const double T0 = 1e6, sigma0 = T0, P = sigma0 * M_PI * 2. * R * t / 2.;
      const auto   h  = FEM::Analytical::Hondros::from_load(R, t, alpha, P);
      double       best = 0., where = 0.;
      for (int k = 0; k <= 20000; ++k)
        {
          const double rho = 0.99 * k / 20000.;
          const auto   d   = h.loaded_diameter_stress(rho);
          dealii::SymmetricTensor<2, 2> s;
          s[0][0] = d.transverse;
          s[1][1] = d.axial;
          const double f = criterion_index(s, T0, row.m * T0);
          if (f > best)
            best = f, where = rho;
        }
      EXPECT_NEAR(1. / best, row.strength, 0.0006) << row.alpha_deg << " deg, m " << row.m;
      EXPECT_NEAR(where, row.rho, 0.006) << row.alpha_deg << " deg, m " << row.m;
    }
}

namespace
{
  /** A 100 mm disk of 2 mm particles, 10 degree arcs, tension only (m = 1e6). */
  AutomaticRegionParameters
  tension_only()
  {
    AutomaticRegionParameters p;
    p.threshold          = 0.5;
    p.strength_ratio     = 1e6; // tension only, to 3e-6 of T0
    p.tensile_strength   = 10e6;
    p.margin             = 0.;
    p.crushed_zone       = 1.;
    p.grid_spacing       = 0.25;
    p.contact_half_angle = 10. * M_PI / 180.;
    return p;
  }
  constexpr double R = 0.05, t = 0.025, d = 0.002, E = 30e9, nu = 0.2;
} // namespace

// Tension only: at the trial load the centre stress is T0, so the region's
// edge on the horizontal diameter is where the closed form of Hondros gives
// sigma_xx(rho) = threshold sigma_xx(0) (found here by bisection on the closed
// form, independent of the series the map is made of).  Inside 2 h before it,
// outside 2 h after it; the trial load is T0 pi D t / (2 c(alpha)).
TEST(AutomaticRegion, TensionRegionEndsWhereHondrosSays)
{
  const auto p   = tension_only();
  const auto reg = make_automatic_region(p, {}, R, t, d, E, nu, true, 20e6, 50e9, 3. * d);
  const double alpha = p.contact_half_angle;
  EXPECT_NEAR(reg.trial_load, M_PI * 2. * R * t * p.tensile_strength / (2. * (std::sin(2. * alpha) / alpha - 1.)),
              1e-9 * reg.trial_load);
  EXPECT_FALSE(reg.strength_estimated);
  const auto hondros = FEM::Analytical::Hondros::from_load(R, t, alpha, reg.trial_load);
  EXPECT_NEAR(hondros.centre_stress().transverse, p.tensile_strength, 1e-9 * p.tensile_strength);
  double lo = 0., hi = 1.;
  for (int k = 0; k < 60; ++k)
    {
      const double mid = 0.5 * (lo + hi);
      (hondros.horizontal_diameter_stress(mid).transverse >= p.threshold * p.tensile_strength ? lo : hi) = mid;
    }
  const double edge = lo * R, h = p.grid_spacing * d;
  DemRegion    region;
  region.shape         = DemRegion::Shape::automatic;
  region.disk_diameter = 2. * R;
  region.overlap_width = 3. * d;
  region.ramp          = DemRegion::Ramp::linear;
  region.map           = reg.map;
  EXPECT_EQ(region.alpha(dealii::Point<2>(edge - 2. * h, 0.)), 1.);
  EXPECT_EQ(region.alpha(dealii::Point<2>(-(edge - 2. * h), 0.)), 1.);
  EXPECT_LT(region.alpha(dealii::Point<2>(edge + 2. * h, 0.)), 1.);
  // the overlap: alpha = 1 - distance/W (linear) half an overlap beyond the edge
  EXPECT_NEAR(region.alpha(dealii::Point<2>(edge + 1.5 * d, 0.)), 0.5, std::sqrt(2.) * h / (3. * d));
  // the crushed zones reach the platens: the contact points are DEM-only
  EXPECT_EQ(region.alpha(dealii::Point<2>(0., R)), 1.);
  EXPECT_EQ(region.alpha(dealii::Point<2>(reg.contact_half_width, -std::sqrt(R * R - std::pow(reg.contact_half_width, 2)))), 1.);
  EXPECT_NEAR(reg.crushed_zone_radius, 2. * R * std::sin(alpha) + d, 1e-15);
}

// The area fraction of the map against a second method: Monte Carlo sampling
// of the disk with the criterion evaluated by the series at each sample (no
// grid, no distance transform).  Bound: 3 standard errors of the sampling
// plus the boundary cells (perimeter of the region's outline, bounded by
// 4 D here, times h/sqrt(2) over the disk's area).
TEST(AutomaticRegion, AreaFractionAgreesWithSampling)
{
  auto p           = tension_only();
  p.strength_ratio = 8.;
  p.threshold      = 0.6;
  const auto   reg = make_automatic_region(p, {}, R, t, d, E, nu, true, 20e6, 50e9, 3. * d);
  const auto   hondros = FEM::Analytical::Hondros::from_load(R, t, p.contact_half_angle, reg.trial_load);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-R, R);
  int                                    in_disk = 0, in_region = 0;
  const double                           rc = reg.crushed_zone_radius;
  while (in_disk < 20000)
    {
      const double x = u(rng), y = u(rng);
      if (x * x + y * y > 0.999 * R * R)
        continue;
      ++in_disk;
      const bool zone = x * x + (std::abs(y) - R) * (std::abs(y) - R) <= rc * rc;
      if (zone || criterion_index(hondros.stress(dealii::Point<2>(std::abs(x), std::abs(y)), 1e-9), p.tensile_strength,
                                  p.strength_ratio * p.tensile_strength) >= p.threshold)
        ++in_region;
    }
  const double sampled = double(in_region) / in_disk;
  const double se      = std::sqrt(sampled * (1. - sampled) / in_disk);
  const double h       = p.grid_spacing * d;
  EXPECT_GT(sampled, 0.05);
  EXPECT_LT(sampled, 0.95);
  EXPECT_NEAR(reg.area_fraction, sampled, 3. * se + 4. * 2. * R * h / std::sqrt(2.) / (M_PI * R * R));
}

// The Hertz estimate sets the contact width: flat rigid platens give
// b = sqrt(4 q R / (pi E)) at the trial load (plane stress disk), at least
// d/2; a concave jaw (ratio 1.5) a wider contact.  The estimated T0 is
// sigma_bar_c E / E_bar_c.
TEST(AutomaticRegion, HertzContactAndEstimatedStrength)
{
  AutomaticRegionParameters p;
  p.margin = 2.;
  const auto flat = make_automatic_region(p, {}, R, t, d, E, nu, true, 20e6, 50e9, 3. * d);
  EXPECT_TRUE(flat.strength_estimated);
  EXPECT_NEAR(flat.tensile_strength, 20e6 * E / 50e9, 1e-6);
  const double q = flat.trial_load / t;
  const double b = std::max(std::sqrt(4. * q * R / (M_PI * E)), 0.5 * d);
  EXPECT_NEAR(flat.contact_half_width, b, 1e-9 * b);
  PlatenLoading jaw;
  jaw.jaw_radius_ratio = 1.5;
  const auto curved    = make_automatic_region(p, jaw, R, t, d, E, nu, true, 20e6, 50e9, 3. * d);
  EXPECT_GT(curved.contact_half_width, 1.5 * flat.contact_half_width);
  // the region includes its overlap in the reported fraction with the overlap
  EXPECT_GT(flat.area_fraction_with_overlap, flat.area_fraction);
  EXPECT_LT(flat.area_fraction_with_overlap, 0.999);
}

// Entries out of range stop with the entry's name; a threshold so low that
// the region covers the disk is refused (no far field to gain).
TEST(AutomaticRegion, BadEntriesAreNamed)
{
  auto check = [](AutomaticRegionParameters p, const std::string &entry) {
    try
      {
        make_automatic_region(p, {}, R, t, d, E, nu, true, 20e6, 50e9, 3. * d);
        ADD_FAILURE() << entry << " accepted";
      }
    catch (const std::exception &e)
      {
        EXPECT_NE(std::string(e.what()).find(entry), std::string::npos) << e.what();
      }
  };
  AutomaticRegionParameters p;
  p.threshold = 0.;
  check(p, "DEM region/Threshold");
  p           = {};
  p.strength_ratio = 0.5;
  check(p, "DEM region/Strength ratio");
  p               = {};
  p.crushed_zone  = 0.;
  check(p, "DEM region/Crushed zone");
  p               = {};
  p.grid_spacing  = 2.;
  check(p, "DEM region/Grid spacing");
  p               = {};
  p.grid_spacing  = 0.01; // in range, but more than 2048 map nodes across this disk
  check(p, "DEM region/Grid spacing");
  p           = {};
  p.threshold = 1e-3;
  check(p, "cover the whole disk");
}
