// The staged search of `carneiro calibrate` (apps/scenes/calibration_search.h) on
// closed-form materials: the exact rescalings, the nu step, the refusals (a target
// beyond the bounds, a tolerance below the seed-to-seed scatter) and a whole search
// that recovers targets made from a hidden parameter set.  The expected numbers come
// from the closed forms below, never from what the search returned.
#include <apps/scenes/calibration_search.h>

#include <gtest/gtest.h>

#include <cmath>

using namespace Scenes::Calibration;

namespace
{
  /** A synthetic bonded material: E linear in the modulus at fixed kappa, nu of kappa only
   *  (plus an optional weak dependence on tau_c/sigma_c, as the measured nu of the specimens
   *  has), the strengths linear in sigma_c at fixed beta and r = tau_c/sigma_c, UCS/UTS
   *  decreasing in beta and increasing in r. */
  struct Model
  {
    double nu_r_coupling = 0.;

    double
    e(const MicroParameters &p) const
    {
      return 0.8 * p[modulus] * (1. + 0.1 / p[stiffness_ratio]);
    }
    double
    nu(const MicroParameters &p) const
    {
      const double k = p[stiffness_ratio];
      return (k - 1.) / (3. * k + 1.) + 0.05 + nu_r_coupling * std::log(r(p) / 5.);
    }
    static double
    r(const MicroParameters &p)
    {
      return p[shear_strength] / p[tensile_strength];
    }
    static double
    ratio(const double beta, const double r)
    {
      return 3. + 4. * std::sqrt(r) / (1. + 4. * beta);
    }
    double
    uts_of(const MicroParameters &p) const
    {
      return 0.7 * p[tensile_strength] / (1. + 0.5 * p[softening]);
    }
    double
    ucs_of(const MicroParameters &p) const
    {
      return ratio(p[softening], r(p)) * uts_of(p);
    }
    Measurement
    measure(const MicroParameters &p) const
    {
      Measurement m;
      m.ok = true;
      m.per_seed[youngs_modulus] = {e(p)};
      m.per_seed[poisson_ratio]  = {nu(p)};
      m.per_seed[ucs]            = {ucs_of(p)};
      m.per_seed[uts]            = {uts_of(p)};
      m.finish();
      return m;
    }
  };

  Bounds
  default_bounds()
  {
    return {{{1e9, 500e9}, {1., 5.}, {1e5, 1e9}, {1e5, 1e10}, {0.02, 2.}}};
  }

  MicroParameters
  default_start()
  {
    return {50e9, 2.5, 20e6, 100e6, 0.1};
  }

  Targets
  targets_of(const Model &model, const MicroParameters &hidden, const double tolerance)
  {
    const auto m = model.measure(hidden);
    Targets    t;
    for (std::size_t p = 0; p < n_properties; ++p)
      t[p] = {m.mean[p], tolerance};
    return t;
  }

  /** E, nu, UCS, UTS targets, each to 5 %. */
  Targets
  targets_5_percent(const double e, const double nu, const double ucs_value, const double uts_value)
  {
    Targets t;
    t[youngs_modulus] = {e, 0.05};
    t[poisson_ratio]  = {nu, 0.05};
    t[ucs]            = {ucs_value, 0.05};
    t[uts]            = {uts_value, 0.05};
    return t;
  }

  Evaluator
  evaluator(const Model &model, unsigned int &count)
  {
    return [&model, &count](const MicroParameters &p, const std::string &, bool) {
      ++count;
      return model.measure(p);
    };
  }
} // namespace

TEST(CalibrationSearch, ModulusRescalingIsExactForALinearMaterial)
{
  const Model     model;
  MicroParameters p      = default_start();
  const double    target = 31.7e9;
  p[modulus]             = rescaled_modulus(p[modulus], model.e(p), target);
  EXPECT_NEAR(model.e(p), target, 1e-12 * target);
  // no measurement (0): unchanged
  EXPECT_EQ(rescaled_modulus(5e9, 0., 1e9), 5e9);
}

TEST(CalibrationSearch, StrengthRescalingKeepsTheRatioAndHitsUts)
{
  const Model     model;
  MicroParameters p      = default_start();
  const double    before = model.ucs_of(p) / model.uts_of(p);
  const double    f      = strength_factor(model.uts_of(p), 7.5e6);
  p[tensile_strength] *= f;
  p[shear_strength] *= f;
  EXPECT_NEAR(model.uts_of(p), 7.5e6, 1e-9 * 7.5e6);
  EXPECT_NEAR(model.ucs_of(p) / model.uts_of(p), before, 1e-12 * before);
}

TEST(CalibrationSearch, StiffnessRatioStep)
{
  const std::pair<double, double> bounds{1., 5.};
  // two points on a straight line nu = 0.1 + 0.05 kappa: the secant step is exact
  const std::vector<std::pair<double, double>> line{{1.5, 0.175}, {3., 0.25}};
  EXPECT_NEAR(next_stiffness_ratio(line, 0.2, 2, bounds), 2., 1e-12);
  // clamped to the bounds
  EXPECT_EQ(next_stiffness_ratio(line, 0.9, 2, bounds), 5.);
  EXPECT_EQ(next_stiffness_ratio(line, 0.01, 2, bounds), 1.);
  // one point on the 2D lattice relation nu = (kappa-1)/(3 kappa+1): the step goes the right
  // way and ends closer to kappa* = 2 (nu* = 1/7) than the start 3
  const auto   lattice = [](const double k) { return (k - 1.) / (3. * k + 1.); };
  const double k1      = next_stiffness_ratio({{3., lattice(3.)}}, lattice(2.), 2, bounds);
  EXPECT_LT(k1, 3.);
  EXPECT_LT(std::abs(k1 - 2.), 0.5 * std::abs(3. - 2.)); // at least halves the distance
  // no point: the inverse of the lattice relation
  EXPECT_NEAR(next_stiffness_ratio({}, lattice(2.), 2, bounds), 2., 1e-12);
}

TEST(CalibrationSearch, ToleranceBelowTheScatterIsRefusedNamingIt)
{
  Measurement m;
  m.ok                       = true;
  m.per_seed[youngs_modulus] = {9e9, 10e9, 11e9}; // sample std 1e9 = 10 % of the mean
  m.per_seed[poisson_ratio]  = {0.2, 0.2, 0.2};
  m.per_seed[ucs]            = {100e6, 100e6, 100e6};
  m.per_seed[uts]            = {10e6, 10e6, 10e6};
  m.finish();
  EXPECT_NEAR(m.scatter[youngs_modulus], 1e9, 1e-6);
  Targets t;
  for (auto &x : t)
    x = {1., 0.05};
  const std::string why = scatter_refusal(t, m);
  EXPECT_NE(why.find("E tolerance 5 %"), std::string::npos) << why;
  EXPECT_NE(why.find("10 %"), std::string::npos) << why;
  EXPECT_EQ(why.find("UCS"), std::string::npos) << why;
  t[youngs_modulus].tolerance = 0.15;
  EXPECT_EQ(scatter_refusal(t, m), "");
  // one seed: the scatter is not measured, nothing is refused
  Measurement one;
  for (std::size_t p = 0; p < n_properties; ++p)
    one.per_seed[p] = {1.};
  one.finish();
  t[youngs_modulus].tolerance = 1e-4;
  EXPECT_EQ(scatter_refusal(t, one), "");
}

TEST(CalibrationSearch, BoundRefusalNamesTheClosestValue)
{
  EXPECT_EQ(bound_refusal(modulus, 5e9, {1e9, 10e9}, youngs_modulus, 4e9, 4e9), "");
  const std::string why = bound_refusal(modulus, 20e9, {1e9, 10e9}, youngs_modulus, 8e9, 4e9);
  EXPECT_NE(why.find("upper bound 1e+10"), std::string::npos) << why;
  EXPECT_NE(why.find("closest achievable is E = 4e+09"), std::string::npos) << why;
  EXPECT_NE(why.find("Parameters/Modulus bounds"), std::string::npos) << why;
}

TEST(CalibrationSearch, RecoversTargetsOfAHiddenSet)
{
  for (const double coupling : {0., 0.02})
    {
      Model model;
      model.nu_r_coupling = coupling;
      // the hidden set: another modulus, kappa, strengths, beta and r than the start
      const MicroParameters hidden  = {23e9, 1.8, 11e6, 35e6, 0.4};
      const Targets         targets = targets_of(model, hidden, 0.02);
      unsigned int          count   = 0;
      Settings              settings;
      settings.max_optimiser_evaluations = 40;
      const Outcome o = calibrate(targets, default_bounds(), default_start(), settings, evaluator(model, count));
      ASSERT_EQ(o.status, Outcome::calibrated) << o.reason;
      for (std::size_t p = 0; p < n_properties; ++p)
        EXPECT_LE(std::abs(model.measure(o.best).mean[p] / targets[p].value - 1.), 0.02) << property_name(p);
      EXPECT_TRUE(o.validated);
      bool optimised = false;
      for (const auto &it : o.history)
        optimised = optimised || it.stage == "optimise";
      EXPECT_TRUE(optimised); // the start's UCS/UTS (9.4) is far from the hidden set's (6.3)
      EXPECT_EQ(count, o.history.size() + 1); // + the validation
    }
}

TEST(CalibrationSearch, UnreachableStrengthRatioIsRefusedWithTheClosestValue)
{
  const Model model;
  const Targets targets   = targets_5_percent(40e9, 0.2, 400e6, 10e6); // UCS/UTS = 40
  Bounds bounds           = default_bounds();
  bounds[shear_strength]  = {1e6, 60e6}; // tau_c capped
  MicroParameters start   = default_start();
  start[shear_strength]   = 30e6;
  unsigned int  count     = 0;
  const Outcome o         = calibrate(targets, bounds, start, {}, evaluator(model, count));
  ASSERT_EQ(o.status, Outcome::refused) << o.reason;
  EXPECT_NE(o.reason.find("UCS/UTS = 40"), std::string::npos) << o.reason;
  // the largest ratio within the bounds: beta at its lower bound, tau_c at its cap, with sigma_c
  // as stage 1 left it (UTS = 10 MPa: sigma_c = 10e6 (1 + 0.5 beta)/0.7 at beta = 0.1)
  const double sigma = 10e6 * (1. + 0.5 * 0.1) / 0.7;
  const double best  = Model::ratio(0.02, 60e6 / sigma);
  EXPECT_NEAR(o.closest[ucs] / o.closest[uts], best, 0.01 * best);
  EXPECT_FALSE(o.validated);
}

TEST(CalibrationSearch, UnreachablePoissonRatioIsRefused)
{
  const Model model;
  // kappa <= 5 gives nu at most 4/16 + 0.05 = 0.3
  const Targets targets   = targets_5_percent(40e9, 0.4, 90e6, 10e6);
  unsigned int  count     = 0;
  Settings      settings;
  settings.max_rescaling_iterations = 10;
  const Outcome o = calibrate(targets, default_bounds(), default_start(), settings, evaluator(model, count));
  ASSERT_EQ(o.status, Outcome::refused) << o.reason;
  EXPECT_NE(o.reason.find("nu = 0.4 is not reachable"), std::string::npos) << o.reason;
  EXPECT_NEAR(o.closest[poisson_ratio], 0.3, 1e-12);
}

TEST(CalibrationSearch, UnreachableModulusIsRefused)
{
  const Model model;
  const Targets targets   = targets_5_percent(400e9, 0.2, 90e6, 10e6);
  Bounds bounds           = default_bounds();
  bounds[modulus]         = {10e9, 100e9};
  unsigned int  count     = 0;
  const Outcome o         = calibrate(targets, bounds, default_start(), {}, evaluator(model, count));
  ASSERT_EQ(o.status, Outcome::refused) << o.reason;
  // E at the bound: 0.8 * 100e9 * (1 + 0.1/2.5)
  EXPECT_NE(o.reason.find("closest achievable is E = 8.32e+10"), std::string::npos) << o.reason;
}

TEST(CalibrationSearch, ShearStrengthAtItsCapIsKeptNotRefused)
{
  // the strength rescaling would take tau_c beyond its cap: tau_c stays at the cap and the
  // search goes on (here to the targets of a set with tau_c at the cap)
  const Model           model;
  Bounds                bounds = default_bounds();
  bounds[shear_strength]       = {1e6, 40e6};
  const MicroParameters hidden = {30e9, 2., 10e6, 40e6, 0.3};
  const Targets         targets = targets_of(model, hidden, 0.03);
  MicroParameters       start   = default_start();
  start[shear_strength]         = 40e6;
  start[tensile_strength]       = 30e6;
  unsigned int count            = 0;
  Settings     settings;
  settings.max_optimiser_evaluations = 40;
  const Outcome o = calibrate(targets, bounds, start, settings, evaluator(model, count));
  ASSERT_EQ(o.status, Outcome::calibrated) << o.reason;
  EXPECT_LE(o.best[shear_strength], 40e6);
}

// The scatter moves with the parameters: a tolerance the first evaluation's scatter allows can be
// below the scatter where the search ends, and is refused there too (it was checked at the first
// evaluation only).  Synthetic: three seeds whose UCS spreads by +-0.6/(UCS/UTS) of the mean (sample
// sd exactly that fraction), so 6.4 % at the start (UCS/UTS 9.4) and 10.5 % at the hidden set's 5.7;
// the UCS tolerance 8 % lies between.
TEST(CalibrationSearch, ScatterAboveTheToleranceWhereTheSearchEndsIsRefused)
{
  Model                 model;
  const MicroParameters hidden  = {23e9, 1.8, 11e6, 35e6, 0.4};
  Targets               targets = targets_of(model, hidden, 0.02);
  targets[ucs].tolerance        = 0.08;
  const auto spread = [](const Measurement &m) { return 0.6 / (m.mean[ucs] / m.mean[uts]); };
  const Evaluator three_seeds = [&model, &spread](const MicroParameters &p, const std::string &, bool) {
    Measurement one = model.measure(p), m;
    m.ok            = true;
    const double s  = spread(one);
    for (std::size_t q = 0; q < n_properties; ++q)
      {
        const double v  = one.mean[q];
        const double sq = q == ucs ? s : 0.;
        m.per_seed[q]   = {v * (1. - sq), v, v * (1. + sq)};
      }
    m.finish();
    return m;
  };
  EXPECT_LT(spread(model.measure(default_start())), 0.08); // the first evaluation passes
  EXPECT_GT(spread(model.measure(hidden)), 0.08);          // where the targets are, it does not
  Settings settings;
  settings.max_optimiser_evaluations = 40;
  const Outcome o = calibrate(targets, default_bounds(), default_start(), settings, three_seeds);
  ASSERT_EQ(o.status, Outcome::refused) << o.reason;
  EXPECT_NE(o.reason.find("UCS tolerance 8"), std::string::npos) << o.reason;
  EXPECT_NE(o.reason.find("seed-to-seed scatter"), std::string::npos) << o.reason;
  EXPECT_FALSE(o.validated);
  // the closest values reported are where the search ended: within the tolerances of the targets
  for (std::size_t p = 0; p < n_properties; ++p)
    EXPECT_LE(std::abs(o.closest[p] / targets[p].value - 1.), targets[p].tolerance) << property_name(p);
}

TEST(CalibrationSearch, FailedRunStopsTheSearch)
{
  const Evaluator failing = [](const MicroParameters &, const std::string &, bool) {
    Measurement m;
    m.problem = "ucs_seed_1: exit code 2";
    return m;
  };
  Targets t;
  for (auto &x : t)
    x = {1., 0.05};
  t[ucs].value  = 10.;
  const Outcome o = calibrate(t, default_bounds(), default_start(), {}, failing);
  EXPECT_EQ(o.status, Outcome::failed);
  EXPECT_NE(o.reason.find("exit code 2"), std::string::npos) << o.reason;
}
