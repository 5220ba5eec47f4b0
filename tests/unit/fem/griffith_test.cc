// Griffith equivalent stress and the failure-initiation table of PHYSICS.md §5.6.
#include <fem/analytical/griffith.h>
#include <fem/analytical/hondros.h>

#include <gtest/gtest.h>

#include <cmath>

using namespace FEM::Analytical;

namespace
{
  constexpr double degree = M_PI / 180.;

  Hondros
  disk(const double half_angle)
  {
    return Hondros::from_load(0.025, 0.02, half_angle, 1e4);
  }

  double
  griffith_on_loaded_diameter(const Hondros &h, const double rho)
  {
    const DiameterStress s = h.loaded_diameter_stress(rho);
    return griffith_equivalent_stress(s.transverse, s.axial);
  }

  /** Largest sigma_G along the loaded diameter for rho in [rho_min, 1):
   *  a scan at step 1e-3, then golden-section refinement. */
  struct Maximum
  {
    double rho, value;
  };
  Maximum
  maximum_on_loaded_diameter(const Hondros &h, const double rho_min)
  {
    const double step = 1e-3;
    Maximum      best{rho_min, griffith_on_loaded_diameter(h, rho_min)};
    for (double rho = rho_min; rho < 1.; rho += step)
      if (const double g = griffith_on_loaded_diameter(h, rho); g > best.value)
        best = {rho, g};
    double       a = std::max(rho_min, best.rho - step), b = std::min(1., best.rho + step);
    const double golden = 0.5 * (std::sqrt(5.) - 1.);
    for (unsigned int i = 0; i < 60; ++i)
      {
        const double c = b - golden * (b - a), d = a + golden * (b - a);
        if (griffith_on_loaded_diameter(h, c) > griffith_on_loaded_diameter(h, d))
          b = d;
        else
          a = c;
      }
    const double rho = 0.5 * (a + b);
    const double g   = griffith_on_loaded_diameter(h, rho);
    return g > best.value ? Maximum{rho, g} : best;
  }
} // namespace


TEST(Griffith, Branches)
{
  const double T0 = 10e6;
  EXPECT_DOUBLE_EQ(griffith_equivalent_stress(T0, 0.), T0);       // uniaxial tension
  EXPECT_DOUBLE_EQ(griffith_equivalent_stress(T0, -T0), T0);      // 3 s1 + s2 > 0
  EXPECT_DOUBLE_EQ(griffith_equivalent_stress(0., -8. * T0), T0); // UCS = 8 T0
  EXPECT_DOUBLE_EQ(griffith_equivalent_stress(-8. * T0, 0.), T0); // any order
  // continuous at the transition 3 s1 + s2 = 0 (centre of a point-loaded disk)
  EXPECT_NEAR(griffith_equivalent_stress(T0, -3. * T0), T0, 1e-9 * T0);
  EXPECT_NEAR(griffith_equivalent_stress(T0, -3. * T0 - 1e-3), T0, 1e-6 * T0);
  // equal biaxial compression never fails (sigma_G = 0)
  EXPECT_NEAR(griffith_equivalent_stress(-T0, -T0), 0., 1e-9 * T0);

  // tensor version uses the principal stresses, whatever the frame
  dealii::SymmetricTensor<2, 2> s;
  const double                  c = std::cos(0.3), n = std::sin(0.3);
  const double                  s1 = 2e6, s2 = -9e6;
  s[0][0] = s1 * c * c + s2 * n * n;
  s[1][1] = s1 * n * n + s2 * c * c;
  s[0][1] = (s1 - s2) * c * n;
  EXPECT_NEAR(griffith_equivalent_stress(s), griffith_equivalent_stress(s1, s2), 1e-9 * s1);
}


TEST(Griffith, DiskCentre)
{
  // sigma_G(0) = sigma0 (sin 2alpha / alpha)^2 / 4, within 1 % of sigma_bb(0)
  // (PHYSICS.md §5.6; checked up to 20 deg, at 30 deg the gap is 4.6 %).
  for (const double alpha_degrees : {0.5, 2.5, 5., 10., 15., 20.})
    {
      const double         alpha  = alpha_degrees * degree;
      const Hondros        h      = disk(alpha);
      const DiameterStress centre = h.centre_stress();
      const double         g      = griffith_equivalent_stress(centre.transverse, centre.axial);
      EXPECT_NEAR(g / h.sigma0(), std::pow(std::sin(2. * alpha) / alpha, 2) / 4., 1e-13);
      EXPECT_NEAR(g / centre.transverse, 1., 0.01) << alpha_degrees;
    }
}


TEST(Griffith, InitiationAlongLoadedDiameterTable)
{
  // PHYSICS.md §5.6: max sigma_G / sigma_G(0) along the loaded diameter and its
  // location, printed to 3 significant digits.
  const double alphas[] = {1., 2.5, 5., 7.5};
  const double ratios[] = {5.48, 2.38, 1.38, 1.08};
  const double places[] = {0.973, 0.929, 0.845, 0.735};
  for (unsigned int i = 0; i < 4; ++i)
    {
      const Hondros h       = disk(alphas[i] * degree);
      const double  centre  = griffith_on_loaded_diameter(h, 0.);
      const Maximum maximum = maximum_on_loaded_diameter(h, 0.);
      EXPECT_NEAR(maximum.value / centre, ratios[i], 0.005 + 1e-9) << alphas[i];
      EXPECT_NEAR(maximum.rho, places[i], 0.0005 + 1e-9) << alphas[i];
    }
  // From 9.1 deg on, the centre is the maximum.
  for (const double alpha_degrees : {9.1, 10., 15.})
    {
      const Hondros h = disk(alpha_degrees * degree);
      EXPECT_LE(maximum_on_loaded_diameter(h, 0.).value,
                griffith_on_loaded_diameter(h, 0.) * (1. + 1e-12))
          << alpha_degrees;
    }

  // Threshold: the off-centre maximum (sought for rho >= 0.3, at rho ~ 0.63)
  // falls to the centre value at alpha = 9.0743 deg. PHYSICS.md §5.6 prints
  // 9.08 deg (2 alpha >= 18.2 deg); the bisection gives 9.0743 (2 alpha = 18.15),
  // and the ratio at 9.08 deg is already 0.99980 < 1. The centre stays a local
  // maximum throughout (negative curvature), so no other criterion moves it.
  // A search over the whole disk finds the off-centre maximum on the axis.
  double low = 8. * degree, high = 10. * degree;
  for (unsigned int i = 0; i < 30; ++i)
    {
      const double  middle = 0.5 * (low + high);
      const Hondros h      = disk(middle);
      (maximum_on_loaded_diameter(h, 0.3).value > griffith_on_loaded_diameter(h, 0.) ? low : high) =
          middle;
    }
  EXPECT_NEAR(0.5 * (low + high) / degree, 9.0743, 0.0005);
}
