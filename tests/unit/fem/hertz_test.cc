// Hertz line contact of the disk on a platen, examples of PHYSICS.md §5.9.
#include <deal.II/base/exceptions.h>

#include <fem/analytical/hertz.h>

#include <gtest/gtest.h>

#include <cmath>

using namespace FEM::Analytical;

namespace
{
  constexpr double degree   = M_PI / 180.;
  constexpr double diameter = 0.05; // m
  constexpr double radius   = 0.5 * diameter;

  /** Load per thickness at which the nominal stress 2P/(pi D t) equals T0:
   *  q = P/t = pi D T0 / 2 (785.4 kN/m for D = 50 mm, T0 = 10 MPa). */
  double
  splitting_load_per_thickness(const double tensile_strength)
  {
    return M_PI * diameter * tensile_strength / 2.;
  }
} // namespace


TEST(Hertz, Compliance)
{
  EXPECT_DOUBLE_EQ(line_contact_compliance(200e9, 0.3, PlaneModel::plane_strain), 0.91 / 200e9);
  EXPECT_DOUBLE_EQ(line_contact_compliance(30e9, 0.25, PlaneModel::plane_stress), 1. / 30e9);
}


TEST(Hertz, RockOnSteelExample)
{
  // Rock 30 GPa / 0.25 (plane strain) on steel 200 GPa / 0.3, T0 = 10 MPa,
  // D = 50 mm: q = pi D T0/2 = 785398 N/m (e.g. P = 15.7 kN for t = 20 mm).
  const double q = splitting_load_per_thickness(10e6);
  EXPECT_NEAR(q, 785398.16, 0.01);
  const double k = line_contact_compliance(30e9, 0.25, PlaneModel::plane_strain) +
                   line_contact_compliance(200e9, 0.3, PlaneModel::plane_strain);
  const HertzLineContact contact = hertz_line_contact(q, radius, k);
  // By hand (Johnson 1985, 4.3: b = sqrt(4 q R / (pi E*)), p0 = 2 q / (pi b)):
  // 1/E* = 0.9375/30e9 + 0.91/200e9 = 3.125e-11 + 0.455e-11 = 3.58e-11 1/Pa; with
  // q = pi D T0 / 2, 4 q R / pi = 2 D T0 R = 2 x 0.05 x 1e7 x 0.025 = 25000 N/m,
  // so b^2 = 25000 x 3.58e-11 = 8.95e-7 m^2, b = 0.946044 mm; p0 = 2q/(pi b) =
  // D T0 / b = 5e5 / 0.946044e-3 = 528.516 MPa; alpha = asin(b/R) =
  // asin(0.0378418) = 2.16869 deg.  Tolerances: the last printed digit.  (This
  // replaces p0 = sqrt(q E*/(pi R)) and pi b p0 / 2 = q checked to 1e-9: the
  // code's own algebra, true of any b.)
  EXPECT_NEAR(contact.half_width, 0.946044e-3, 0.000001e-3);
  EXPECT_NEAR(contact.peak_pressure, 528.516e6, 0.001e6);
  EXPECT_NEAR(contact.half_angle / degree, 2.16869, 0.00001);

  // Thin disk (plane stress, k = 1/E): a slightly wider contact.
  const HertzLineContact thin =
      hertz_line_contact(q, radius,
                         line_contact_compliance(30e9, 0.25, PlaneModel::plane_stress) +
                             line_contact_compliance(200e9, 0.3, PlaneModel::plane_strain));
  EXPECT_NEAR(thin.half_width, 0.973e-3, 0.0005e-3);
}


TEST(Hertz, OtherExamples)
{
  // Rock on a rock-like platen, both 30 GPa / 0.25: b = 1.25 mm, alpha = 2.9 deg.
  const double           q10  = splitting_load_per_thickness(10e6);
  const double           k    = 2. * line_contact_compliance(30e9, 0.25, PlaneModel::plane_strain);
  // By hand: 1/E* = 2 x 0.9375/30e9 = 6.25e-11 1/Pa, b^2 = 2 D T0 R / E* =
  // 25000 x 6.25e-11 = 1.5625e-6 m^2: b = 1.25 mm exactly, p0 = D T0 / b =
  // 5e5 / 1.25e-3 = 400 MPa, alpha = asin(0.05) = 2.86598 deg.
  const HertzLineContact soft = hertz_line_contact(q10, radius, k);
  EXPECT_NEAR(soft.half_width, 1.25e-3, 1e-12);
  EXPECT_NEAR(soft.peak_pressure, 400e6, 1e-3);
  EXPECT_NEAR(soft.half_angle / degree, 2.86598, 0.00001);

  // 60 GPa rock, T0 = 15 MPa, on steel: PHYSICS.md prints b = 0.88 mm,
  // alpha = 2.0 deg, p0 ~ 850 MPa without giving the rock's nu. With nu = 0.25
  // (as in the other examples) the formula gives b = 0.870 mm, p0 = 862 MPa;
  // the printed numbers match nu = 0.2 (b = 0.878 mm, p0 = 854 MPa).
  const double           q15     = splitting_load_per_thickness(15e6);
  const double           k_steel = line_contact_compliance(200e9, 0.3, PlaneModel::plane_strain);
  const HertzLineContact nu_02   = hertz_line_contact(
        q15, radius, line_contact_compliance(60e9, 0.2, PlaneModel::plane_strain) + k_steel);
  EXPECT_NEAR(nu_02.half_width, 0.88e-3, 0.005e-3);
  EXPECT_NEAR(nu_02.half_angle / degree, 2.0, 0.05);
  EXPECT_NEAR(nu_02.peak_pressure, 850e6, 10e6);
  const HertzLineContact nu_025 = hertz_line_contact(
      q15, radius, line_contact_compliance(60e9, 0.25, PlaneModel::plane_strain) + k_steel);
  EXPECT_NEAR(nu_025.half_width, 0.8698e-3, 0.00005e-3);
  EXPECT_NEAR(nu_025.peak_pressure, 862.3e6, 0.1e6);
}


TEST(Hertz, BadInputThrows)
{
  EXPECT_THROW(hertz_line_contact(0., radius, 1e-11), dealii::ExceptionBase);
  EXPECT_THROW(hertz_line_contact(1e5, -radius, 1e-11), dealii::ExceptionBase);
  EXPECT_THROW(hertz_line_contact(1e5, radius, 0.), dealii::ExceptionBase);
  EXPECT_THROW(hertz_line_contact(1e12, radius, 1e-9), dealii::ExceptionBase); // b > R
  EXPECT_THROW(line_contact_compliance(-1., 0.25, PlaneModel::plane_strain), dealii::ExceptionBase);
  EXPECT_THROW(line_contact_compliance(30e9, 0.5, PlaneModel::plane_stress), dealii::ExceptionBase);
}
