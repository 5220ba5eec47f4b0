#include <dem/contact_law.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <type_traits>

using namespace DEM;

namespace
{
  constexpr double infinity = std::numeric_limits<double>::infinity();

  template <int dim>
  Vector<dim>
  unit_vector(const unsigned int i)
  {
    Vector<dim> v;
    v[i] = 1.;
    return v;
  }

  /** Unit normal not aligned with an axis: (0.6, 0.8) in 2D, (0.6, 0, 0.8) in 3D. */
  template <int dim>
  Vector<dim>
  oblique_normal()
  {
    Vector<dim> n;
    n[0]       = 0.6;
    n[dim - 1] = 0.8;
    return n;
  }

  /** In-plane unit tangent for oblique_normal(). */
  template <int dim>
  Vector<dim>
  oblique_tangent()
  {
    Vector<dim> t;
    t[0]       = -0.8;
    t[dim - 1] = 0.6;
    return t;
  }

  /** K_n = 1e8 N/m, K_s = 4e7 N/m (kappa = 2.5). */
  ContactStiffness
  test_stiffness()
  {
    ContactStiffness k;
    k.normal = 1e8;
    k.shear  = 4e7;
    return k;
  }
} // namespace

template <typename T>
class ContactLaw : public ::testing::Test
{};
using Dimensions = ::testing::Types<std::integral_constant<int, 2>, std::integral_constant<int, 3>>;
TYPED_TEST_SUITE(ContactLaw, Dimensions);


TEST(ContactStiffness, ThreeDimensionalSeedFormula)
{
  ContactMaterial m;
  m.contact_modulus = 50e9;
  m.stiffness_ratio = 2.5;
  // equal radii: K_n = 2 R E_c
  const ContactStiffness equal = contact_stiffness<3>(m, 1e-3, 1e-3, 0.);
  EXPECT_NEAR(equal.normal, 1e8, 1e-6);
  EXPECT_NEAR(equal.shear, 4e7, 1e-6);
  // 4 R_A R_B/(R_A+R_B) E_c = 4 (3e-6/4e-3) 50e9 = 1.5e8, symmetric in A and B
  EXPECT_NEAR(contact_stiffness<3>(m, 1e-3, 3e-3, 0.).normal, 1.5e8, 1e-6);
  EXPECT_NEAR(contact_stiffness<3>(m, 3e-3, 1e-3, 0.).normal, 1.5e8, 1e-6);
  // wall: 4 R_A E_c, the limit of a huge second sphere
  const ContactStiffness wall = contact_stiffness<3>(m, 1e-3, infinity, 0.);
  EXPECT_NEAR(wall.normal, 2e8, 1e-6);
  EXPECT_NEAR(wall.shear, 2e8 / 2.5, 1e-6);
  EXPECT_NEAR(contact_stiffness<3>(m, 1e-3, 1e3, 0.).normal, 2e8, 2e8 * 1e-5);
  EXPECT_NE(std::string(contact_stiffness_convention<3>()).find("4 R_A R_B"), std::string::npos);
}

TEST(ContactStiffness, TwoDimensionalPfc5Form)
{
  ContactMaterial m;
  m.contact_modulus = 50e9;
  m.stiffness_ratio = 2.;
  const double t    = 0.02;
  // equal radii: 2 R t E/(2R) = t E = 1e9, independent of R
  EXPECT_NEAR(contact_stiffness<2>(m, 1e-3, 1e-3, t).normal, 1e9, 1e-3);
  EXPECT_NEAR(contact_stiffness<2>(m, 1e-2, 1e-2, t).normal, 1e9, 1e-3);
  EXPECT_NEAR(contact_stiffness<2>(m, 1e-3, 1e-3, t).shear, 5e8, 1e-3);
  // unequal: 2 (1e-3) t E/(4e-3) = t E/2
  EXPECT_NEAR(contact_stiffness<2>(m, 1e-3, 3e-3, t).normal, 5e8, 1e-3);
  EXPECT_NEAR(contact_stiffness<2>(m, 3e-3, 1e-3, t).normal, 5e8, 1e-3);
  // wall: 2 t E, finite (r = L = R_A)
  const ContactStiffness wall = contact_stiffness<2>(m, 1e-3, infinity, t);
  EXPECT_TRUE(std::isfinite(wall.normal));
  EXPECT_NEAR(wall.normal, 2e9, 1e-3);
  EXPECT_NEAR(wall.shear, 1e9, 1e-3);
  EXPECT_NE(std::string(contact_stiffness_convention<2>()).find("min(R_A,R_B)"), std::string::npos);
}

TYPED_TEST(ContactLaw, NoTensionResetsState)
{
  constexpr int          dim = TypeParam::value;
  PointContactState<dim> state;
  state.shear_force = 3. * oblique_tangent<dim>();
  for (const double gap : {1e-6, 0.})
    {
      const auto r = evaluate_point_contact<dim>(test_stiffness(), 0.5, gap, oblique_normal<dim>(),
                                                 1e-6 * oblique_tangent<dim>(), state);
      EXPECT_EQ(r.force.norm(), 0.);
      EXPECT_EQ(r.normal_force, 0.);
      EXPECT_FALSE(r.sliding);
      EXPECT_EQ(r.slip_work, 0.);
      EXPECT_EQ(state.shear_force.norm(), 0.);
    }
}

TYPED_TEST(ContactLaw, NormalForceIsStiffnessTimesGap)
{
  constexpr int          dim = TypeParam::value;
  PointContactState<dim> state;
  const Vector<dim>      n = oblique_normal<dim>();
  const auto r = evaluate_point_contact<dim>(test_stiffness(), 0.5, -1e-6, n, Vector<dim>(), state);
  // F_n = K_n g = -100 N (compression); the force on B pushes it away from A, along +n
  EXPECT_NEAR(r.normal_force, -100., 1e-12);
  EXPECT_NEAR((r.force - 100. * n).norm(), 0., 1e-12);
  EXPECT_FALSE(r.sliding);
}

TYPED_TEST(ContactLaw, ShearHistoryAccumulates)
{
  constexpr int          dim = TypeParam::value;
  PointContactState<dim> state;
  const Vector<dim>      n  = oblique_normal<dim>();
  const Vector<dim>      ds = 1e-6 * oblique_tangent<dim>();
  const double           mu = 10.; // limit 1000 N: no slip here
  evaluate_point_contact<dim>(test_stiffness(), mu, -1e-6, n, ds, state);
  auto r = evaluate_point_contact<dim>(test_stiffness(), mu, -1e-6, n, ds, state);
  // F_s = -K_s (2 ds) = -80 N along the tangent, opposing the relative motion of B
  EXPECT_NEAR((state.shear_force + 80. * oblique_tangent<dim>()).norm(), 0., 1e-10);
  EXPECT_NEAR((r.force - (100. * n - 80. * oblique_tangent<dim>())).norm(), 0., 1e-10);
  EXPECT_FALSE(r.sliding);
  EXPECT_EQ(r.slip_work, 0.);
  // moving back by one step leaves -K_s ds
  r = evaluate_point_contact<dim>(test_stiffness(), mu, -1e-6, n, -1. * ds, state);
  EXPECT_NEAR((state.shear_force + 40. * oblique_tangent<dim>()).norm(), 0., 1e-10);
}

TYPED_TEST(ContactLaw, FrictionLimitAndSlipWork)
{
  constexpr int          dim = TypeParam::value;
  PointContactState<dim> state;
  const Vector<dim>      n  = oblique_normal<dim>();
  const Vector<dim>      t  = oblique_tangent<dim>();
  const double           ks = test_stiffness().shear;
  // F_n = -100 N, mu = 0.5: limit 50 N.  Steps of 1, 1.25, 1 um: trial forces 40, 90, 90 N.
  auto r = evaluate_point_contact<dim>(test_stiffness(), 0.5, -1e-6, n, 1e-6 * t, state);
  EXPECT_FALSE(r.sliding);
  r = evaluate_point_contact<dim>(test_stiffness(), 0.5, -1e-6, n, 1.25e-6 * t, state);
  EXPECT_TRUE(r.sliding);
  EXPECT_NEAR((state.shear_force + 50. * t).norm(), 0., 1e-10);
  // elastic up to 50 N, then slips (90 - 50)/K_s = 1 um at 50 N
  EXPECT_NEAR(r.slip_work, 50. * 40. / ks, 1e-15);
  r = evaluate_point_contact<dim>(test_stiffness(), 0.5, -1e-6, n, 1e-6 * t, state);
  EXPECT_TRUE(r.sliding);
  EXPECT_NEAR(r.slip_work, 50. * 1e-6, 1e-15); // steady sliding: mu |F_n| ds
  // shear work 1/2 50 (50/K_s) + 50 (3.25e-6 - 50/K_s) = stored 1/2 50^2/K_s + slip work
  const double work = 0.5 * 50. * (50. / ks) + 50. * (3.25e-6 - 50. / ks);
  EXPECT_NEAR(work - stored_energy<dim>(test_stiffness(), 0., state), 50. * 40. / ks + 50e-6, 1e-15);
}

TYPED_TEST(ContactLaw, SlipWorkWhenTheNormalForceDrops)
{
  constexpr int          dim = TypeParam::value;
  PointContactState<dim> state;
  const Vector<dim>      n = oblique_normal<dim>();
  const Vector<dim>      t = oblique_tangent<dim>();
  // slide at 50 N (F_n = -100 N), then halve the overlap without shear motion:
  // the force must follow the limit down to 25 N, and with no work done the
  // whole drop of stored shear energy, (50^2 - 25^2)/(2 K_s), is dissipated.
  evaluate_point_contact<dim>(test_stiffness(), 0.5, -1e-6, n, 2e-6 * t, state);
  const auto r = evaluate_point_contact<dim>(test_stiffness(), 0.5, -0.5e-6, n, Vector<dim>(), state);
  EXPECT_TRUE(r.sliding);
  EXPECT_NEAR((state.shear_force + 25. * t).norm(), 0., 1e-10);
  EXPECT_NEAR(r.slip_work, (50. * 50. - 25. * 25.) / (2. * test_stiffness().shear), 1e-15);
}

TYPED_TEST(ContactLaw, RotateIntoPlaneKeepsMagnitude)
{
  constexpr int     dim = TypeParam::value;
  Vector<dim>       v;
  for (unsigned int i = 0; i < dim; ++i)
    v[i] = 1. + i;
  const Vector<dim> n = oblique_normal<dim>();
  for (const double spin : {0., 0.3})
    {
      const Vector<dim> w = rotate_into_plane<dim>(v, n, spin);
      EXPECT_NEAR(w * n, 0., 1e-14);
      EXPECT_NEAR(w.norm(), v.norm(), 1e-14);
    }
  // 2D: in-plane rotation has nothing to follow, the spin is ignored
  if constexpr (dim == 2)
    {
      EXPECT_NEAR((rotate_into_plane<dim>(v, n, 0.3) - rotate_into_plane<dim>(v, n, 0.)).norm(), 0., 1e-15);
    }
  // nothing left in the plane: zero, not NaN
  EXPECT_EQ(rotate_into_plane<dim>(2. * n, n, 0.1).norm(), 0.);
  EXPECT_EQ(rotate_into_plane<dim>(Vector<dim>(), n, 0.1).norm(), 0.);
}

TEST(RotateIntoPlane, SpinAboutTheNormalIn3D)
{
  // e_x rotated about e_z by +pi/2 is e_y (right-hand rule); a vector with an
  // e_z part is first projected (e_x + e_z -> sqrt 2 e_x) and then rotated
  const Vector<3> ez = unit_vector<3>(2);
  const Vector<3> w  = rotate_into_plane<3>(unit_vector<3>(0), ez, M_PI / 2.);
  EXPECT_NEAR((w - unit_vector<3>(1)).norm(), 0., 1e-15);
  const Vector<3> u = rotate_into_plane<3>(unit_vector<3>(0) + ez, ez, M_PI / 6.);
  EXPECT_NEAR(u[0], std::sqrt(2.) * std::cos(M_PI / 6.), 1e-15);
  EXPECT_NEAR(u[1], std::sqrt(2.) * std::sin(M_PI / 6.), 1e-15);
  EXPECT_NEAR(u[2], 0., 1e-15);
}

TYPED_TEST(ContactLaw, StoredEnergy)
{
  constexpr int          dim = TypeParam::value;
  PointContactState<dim> state;
  state.shear_force = 50. * oblique_tangent<dim>();
  // 100^2/(2 1e8) + 50^2/(2 4e7)
  EXPECT_NEAR(stored_energy<dim>(test_stiffness(), -100., state), 5e-5 + 3.125e-5, 1e-18);
}
