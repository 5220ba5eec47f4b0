#include <dem/bond_law.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

using namespace DEM;

namespace
{
  constexpr double infinity  = std::numeric_limits<double>::infinity();
  constexpr double radius    = 0.5e-3; // m, both particles
  constexpr double thickness = 1e-3;   // m, 2D only
  // PHYSICS.md §2.2 example: E_bar = 50 GPa, R = 0.5 mm, sigma_c = 20 MPa, beta = 0.1
  constexpr double u_c = 0.4e-6; // m
  constexpr double u_f = 4.4e-6; // m

  BondMaterial
  test_material(const UnloadingRule rule = UnloadingRule::secant)
  {
    BondMaterial m;
    m.modulus           = 50e9;
    m.stiffness_ratio   = 2.5;
    m.radius_multiplier = 1.;
    m.tensile_strength  = 20e6;
    m.shear_strength    = 100e6;
    m.softening         = 0.1;
    m.moment_factor     = 1.;
    m.unloading         = rule;
    return m;
  }

  BondMaterial
  brittle_material()
  {
    BondMaterial m = test_material();
    m.softening    = infinity;
    return m;
  }

  template <int dim>
  Vector<dim>
  unit_vector(const unsigned int i)
  {
    Vector<dim> v;
    v[i] = 1.;
    return v;
  }

  /** (0.6, 0.8) in 2D, (0.6, 0, 0.8) in 3D, and an in-plane tangent. */
  template <int dim>
  Vector<dim>
  oblique_normal()
  {
    Vector<dim> n;
    n[0]       = 0.6;
    n[dim - 1] = 0.8;
    return n;
  }
  template <int dim>
  Vector<dim>
  oblique_tangent()
  {
    Vector<dim> t;
    t[0]       = -0.8;
    t[dim - 1] = 0.6;
    return t;
  }

  /** A bending rotation of size @p angle (about e_y in 3D, which is normal to oblique_normal()). */
  template <int dim>
  AngularVector<dim>
  bending_rotation(const double angle)
  {
    if constexpr (dim == 2)
      return angle;
    else
      return angle * unit_vector<3>(1);
  }

  /** One bond between two equal particles, driven step by step; tallies the
   *  normal work (trapezoid of T over the opening increments) and the dissipation. */
  template <int dim>
  struct Pull
  {
    explicit Pull(const BondMaterial &m)
      : material(m)
      , geometry(bond_geometry<dim>(m, radius, radius, thickness))
      , normal(oblique_normal<dim>())
    {}

    BondResponse<dim>
    step(const double              du,
         const Vector<dim> &       ds     = Vector<dim>(),
         const AngularVector<dim> &dtheta = AngularVector<dim>())
    {
      BondKinematics<dim> k;
      k.normal             = normal;
      k.normal_increment   = du;
      k.shear_increment    = ds;
      k.rotation_increment = dtheta;
      const BondResponse<dim> r = evaluate_bond<dim>(material, geometry, k, state);
      normal_work += 0.5 * (tension + r.tension) * du;
      tension = r.tension;
      dissipated += r.dissipated;
      min_dissipated = std::min(min_dissipated, r.dissipated);
      n_onsets += r.soft_onset ? 1 : 0;
      return r;
    }

    /** Move the opening to @p target in @p n equal steps; the last response. */
    BondResponse<dim>
    go_to(const double target, const unsigned int n = 4)
    {
      const double      du = (target - state.opening) / n;
      BondResponse<dim> r;
      for (unsigned int i = 0; i < n; ++i)
        r = step(du);
      return r;
    }

    double
    energy() const
    {
      return stored_energy<dim>(material, geometry, state, normal);
    }

    BondMaterial   material;
    BondGeometry   geometry;
    Vector<dim>    normal;
    BondState<dim> state;
    double         tension        = 0.;
    double         normal_work    = 0.;
    double         dissipated     = 0.;
    double         min_dissipated = 0.;
    unsigned int   n_onsets       = 0;
  };
} // namespace

template <typename T>
class BondLaw : public ::testing::Test
{};
using Dimensions = ::testing::Types<std::integral_constant<int, 2>, std::integral_constant<int, 3>>;
TYPED_TEST_SUITE(BondLaw, Dimensions);


TEST(BondGeometry, ThreeDimensional)
{
  const BondGeometry g = bond_geometry<3>(test_material(), radius, radius, thickness);
  // disk section R = 0.5 mm; k_bar_n = 50e9/1e-3 = 5e13 Pa/m, k_bar_s = 2e13 Pa/m
  const double A = M_PI * 0.25e-6, I = M_PI * 0.0625e-12 / 4., J = M_PI * 0.0625e-12 / 2.;
  EXPECT_DOUBLE_EQ(g.radius, 0.5e-3);
  EXPECT_DOUBLE_EQ(g.area, A);
  EXPECT_DOUBLE_EQ(g.inertia, I);
  EXPECT_DOUBLE_EQ(g.polar, J);
  EXPECT_DOUBLE_EQ(g.k_normal, 5e13 * A);
  EXPECT_DOUBLE_EQ(g.k_shear, 2e13 * A);
  EXPECT_DOUBLE_EQ(g.k_bending, 5e13 * I);
  EXPECT_DOUBLE_EQ(g.k_twist, 2e13 * J);
  EXPECT_DOUBLE_EQ(g.opening_at_onset, u_c);
  EXPECT_DOUBLE_EQ(g.opening_at_break, u_f);
  EXPECT_DOUBLE_EQ(g.max_tension, 20e6 * A); // 15.7 N
  // G_b = W_b/A = T_max u_f/(2A) = 44 J/m^2 (PHYSICS.md §2.2)
  EXPECT_NEAR(0.5 * g.max_tension * g.opening_at_break / g.area, 44., 1e-12);
}

TEST(BondGeometry, TwoDimensional)
{
  const BondGeometry g = bond_geometry<2>(test_material(), radius, radius, thickness);
  // section 2R x t = 1 mm x 1 mm; I = 2/3 R^3 t = 8.33e-14 m^4
  EXPECT_DOUBLE_EQ(g.area, 1e-6);
  EXPECT_DOUBLE_EQ(g.inertia, 2. / 3. * 1.25e-13);
  EXPECT_EQ(g.polar, 0.);
  EXPECT_DOUBLE_EQ(g.k_normal, 5e7);
  EXPECT_DOUBLE_EQ(g.k_shear, 2e7);
  EXPECT_DOUBLE_EQ(g.k_bending, 5e13 * 2. / 3. * 1.25e-13);
  EXPECT_EQ(g.k_twist, 0.);
  EXPECT_DOUBLE_EQ(g.max_tension, 20.);
  EXPECT_DOUBLE_EQ(g.opening_at_onset, u_c);
  EXPECT_DOUBLE_EQ(g.opening_at_break, u_f);
  EXPECT_NEAR(0.5 * g.max_tension * g.opening_at_break / g.area, 44., 1e-12);
  // PHYSICS.md §1.5 2D check: R/I = 3/(2 R^2 t) = 6e9 m^-3
  EXPECT_DOUBLE_EQ(g.radius / g.inertia, 6e9);
}

TEST(BondGeometry, UnequalRadiiMultiplierAndBrittle)
{
  BondMaterial m      = test_material();
  m.radius_multiplier = 0.8;
  // R_bar = 0.8 min(1, 2) mm; k_bar_n = 50e9/3e-3; u_c = 20e6 3e-3/50e9 = 1.2 um, u_f = 13.2 um
  const BondGeometry g3 = bond_geometry<3>(m, 2e-3, 1e-3, thickness);
  EXPECT_DOUBLE_EQ(g3.radius, 0.8e-3);
  EXPECT_DOUBLE_EQ(g3.area, M_PI * 0.64e-6);
  EXPECT_DOUBLE_EQ(g3.k_normal, 50e9 / 3e-3 * M_PI * 0.64e-6);
  EXPECT_DOUBLE_EQ(g3.opening_at_onset, 1.2e-6);
  EXPECT_DOUBLE_EQ(g3.opening_at_break, 13.2e-6);
  const BondGeometry g2 = bond_geometry<2>(m, 1e-3, 2e-3, thickness);
  EXPECT_DOUBLE_EQ(g2.area, 1.6e-6);
  EXPECT_DOUBLE_EQ(g2.k_shear, 50e9 / 3e-3 / 2.5 * 1.6e-6);
  // brittle: 1/beta = 0, u_f = u_c
  const BondGeometry gb = bond_geometry<3>(brittle_material(), radius, radius, thickness);
  EXPECT_EQ(gb.opening_at_break, gb.opening_at_onset);
}

TEST(EnvelopeTension, ElasticThenLinearSofteningToZero)
{
  const BondMaterial m = test_material();
  const BondGeometry g = bond_geometry<3>(m, radius, radius, thickness);
  const double       t = g.max_tension;
  EXPECT_EQ(envelope_tension(m, g, 0.), 0.);
  EXPECT_NEAR(envelope_tension(m, g, 0.5 * u_c), 0.5 * t, 1e-12 * t);
  EXPECT_NEAR(envelope_tension(m, g, u_c), t, 1e-12 * t);
  // T_max [1 - 0.1 (w - u_c)/u_c]: at 6 u_c half the peak, zero at u_f and beyond
  EXPECT_NEAR(envelope_tension(m, g, 6. * u_c), 0.5 * t, 1e-12 * t);
  EXPECT_NEAR(envelope_tension(m, g, u_f), 0., 1e-12 * t);
  EXPECT_EQ(envelope_tension(m, g, 2. * u_f), 0.);
  const BondMaterial b  = brittle_material();
  const BondGeometry gb = bond_geometry<3>(b, radius, radius, thickness);
  EXPECT_NEAR(envelope_tension(b, gb, u_c), t, 1e-12 * t);
  EXPECT_EQ(envelope_tension(b, gb, u_c * (1. + 1e-12)), 0.);
}

TYPED_TEST(BondLaw, ElasticStiffness)
{
  constexpr int dim = TypeParam::value;
  Pull<dim>     p(test_material());
  const double  kl = p.geometry.k_normal;
  auto          r  = p.step(0.25 * u_c);
  EXPECT_NEAR(r.tension, 0.25 * kl * u_c, 1e-12 * kl * u_c);
  // tension pulls B back toward A
  EXPECT_NEAR((r.force + r.tension * p.normal).norm(), 0., 1e-12 * kl * u_c);
  EXPECT_LT(r.force * p.normal, 0.);
  EXPECT_EQ(p.state.status, BondStatus::intact);
  EXPECT_EQ(r.dissipated, 0.);
  EXPECT_FALSE(r.soft_onset);
  EXPECT_NEAR(p.energy(), 0.5 * kl * 0.0625 * u_c * u_c, 1e-12 * kl * u_c * u_c);
  // compression has the same stiffness and pushes B away
  r = p.step(-0.75 * u_c);
  EXPECT_NEAR(r.tension, -0.5 * kl * u_c, 1e-12 * kl * u_c);
  EXPECT_GT(r.force * p.normal, 0.);
}

TYPED_TEST(BondLaw, OnsetAtMaxTension)
{
  constexpr int dim = TypeParam::value;
  Pull<dim>     p(test_material());
  const double  t_max = p.geometry.max_tension;
  auto          r     = p.step(u_c);
  EXPECT_NEAR(r.tension, 20e6 * p.geometry.area, 1e-12 * t_max); // T_max = sigma_c A
  EXPECT_FALSE(r.soft_onset);
  EXPECT_EQ(p.state.status, BondStatus::intact);
  r = p.step(0.01 * u_c);
  EXPECT_TRUE(r.soft_onset);
  EXPECT_EQ(p.state.status, BondStatus::softening);
  EXPECT_NEAR(r.tension, t_max * (1. - 0.1 * 0.01), 1e-12 * t_max);
  // once only: further loading, unloading and reloading past the old maximum
  p.step(0.1 * u_c);
  p.go_to(0.5 * u_c);
  p.go_to(3. * u_c);
  EXPECT_EQ(p.n_onsets, 1u);
  EXPECT_EQ(p.state.status, BondStatus::softening);
}

TYPED_TEST(BondLaw, SofteningSlope)
{
  constexpr int dim = TypeParam::value;
  Pull<dim>     p(test_material());
  const double  t1 = p.go_to(2. * u_c).tension;
  const double  t2 = p.go_to(3. * u_c).tension;
  EXPECT_NEAR(t1, 0.9 * p.geometry.max_tension, 1e-12 * p.geometry.max_tension);
  // dT/du = -beta k_l
  EXPECT_NEAR((t2 - t1) / u_c, -0.1 * p.geometry.k_normal, 1e-9 * p.geometry.k_normal);
}

TYPED_TEST(BondLaw, RemovedAtFullSeparation)
{
  constexpr int dim = TypeParam::value;
  for (const UnloadingRule rule : {UnloadingRule::secant, UnloadingRule::elastic})
    {
      Pull<dim> p(test_material(rule));
      auto      r = p.go_to(u_f * (1. - 1e-6), 50);
      EXPECT_FALSE(r.broke);
      EXPECT_EQ(p.state.status, BondStatus::softening);
      // T_env = beta k_l (u_f - u) > 0 just before
      EXPECT_NEAR(r.tension, 0.1 * p.geometry.k_normal * u_f * 1e-6, 1e-6 * p.geometry.k_normal * u_f * 1e-6);
      r = p.step(2e-6 * u_f);
      EXPECT_TRUE(r.broke);
      EXPECT_EQ(r.break_type, BondEventType::break_tensile);
      EXPECT_EQ(p.state.status, BondStatus::broken);
      EXPECT_EQ(r.tension, 0.);
      EXPECT_EQ(r.force.norm(), 0.);
      EXPECT_EQ(angular_norm(r.moment), 0.);
      EXPECT_EQ(p.energy(), 0.);
      // stays broken and carries nothing, in tension, compression, shear or rotation
      for (const double du : {1e-7, -1e-5})
        {
          r = p.step(du, 1e-6 * oblique_tangent<dim>(), bending_rotation<dim>(1e-3));
          EXPECT_FALSE(r.broke);
          EXPECT_EQ(r.force.norm(), 0.);
          EXPECT_EQ(angular_norm(r.moment), 0.);
          EXPECT_EQ(r.dissipated, 0.);
          EXPECT_EQ(p.state.status, BondStatus::broken);
        }
      // reaching u_f exactly is enough
      Pull<dim> q(test_material(rule));
      EXPECT_TRUE(q.step(u_f).broke);
    }
}

TYPED_TEST(BondLaw, DissipationOfMonotonicPull)
{
  constexpr int dim = TypeParam::value;
  for (const UnloadingRule rule : {UnloadingRule::secant, UnloadingRule::elastic})
    {
      Pull<dim>    p(test_material(rule));
      const double du = u_f / 997.3; // steps that hit neither u_c nor u_f
      unsigned int n  = 0;
      while (!p.step(du).broke && n < 2000)
        ++n;
      EXPECT_EQ(n, 997u);
      const double w_b = 0.5 * p.geometry.max_tension * u_f;
      // The law accounts dissipation path-exactly (telescoping damage energy),
      // so the total is W_b up to rounding, whatever the step.
      EXPECT_NEAR(p.dissipated, w_b, 1e-12 * w_b);
      EXPECT_GE(p.min_dissipated, 0.);
      // The trapezoid work of the sampled forces differs from the exact area only
      // in the step holding the kink at u_c, by (1+beta) k_l a b/2 <= (1+beta) k_l du^2/8,
      // and in the last step, by beta k_l a b/2 <= beta k_l du^2/8 (a + b = du).
      const double bound = p.geometry.k_normal * du * du * (1. + 2. * 0.1) / 8.;
      EXPECT_NEAR(p.normal_work, p.dissipated, bound);
    }
}

TYPED_TEST(BondLaw, SecantUnloadReload)
{
  constexpr int dim = TypeParam::value;
  Pull<dim>     p(test_material(UnloadingRule::secant));
  const double  t_max = p.geometry.max_tension, kl = p.geometry.k_normal, tol = 1e-9 * t_max;
  // to u_max = 6 u_c on the envelope: T_env = T_max/2, damage energy
  // int_0^{6u_c} T_env - T_env 6u_c/2 = (4.25 - 1.5) T_max u_c
  EXPECT_NEAR(p.go_to(6. * u_c, 12).tension, 0.5 * t_max, tol);
  EXPECT_NEAR(p.dissipated, 2.75 * t_max * u_c, tol * u_c);
  const double d_max = p.dissipated;
  // unloading along the secant to the origin, no further dissipation
  EXPECT_NEAR(p.go_to(3. * u_c, 3).tension, 0.25 * t_max, tol);
  EXPECT_NEAR(p.energy(), 0.5 * 0.25 * t_max * 3. * u_c, tol * u_c);
  EXPECT_NEAR(p.go_to(0., 3).tension, 0., tol);
  // closed crack: compression with k_l
  EXPECT_NEAR(p.go_to(-0.5 * u_c, 2).tension, -0.5 * kl * u_c, tol);
  EXPECT_NEAR(p.go_to(0., 1).tension, 0., tol);
  // reloading follows the secant, then the envelope
  EXPECT_NEAR(p.go_to(3. * u_c, 4).tension, 0.25 * t_max, tol);
  EXPECT_NEAR(p.go_to(6. * u_c, 3).tension, 0.5 * t_max, tol);
  EXPECT_NEAR(p.dissipated, d_max, tol * u_c);
  EXPECT_EQ(p.n_onsets, 1u);
  EXPECT_NEAR(p.go_to(7. * u_c, 2).tension, 0.4 * t_max, tol);
  EXPECT_NEAR(p.dissipated, 0.5 * (7. - 0.4) * t_max * u_c, tol * u_c);
  // energy balance (all kinks on step ends, so the trapezoid work is exact):
  // area under the envelope up to 7 u_c = stored 1/2 T u + dissipated = 4.7 T_max u_c
  EXPECT_NEAR(p.energy(), 0.5 * 0.4 * t_max * 7. * u_c, tol * u_c);
  EXPECT_NEAR(p.normal_work, 4.7 * t_max * u_c, tol * u_c);
  EXPECT_NEAR(p.normal_work, p.energy() + p.dissipated, tol * u_c);
  EXPECT_GE(p.min_dissipated, 0.);
}

TYPED_TEST(BondLaw, ElasticUnloadReload)
{
  constexpr int dim = TypeParam::value;
  Pull<dim>     p(test_material(UnloadingRule::elastic));
  const double  t_max = p.geometry.max_tension, tol = 1e-9 * t_max;
  // u_max = 6 u_c, T_env = T_max/2, permanent opening u_p = 6 u_c - T_env/k_l = 5.5 u_c;
  // damage energy = 4.25 T_max u_c - T_env^2/(2 k_l) = 4.125 T_max u_c
  EXPECT_NEAR(p.go_to(6. * u_c, 12).tension, 0.5 * t_max, tol);
  EXPECT_NEAR(p.dissipated, 4.125 * t_max * u_c, tol * u_c);
  const double d_max = p.dissipated;
  EXPECT_NEAR(p.go_to(5.75 * u_c, 1).tension, 0.25 * t_max, tol); // slope k_l
  EXPECT_NEAR(p.go_to(5.5 * u_c, 1).tension, 0., tol);            // u_p
  EXPECT_NEAR(p.go_to(5.25 * u_c, 1).tension, -0.25 * t_max, tol); // compression below u_p
  EXPECT_NEAR(p.energy(), 0.5 * 0.0625 * t_max * u_c, tol * u_c);  // T^2/(2 k_l)
  EXPECT_NEAR(p.go_to(5.75 * u_c, 2).tension, 0.25 * t_max, tol); // reload along k_l
  EXPECT_NEAR(p.go_to(6. * u_c, 1).tension, 0.5 * t_max, tol);
  EXPECT_NEAR(p.dissipated, d_max, tol * u_c);
  EXPECT_NEAR(p.go_to(7. * u_c, 2).tension, 0.4 * t_max, tol); // envelope again
  EXPECT_NEAR(p.dissipated, (4.7 - 0.08) * t_max * u_c, tol * u_c);
  EXPECT_NEAR(p.energy(), 0.08 * t_max * u_c, tol * u_c);
  EXPECT_NEAR(p.normal_work, p.energy() + p.dissipated, tol * u_c);
  EXPECT_EQ(p.n_onsets, 1u);
  EXPECT_GE(p.min_dissipated, 0.);
}

TYPED_TEST(BondLaw, CompressionAfterDamageUsesLoadingStiffness)
{
  constexpr int dim = TypeParam::value;
  for (const UnloadingRule rule : {UnloadingRule::secant, UnloadingRule::elastic})
    {
      Pull<dim> p(test_material(rule));
      p.go_to(6. * u_c, 12);
      // the crack closes at the origin (secant) or at u_p = 5.5 u_c (elastic)
      const double closed = rule == UnloadingRule::secant ? 0. : 5.5 * u_c;
      p.go_to(closed, 4);
      const double t1 = p.go_to(closed - 0.2 * u_c, 1).tension;
      const double t2 = p.go_to(closed - 0.4 * u_c, 1).tension;
      const double kl = p.geometry.k_normal;
      EXPECT_NEAR(t1, -0.2 * kl * u_c, 1e-9 * kl * u_c);
      EXPECT_NEAR((t2 - t1) / (-0.2 * u_c), kl, 1e-9 * kl);
    }
  // while in tension the secant is softer: T_env(6 u_c)/(6 u_c) = k_l/12
  Pull<dim>    s(test_material(UnloadingRule::secant));
  const double t6 = s.go_to(6. * u_c, 12).tension;
  const double t5 = s.go_to(5. * u_c, 1).tension;
  EXPECT_NEAR((t6 - t5) / u_c, s.geometry.k_normal / 12., 1e-9 * s.geometry.k_normal);
}

TYPED_TEST(BondLaw, ShearForceAndMomentIncrements)
{
  constexpr int     dim = TypeParam::value;
  Pull<dim>         p(test_material());
  const Vector<dim> ds = 1e-7 * oblique_tangent<dim>();
  p.step(0., ds, bending_rotation<dim>(1e-5));
  const auto r = p.step(0., ds, bending_rotation<dim>(1e-5));
  // F_s = -k_s (2 ds), M_b = -k_b (2 dtheta); far below the strengths
  const Vector<dim> fs = -2. * p.geometry.k_shear * ds;
  EXPECT_NEAR((p.state.shear_force - fs).norm(), 0., 1e-12 * fs.norm());
  EXPECT_NEAR((r.force - fs).norm(), 0., 1e-12 * fs.norm()); // no opening, no tension
  const AngularVector<dim> m = bending_rotation<dim>(-2e-5 * p.geometry.k_bending);
  EXPECT_NEAR(angular_norm(p.state.moment - m), 0., 1e-12 * angular_norm(m));
  EXPECT_NEAR(angular_norm(r.moment - m), 0., 1e-12 * angular_norm(m));
  const double e = 0.5 * fs.norm_square() / p.geometry.k_shear + 0.5 * 4e-10 * p.geometry.k_bending;
  EXPECT_NEAR(p.energy(), e, 1e-12 * e);
  EXPECT_NEAR(stored_energy<dim>(p.material, p.geometry, p.state), e, 1e-12 * e); // no twist: exact too
  EXPECT_EQ(p.state.status, BondStatus::intact);
  EXPECT_EQ(p.dissipated, 0.);
}

TYPED_TEST(BondLaw, ShearBreak)
{
  constexpr int dim = TypeParam::value;
  Pull<dim>     p(test_material());
  // |F_s|/A = k_bar_s delta reaches tau_c at delta_b = 1e8/2e13 = 5 um
  const double      delta_b = 100e6 / (p.geometry.k_shear / p.geometry.area);
  const Vector<dim> t       = oblique_tangent<dim>();
  for (unsigned int i = 0; i < 3; ++i)
    EXPECT_FALSE(p.step(0., 0.3 * delta_b * t).broke); // tau = 0.9 tau_c
  const auto r = p.step(0., 0.2 * delta_b * t);          // 1.1 tau_c
  EXPECT_TRUE(r.broke);
  EXPECT_EQ(r.break_type, BondEventType::break_shear);
  EXPECT_EQ(p.state.status, BondStatus::broken);
  EXPECT_EQ(r.force.norm(), 0.);
  // the released elastic shear energy is dissipated
  const double e = 0.5 * p.geometry.k_shear * 1.21 * delta_b * delta_b;
  EXPECT_NEAR(r.dissipated, e, 1e-12 * e);
  EXPECT_DOUBLE_EQ(delta_b, 5e-6);
}

TYPED_TEST(BondLaw, ShearBreakWhileSoftening)
{
  constexpr int dim = TypeParam::value;
  Pull<dim>     p(test_material());
  p.go_to(2. * u_c);
  const double delta_b = 100e6 / (p.geometry.k_shear / p.geometry.area);
  const auto   r       = p.step(0., 1.1 * delta_b * oblique_tangent<dim>());
  EXPECT_TRUE(r.broke);
  EXPECT_EQ(r.break_type, BondEventType::break_shear);
  // released: normal 1/2 T u = 1/2 (0.9 T_max)(2 u_c) and shear 1/2 k_s (1.1 delta_b)^2
  const double e = 0.9 * p.geometry.max_tension * u_c + 0.5 * p.geometry.k_shear * 1.21 * delta_b * delta_b;
  EXPECT_NEAR(r.dissipated, e, 1e-12 * e);
}

TYPED_TEST(BondLaw, BendingBreakInBrittleLimit)
{
  constexpr int dim = TypeParam::value;
  // sigma = T/A + beta_m |M| R/I with |M| = k_bar_n I theta: the bending term is
  // k_bar_n R theta, equal to sigma_c at theta_b = 20e6/(5e13 0.5e-3) = 0.8 mrad
  const double theta_b = 8e-4;
  {
    Pull<dim> p(brittle_material());
    EXPECT_FALSE(p.step(0.5 * u_c).broke);                                    // T/A = sigma_c/2
    EXPECT_FALSE(p.step(0., Vector<dim>(), bending_rotation<dim>(0.45 * theta_b)).broke); // 0.95 sigma_c
    const auto r = p.step(0., Vector<dim>(), bending_rotation<dim>(0.1 * theta_b));       // 1.05 sigma_c
    EXPECT_TRUE(r.broke);
    EXPECT_EQ(r.break_type, BondEventType::break_tensile);
    EXPECT_FALSE(r.soft_onset);
    const double e = 0.5 * p.geometry.k_normal * 0.25 * u_c * u_c +
                     0.5 * p.geometry.k_bending * 0.3025 * theta_b * theta_b;
    EXPECT_NEAR(r.dissipated, e, 1e-12 * e);
  }
  {
    // half the moment contribution: 0.5 + 0.5 0.55 < 1, intact
    BondMaterial m  = brittle_material();
    m.moment_factor = 0.5;
    Pull<dim> p(m);
    p.step(0.5 * u_c);
    EXPECT_FALSE(p.step(0., Vector<dim>(), bending_rotation<dim>(0.55 * theta_b)).broke);
  }
  {
    // a softening bond does not break in bending (onset and break use T alone)
    Pull<dim> p(test_material());
    p.step(0.5 * u_c);
    const auto r = p.step(0., Vector<dim>(), bending_rotation<dim>(0.55 * theta_b));
    EXPECT_FALSE(r.broke);
    EXPECT_NEAR(angular_norm(r.moment), 0.55 * theta_b * p.geometry.k_bending, 1e-12 * theta_b * p.geometry.k_bending);
  }
}

TYPED_TEST(BondLaw, BrittleBreaksAtThePeak)
{
  constexpr int dim = TypeParam::value;
  Pull<dim>     p(brittle_material());
  const double  t_max = p.geometry.max_tension;
  auto          r     = p.step(u_c * (1. - 1e-9));
  EXPECT_FALSE(r.broke);
  EXPECT_NEAR(r.tension, t_max, 2e-9 * t_max);
  r = p.step(2e-9 * u_c);
  EXPECT_TRUE(r.broke);
  EXPECT_EQ(r.break_type, BondEventType::break_tensile);
  EXPECT_FALSE(r.soft_onset);
  EXPECT_EQ(p.n_onsets, 0u);
  // the elastic energy at the peak, T_max u_c/2, is released
  EXPECT_NEAR(p.dissipated, 0.5 * t_max * u_c, 1e-12 * t_max * u_c);
  // the strength itself breaks it
  Pull<dim> q(brittle_material());
  EXPECT_TRUE(q.step(u_c).broke);
}

TYPED_TEST(BondLaw, MinimumSoftening)
{
  constexpr int dim = TypeParam::value;
  BondMaterial  m   = test_material();
  m.softening       = BondMaterial::min_softening; // 1e-3: u_f = 1001 u_c
  Pull<dim>     p(m);
  const double  t_max = p.geometry.max_tension, uf = 1001. * u_c;
  EXPECT_NEAR(p.geometry.opening_at_break, uf, 1e-12 * uf);
  // half way down the long branch: T_max (1 - 1e-3 500) = T_max/2; secant unloading halves it
  EXPECT_NEAR(p.go_to(501. * u_c, 20).tension, 0.5 * t_max, 1e-9 * t_max);
  EXPECT_NEAR(p.go_to(250.5 * u_c, 5).tension, 0.25 * t_max, 1e-9 * t_max);
  EXPECT_FALSE(p.go_to(uf * (1. - 1e-6), 20).broke);
  EXPECT_TRUE(p.step(2e-6 * uf).broke);
  EXPECT_NEAR(p.dissipated, 0.5 * t_max * uf, 1e-12 * t_max * uf);
  EXPECT_TRUE(std::isfinite(p.normal_work));
}

TYPED_TEST(BondLaw, StoredEnergy)
{
  constexpr int      dim = TypeParam::value;
  const BondMaterial sec = test_material(UnloadingRule::secant);
  const BondMaterial ela = test_material(UnloadingRule::elastic);
  const BondGeometry g   = bond_geometry<dim>(sec, radius, radius, thickness);
  const double       tu  = g.max_tension * u_c, tol = 1e-12 * tu;
  BondState<dim>     s;
  s.opening = 0.5 * u_c; // intact: k_l u^2/2
  EXPECT_NEAR(stored_energy<dim>(sec, g, s), 0.125 * tu, tol);
  EXPECT_NEAR(stored_energy<dim>(ela, g, s), 0.125 * tu, tol);
  s.status      = BondStatus::softening;
  s.max_opening = 6. * u_c; // T_env = T_max/2
  s.opening     = 3. * u_c; // secant: T = T_max/4, T u/2
  EXPECT_NEAR(stored_energy<dim>(sec, g, s), 0.375 * tu, tol);
  s.opening = -0.5 * u_c; // secant, closed: k_l u^2/2
  EXPECT_NEAR(stored_energy<dim>(sec, g, s), 0.125 * tu, tol);
  s.opening = 5.75 * u_c; // elastic: T = T_max/4, T^2/(2 k_l)
  EXPECT_NEAR(stored_energy<dim>(ela, g, s), 0.03125 * tu, tol);
  // plus |F_s|^2/(2 k_s) and M_b^2/(2 k_b)
  s.shear_force = 2. * oblique_tangent<dim>();
  s.moment      = bending_rotation<dim>(1e-4);
  EXPECT_NEAR(stored_energy<dim>(ela, g, s), 0.03125 * tu + 2. / g.k_shear + 0.5e-8 / g.k_bending, tol);
  s.status = BondStatus::broken;
  EXPECT_EQ(stored_energy<dim>(ela, g, s), 0.);
}

TEST(BondLaw3D, TwistIncrementsWithTwistStiffness)
{
  Pull<3>         p(test_material());
  const Vector<3> n  = p.normal;
  const Vector<3> ey = unit_vector<3>(1);
  p.step(0., Vector<3>(), 1e-4 * n + 2e-4 * ey);
  const auto r = p.step(0., Vector<3>(), 1e-4 * n + 2e-4 * ey);
  // M = M_b + M_t n with M_t = -k_twist (2e-4), M_b = -k_bending (4e-4) e_y
  const double kt = p.geometry.k_twist, kb = p.geometry.k_bending;
  EXPECT_NEAR(r.moment * n, -2e-4 * kt, 1e-12 * kt);
  EXPECT_NEAR((r.moment - (r.moment * n) * n + 4e-4 * kb * ey).norm(), 0., 1e-12 * kb);
  EXPECT_EQ((p.state.moment - r.moment).norm(), 0.);
  EXPECT_NEAR(kt, 0.8 * kb, 1e-12 * kb); // k_bar_s J = (k_bar_n/2.5)(2 I)
  // exact split with the normal; without it the moment counts as bending
  const double e = 0.5 * kt * 4e-8 + 0.5 * kb * 16e-8;
  EXPECT_NEAR(p.energy(), e, 1e-12 * e);
  EXPECT_NEAR(stored_energy<3>(p.material, p.geometry, p.state), 0.5 * r.moment.norm_square() / kb, 1e-12 * e);
}

TEST(BondLaw3D, TwistEntersTheShearStress)
{
  // tau = beta_m |M_t| R/J = k_bar_s R theta: tau_c at 1e8/(2e13 0.5e-3) = 10 mrad
  const double theta_b = 1e-2;
  {
    Pull<3> p(test_material());
    EXPECT_FALSE(p.step(0., Vector<3>(), 0.9 * theta_b * p.normal).broke);
    const auto r = p.step(0., Vector<3>(), 0.2 * theta_b * p.normal);
    EXPECT_TRUE(r.broke);
    EXPECT_EQ(r.break_type, BondEventType::break_shear);
    const double e = 0.5 * p.geometry.k_twist * 1.21 * theta_b * theta_b;
    EXPECT_NEAR(r.dissipated, e, 1e-12 * e);
  }
  {
    BondMaterial m  = test_material();
    m.moment_factor = 0.5;
    Pull<3> p(m);
    EXPECT_FALSE(p.step(0., Vector<3>(), 1.1 * theta_b * p.normal).broke);
    EXPECT_TRUE(p.step(0., Vector<3>(), 1. * theta_b * p.normal).broke);
  }
}

// PHYSICS.md §2.4 option "scaled": a softening bond transmits (1 - D) times its
// elastic bending moment, 1 - D = T_env(u_max)/(k_l u_max) (0.45 at u_max = 2 u_c
// for beta = 0.1); the paper-literal default keeps the moment.
TYPED_TEST(BondLaw, ScaledBendingFollowsTheNormalSecant)
{
  constexpr int dim = TypeParam::value;
  for (const BendingSoftening mode : {BendingSoftening::elastic, BendingSoftening::scaled})
    {
      BondMaterial m      = test_material();
      m.bending_softening = mode;
      Pull<dim> p(m);
      const auto r0 = p.step(0., Vector<dim>(), bending_rotation<dim>(1e-4));
      const AngularVector<dim> elastic = bending_rotation<dim>(-1e-4 * p.geometry.k_bending);
      EXPECT_NEAR(angular_norm(r0.moment - elastic), 0., 1e-12 * angular_norm(elastic));
      const auto   r      = p.go_to(2. * u_c);
      const double factor = mode == BendingSoftening::scaled ? 0.45 : 1.;
      EXPECT_EQ(p.state.status, BondStatus::softening);
      EXPECT_NEAR(angular_norm(r.moment - factor * elastic), 0., 1e-12 * angular_norm(elastic));
      EXPECT_NEAR(r.tension, 0.45 * p.geometry.k_normal * 2. * u_c, 1e-9 * p.geometry.max_tension);
    }
}

namespace
{
  /** Pull with bending: also tallies the work of the transmitted moment (trapezoid over the
   *  rotation increments); check() holds work = stored + dissipated within 2e-3. */
  template <int dim>
  struct BendPull
  {
    explicit BendPull(const BondMaterial &m)
      : pull(m)
    {}
    BondResponse<dim>
    step(const double du, const double dtheta)
    {
      const AngularVector<dim> d = bending_rotation<dim>(dtheta);
      const auto               r = pull.step(du, Vector<dim>(), d);
      moment_work -= 0.5 * angular_dot(moment + r.moment, d);
      moment = r.moment;
      return r;
    }
    void
    check(const char *stage) const
    {
      const double work = pull.normal_work + moment_work;
      EXPECT_NEAR(pull.energy() + pull.dissipated, work, 2e-3 * work) << stage;
      EXPECT_GE(pull.min_dissipated, 0.) << stage;
    }
    Pull<dim>          pull;
    double             moment_work = 0.;
    AngularVector<dim> moment{};
  };
} // namespace

// Energy of the scaled option along a mixed path (bend, open into softening,
// bend further, open to removal): the work of the normal force and of the
// transmitted moment equals stored plus dissipated energy at every stage, and
// all of it is dissipated once the bond is removed.
TYPED_TEST(BondLaw, ScaledBendingConservesEnergy)
{
  constexpr int dim = TypeParam::value;
  BondMaterial  m     = test_material();
  m.bending_softening = BendingSoftening::scaled;
  BendPull<dim>      b(m);
  auto &             p    = b.pull;
  auto               step = [&](const double du, const double dtheta) { return b.step(du, dtheta); };
  const unsigned int n    = 4000;
  const double       dth  = 1e-2 / n; // bending energy comparable to the normal work
  auto               check = [&](const char *stage) { b.check(stage); };
  for (unsigned int i = 0; i < n; ++i)
    step(0., dth);
  check("bent, intact");
  for (unsigned int i = 0; i < n; ++i)
    step(2. * u_c / n, 0.);
  check("opened to 2 u_c");
  EXPECT_GT(p.dissipated, 0.);
  for (unsigned int i = 0; i < n; ++i)
    step(0., dth);
  check("bent further while softening");
  bool broke = false;
  for (unsigned int i = 0; i < 4 * n && !broke; ++i)
    broke = step(u_f / n, 0.).broke;
  ASSERT_TRUE(broke);
  EXPECT_EQ(p.energy(), 0.);
  const double work = p.normal_work + b.moment_work;
  EXPECT_NEAR(p.dissipated, work, 2e-3 * work);
}

namespace
{
  BondMaterial
  peripheral_material(const double beta)
  {
    BondMaterial m    = test_material();
    m.softening       = beta;
    m.softening_onset = SofteningOnset::peripheral;
    return m;
  }
} // namespace

// Softening onset = peripheral (PHYSICS.md §2.4): the peripheral stretch u + beta_m R |M_b|/k_b
// (k_bar_n times it is the brittle check's T/A + beta_m |M_b| R/I) starts the softening: half the
// strength in opening and 0.55 of it in bending soften the bond where the paper-literal onset
// (BendingBreakInBrittleLimit) leaves it intact; the force and the moment are then both scaled by
// the secant 1 - D of the stretch.
TYPED_TEST(BondLaw, PeripheralOnsetFollowsThePeripheralStress)
{
  constexpr int dim     = TypeParam::value;
  const double  theta_b = 8e-4; // bending alone at sigma_c (BendingBreakInBrittleLimit)
  Pull<dim>     p(peripheral_material(0.1));
  p.step(0.5 * u_c);
  auto r = p.step(0., Vector<dim>(), bending_rotation<dim>(0.45 * theta_b)); // 0.95 sigma_c
  EXPECT_EQ(p.state.status, BondStatus::intact);
  EXPECT_FALSE(r.soft_onset);
  r = p.step(0., Vector<dim>(), bending_rotation<dim>(0.1 * theta_b)); // 1.05 sigma_c: stretch 1.05 u_c
  EXPECT_TRUE(r.soft_onset);
  EXPECT_FALSE(r.broke);
  EXPECT_EQ(p.state.status, BondStatus::softening);
  EXPECT_NEAR(p.state.max_opening, 1.05 * u_c, 1e-9 * u_c);
  // 1 - D at s = 1.05 u_c with beta = 0.1: T_env/(k_l s) = (1 - 0.1 0.05)/1.05
  const double scale = (1. - 0.1 * 0.05) / 1.05;
  EXPECT_NEAR(r.tension, scale * p.geometry.k_normal * 0.5 * u_c, 1e-9 * p.geometry.max_tension);
  EXPECT_NEAR(angular_norm(r.moment), scale * 0.55 * theta_b * p.geometry.k_bending,
              1e-9 * theta_b * p.geometry.k_bending);
  // opening alone to 0.5 u_c more: the stretch 1.55 u_c
  p.step(0.5 * u_c);
  EXPECT_NEAR(p.state.max_opening, 1.55 * u_c, 1e-9 * u_c);
}

// beta -> infinity of the peripheral mode is the brittle bond: beta = 1e4 breaks (in tension) at the
// step where the brittle bond breaks, on the same opening-and-bending path, and not before.
TYPED_TEST(BondLaw, PeripheralLimitIsTheBrittleBond)
{
  constexpr int dim     = TypeParam::value;
  const double  theta_b = 8e-4;
  for (const bool brittle : {true, false})
    {
      Pull<dim> p(brittle ? brittle_material() : peripheral_material(1e4));
      EXPECT_FALSE(p.step(0.5 * u_c).broke);
      bool broke = false;
      int  at    = -1;
      for (int k = 1; k <= 60 && !broke; ++k)
        {
          const auto r = p.step(0., Vector<dim>(), bending_rotation<dim>(0.011 * theta_b));
          broke        = r.broke;
          if (broke)
            {
              at = k;
              EXPECT_EQ(r.break_type, BondEventType::break_tensile);
            }
        }
      // 0.5 + 0.011 k >= 1 first at k = 46 (brittle, and 1.0001 for the 1e-4 u_c long softening branch of
      // beta = 1e4)
      EXPECT_EQ(at, 46) << (brittle ? "brittle" : "peripheral, beta = 1e4");
    }
}

// Energy of the peripheral mode along a mixed path (bend, open into softening, bend further while
// softening, open to removal): the work of the normal force and of the transmitted moment equals
// stored plus dissipated energy at every stage (the damage is dissipated at the new configuration:
// first order in the increment, hence the 2e-3 of n = 4000 steps), the dissipation is never
// negative, and all the work is dissipated once the bond is removed.
TYPED_TEST(BondLaw, PeripheralConservesEnergy)
{
  constexpr int      dim = TypeParam::value;
  BendPull<dim>      b(peripheral_material(0.1));
  auto &             p       = b.pull;
  const double       theta_b = 8e-4;
  auto               step    = [&](const double du, const double dtheta) { return b.step(du, dtheta); };
  const unsigned int n       = 4000;
  auto               check   = [&](const char *stage) { b.check(stage); };
  for (unsigned int i = 0; i < n; ++i)
    step(0., 0.3 * theta_b / n);
  check("bent, intact");
  EXPECT_EQ(p.dissipated, 0.);
  for (unsigned int i = 0; i < n; ++i)
    step(0.9 * u_c / n, 0.);
  check("opened into softening");
  EXPECT_EQ(p.state.status, BondStatus::softening);
  EXPECT_GT(p.dissipated, 0.);
  for (unsigned int i = 0; i < n; ++i)
    step(0., 2. * theta_b / n);
  check("bent further while softening");
  bool broke = false;
  for (unsigned int i = 0; i < 4 * n && !broke; ++i)
    broke = step(u_f / n, 0.).broke;
  ASSERT_TRUE(broke);
  EXPECT_EQ(p.energy(), 0.);
  const double work = p.normal_work + b.moment_work;
  EXPECT_NEAR(p.dissipated, work, 2e-3 * work);
}
