// Hondros (1959) disk solution against the closed forms and check values of
// PHYSICS.md §5.2–5.5 and §5.7.
#include <deal.II/base/exceptions.h>

#include <fem/analytical/hondros.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

using namespace FEM::Analytical;
using dealii::Point;
using dealii::SymmetricTensor;

namespace
{
  constexpr double degree = M_PI / 180.;
  // A 50 mm disk, 20 mm thick, loaded to 10 kN: only ratios are checked.
  constexpr double radius    = 0.025;
  constexpr double thickness = 0.02;
  constexpr double load      = 1e4;

  Hondros
  disk(const double half_angle_degrees)
  {
    return Hondros::from_load(radius, thickness, half_angle_degrees * degree, load);
  }

  Point<2>
  polar_point(const double rho, const double theta)
  {
    // theta from the load axis (+y) towards +x
    return Point<2>(rho * radius * std::sin(theta), rho * radius * std::cos(theta));
  }

  double
  max_abs_difference(const SymmetricTensor<2, 2> &a, const SymmetricTensor<2, 2> &b)
  {
    return std::max(
        {std::abs(a[0][0] - b[0][0]), std::abs(a[1][1] - b[1][1]), std::abs(a[0][1] - b[0][1])});
  }
} // namespace


TEST(Hondros, FactoriesAndLoadDefinitions)
{
  const double  alpha = 10. * degree, p = 50e6;
  const Hondros by_pressure = Hondros::from_arc_pressure(radius, thickness, alpha, p);
  const Hondros by_load =
      Hondros::from_load(radius, thickness, alpha, 2. * p * alpha * radius * thickness);

  EXPECT_NEAR(by_load.arc_pressure(), p, 1e-14 * p);
  EXPECT_NEAR(by_pressure.load(), 2. * p * alpha * radius * thickness, 1e-14 * by_pressure.load());
  // sigma0 = 2P/(pi D t) = 2 alpha p/pi
  EXPECT_NEAR(by_pressure.sigma0(), 2. * by_pressure.load() / (M_PI * 2. * radius * thickness),
              1e-14 * p);
  EXPECT_NEAR(by_pressure.sigma0(), 2. * alpha * p / M_PI, 1e-14 * p);
  // exact resultant / Hondros load = sin(alpha)/alpha (PHYSICS.md §5.1: -0.51 % at 10 deg)
  EXPECT_NEAR(by_pressure.resultant() / by_pressure.load(), std::sin(alpha) / alpha, 1e-15);
  EXPECT_NEAR(by_pressure.load() / by_pressure.resultant() - 1., 0.0051, 0.00005);
  EXPECT_DOUBLE_EQ(by_pressure.diameter(), 2. * radius);
  EXPECT_DOUBLE_EQ(by_load.thickness(), thickness);
  EXPECT_DOUBLE_EQ(by_load.half_angle(), alpha);
}


TEST(Hondros, SeriesMatchesClosedFormsOnBothDiameters)
{
  for (const double alpha_degrees : {2.5, 10., 30.})
    {
      const Hondros h  = disk(alpha_degrees);
      const double  s0 = h.sigma0();
      for (int i = 0; i <= 19; ++i)
        {
          const double rho = 0.05 * i; // 0 ... 0.95
          for (const double sign : {-1., 1.})
            {
              const DiameterStress        loaded = h.loaded_diameter_stress(sign * rho);
              const SymmetricTensor<2, 2> on_y   = h.stress(Point<2>(0., sign * rho * radius));
              EXPECT_NEAR(on_y[0][0], loaded.transverse, 1e-10 * s0) << alpha_degrees << " " << rho;
              EXPECT_NEAR(on_y[1][1], loaded.axial, 1e-10 * s0) << alpha_degrees << " " << rho;
              EXPECT_NEAR(on_y[0][1], 0., 1e-10 * s0);

              const DiameterStress        horizontal = h.horizontal_diameter_stress(sign * rho);
              const SymmetricTensor<2, 2> on_x       = h.stress(Point<2>(sign * rho * radius, 0.));
              EXPECT_NEAR(on_x[0][0], horizontal.transverse, 1e-10 * s0)
                  << alpha_degrees << " " << rho;
              EXPECT_NEAR(on_x[1][1], horizontal.axial, 1e-10 * s0) << alpha_degrees << " " << rho;
              EXPECT_NEAR(on_x[0][1], 0., 1e-10 * s0);
            }
        }
      // Rim values of the closed forms (PHYSICS.md §5.3).
      EXPECT_NEAR(h.loaded_diameter_stress(1.).transverse, -h.arc_pressure(),
                  1e-14 * h.arc_pressure());
      EXPECT_NEAR(h.loaded_diameter_stress(-1.).axial, -h.arc_pressure(), 1e-14 * h.arc_pressure());
      EXPECT_NEAR(h.horizontal_diameter_stress(1.).transverse, 0., 1e-15 * s0);
      EXPECT_NEAR(h.horizontal_diameter_stress(-1.).axial, 0., 1e-15 * s0);
    }
}


TEST(Hondros, CheckValueTable)
{
  // PHYSICS.md §5.5, sigma/sigma0 printed to 5 decimals: a correctly rounded
  // value lies within 5e-6 of the print.
  struct Row
  {
    double alpha_degrees, rho, loaded_transverse, loaded_axial, horizontal_transverse,
        horizontal_axial;
  };
  const std::vector<Row> table   = {{5., 0., 0.98986, -2.98986, 0.98986, -2.98986},
                                    {5., 0.5, 0.95858, -4.27701, 0.35882, -1.56078},
                                    {5., 0.9, -1.73448, -14.18925, 0.01104, -0.22151},
                                    {10., 0., 0.95963, -2.95963, 0.95963, -2.95963},
                                    {10., 0.5, 0.84221, -4.11759, 0.35521, -1.56305},
                                    {10., 0.9, -3.14057, -8.70613, 0.01110, -0.22318},
                                    {15., 0., 0.90986, -2.90986, 0.90986, -2.90986},
                                    {15., 0.5, 0.67118, -3.87981, 0.34891, -1.56668},
                                    {15., 0.9, -3.14028, -6.00727, 0.01121, -0.22603}};
  const double           printed = 5e-6 + 1e-12;

  for (const Row &row : table)
    {
      const Hondros h  = disk(row.alpha_degrees);
      const double  s0 = h.sigma0();
      // closed forms
      EXPECT_NEAR(h.loaded_diameter_stress(row.rho).transverse / s0, row.loaded_transverse,
                  printed);
      EXPECT_NEAR(h.loaded_diameter_stress(row.rho).axial / s0, row.loaded_axial, printed);
      EXPECT_NEAR(h.horizontal_diameter_stress(row.rho).transverse / s0, row.horizontal_transverse,
                  printed);
      EXPECT_NEAR(h.horizontal_diameter_stress(row.rho).axial / s0, row.horizontal_axial, printed);
      // series
      const SymmetricTensor<2, 2> on_y = h.stress(Point<2>(0., row.rho * radius));
      const SymmetricTensor<2, 2> on_x = h.stress(Point<2>(row.rho * radius, 0.));
      EXPECT_NEAR(on_y[0][0] / s0, row.loaded_transverse, printed);
      EXPECT_NEAR(on_y[1][1] / s0, row.loaded_axial, printed);
      EXPECT_NEAR(on_x[0][0] / s0, row.horizontal_transverse, printed);
      EXPECT_NEAR(on_x[1][1] / s0, row.horizontal_axial, printed);
    }
}


TEST(Hondros, PointLoadTableRowAndClosedForms)
{
  // PHYSICS.md §5.5 last row and the diameter formulas of §5.4.
  const double s0                      = 2. * load / (M_PI * 2. * radius * thickness);
  const double rhos[]                  = {0., 0.5, 0.9};
  const double loaded_axial[]          = {-3., -4.33333, -20.05263};
  const double horizontal_transverse[] = {1., 0.36, 0.01102};
  const double horizontal_axial[]      = {-3., -1.56, -0.22096};
  const double printed                 = 5e-6 + 1e-12;
  for (unsigned int i = 0; i < 3; ++i)
    {
      const SymmetricTensor<2, 2> on_y =
          point_load_stress(radius, thickness, load, Point<2>(0., rhos[i] * radius));
      const SymmetricTensor<2, 2> on_x =
          point_load_stress(radius, thickness, load, Point<2>(rhos[i] * radius, 0.));
      EXPECT_NEAR(on_y[0][0] / s0, 1., printed);
      EXPECT_NEAR(on_y[1][1] / s0, loaded_axial[i], printed);
      EXPECT_NEAR(on_x[0][0] / s0, horizontal_transverse[i], printed);
      EXPECT_NEAR(on_x[1][1] / s0, horizontal_axial[i], printed);
    }

  for (int i = -19; i <= 19; ++i)
    {
      const double                rho  = 0.05 * i;
      const double                rho2 = rho * rho;
      const SymmetricTensor<2, 2> on_y =
          point_load_stress(radius, thickness, load, Point<2>(0., rho * radius));
      const SymmetricTensor<2, 2> on_x =
          point_load_stress(radius, thickness, load, Point<2>(rho * radius, 0.));
      EXPECT_NEAR(on_y[0][0], s0, 1e-13 * s0); // uniform on the loaded diameter
      EXPECT_NEAR(on_y[1][1], -s0 * (4. / (1. - rho2) - 1.), 1e-12 * s0);
      EXPECT_NEAR(on_y[0][1], 0., 1e-13 * s0);
      EXPECT_NEAR(on_x[0][0], s0 * std::pow((1. - rho2) / (1. + rho2), 2), 1e-13 * s0);
      EXPECT_NEAR(on_x[1][1], s0 * (1. - 4. / ((1. + rho2) * (1. + rho2))), 1e-13 * s0);
      EXPECT_NEAR(on_x[0][1], 0., 1e-13 * s0);
    }
  // traction-free rim away from the load points: sigma . n = 0
  for (const double theta : {0.3, 1., M_PI / 2., 2.5})
    {
      const Point<2>              x        = polar_point(1., theta);
      const SymmetricTensor<2, 2> s        = point_load_stress(radius, thickness, load, x);
      const dealii::Tensor<1, 2>  traction = s * (x / radius);
      EXPECT_NEAR(traction.norm(), 0., 1e-12 * s0) << theta;
    }
}


TEST(Hondros, CentreFactorTable)
{
  // PHYSICS.md §5.5 second table (Hondros P).
  const double alphas[]     = {0.5, 1., 2.5, 5., 7.5, 10., 12.5, 15., 20., 30.};
  const double transverse[] = {0.99990, 0.99959, 0.99746, 0.98986, 0.97723,
                               0.95963, 0.93714, 0.90986, 0.84145, 0.65399};
  const double axial[]      = {-2.99990, -2.99959, -2.99746, -2.98986, -2.97723,
                               -2.95963, -2.93714, -2.90986, -2.84145, -2.65399};
  const double printed      = 5e-6 + 1e-12;
  for (unsigned int i = 0; i < 10; ++i)
    {
      const Hondros        h      = disk(alphas[i]);
      const double         s0     = h.sigma0();
      const DiameterStress centre = h.centre_stress();
      EXPECT_NEAR(centre.transverse / s0, transverse[i], printed) << alphas[i];
      EXPECT_NEAR(centre.axial / s0, axial[i], printed) << alphas[i];
      // same as the closed forms and the series at rho = 0
      EXPECT_NEAR(h.loaded_diameter_stress(0.).transverse, centre.transverse, 1e-14 * s0);
      EXPECT_NEAR(h.horizontal_diameter_stress(0.).axial, centre.axial, 1e-14 * s0);
      const SymmetricTensor<2, 2> series = h.stress(Point<2>());
      EXPECT_NEAR(series[0][0], centre.transverse, 1e-13 * s0);
      EXPECT_NEAR(series[1][1], centre.axial, 1e-13 * s0);
      EXPECT_NEAR(series[0][1], 0., 1e-13 * s0);
      // small-arc expansion sigma_bb(0) = sigma0 (1 - 4 alpha^2/3 + 4 alpha^4/15 - ...)
      // (PHYSICS.md §5.3 prints 2 alpha^2/3; sin(2a)/a - 1 = 1 - 4a^2/3 + ... and
      // the table, e.g. 0.98986 at 5 deg, confirm 4/3).
      const double a = alphas[i] * degree;
      if (alphas[i] <= 5.)
        {
          EXPECT_NEAR(centre.transverse / s0, 1. - 4. * a * a / 3., 0.3 * std::pow(a, 4));
        }
    }
}


TEST(Hondros, PointLoadLimitAtSmallArc)
{
  // Hondros with alpha = 0.2 deg against the point-load field with the same P.
  // The difference is the O(alpha^2) effect of spreading the load over the arc;
  // it grows towards the load points like (alpha R / distance)^2, largest on
  // the loaded diameter. Measured maxima over circles (units sigma0):
  //   rho = 0.2: 2.2e-5, 0.4: 5.1e-5, 0.5: 9.1e-5, 0.6: 1.9e-4, 0.8: 1.75e-3.
  // PHYSICS.md §5.4 states ~1e-5 (rho <= 0.6) and 1e-4 (rho = 0.8); that holds
  // only away from the load axis, so the bounds below follow the measurement,
  // and the second-order convergence in alpha is checked separately.
  const double  alpha = 0.2 * degree;
  const Hondros h     = disk(0.2);
  const double  s0    = h.sigma0();
  for (const double rho : {0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8})
    for (int k = 0; k < 24; ++k)
      {
        const double   theta = k * M_PI / 12. + 0.1; // off both diameters
        const Point<2> x     = polar_point(rho, theta);
        const double   difference =
            max_abs_difference(h.stress(x), point_load_stress(radius, thickness, load, x));
        const double bound = rho <= 0.4 ? 1e-4 : 2e-3;
        EXPECT_LT(difference, bound * s0) << rho << " " << theta;
      }
  // On the diameters, the closed forms.
  for (const double rho : {0.2, 0.4, 0.6, 0.8})
    {
      const DiameterStress        h_y = h.loaded_diameter_stress(rho);
      const SymmetricTensor<2, 2> p_y =
          point_load_stress(radius, thickness, load, Point<2>(0., rho * radius));
      const DiameterStress        h_x = h.horizontal_diameter_stress(rho);
      const SymmetricTensor<2, 2> p_x =
          point_load_stress(radius, thickness, load, Point<2>(rho * radius, 0.));
      const double bound = rho <= 0.4 ? 1e-4 : 2e-3;
      EXPECT_NEAR(h_y.transverse, p_y[0][0], bound * s0);
      EXPECT_NEAR(h_y.axial, p_y[1][1], bound * s0);
      EXPECT_NEAR(h_x.transverse, p_x[0][0], 1e-4 * s0);
      EXPECT_NEAR(h_x.axial, p_x[1][1], 1e-4 * s0);
    }

  // Halving alpha divides the difference by 4 (leading error ~ alpha^2).
  const Hondros half = Hondros::from_load(radius, thickness, 0.5 * alpha, load);
  for (const double rho : {0.6, 0.8})
    for (const double theta : {0., 0.3, 0.8})
      {
        const Point<2>              x     = polar_point(rho, theta);
        const SymmetricTensor<2, 2> exact = point_load_stress(radius, thickness, load, x);
        const double                ratio =
            max_abs_difference(h.stress(x), exact) / max_abs_difference(half.stress(x), exact);
        EXPECT_NEAR(ratio, 4., 0.05) << rho << " " << theta;
      }
}


TEST(Hondros, Symmetry)
{
  const Hondros h  = disk(7.5);
  const double  s0 = h.sigma0();
  for (const double rho : {0.3, 0.7, 0.9})
    for (const double theta : {0.05, 0.4, 1.1})
      {
        const Point<2>              x        = polar_point(rho, theta);
        const SymmetricTensor<2, 2> s        = h.stress(x);
        const SymmetricTensor<2, 2> mirror_x = h.stress(Point<2>(-x[0], x[1]));
        const SymmetricTensor<2, 2> mirror_y = h.stress(Point<2>(x[0], -x[1]));
        const SymmetricTensor<2, 2> rotated  = h.stress(Point<2>(-x[0], -x[1]));
        // normal components even, shear odd in each coordinate
        for (const SymmetricTensor<2, 2> *m : {&mirror_x, &mirror_y})
          {
            EXPECT_NEAR((*m)[0][0], s[0][0], 1e-12 * s0);
            EXPECT_NEAR((*m)[1][1], s[1][1], 1e-12 * s0);
            EXPECT_NEAR((*m)[0][1], -s[0][1], 1e-12 * s0);
          }
        EXPECT_NEAR(max_abs_difference(rotated, s), 0., 1e-12 * s0);
        // shear does not vanish off the diameters
        EXPECT_GT(std::abs(s[0][1]), 1e-3 * s0);
        // polar components agree with the Cartesian ones
        const PolarStress          polar = h.polar_stress(x);
        const dealii::Tensor<1, 2> e_r   = x / x.norm();
        dealii::Tensor<1, 2>       e_theta; // theta grows from +y towards +x
        e_theta[0] = e_r[1];
        e_theta[1] = -e_r[0];
        EXPECT_NEAR(e_r * (s * e_r), polar.rr, 1e-12 * s0);
        EXPECT_NEAR(e_theta * (s * e_theta), polar.theta, 1e-12 * s0);
        EXPECT_NEAR(e_r * (s * e_theta), polar.r_theta, 1e-12 * s0);
      }
}


TEST(Hondros, EquilibriumByFiniteDifferences)
{
  // div sigma = 0 (no body force): fourth-order central differences.
  const Hondros h     = disk(10.);
  const double  s0    = h.sigma0();
  const double  step  = 1e-3 * radius;
  const auto    d_dxi = [&](const Point<2> &x, const unsigned int direction) {
    dealii::Tensor<1, 2> e;
    e[direction] = step;
    const SymmetricTensor<2, 2> d =
        (8. * (h.stress(x + e) - h.stress(x - e)) - (h.stress(x + 2. * e) - h.stress(x - 2. * e))) /
        (12. * step);
    return d;
  };
  for (const double rho : {0.2, 0.5, 0.8})
    for (const double theta : {0.3, 1.2, 2.2})
      {
        const Point<2>              x    = polar_point(rho, theta);
        const SymmetricTensor<2, 2> d_dx = d_dxi(x, 0), d_dy = d_dxi(x, 1);
        const double                div_x = d_dx[0][0] + d_dy[0][1];
        const double                div_y = d_dx[0][1] + d_dy[1][1];
        EXPECT_NEAR(div_x * radius / s0, 0., 1e-6) << rho << " " << theta;
        EXPECT_NEAR(div_y * radius / s0, 0., 1e-6) << rho << " " << theta;
        // the individual gradients are O(sigma0/R): the check is not void
        EXPECT_GT(std::abs(d_dy[1][1]) * radius / s0, 1e-2);
      }
}


TEST(Hondros, TractionFreeRimOutsideTheArc)
{
  // At rho = 0.999 sigma_rr and sigma_r_theta are O(1 - rho) off the arcs,
  // and the series needs ~1.7e4 terms.
  const Hondros h  = disk(10.);
  const double  s0 = h.sigma0();
  for (const double theta_degrees : {20., 45., 90., 120., 160.})
    {
      const double      theta = theta_degrees * degree;
      const PolarStress near  = h.polar_stress(polar_point(0.999, theta));
      const PolarStress far   = h.polar_stress(polar_point(0.99, theta));
      EXPECT_LT(std::abs(near.rr), 2e-2 * s0) << theta_degrees;
      EXPECT_LT(std::abs(near.r_theta), 2e-2 * s0) << theta_degrees;
      // linear decay to zero at the rim
      EXPECT_LT(std::abs(near.rr), 0.15 * std::abs(far.rr) + 1e-9 * s0) << theta_degrees;
      EXPECT_LT(std::abs(near.r_theta), 0.15 * std::abs(far.r_theta) + 1e-9 * s0) << theta_degrees;
    }
  // Under the arc sigma_rr -> -p.
  const PolarStress under = h.polar_stress(polar_point(0.999, 3. * degree));
  EXPECT_NEAR(under.rr / h.arc_pressure(), -1., 2e-2);
  EXPECT_NEAR(under.r_theta / h.arc_pressure(), 0., 2e-2);
}


TEST(Hondros, SeriesTermCountAndRimFailure)
{
  EXPECT_EQ(Hondros::n_series_terms(0.), 1u);
  EXPECT_LE(Hondros::n_series_terms(0.5), 25u);
  EXPECT_LE(Hondros::n_series_terms(0.95), 600u);
  EXPECT_EQ(Hondros::n_series_terms(1.), std::numeric_limits<unsigned int>::max());

  const Hondros h = disk(10.);
  // the series converges only conditionally on the rim
  EXPECT_THROW(h.stress(polar_point(1., 0.5)), dealii::ExceptionBase);
  // about 1.8e5 terms would be needed at rho = 0.9999, over the default cap
  EXPECT_THROW(h.stress(polar_point(0.9999, 0.5)), dealii::ExceptionBase);
  EXPECT_THROW(h.stress(polar_point(0.9, 0.5), 1e-12, 10), dealii::ExceptionBase);
  EXPECT_NO_THROW(h.stress(polar_point(0.9, 0.5), 1e-6, 100));
}


TEST(Hondros, BadInputThrows)
{
  const double a = 10. * degree;
  EXPECT_THROW(Hondros::from_load(0., thickness, a, load), dealii::ExceptionBase);
  EXPECT_THROW(Hondros::from_load(-radius, thickness, a, load), dealii::ExceptionBase);
  EXPECT_THROW(Hondros::from_load(radius, 0., a, load), dealii::ExceptionBase);
  EXPECT_THROW(Hondros::from_load(radius, thickness, 0., load), dealii::ExceptionBase);
  EXPECT_THROW(Hondros::from_load(radius, thickness, -a, load), dealii::ExceptionBase);
  EXPECT_THROW(Hondros::from_load(radius, thickness, M_PI / 2., load), dealii::ExceptionBase);
  EXPECT_THROW(Hondros::from_load(radius, thickness, a, 0.), dealii::ExceptionBase);
  EXPECT_THROW(Hondros::from_load(radius, thickness, a, std::nan("")), dealii::ExceptionBase);
  EXPECT_THROW(Hondros::from_arc_pressure(radius, thickness, a, -1e6), dealii::ExceptionBase);
  EXPECT_THROW(Hondros::from_arc_pressure(radius, std::numeric_limits<double>::infinity(), a, 1e6),
               dealii::ExceptionBase);

  const Hondros h = disk(10.);
  EXPECT_THROW(h.stress(Point<2>(0.02, 0.02)), dealii::ExceptionBase); // r = 1.13 R
  EXPECT_THROW(h.stress(Point<2>(0., 0.), 0.), dealii::ExceptionBase);
  EXPECT_THROW(h.loaded_diameter_stress(1.01), dealii::ExceptionBase);
  EXPECT_THROW(h.horizontal_diameter_stress(-1.01), dealii::ExceptionBase);
  EXPECT_THROW(h.horizontal_extension(0., 0.25, PlaneModel::plane_stress), dealii::ExceptionBase);
  EXPECT_THROW(h.loaded_diameter_shortening(30e9, 0.5, PlaneModel::plane_strain),
               dealii::ExceptionBase);
  EXPECT_THROW(h.loaded_diameter_shortening(30e9, -1., PlaneModel::plane_stress),
               dealii::ExceptionBase);

  EXPECT_THROW(point_load_stress(radius, thickness, load, Point<2>(0., radius)),
               dealii::ExceptionBase);
  EXPECT_THROW(point_load_stress(radius, thickness, load, Point<2>(0.03, 0.)),
               dealii::ExceptionBase);
  EXPECT_THROW(point_load_stress(radius, thickness, -load, Point<2>()), dealii::ExceptionBase);
  EXPECT_THROW(
      point_load_horizontal_extension(thickness, load, 30e9, 0.6, PlaneModel::plane_stress),
      dealii::ExceptionBase);

  // The message names the quantity and its value.
  try
    {
      Hondros::from_load(radius, thickness, 2., load);
      FAIL() << "no exception";
    }
  catch (const std::exception &e)
    {
      const std::string what = e.what();
      EXPECT_NE(what.find("half-angle"), std::string::npos) << what;
      EXPECT_NE(what.find("is 2 rad"), std::string::npos) << what;
    }
}


TEST(Hondros, DiametralDeformationTable)
{
  // PHYSICS.md §5.7, nu = 0.25, in units of P/(E t) with the Hondros P.
  // Delta D_h printed to 4 decimals, Delta D_v to 3.
  const double E = 30e9, nu = 0.25, unit = load / (E * thickness);
  const double alphas[]   = {2.5, 5., 10., 15.};
  const double stress_h[] = {0.5227, 0.5210, 0.5141, 0.5027};
  // 10 deg: PHYSICS.md prints 3.152, the integral is 3.151484 (two independent
  // quadratures agree to 1e-12), i.e. 3.151 when rounded once; the printed value
  // looks double-rounded (3.1515 -> 3.152). The correctly rounded value is used.
  const double stress_v[] = {4.885, 4.015, 3.151, 2.650};
  const double strain_h[] = {0.5681, 0.5664, 0.5597, 0.5485};
  const double strain_v[] = {4.578, 3.760, 2.948, 2.474};
  for (unsigned int i = 0; i < 4; ++i)
    {
      const Hondros h = disk(alphas[i]);
      EXPECT_NEAR(h.horizontal_extension(E, nu, PlaneModel::plane_stress) / unit, stress_h[i], 5e-5)
          << alphas[i];
      EXPECT_NEAR(h.loaded_diameter_shortening(E, nu, PlaneModel::plane_stress) / unit, stress_v[i],
                  5e-4)
          << alphas[i];
      EXPECT_NEAR(h.horizontal_extension(E, nu, PlaneModel::plane_strain) / unit, strain_h[i], 5e-5)
          << alphas[i];
      EXPECT_NEAR(h.loaded_diameter_shortening(E, nu, PlaneModel::plane_strain) / unit, strain_v[i],
                  5e-4)
          << alphas[i];
    }
  EXPECT_NEAR(disk(10.).loaded_diameter_shortening(E, nu, PlaneModel::plane_stress) / unit,
              3.1514843, 1e-7);

  // Independent of R at fixed P/(E t).
  const Hondros large = Hondros::from_load(10. * radius, thickness, 10. * degree, load);
  EXPECT_NEAR(large.loaded_diameter_shortening(E, nu, PlaneModel::plane_stress) / unit, 3.1514843,
              1e-7);
}


TEST(Hondros, DiametralDeformationPointLoadLimit)
{
  const double E = 30e9, unit = load / (E * thickness);
  for (const double nu : {0., 0.25, 0.4})
    {
      // P/(pi E t) (4 - pi + pi nu) = P/(E t) (0.2732 + nu)
      EXPECT_NEAR(
          point_load_horizontal_extension(thickness, load, E, nu, PlaneModel::plane_stress) / unit,
          (4. - M_PI) / M_PI + nu, 1e-14);
      EXPECT_NEAR(
          point_load_horizontal_extension(thickness, load, E, nu, PlaneModel::plane_stress) / unit,
          0.2732 + nu, 1e-4);
      // plane strain: E -> E/(1 - nu^2), nu -> nu/(1 - nu)
      EXPECT_NEAR(
          point_load_horizontal_extension(thickness, load, E, nu, PlaneModel::plane_strain) / unit,
          (1. - nu * nu) * ((4. - M_PI) / M_PI + nu / (1. - nu)), 1e-14);

      // Hondros tends to it as alpha -> 0 (difference O(alpha^2)).
      const Hondros h = disk(0.1);
      for (const PlaneModel model : {PlaneModel::plane_stress, PlaneModel::plane_strain})
        EXPECT_NEAR(h.horizontal_extension(E, nu, model),
                    point_load_horizontal_extension(thickness, load, E, nu, model), 1e-5 * unit);
    }

  // Delta D_v diverges like (4/pi) ln(1/alpha) P/(E t): the slope against
  // ln(1/alpha) between alpha and alpha/2 tends to 4/pi with an O(alpha) error
  // (-2.3e-3 from 0.5 to 0.25 deg, -2.9e-4 from 0.0625 to 0.03125 deg).
  const double nu    = 0.25;
  const double slope = (disk(0.03125).loaded_diameter_shortening(E, nu, PlaneModel::plane_stress) -
                        disk(0.0625).loaded_diameter_shortening(E, nu, PlaneModel::plane_stress)) /
                       (unit * std::log(2.));
  EXPECT_NEAR(slope, 4. / M_PI, 5e-4);
}

// The mean over a measurement circle (what a particle model measures): a small circle gives the
// point value; the first invariant sigma_xx + sigma_yy is harmonic in plane elasticity, so its mean
// over any circle inside the disk equals its value at the centre (mean-value property), which
// checks the quadrature independently of the series; the individual components are not harmonic
// and their means differ from the point values.
TEST(Hondros, CircleAverageObeysTheMeanValuePropertyOfTheFirstInvariant)
{
  const double R = 0.025, t = 0.01, alpha = 0.15, P = 1e4;
  const auto   h = FEM::Analytical::Hondros::from_load(R, t, alpha, P);
  const auto   c = h.centre_stress();
  const auto   tiny = FEM::Analytical::circle_average_stress(h, dealii::Point<2>(), 1e-4 * R);
  EXPECT_NEAR(tiny.transverse / c.transverse, 1., 1e-6);
  EXPECT_NEAR(tiny.axial / c.axial, 1., 1e-6);
  for (const auto &[x, y, r] : {std::array<double, 3>{0., 0., 0.3}, std::array<double, 3>{0.3, 0.2, 0.3},
                                std::array<double, 3>{0., 0.55, 0.25}})
    {
      const dealii::Point<2> centre(x * R, y * R);
      const auto             mean  = FEM::Analytical::circle_average_stress(h, centre, r * R);
      const auto             point = h.stress(centre);
      EXPECT_NEAR(mean.transverse + mean.axial, point[0][0] + point[1][1], 1e-9 * h.arc_pressure())
        << "circle at (" << x << ", " << y << ") R, radius " << r << " R";
    }
  // the components alone are not harmonic: over a 0.3 R circle the mean of sigma_yy differs from
  // its centre value (by more than the quadrature error above)
  const auto mean = FEM::Analytical::circle_average_stress(h, dealii::Point<2>(), 0.3 * R);
  EXPECT_GT(std::abs(mean.axial - c.axial), 1e-3 * std::abs(c.axial));
  EXPECT_THROW(FEM::Analytical::circle_average_stress(h, dealii::Point<2>(0., 0.8 * R), 0.3 * R),
               dealii::ExceptionBase);
}
