/**
 * @file calibration_search.h
 * The staged search of `carneiro calibrate` (apps/calibrate.h): macro-properties
 * of a rock (E, nu, UCS, UTS) in, micro-parameters of the bonded material out
 * (PHYSICS.md §6).  Pure: the specimen runs come in through an Evaluator, so
 * the unit tests drive the search with closed-form materials.
 *
 * Stages (each evaluation is one set of micro-parameters run on every seed):
 *  1. rescale: at fixed stiffness ratio, E is linear in the moduli (E_c = Ē_c;
 *     all stiffnesses scale together): E_c <- E_c E_target / E; nu depends on the
 *     stiffness ratio kappa = kappa_bar only: a secant step on nu(kappa) (the first
 *     step a power law with the local exponent of the lattice relation
 *     nu = (kappa-1)/(3 kappa+1) in 2D, (kappa-1)/(4 kappa+1) in 3D); the strengths at a fixed tau_c/sigma_c and
 *     beta scale the strengths of the specimens: sigma_c, tau_c <- (.) UTS_target / UTS.
 *     Repeated until E, nu and UTS are within tolerance.
 *  2. optimise: UCS/UTS is scale free; it depends on beta and tau_c/sigma_c
 *     (decreasing in beta, increasing in tau_c/sigma_c: Ma & Huang 2018).  The
 *     corner of the bounds that moves UCS/UTS toward the target is evaluated
 *     first (unreachable: refused); then NLopt (derivative-free, bounded) on
 *     (ln beta, ln tau_c/sigma_c) minimises (ln (UCS/UTS) - ln (UCS_target / UTS_target))^2,
 *     every evaluation rescaled as in stage 1 for E and UTS.
 *  3. final: stage 1 again at the new beta and tau_c/sigma_c (nu, measured over
 *     10-50 % of the peak, moves with the strengths); if UCS left its tolerance,
 *     stage 2 and 3 again (Settings::max_rounds).
 * Refusals: a required parameter outside its bounds (the closest achievable
 * value is the one at the bound), and a tolerance tighter than the
 * seed-to-seed scatter of the property (relative sample standard deviation).
 */
#pragma once

#include <array>
#include <cstddef>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace Scenes::Calibration
{
  /** The macro-properties, in this order everywhere. */
  enum Property : std::size_t
  {
    youngs_modulus = 0,
    poisson_ratio  = 1,
    ucs            = 2,
    uts            = 3
  };
  constexpr std::size_t n_properties = 4;
  /** "E", "nu", "UCS", "UTS". */
  const char *
  property_name(std::size_t p);
  /** "Pa" or "-". */
  const char *
  property_unit(std::size_t p);

  /** The micro-parameters that vary (density, friction, radius multiplier stay as the scenes set them). */
  enum Parameter : std::size_t
  {
    modulus          = 0, ///< E_c = Ē_c, Pa
    stiffness_ratio  = 1, ///< kappa = kappa_bar
    tensile_strength = 2, ///< sigma_bar_c, Pa
    shear_strength   = 3, ///< tau_bar_c, Pa
    softening        = 4  ///< beta
  };
  constexpr std::size_t n_parameters = 5;
  /** The .prm entry name of a parameter ("Modulus", ...). */
  const char *
  parameter_name(std::size_t k);

  using MicroParameters = std::array<double, n_parameters>;

  struct Target
  {
    double value     = 0.; ///< Pa for E, UCS, UTS
    double tolerance = 0.; ///< relative (0.05: 5 %)
  };
  using Targets = std::array<Target, n_properties>;
  using Bounds  = std::array<std::pair<double, double>, n_parameters>;

  /** One evaluation: the properties of every seed's specimens, their mean and scatter. */
  struct Measurement
  {
    bool                                         ok = false; ///< every run succeeded
    std::string                                  problem;    ///< why not ok
    std::array<std::vector<double>, n_properties> per_seed;
    std::array<double, n_properties>             mean{};
    std::array<double, n_properties>             scatter{}; ///< sample standard deviation over the seeds (0 for one)
    /** mean and scatter from per_seed. */
    void
    finish();
  };

  /** Runs the specimens of one parameter set; @p stage names the evaluation, @p validation: on the
   *  validation seeds instead of the search's. */
  using Evaluator = std::function<Measurement(const MicroParameters &, const std::string &stage, bool validation)>;

  struct Settings
  {
    unsigned int dimension                 = 2;
    unsigned int max_rescaling_iterations  = 6;
    unsigned int max_optimiser_evaluations = 16;
    unsigned int max_final_iterations      = 3; ///< of each rescaling after a stage 2
    unsigned int max_rounds                = 2; ///< of stage 2 followed by a rescaling
    std::string  algorithm                 = "cobyla"; ///< NLopt LN_COBYLA | LN_BOBYQA | LN_NELDERMEAD | LN_SBPLX
  };

  struct Iteration
  {
    std::size_t     index = 0; ///< 1, 2, ...
    std::string     stage;     ///< rescale, corner, optimise, final, validation
    MicroParameters parameters{};
    Measurement     measurement;
  };

  struct Outcome
  {
    enum Status
    {
      calibrated,    ///< every target within its tolerance (search seeds)
      not_converged, ///< the iterations ran out; the closest set is given
      refused,       ///< a target is unreachable within the bounds, or a tolerance is below the scatter
      failed         ///< a specimen run failed
    } status = failed;
    std::string                      reason; ///< refused / failed / not converged: why, with the closest values
    MicroParameters                  best{};
    Measurement                      best_measurement;
    /** refused: the closest achievable values of the properties (the evaluated set nearest the target). */
    std::array<double, n_properties> closest{};
    std::vector<Iteration>           history;
    bool                             validated = false; ///< a validation run was made
    Measurement                      validation;
  };

  /** Relative error (a - t)/|t|. */
  double
  relative_error(double achieved, double target);

  /** True if every mean of @p m is within the tolerance of its target. */
  bool
  within_tolerance(const Targets &targets, const Measurement &m);

  /** Stage 1, E: the modulus that gives @p target at a fixed stiffness ratio (E is linear in E_c = Ē_c). */
  double
  rescaled_modulus(double modulus, double measured, double target);

  /** Stage 1, UTS: the strength factor sigma_c, tau_c <- factor (.) (the strengths scale the specimen's). */
  double
  strength_factor(double measured_uts, double target_uts);

  /** Stage 1, nu: the next stiffness ratio from the evaluated points (kappa, nu) (secant on the two
   *  nearest the target; with one point, nu ~ kappa^s with the local exponent s of the lattice
   *  relation of @p dimension; with none, the lattice relation), within @p bounds. */
  double
  next_stiffness_ratio(const std::vector<std::pair<double, double>> &points, double target, unsigned int dimension,
                       const std::pair<double, double> &bounds);

  /** The refusal of tolerances tighter than the seed-to-seed scatter: for every property whose
   *  relative scatter (sample std / |mean|, two or more seeds) exceeds its tolerance, a sentence
   *  naming the scatter; empty if none (or one seed: not measured). */
  std::string
  scatter_refusal(const Targets &targets, const Measurement &m);

  /** A parameter required outside its bounds: the sentence of the refusal, or empty if @p required is
   *  within them. @p property is what could not be reached, @p at_bound its value at the bound. */
  std::string
  bound_refusal(std::size_t parameter, double required, const std::pair<double, double> &bounds,
                std::size_t property, double target, double at_bound);

  /** Run the staged search from @p start (within @p bounds) with @p evaluate. */
  Outcome
  calibrate(const Targets &targets, const Bounds &bounds, const MicroParameters &start, const Settings &settings,
            const Evaluator &evaluate);
} // namespace Scenes::Calibration
