// Integrator, time step, stability watch, energy balance, walls and
// determinism of the bonded assembly (dem/assembly.h).
#include <dem/assembly.h>
#include <dem/packing.h>
#include <dem/parameters.h>

#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <vector>
#include <unistd.h> // getpid: scratch names unique per process (concurrent suites)

using namespace DEM;

namespace
{
  Material
  test_material()
  {
    Material m;
    m.density                  = 2500.;
    m.contact.contact_modulus  = 10e9;
    m.contact.friction         = 0.5;
    m.bond.modulus             = 20e9;
    m.bond.tensile_strength    = 1e12; // stays elastic
    m.bond.shear_strength      = 1e12;
    return m;
  }

  /** Two equal particles with a surface gap, bonded, moving apart at +-v0. */
  template <int dim>
  BondedAssembly<dim>
  oscillator(const double damping, const double v0, const unsigned int check_interval = 50)
  {
    typename BondedAssembly<dim>::Settings s;
    s.thickness      = 0.01;
    s.local_damping  = damping;
    s.check_interval = check_interval;
    BondedAssembly<dim> a(s, {test_material()});
    const double        r = 1e-3;
    Vector<dim>         x;
    a.particles.add(x, r, 2500., s.thickness);
    x[0] = 2.3 * r; // gap 0.3 r: the point contact never closes, no candidate pair
    a.particles.add(x, r, 2500., s.thickness);
    a.install_bonds(0.5);
    EXPECT_EQ(a.bonds.size(), 1u);
    a.particles.velocity[0][0] = -v0;
    a.particles.velocity[1][0] = v0;
    return a;
  }
} // namespace

template <typename T>
class AssemblyTest : public ::testing::Test
{};
using Dimensions = ::testing::Types<std::integral_constant<int, 2>, std::integral_constant<int, 3>>;
TYPED_TEST_SUITE(AssemblyTest, Dimensions);

// Velocity Verlet on the bonded pair: the opening is u(t) = (2 v0/omega) sin(omega t),
// omega = sqrt(2 k_l/m) (reduced mass m/2).  Error at a fixed time falls as dt^2.
TYPED_TEST(AssemblyTest, IntegratorIsSecondOrder)
{
  constexpr int dim = TypeParam::value;
  const double  v0  = 1e-4;
  auto          ref = oscillator<dim>(0., v0);
  const auto    g   = bond_geometry<dim>(ref.materials()[0].bond, 1e-3, 1e-3, 0.01);
  const double  m   = ref.particles.mass[0];
  const double  w   = std::sqrt(2. * g.k_normal / m);
  const double  T   = 1.3 * 2. * M_PI / w;
  double        err[3];
  for (int level = 0; level < 3; ++level)
    {
      auto               a  = oscillator<dim>(0., v0);
      const unsigned int n  = 200u << level;
      a.set_time_step(T / n);
      for (unsigned int k = 0; k < n; ++k)
        a.step();
      const double u     = (a.particles.position[1] - a.particles.position[0]).norm() - 2.3e-3;
      const double exact = 2. * v0 / w * std::sin(w * T);
      err[level]         = std::abs(u - exact);
    }
  const double order1 = std::log2(err[0] / err[1]);
  const double order2 = std::log2(err[1] / err[2]);
  EXPECT_NEAR(order1, 2.0, 0.05);
  EXPECT_NEAR(order2, 2.0, 0.05);
}

// Symplectic integration: no secular energy drift over 1e5 undamped steps.
TYPED_TEST(AssemblyTest, EnergyDriftBelow1e6)
{
  constexpr int dim = TypeParam::value;
  auto          a   = oscillator<dim>(0., 1e-4);
  const auto    g   = bond_geometry<dim>(a.materials()[0].bond, 1e-3, 1e-3, 0.01);
  const double  w   = std::sqrt(2. * g.k_normal / a.particles.mass[0]);
  const unsigned int per_period = 500;
  a.set_time_step(2. * M_PI / w / per_period);
  a.reset_energy_accounting();
  const double e0 = a.energy().initial;
  ASSERT_GT(e0, 0.);
  auto mean_energy = [&]() {
    double s = 0.;
    for (unsigned int k = 0; k < per_period; ++k)
      {
        a.step();
        const auto e = a.energy();
        s += e.kinetic + e.stored_bonds + e.stored_contacts;
      }
    return s / per_period;
  };
  const double first = mean_energy();
  for (unsigned int k = 0; k < 100000 - 2 * per_period; ++k)
    a.step();
  const double last = mean_energy();
  EXPECT_LT(std::abs(last - first) / e0, 1e-6);
  EXPECT_LT(a.energy().balance_error(), 1e-4); // instantaneous fluctuation ~ (omega dt)^2
  EXPECT_EQ(a.step_number(), 100000u);
}

// A prescribed step above the stable one is refused, and one that becomes
// unstable because the assembly stiffened is stopped with a message.
TYPED_TEST(AssemblyTest, UnstableTimeStepIsStopped)
{
  constexpr int dim    = TypeParam::value;
  auto          a      = oscillator<dim>(0., 1e-4);
  const double  stable = a.stable_time_step() / a.settings().time_step_safety;
  EXPECT_THROW(a.set_time_step(1.5 * stable), std::exception);
  try
    {
      a.set_time_step(1.5 * stable);
    }
  catch (const std::exception &e)
    {
      EXPECT_NE(std::string(e.what()).find("DEM/Time step"), std::string::npos);
    }
  a.set_time_step(0.9 * stable);
  a.materials()[0].bond.modulus *= 100.; // the same step is now 9x too large
  EXPECT_THROW(
    {
      for (int k = 0; k < 1000; ++k)
        a.step();
    },
    std::exception);
}

// The watch (a particle moving more than 5 % of its radius in one step) tells an unstable step
// (lower the safety factor) from a particle with no bond and nothing within the Verlet skin, which
// a force that nothing holds drives and a smaller step would not help (the Hondros bonds-only
// control: an unbonded rim particle under the arc pressure, pushed through the disk).
TYPED_TEST(AssemblyTest, StabilityWatchNamesAFreeFlyer)
{
  constexpr int dim = TypeParam::value;
  for (const bool bonded : {true, false})
    {
      auto a = oscillator<dim>(0., 0.);
      if (!bonded)
        {
          a.bonds.clear();
          a.particles.position[1][0] = 100e-3; // 100 radii away: no candidate pair either
        }
      a.set_time_step(0.);
      a.particles.velocity[0][0] = -0.1e-3 / a.time_step(); // 10 % of the radius per step
      std::string what;
      try
        {
          for (int k = 0; k < 100; ++k)
            a.step();
        }
      catch (const std::exception &e)
        {
          what = readable_message(e.what()); // one line, as the program prints it
        }
      EXPECT_NE(what.find("of its radius in one step"), std::string::npos) << what;
      EXPECT_EQ(what.find("flies free") != std::string::npos, !bonded) << what;
      EXPECT_EQ(what.find("lower 'DEM/Time step safety factor'") != std::string::npos, bonded) << what;
    }
}

// A coupling's cap (set_time_step_limit(), e.g. the FE stable step) bounds the
// automatic step: safety x the particles' critical step or the cap, the
// smaller.  A prescribed step is checked against the particles' critical step
// alone, as without a cap (the coupled side checks its own critical step:
// FEM::ElasticSolid::begin_step()); it used to be checked against the cap
// over the safety factor, which refused steps the particles allow when the
// cap is the smaller.
TYPED_TEST(AssemblyTest, CouplingCapBoundsTheAutomaticStepOnly)
{
  constexpr int dim      = TypeParam::value;
  auto          a        = oscillator<dim>(0., 1e-4);
  const double  critical = a.critical_time_step();
  const double  safety   = a.settings().time_step_safety;
  EXPECT_NEAR(a.stable_time_step(), safety * critical, 1e-12 * critical);
  for (const double cap : {0.5 * critical, 2. * critical})
    {
      a.set_time_step(0.);
      a.set_time_step_limit(cap);
      EXPECT_DOUBLE_EQ(a.stable_time_step(), std::min(cap, safety * critical));
      EXPECT_DOUBLE_EQ(a.time_step(), a.stable_time_step()); // automatic: follows the cap
      a.set_time_step(0.95 * critical);                      // above the cap of 0.5: the FE checks
      EXPECT_DOUBLE_EQ(a.time_step(), 0.95 * critical);
      EXPECT_THROW(a.set_time_step(1.05 * critical), std::exception);
    }
}

// A prescribed (fixed) particle does work on the rest: what holds it to its
// motion supplies -F.v (and -M.w), counted in the boundary work with the
// trapezoid of each step's two kicks, so the balance closes.  A bonded pair
// whose first particle is dragged away at constant speed and spun about its
// own centre, undamped: the second oscillates behind it.  Before, the
// boundary work ignored fixed particles (balance error ~1); the direct-tension
// scene added its grips' work by hand.
TYPED_TEST(AssemblyTest, PrescribedParticleWorkClosesTheBalance)
{
  constexpr int dim = TypeParam::value;
  double        error[2];
  for (const int refinement : {1, 2})
    {
      auto a = oscillator<dim>(0., 0.);
      a.initialize();
      a.particles.fixed[0]       = 1;
      a.particles.velocity[0][0] = -0.05; // m/s, away from the other
      if constexpr (dim == 2)
        a.particles.angular_velocity[0] = 20.; // rad/s
      else
        a.particles.angular_velocity[0][2] = 20.;
      a.set_time_step(0.1 / refinement * a.stable_time_step());
      a.reset_energy_accounting();
      for (int k = 0; k < 20000 * refinement; ++k)
        a.step();
      const auto e          = a.energy();
      error[refinement - 1] = e.balance_error();
      std::printf("prescribed particle, dt = %.2f dt_stable: boundary work %.4g J, stored %.4g J, kinetic %.4g J, "
                  "balance error %.3g\n",
                  0.1 / refinement, e.boundary_work, e.stored_bonds, e.kinetic, e.balance_error());
      EXPECT_GT(e.boundary_work, 0.5 * e.stored_bonds);
    }
  // measured 2.5e-4 -> 7.7e-5 (2D), 1.1e-4 -> 2.4e-5 (3D): the Verlet
  // fluctuation, second order in dt
  EXPECT_LT(error[1], 0.4 * error[0]);
  EXPECT_LT(error[1], 1e-4);
}

// The critical step against the measured stability limit of velocity Verlet
// on the bonded pair (no contact), all modes excited (random velocities and
// spins).  Verlet is stable iff omega_max dt <= 2.  Two independent bounds:
//  * critical_time_step() promises stability (PHYSICS.md §3.2): the measured
//    limit s* dt_c (dt_c = critical_time_step()) must have s* > 1;
//  * Rayleigh: omega_max^2 = lambda_max(M^-1 K) >= K_ii / M_ii for every
//    degree of freedom i (the Rayleigh quotient of the unit vector e_i), so
//    the limit 2 / omega_max <= 2 min_i sqrt(M_ii / K_ii).  The code's k per
//    body is max(k_n, k_s) = K_xx (the axis along x) and k_s R^2 + k_b
//    (+ k_t in 3D) >= K_thetatheta, so dt_c <= min_i sqrt(M_ii / K_ii) and s* <= 2.
// A larger step is refused, so the step is kept at dt_c and all the bond
// stiffnesses are multiplied by s^2 instead (same omega dt; the stability
// watch is disabled: check interval 1e9).  Unstable: the energy grows beyond
// 1e6 times its start within 4000 steps (near the limit Verlet's bounded
// energy is at most ~1/(1 - (omega dt/2)^2) = 50 times the start at
// omega dt = 1.98; beyond it the growth is >= 1.3 per step at s = 1.01 s*).
// Measured s* (bisection to 0.006): 1.42 (2D), 1.57 (3D); the rotational
// bound binds (dt_c = 0.826 / 0.686 sqrt(m/k_n)).  (This replaces a test that
// re-derived the code's formula min(sqrt(m/k_tran), sqrt(I/k_rot)) and
// compared the two to 1e-12.)
TYPED_TEST(AssemblyTest, CriticalStepAgainstMeasuredStabilityLimit)
{
  constexpr int dim = TypeParam::value;
  auto          run = [](const double s_factor) {
    auto a = oscillator<dim>(0., 0., 1000000000u);
    // a fixed pseudo-random start exciting every mode: speeds ~ 1e-4 m/s, spins ~ 1e-4 m/s / R
    unsigned int seed = 12345u;
    auto         next = [&seed]() {
      seed = 1664525u * seed + 1013904223u;
      return static_cast<double>(seed) / 4294967296. - 0.5;
    };
    for (unsigned int i = 0; i < 2; ++i)
      {
        for (unsigned int c = 0; c < dim; ++c)
          a.particles.velocity[i][c] = 2e-4 * next();
        if constexpr (dim == 2)
          a.particles.angular_velocity[i] = 0.2 * next();
        else
          for (unsigned int c = 0; c < 3; ++c)
            a.particles.angular_velocity[i][c] = 0.2 * next();
      }
    const double critical = a.critical_time_step();
    a.set_time_step(critical);
    a.materials()[0].bond.modulus *= s_factor * s_factor;
    a.reset_energy_accounting();
    const double e0      = a.energy().kinetic;
    double       largest = 0.;
    for (int k = 0; k < 4000 && largest < 1e6; ++k)
      {
        a.step();
        const auto e = a.energy();
        largest      = std::max(largest, (e.kinetic + e.stored_bonds + e.stored_contacts) / e0);
        if (!std::isfinite(largest))
          largest = 1e300;
      }
    return largest;
  };
  const double at_critical = run(1.);
  EXPECT_LT(at_critical, 1e3);
  // bisection on s in [1, 2.5] to 0.006: stable at lo, unstable at hi
  double lo = 1., hi = 2.5;
  ASSERT_GE(run(hi), 1e6);
  while (hi - lo > 0.006)
    (run(0.5 * (lo + hi)) >= 1e6 ? hi : lo) = 0.5 * (lo + hi);
  const double s_star = hi;
  auto         a      = oscillator<dim>(0., 0.);
  const auto   g      = bond_geometry<dim>(a.materials()[0].bond, 1e-3, 1e-3, 0.01);
  std::printf("critical step %.4f sqrt(m/k_n): energy at it <= %.3g x start; measured limit s* = %.2f dt_c\n",
              a.critical_time_step() / std::sqrt(a.particles.mass[0] / g.k_normal), at_critical, s_star);
  EXPECT_GT(s_star, 1.);
  EXPECT_LE(s_star, 2.);
}

// Contact dashpots shrink the stable step of the explicit scheme, measured.
// A bonded pair with a prestressed point contact (centres 1.99 r: the
// contact stays closed), relaxed to rest, then its normal mode excited
// alone (velocities along the axis, +-1e-3 m/s: amplitudes ~1e-10 m against
// a 7e-6 m overlap, so the contact never opens).  Relative coordinate:
// (m/2) u'' = -(k_b + k_c) u - c u' with c = 2 beta sqrt((m/2) k_c) (the
// force loop's dashpot), so omega^2 = 2 (k_b + k_c)/m and
// zeta = beta sqrt(k_c / (k_b + k_c)).  The scheme evaluates the dashpot
// with the half-step velocity v_{n+1/2} (velocity Verlet: the force at
// x_{n+1} sees the velocity of the first half kick), i.e. the central
// difference with lagged velocity, x_{n+2} - (2 - 2 zeta W - W^2) x_{n+1} +
// (1 - 2 zeta W) x_n = 0 with W = omega dt; by the Jury criterion it is
// stable iff W^2 + 4 zeta W < 4 (and zeta W < 1), i.e.
//   dt* = (2/omega) (sqrt(1 + zeta^2) - zeta),
// the undamped 2/omega times sqrt(1 + zeta^2) - zeta.  Measured by
// bisection, as the test above does: the step is kept at dt_c =
// critical_time_step() and the masses and inertias divided by s^2 (omega dt
// grows as s, zeta unchanged, and the relaxed equilibrium is kept: the
// forces do not change); unstable when the kinetic energy exceeds 1e6 times
// its start within 20000 steps.  Two independent numbers: the measured limit
// s* dt_c against the closed form dt* within 1 % (bisection to 0.2 %), for
// Normal viscous damping 0 and 1; and the promise of critical_time_step(),
// s* > 1, with and without dashpots.  Measured s* (closed form): 2D 1.5782
// (1.5776) undamped, 1.3553 (1.3557) damped; 3D 1.8361 (1.8371), 1.5648
// (1.5636).  With the force loop's dashpot coefficient halved (tried) the
// damped 2D limit is 1.766 against 1.356: it fails.  (This replaces a check that
// re-derived the code's own formula of the damped bound and compared the
// two to 1e-12.)  Then: a prescribed step above the damped bound is refused;
// and two particles colliding with Normal viscous damping = 1 (critically
// damped in their relative motion) come to rest, never faster than they came.
TYPED_TEST(AssemblyTest, ContactDashpotsShrinkTheStableStep)
{
  constexpr int dim = TypeParam::value;
  const double  r   = 1e-3;
  // the largest kinetic energy over the start's, at masses / s^2
  auto run = [&](const double beta, const double s_factor, double *predicted, double *dt_c) {
    typename BondedAssembly<dim>::Settings st;
    st.thickness      = 0.01;
    st.local_damping  = 0.7; // relaxation first
    st.check_interval = 1000000000u;
    Material m                 = test_material();
    m.contact.normal_damping   = beta;
    BondedAssembly<dim> a(st, {m});
    Vector<dim>         x;
    a.particles.add(x, r, m.density, st.thickness);
    x[0] = 1.99 * r; // overlap 0.01 r
    a.particles.add(x, r, m.density, st.thickness);
    EXPECT_EQ(a.install_bonds(0.5), 1u);
    for (int k = 0; k < 4000; ++k)
      a.step();
    a.set_local_damping(0.);
    const double critical = a.critical_time_step();
    const auto   kc       = contact_stiffness<dim>(m.contact, r, r, st.thickness).normal;
    const auto   kb       = bond_geometry<dim>(m.bond, r, r, st.thickness).k_normal;
    const double omega    = std::sqrt(2. * (kb + kc) / a.particles.mass[0]);
    const double zeta     = beta * std::sqrt(kc / (kb + kc));
    *predicted            = 2. / omega * (std::sqrt(1. + zeta * zeta) - zeta) / critical;
    *dt_c                 = critical;
    a.set_time_step(critical);
    for (unsigned int i = 0; i < 2; ++i)
      {
        a.particles.mass[i] /= s_factor * s_factor;
        a.particles.inertia[i] /= s_factor * s_factor;
        a.particles.velocity[i]         = Vector<dim>();
        a.particles.velocity[i][0]      = i == 0 ? -1e-3 : 1e-3;
        a.particles.angular_velocity[i] = std::remove_reference_t<decltype(a.particles.angular_velocity[i])>();
      }
    const double k0      = a.energy().kinetic;
    double       largest = 0.;
    for (int k = 0; k < 20000 && largest < 1e6; ++k)
      {
        a.step();
        largest = std::max(largest, a.energy().kinetic / k0);
        if (!std::isfinite(largest))
          largest = 1e300;
      }
    return largest;
  };
  double limit[2];
  for (const double beta : {0., 1.})
    {
      double predicted = 0., dt_c = 0.;
      EXPECT_LT(run(beta, 1., &predicted, &dt_c), 1e3);
      double lo = 0.5, hi = 6.;
      ASSERT_GE(run(beta, hi, &predicted, &dt_c), 1e6);
      ASSERT_LT(run(beta, lo, &predicted, &dt_c), 1e6);
      while (hi - lo > 0.002 * lo)
        (run(beta, 0.5 * (lo + hi), &predicted, &dt_c) >= 1e6 ? hi : lo) = 0.5 * (lo + hi);
      const double s_star = 0.5 * (lo + hi);
      limit[beta > 0.] = s_star * dt_c;
      std::printf("Normal viscous damping %.0f: measured limit s* = %.4f dt_c, closed form %.4f dt_c "
                  "(dt_c = %.4g s)\n",
                  beta, s_star, predicted, dt_c);
      EXPECT_NEAR(s_star / predicted, 1., 0.01);
      EXPECT_GT(s_star, 1.); // the promise of critical_time_step()
    }
  std::printf("damped / undamped limit %.4f\n", limit[1] / limit[0]);
  EXPECT_LT(limit[1], limit[0]);
}

// Contact dashpots: a prescribed step above the damped bound is refused, and
// a critically damped collision comes to rest (see the test above).
TYPED_TEST(AssemblyTest, ContactDashpotsRefuseALargeStepAndDampACollision)
{
  constexpr int dim = TypeParam::value;
  typename BondedAssembly<dim>::Settings s;
  s.thickness     = 0.01;
  s.local_damping = 0.;
  Material m      = test_material();
  m.contact.normal_damping = 1.;
  BondedAssembly<dim> a(s, {m});
  const double        r = 1e-3;
  Vector<dim>         x;
  a.particles.add(x, r, m.density, s.thickness);
  x[0] = 2. * r; // touching
  a.particles.add(x, r, m.density, s.thickness);
  a.initialize();
  const auto   k    = contact_stiffness<dim>(m.contact, r, r, s.thickness);
  const double mass = a.particles.mass[0];
  // refused: 0.8 sqrt(m/K_n) is above the pair's own limit, the closed form
  // above with k_b = 0 and zeta = 1: (2/omega)(sqrt(2) - 1) = 0.586 sqrt(m/K_n)
  EXPECT_THROW(a.set_time_step(0.8 * std::sqrt(mass / k.normal)), dealii::ExceptionBase);
  a.particles.velocity[0][0] = 0.01;
  a.particles.velocity[1][0] = -0.01;
  double max_speed = 0.;
  for (unsigned int n = 0; n < 2000; ++n)
    {
      a.step();
      max_speed = std::max(max_speed, a.particles.velocity[0].norm());
    }
  EXPECT_TRUE(std::isfinite(a.particles.position[0][0]));
  EXPECT_LE(max_speed, 0.01 * (1. + 1e-9));
  EXPECT_LT(a.particles.velocity[0].norm(), 1e-4);
}

// PFC local damping (PHYSICS.md §3.4) on a free oscillation, tested on its own.
// Each particle of the symmetric bonded pair moves as a mass m on a spring
// K = 2 k_n to the fixed centre of the pair (u = 2x), with the unbalanced force
// F = -K x and the applied force F - alpha |F| sign(v) per component:
//  * moving away from equilibrium (F and v opposed) the applied force is
//    F (1 + alpha): an undamped quarter cycle of stiffness K (1 + alpha);
//  * moving back (F and v of the same sign) it is F (1 - alpha): a quarter
//    cycle of stiffness K (1 - alpha).
// Energy is conserved within each quarter for its own stiffness, so leaving
// equilibrium at speed v_n: m v_n^2 = K (1 + alpha) A^2 at the turning point A,
// and back at equilibrium m v_{n+1}^2 = K (1 - alpha) A^2.  Between two
// turning points (one quarter of each kind) the speed peak therefore falls by
//   v_{n+1} / v_n = sqrt((1 - alpha) / (1 + alpha))
// (kinetic energy ratio (1 - alpha)/(1 + alpha); ((1 - alpha)/(1 + alpha))^2
// ~ 1 - 4 alpha per full cycle: PHYSICS.md's dW/W = 4 alpha), whatever the
// amplitude and the stiffness; and the time between two turning points is
// (pi/2) sqrt(m/K) (1/sqrt(1 - alpha) + 1/sqrt(1 + alpha)).  Viscous damping
// c v gives exp(-zeta pi / sqrt(1 - zeta^2)) and a half period pi / omega_d,
// the same in each quarter; sign(F) instead of sign(v) gives F (1 - alpha)
// throughout: ratio 1.  (Both were tried in dem/assembly.cc and fail here:
// sign(F) ratio 1.0000 at every alpha; viscous with the equivalent zeta =
// alpha/pi ratio 0.9066 / 0.7534 / 0.5402 at alpha 0.1 / 0.3 / 0.7 against
// 0.9045 / 0.7338 / 0.4201, half period off by 0.7 / 6.4 / 54 dt.)
// Tolerances, from the time step (omega dt = 2 pi / 400 = 0.0157): the damping
// sign is that of the velocity at the start of each half kick (h = dt/2), so
// at a turning point the switch from K (1 + alpha) to K (1 - alpha) lags by
// up to h.  The work mis-assigned there, 2 alpha |F| v h with v <= a h, is
// O(alpha (omega dt)^2) of the energy: the ratio is second order, bound
// (omega dt)^2 = 2.5e-4 (measured at alpha = 0.7: 1.05e-4, 2.4e-5, 5.5e-6 at
// 400, 800, 1600 steps per period; at 0.1 and 0.3: 2e-5).  The lag adds the
// speed 2 alpha a h, a = K (1 + alpha) A / m, to the return quarter
// (omega'^2 = K (1 - alpha)/m), which reaches equilibrium earlier by
// 2 alpha a h / (omega'^2 A) = alpha (1 + alpha)/(1 - alpha) dt: the time
// between turning points is first order, bound
// (1 + alpha (1 + alpha)/(1 - alpha)) dt (one dt for locating the zero
// crossings; 1.12, 1.56, 4.97 dt at alpha = 0.1, 0.3, 0.7; measured 0.11,
// 0.32-0.35, 2.1-2.3 dt at 400-1600 steps per period).
TYPED_TEST(AssemblyTest, LocalDampingRatioPerHalfCycle)
{
  constexpr int dim = TypeParam::value;
  for (const double alpha : {0.1, 0.3, 0.7})
    {
      const double v0    = 1e-4;
      auto         a     = oscillator<dim>(alpha, v0);
      const auto   g     = bond_geometry<dim>(a.materials()[0].bond, 1e-3, 1e-3, 0.01);
      const double m     = a.particles.mass[1];
      const double K     = 2. * g.k_normal;
      const double omega = std::sqrt(K / m);
      const double dt    = 2. * M_PI / omega / 400.;
      a.set_time_step(dt);
      const double expected_ratio = std::sqrt((1. - alpha) / (1. + alpha));
      const double expected_half  = 0.5 * M_PI / omega * (1. / std::sqrt(1. - alpha) + 1. / std::sqrt(1. + alpha));
      std::vector<double> peaks{v0}, turning_times;
      double              peak = 0., v_old = v0, t = 0.;
      while (peaks.size() < 7 && t < 20. * 2. * M_PI / omega)
        {
          a.step();
          t += dt;
          const double v = a.particles.velocity[1][0];
          peak           = std::max(peak, std::abs(v));
          if (v * v_old <= 0. && v_old != 0.)
            {
              // a turning point between the steps: linear interpolation of v = 0
              turning_times.push_back(t - dt * v / (v - v_old));
              if (turning_times.size() > 1)
                peaks.push_back(peak);
              peak = 0.;
            }
          v_old = v;
        }
      ASSERT_EQ(peaks.size(), 7u) << "alpha " << alpha;
      double worst_ratio = 0., worst_half = 0.;
      for (std::size_t n = 0; n + 1 < peaks.size(); ++n)
        {
          const double ratio = peaks[n + 1] / peaks[n];
          worst_ratio        = std::max(worst_ratio, std::abs(ratio - expected_ratio));
          EXPECT_NEAR(ratio, expected_ratio, omega * dt * omega * dt) << "alpha " << alpha << ", half cycle " << n;
        }
      for (std::size_t n = 0; n + 1 < turning_times.size(); ++n)
        {
          const double half = turning_times[n + 1] - turning_times[n];
          worst_half        = std::max(worst_half, std::abs(half - expected_half));
          EXPECT_NEAR(half, expected_half, (1. + alpha * (1. + alpha) / (1. - alpha)) * dt)
            << "alpha " << alpha << ", half cycle " << n;
        }
      std::printf("local damping %.1f: ratio per half cycle %.5f (exact %.5f), worst error %.2e; half period worst "
                  "error %.2f dt\n",
                  alpha, peaks[1] / peaks[0], expected_ratio, worst_ratio, worst_half / dt);
    }
}

// Contact dashpots (PHYSICS.md §1.2): a head-on collision of two equal free
// particles with Normal viscous damping = beta, no local damping.  The force
// loop's dashpot is 2 beta sqrt(m_c K_n) times the normal relative speed with
// the reduced mass m_c = m/2, so the relative motion m_c x'' + c x' + K_n x = 0
// has the critical-damping fraction zeta = c / (2 sqrt(m_c K_n)) = beta.  From
// touching at relative speed w0: x = (w0/omega_d) exp(-zeta omega t) sin(omega_d t),
// the overlap closes at t = pi/omega_d with speed w0 exp(-zeta omega pi/omega_d):
//   e = exp(-zeta pi / sqrt(1 - zeta^2))   (0.7292, 0.3723, 0.0948 at zeta 0.1, 0.3, 0.6).
// (The dashpot pulls in the last part of the contact: the force ends with the
// overlap, as in the closed form.)  Conservation: after the separation nothing
// is stored, so the dashpot's dissipation equals the kinetic energy lost.
// Tolerance: the contact lasts pi/omega_d = 500 steps (omega dt = 2 pi/1000 =
// 6.3e-3 at zeta = 0); entering and leaving the contact within a step and the
// dashpot's speed taken from the half-step velocity are O(zeta omega dt)
// errors (zeta < 1): bound omega dt on e and on the energy error relative to
// the kinetic energy before.  Measured (2D and 3D alike) at zeta 0.1 / 0.3 /
// 0.6: |e - exact| = 2.6e-4 / 6.0e-4 / 3.1e-4 (1.9e-4 / 0.6e-4 / 0.8e-4 at four
// times the steps); |dissipated - lost| / kinetic = 3e-4 / 1.6e-3 / 3.8e-3
// (first order: 7e-5 at zeta 0.1 with four times the steps).
TYPED_TEST(AssemblyTest, DashpotRestitutionAndDissipation)
{
  constexpr int dim = TypeParam::value;
  for (const double zeta : {0.1, 0.3, 0.6})
    {
      typename BondedAssembly<dim>::Settings s;
      s.thickness     = 0.01;
      s.local_damping = 0.;
      Material m      = test_material();
      m.contact.normal_damping = zeta;
      BondedAssembly<dim> a(s, {m});
      const double        r = 1e-3, v0 = 0.01;
      Vector<dim>         x;
      a.particles.add(x, r, m.density, s.thickness);
      x[0] = 2. * r; // touching: the contact starts now, with no force
      a.particles.add(x, r, m.density, s.thickness);
      a.initialize();
      a.particles.velocity[0][0] = v0;
      a.particles.velocity[1][0] = -v0;
      const auto   k     = contact_stiffness<dim>(m.contact, r, r, s.thickness);
      const double mc    = 0.5 * a.particles.mass[0];
      const double omega = std::sqrt(k.normal / mc);
      const double dt    = 2. * M_PI / omega / 1000.;
      a.set_time_step(dt);
      a.reset_energy_accounting();
      const double kinetic0 = a.energy().kinetic;
      ASSERT_NEAR(kinetic0, mc * 2. * v0 * v0, 1e-12 * kinetic0); // (1/2) m_c w0^2, w0 = 2 v0
      bool separated = false;
      for (int n = 0; n < 5000 && !separated; ++n)
        {
          a.step();
          separated = (a.particles.position[1] - a.particles.position[0]).norm() > 2. * r;
        }
      ASSERT_TRUE(separated);
      a.step(); // forces and both half kicks past the separation
      const double e        = (a.particles.velocity[1][0] - a.particles.velocity[0][0]) / (2. * v0);
      const double expected = std::exp(-zeta * M_PI / std::sqrt(1. - zeta * zeta));
      const auto   en       = a.energy();
      const double lost     = kinetic0 - en.kinetic;
      std::printf("dashpot zeta %.1f: e %.5f (exact %.5f), dissipated %.6g J, kinetic lost %.6g J, stored %.2g J\n",
                  zeta, e, expected, en.viscous_damping, lost, en.stored_contacts);
      EXPECT_NEAR(e, expected, omega * dt) << "zeta " << zeta;
      EXPECT_EQ(en.stored_contacts, 0.);
      EXPECT_NEAR(en.viscous_damping, lost, omega * dt * kinetic0) << "zeta " << zeta;
      EXPECT_EQ(en.local_damping, 0.);
    }
}

// A particle squeezed between two plane walls by delta comes to rest with an
// overlap delta/2 on each side: wall force K_n delta/2 with the wall stiffness
// (R_b -> infinity).  The energy balance (work of the walls = stored +
// dissipated + kinetic) closes.
TYPED_TEST(AssemblyTest, ParticleBetweenWallsAndEnergyBalance)
{
  constexpr int dim = TypeParam::value;
  typename BondedAssembly<dim>::Settings s;
  s.thickness = 0.01;
  const Material      mat = test_material();
  BondedAssembly<dim> a(s, {mat});
  const double        r = 1e-3, delta = 2e-6;
  Vector<dim>         x;
  x[1] = r;
  a.particles.add(x, r, 2500., s.thickness);
  Wall<dim> bottom, top;
  bottom.normal[1] = 1.;
  top.point[1]     = 2. * r;
  top.normal[1]    = -1.;
  top.velocity[1]  = -1e-3;
  a.walls          = {bottom, top};
  a.initialize();
  a.reset_energy_accounting();
  for (int k = 0; k < 40000; ++k)
    {
      if (-a.walls[1].displacement[1] >= delta)
        a.walls[1].velocity = Vector<dim>();
      a.step();
    }
  const double moved = -a.walls[1].displacement[1];
  const double kn    = contact_stiffness<dim>(mat.contact, r, std::numeric_limits<double>::infinity(), 0.01).normal;
  EXPECT_NEAR(a.walls[1].force[1], kn * moved / 2., 1e-3 * kn * moved);
  EXPECT_NEAR(a.walls[0].force[1], -kn * moved / 2., 1e-3 * kn * moved);
  const auto e = a.energy();
  EXPECT_NEAR(e.stored_contacts, 2. * 0.5 * kn * (moved / 2.) * (moved / 2.), 1e-2 * e.stored_contacts);
  EXPECT_GT(e.local_damping, 0.);
  EXPECT_LT(e.balance_error(), 1e-2);
}

// Arcs: a particle outside the solid angular range of a cylinder wall feels nothing.
TYPED_TEST(AssemblyTest, ArcWallRange)
{
  constexpr int dim = TypeParam::value;
  Wall<dim>     w;
  w.shape             = Wall<dim>::Shape::cylinder;
  w.radius            = 0.01;
  w.inside            = true;
  w.arc_direction[1]  = 1.;
  w.arc_half_angle    = 0.3;
  double      gap;
  Vector<dim> n;
  Vector<dim> x;
  x[1] = 0.0095;
  ASSERT_TRUE(w.gap_and_normal(x, 1e-3, gap, n));
  EXPECT_NEAR(gap, 0.01 - 0.0095 - 1e-3, 1e-15);
  EXPECT_NEAR(n[1], 1., 1e-15);
  x[1] = 0.;
  x[0] = 0.0095; // 90 degrees off the arc centre
  EXPECT_FALSE(w.gap_and_normal(x, 1e-3, gap, n));
}

namespace
{
  template <int dim>
  BondedAssembly<dim>
  small_box(const std::uint64_t seed)
  {
    typename BondedAssembly<dim>::Settings s;
    s.thickness         = 0.004;
    s.min_parallel_size = 0; // threads even for this small box: tests the gather path
    Material m          = test_material();
    m.bond.tensile_strength = 5e6;
    m.bond.shear_strength   = 20e6;
    BondedAssembly<dim> a(s, {m});
    PackingParameters   p;
    p.shape       = PackingParameters::Shape::box;
    p.box_size[0] = p.box_size[1] = p.box_size[2] = dim == 2 ? 0.012 : 0.006;
    p.thickness   = s.thickness;
    p.min_radius  = 0.4e-3;
    p.porosity    = dim == 2 ? 0.17 : 0.40;
    p.seed        = seed;
    generate_packing<dim>(p, a);
    return a;
  }

  /** Two flat platens touching the specimen's top and bottom, closing at +-speed. */
  template <int dim>
  void
  add_platens(BondedAssembly<dim> &a, const double speed, const double ramp_time)
  {
    double ymax = -1e9, ymin = 1e9;
    for (std::size_t i = 0; i < a.particles.size(); ++i)
      {
        ymax = std::max(ymax, a.particles.position[i][1] + a.particles.radius[i]);
        ymin = std::min(ymin, a.particles.position[i][1] - a.particles.radius[i]);
      }
    Wall<dim> top, bottom;
    top.point[1]       = ymax;
    top.normal[1]      = -1.;
    top.velocity[1]    = -speed;
    bottom.point[1]    = ymin;
    bottom.normal[1]   = 1.;
    bottom.velocity[1] = speed;
    top.ramp_time = bottom.ramp_time = ramp_time;
    a.walls                          = {top, bottom};
    a.initialize();
  }

  template <int dim>
  std::vector<double>
  strain_and_record(BondedAssembly<dim> &a, const int threads)
  {
    const int old = omp_get_max_threads();
    omp_set_num_threads(threads);
    add_platens(a, 0.2, 0.);
    for (int k = 0; k < 3000; ++k)
      a.step();
    omp_set_num_threads(old);
    std::vector<double> out;
    for (std::size_t i = 0; i < a.particles.size(); ++i)
      for (int d = 0; d < dim; ++d)
        out.push_back(a.particles.position[i][d]);
    out.push_back(a.walls[0].force[1]);
    out.push_back(a.energy().bond_damage);
    out.push_back(a.bond_counts().broken);
    return out;
  }
} // namespace

// Forces are computed per pair and gathered per particle in a fixed order:
// bit-identical results for 1 and 2 threads, and for two runs with one seed.
TYPED_TEST(AssemblyTest, DeterministicAcrossThreadsAndRuns)
{
  constexpr int dim = TypeParam::value;
  auto          a1  = small_box<dim>(7);
  auto          a2  = small_box<dim>(7);
  auto          a3  = small_box<dim>(7);
  ASSERT_GT(a1.particles.size(), 100u);
  const auto r1 = strain_and_record(a1, 1);
  const auto r2 = strain_and_record(a2, 2);
  const auto r3 = strain_and_record(a3, 2);
  ASSERT_EQ(r1.size(), r2.size());
  for (std::size_t k = 0; k < r1.size(); ++k)
    {
      ASSERT_EQ(r1[k], r2[k]) << "entry " << k;
      ASSERT_EQ(r2[k], r3[k]) << "entry " << k;
    }
  auto b = small_box<dim>(8);
  EXPECT_NE(b.particles.position[0][0], a1.particles.position[0][0]);
}

namespace
{
  /** A bonded lattice block (60 x 60 in 2D, 14^3 in 3D) with weak bonds and
   *  contact dashpots, stretched by an initial velocity field and squeezed by
   *  two platens on @p threads threads: positions, velocities, forces,
   *  torques, the platen force, the energies and the event count. */
  template <int dim>
  std::vector<double>
  stretch_lattice(const int threads, std::size_t &n_pairs, std::size_t &n_bonds)
  {
    typename BondedAssembly<dim>::Settings s;
    s.thickness     = 1e-3;
    s.local_damping = 0.1;
    Material m      = test_material();
    m.contact.normal_damping = 0.05;
    m.bond.tensile_strength  = 2e6;
    m.bond.shear_strength    = 2e6;
    BondedAssembly<dim> a(s, {m});
    const std::size_t   side = dim == 2 ? 60 : 14;
    const double        r0   = 0.5e-3;
    std::uint64_t       lcg  = 12345;
    const auto          uniform = [&lcg]() {
      lcg = lcg * 6364136223846793005ull + 1442695040888963407ull;
      return double(lcg >> 11) / double(1ull << 53);
    };
    for (std::size_t k = 0; k < (dim == 3 ? side : 1); ++k)
      for (std::size_t j = 0; j < side; ++j)
        for (std::size_t i = 0; i < side; ++i)
          {
            Vector<dim> x;
            x[0] = 2. * r0 * i + 1e-6 * (uniform() - 0.5);
            x[1] = 2. * r0 * j + 1e-6 * (uniform() - 0.5);
            if (dim == 3)
              x[2] = 2. * r0 * k + 1e-6 * (uniform() - 0.5);
            a.particles.add(x, r0 * (0.98 + 0.04 * uniform()), m.density, s.thickness);
          }
    a.install_bonds(0.02);
    add_platens(a, 0.5, 0.);
    for (std::size_t i = 0; i < a.particles.size(); ++i)
      a.particles.velocity[i] = 20. * (a.particles.position[i] - a.particles.position[0]);
    const int old = omp_get_max_threads();
    omp_set_num_threads(threads);
    for (int k = 0; k < 300; ++k)
      a.step();
    omp_set_num_threads(old);
    n_pairs = a.n_candidate_pairs();
    n_bonds = a.bonds.size();
    std::vector<double> out;
    for (std::size_t i = 0; i < a.particles.size(); ++i)
      for (int d = 0; d < dim; ++d)
        {
          out.push_back(a.particles.position[i][d]);
          out.push_back(a.particles.velocity[i][d]);
          out.push_back(a.particles.force[i][d]);
        }
    for (std::size_t i = 0; i < a.particles.size(); ++i)
      if constexpr (dim == 2)
        out.push_back(a.particles.torque[i]);
      else
        for (int d = 0; d < dim; ++d)
          out.push_back(a.particles.torque[i][d]);
    const auto e = a.energy();
    out.insert(out.end(), {a.walls[0].force[1], e.friction, e.viscous_damping, e.local_damping, e.bond_damage,
                           e.boundary_work, double(a.bond_counts().broken), double(a.events().size())});
    return out;
  }
} // namespace

// The same on a block of several chunks of pairs and bonds, so that every
// thread gets a partition and particles are shared between partitions (the
// gather path; some bonds break, so broken bonds keep routes): 1, 2 and 3
// threads bit-identical.
TYPED_TEST(AssemblyTest, DeterministicAcrossThreadCountsOnSeveralPartitions)
{
  constexpr int dim = TypeParam::value;
  std::size_t   n_pairs = 0, n_bonds = 0;
  const auto    r1 = stretch_lattice<dim>(1, n_pairs, n_bonds);
  ASSERT_GT(n_pairs, 6u * 1024u);
  ASSERT_GT(n_bonds, 6u * 1024u);
  ASSERT_GT(r1[r1.size() - 2], 0.); // some bonds broke
  for (const int threads : {2, 3})
    {
      const auto r = stretch_lattice<dim>(threads, n_pairs, n_bonds);
      ASSERT_EQ(r1.size(), r.size());
      for (std::size_t k = 0; k < r1.size(); ++k)
        ASSERT_EQ(r1[k], r[k]) << threads << " threads, entry " << k;
    }
}

// Average stress (Christoffersen): for the stretched bonded pair the only
// force is the bond tension T along x, so sigma_xx = T d / V inside a circle
// (sphere) holding the contact point and 0 outside it; the per-particle
// (Love-Weber) stress of particle a is lever_a T / V_a.
TYPED_TEST(AssemblyTest, AverageAndParticleStressOfABondedPair)
{
  constexpr int dim = TypeParam::value;
  auto          a   = oscillator<dim>(0., 1e-4);
  a.set_time_step(0.01 * a.stable_time_step());
  for (int k = 0; k < 20; ++k)
    a.step(); // opening, still elastic and positive (quarter period ~ 700 steps)
  const double d = (a.particles.position[1] - a.particles.position[0]).norm();
  const double u = d - 2.3e-3;
  ASSERT_GT(u, 0.);
  const auto   g = bond_geometry<dim>(a.materials()[0].bond, 1e-3, 1e-3, 0.01);
  const double T = g.k_normal * a.bonds[0].state.opening;
  EXPECT_NEAR(a.bonds[0].state.opening, u, 1e-6 * u); // positions ~1e-3 m round at 1e-19 m
  Vector<dim> centre = 0.5 * (a.particles.position[0] + a.particles.position[1]);
  const double radius = 2e-3;
  const double V = dim == 2 ? M_PI * radius * radius * 0.01 : 4. / 3. * M_PI * std::pow(radius, 3);
  const auto s = a.average_stress(centre, radius);
  EXPECT_NEAR(s[0][0], T * d / V, 1e-6 * T * d / V);
  EXPECT_NEAR(s[1][1], 0., 1e-9 * T * d / V);
  centre[1] += 10e-3; // contact point outside
  EXPECT_EQ(a.average_stress(centre, radius)[0][0], 0.);
  const auto   ps      = a.particle_stress();
  const double lever   = 1e-3 + 0.5 * (d - 2e-3);
  const double Vp      = dim == 2 ? M_PI * 1e-6 * 0.01 : 4. / 3. * M_PI * 1e-9;
  EXPECT_NEAR(ps[0][0][0], lever * T / Vp, 1e-6 * lever * T / Vp);
  EXPECT_NEAR(ps[1][0][0], lever * T / Vp, 1e-6 * lever * T / Vp);
}

// A checkpoint taken mid-run and loaded into a fresh assembly continues the
// run exactly: bit-identical positions, forces, energies and event log.
TYPED_TEST(AssemblyTest, CheckpointResumesExactly)
{
  constexpr int dim = TypeParam::value;
  auto          a   = small_box<dim>(5);
  add_platens(a, 0.3, 1e-5); // squeeze to get damage
  a.reset_energy_accounting();
  for (int k = 0; k < 1500; ++k)
    a.step();
  const auto file = (std::filesystem::temp_directory_path() /
                     ("carneiro_checkpoint_" + std::to_string(dim) + "d_" + std::to_string(::getpid()) + ".h5")).string();
  a.save_state(file, {{"scene_value", {1.5, 2.5}}});
  const auto saved_step = a.step_number();
  for (int k = 0; k < 1500; ++k)
    a.step();

  auto b = small_box<dim>(99); // other particles: everything must come from the file
  const auto extra = b.load_state(file);
  std::filesystem::remove(file);
  ASSERT_EQ(extra.at("scene_value"), (std::vector<double>{1.5, 2.5}));
  EXPECT_EQ(b.step_number(), saved_step);
  for (int k = 0; k < 1500; ++k)
    b.step();
  ASSERT_EQ(a.particles.size(), b.particles.size());
  for (std::size_t i = 0; i < a.particles.size(); ++i)
    for (int d = 0; d < dim; ++d)
      {
        ASSERT_EQ(a.particles.position[i][d], b.particles.position[i][d]) << i;
        ASSERT_EQ(a.particles.force[i][d], b.particles.force[i][d]) << i;
      }
  EXPECT_EQ(a.walls[0].force[1], b.walls[0].force[1]);
  EXPECT_EQ(a.energy().bond_damage, b.energy().bond_damage);
  EXPECT_EQ(a.energy().boundary_work, b.energy().boundary_work);
  EXPECT_EQ(a.events().size(), b.events().size());
  EXPECT_EQ(a.time(), b.time());
  EXPECT_GT(a.bond_counts().softening + a.bond_counts().broken, 0u) << "the test should cross some damage";
}

// relax(): the free particles of an affinely strained random packing settle
// into a lower stored energy while the others hold still; the stored energy
// lost is what the relaxation dissipated (energy conservation: the held
// particles and the walls do no work), the clock does not advance and the
// velocities come back as they were.
TYPED_TEST(AssemblyTest, RelaxMovesOnlyTheFreeParticlesAndConservesEnergy)
{
  constexpr int dim = TypeParam::value;
  auto          a   = small_box<dim>(3);
  auto         &P   = a.particles;
  // an affine strain of 2e-5 through the DEM's own integration (every particle prescribed)
  const auto   X     = P.position;
  const double T     = 200. * a.time_step();
  for (std::size_t i = 0; i < P.size(); ++i)
    {
      P.fixed[i]       = 1;
      P.velocity[i]    = Vector<dim>();
      P.velocity[i][0] = 2e-5 * X[i][0] / T;
      P.velocity[i][1] = -1e-5 * X[i][1] / T;
    }
  for (int k = 0; k < 200; ++k)
    a.step();
  for (std::size_t i = 0; i < P.size(); ++i)
    P.fixed[i] = 0;
  std::vector<std::uint8_t> free(P.size(), 0);
  std::size_t               n_free = 0;
  for (std::size_t i = 0; i < P.size(); ++i)
    if (X[i][0] > 0.)
      {
        free[i] = 1;
        ++n_free;
      }
  ASSERT_GT(n_free, 10u);
  const auto   x0 = P.position, v0 = P.velocity;
  const auto   e0 = a.energy();
  const double t0 = a.time();
  const auto   s0 = a.step_number();
  double       left     = 0.;
  const double released = a.relax(free, 3000, 0.9, &left);
  const auto   e1 = a.energy();
  EXPECT_EQ(a.time(), t0);
  EXPECT_EQ(a.step_number(), s0);
  double moved = 0.;
  for (std::size_t i = 0; i < P.size(); ++i)
    {
      if (!free[i])
        EXPECT_EQ((P.position[i] - x0[i]).norm(), 0.) << "held particle " << i << " moved";
      else
        moved = std::max(moved, (P.position[i] - x0[i]).norm());
      EXPECT_EQ((P.velocity[i] - v0[i]).norm(), 0.) << "velocity of particle " << i << " not restored";
    }
  EXPECT_GT(moved, 0.);
  const double stored0 = e0.stored_bonds + e0.stored_contacts, stored1 = e1.stored_bonds + e1.stored_contacts;
  const double dissipated = e1.total_dissipated() - e0.total_dissipated();
  std::cout << dim << "D: " << n_free << " free particles, stored " << stored0 << " -> " << stored1
            << " J, dissipated " << dissipated << " J (local damping " << released << " J), kinetic energy left "
            << left << " J\n";
  EXPECT_LT(stored1, stored0);
  EXPECT_NEAR(released, e1.local_damping - e0.local_damping, 1e-15);
  // the energy balance of the relaxation: the stored energy lost is what was dissipated plus what
  // is still moving at its end, to the balance error the scenes accept (Validity/Maximum energy
  // error, 1e-2): the relaxation starts far from equilibrium, where the step's accounting of
  // friction and damping work is least exact (measured 0.7 % in 2D, 0.6 % in 3D; 0.4 % and 1.3 %
  // without damping)
  EXPECT_NEAR(stored0 - stored1, dissipated + left, 1e-2 * (stored0 - stored1));
}
