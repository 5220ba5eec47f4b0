/**
 * @file calibration_search.cc
 * The staged search of `carneiro calibrate` (see calibration_search.h).
 */
#include <apps/scenes/calibration_search.h>

#include <nlopt.hpp>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

namespace Scenes::Calibration
{
  namespace
  {
    std::string
    num(const double v)
    {
      std::ostringstream o;
      o << std::setprecision(4) << v;
      return o.str();
    }

    std::string
    percent(const double v)
    {
      std::ostringstream o;
      o << std::setprecision(3) << 100. * v << " %";
      return o.str();
    }

    bool
    within(const Targets &targets, const Measurement &m, const std::size_t p)
    {
      return std::abs(relative_error(m.mean[p], targets[p].value)) <= targets[p].tolerance;
    }

    /** The lattice relation nu(kappa) of a regular packing (2D hexagonal: (kappa-1)/(3 kappa+1);
     *  3D: (kappa-1)/(4 kappa+1)) and its inverse: only the first nu step uses it. */
    double
    lattice_stiffness_ratio(const double nu, const unsigned int dimension)
    {
      const double c = dimension == 2 ? 3. : 4.;
      const double n = std::min(nu, 0.95 / c); // the relation saturates at nu = 1/c
      return (1. + n) / (1. - c * n);
    }

    /** The sum of squared normalised errors of @p m: the measure of "closest". */
    double
    distance(const Targets &targets, const Measurement &m)
    {
      if (!m.ok)
        return std::numeric_limits<double>::infinity();
      double d = 0.;
      for (std::size_t p = 0; p < n_properties; ++p)
        {
          const double e = relative_error(m.mean[p], targets[p].value) / std::max(targets[p].tolerance, 1e-12);
          d += e * e;
        }
      return d;
    }

    double
    ratio(const Measurement &m)
    {
      return m.mean[uts] > 0. ? m.mean[ucs] / m.mean[uts] : 0.;
    }

    /** The search's state: the history and the best set so far. */
    struct Search
    {
      const Targets   &targets;
      const Bounds    &bounds;
      const Settings  &settings;
      const Evaluator &evaluate;
      Outcome          outcome;
      double           best_distance = std::numeric_limits<double>::infinity();

      /** Evaluate @p p; a failed run throws Failed. */
      const Measurement &
      run(const MicroParameters &p, const std::string &stage)
      {
        Iteration it;
        it.index       = outcome.history.size() + 1;
        it.stage       = stage;
        it.parameters  = p;
        it.measurement = evaluate(p, stage, false);
        outcome.history.push_back(it);
        const Measurement &m = outcome.history.back().measurement;
        if (!m.ok)
          throw Failed{"evaluation " + std::to_string(it.index) + " (" + stage + ") failed: " + m.problem};
        const double d = distance(targets, m);
        if (d < best_distance)
          {
            best_distance            = d;
            outcome.best             = p;
            outcome.best_measurement = m;
          }
        return m;
      }

      struct Failed
      {
        std::string what;
      };
      struct Refused
      {
        std::string what;
      };

      void
      refuse_if(const std::string &why, const Measurement &closest)
      {
        if (why.empty())
          return;
        outcome.closest = closest.mean;
        throw Refused{why};
      }

      /** The rescaling of E (modulus) and UTS (strengths) of @p p from @p m; throws Refused beyond the bounds. */
      MicroParameters
      rescale(MicroParameters p, const Measurement &m, const bool strengths)
      {
        const auto  &bm       = bounds[modulus];
        const double required = rescaled_modulus(p[modulus], m.mean[youngs_modulus], targets[youngs_modulus].value);
        const double e_bound  = m.mean[youngs_modulus] * std::clamp(required, bm.first, bm.second) / p[modulus];
        refuse_if(bound_refusal(modulus, required, bm, youngs_modulus, targets[youngs_modulus].value, e_bound), m);
        p[modulus] = required;
        if (strengths)
          {
            // UTS follows sigma_c (refused beyond its bounds); tau_c keeps tau_c/sigma_c within its
            // bounds, else stays at the bound (the ratio changes: stage 2 sees it)
            const double f   = strength_factor(m.mean[uts], targets[uts].value);
            const auto  &b   = bounds[tensile_strength];
            const double req = p[tensile_strength] * f;
            refuse_if(bound_refusal(tensile_strength, req, b, uts, targets[uts].value,
                                    m.mean[uts] * std::clamp(req, b.first, b.second) / p[tensile_strength]),
                      m);
            p[tensile_strength] = req;
            p[shear_strength] =
              std::clamp(p[shear_strength] * f, bounds[shear_strength].first, bounds[shear_strength].second);
          }
        return p;
      }
    };
  } // namespace

  const char *
  property_name(const std::size_t p)
  {
    static const char *names[n_properties] = {"E", "nu", "UCS", "UTS"};
    return names[p];
  }

  const char *
  property_unit(const std::size_t p)
  {
    return p == poisson_ratio ? "-" : "Pa";
  }

  const char *
  parameter_name(const std::size_t k)
  {
    static const char *names[n_parameters] = {"Modulus", "Stiffness ratio", "Tensile strength", "Shear strength",
                                              "Softening coefficient"};
    return names[k];
  }

  void
  Measurement::finish()
  {
    for (std::size_t p = 0; p < n_properties; ++p)
      {
        const auto  &v = per_seed[p];
        const double n = static_cast<double>(v.size());
        double       s = 0.;
        for (const double x : v)
          s += x;
        mean[p] = v.empty() ? 0. : s / n;
        double q = 0.;
        for (const double x : v)
          q += (x - mean[p]) * (x - mean[p]);
        scatter[p] = v.size() > 1 ? std::sqrt(q / (n - 1.)) : 0.;
      }
  }

  double
  relative_error(const double achieved, const double target)
  {
    return (achieved - target) / std::abs(target);
  }

  bool
  within_tolerance(const Targets &targets, const Measurement &m)
  {
    if (!m.ok)
      return false;
    for (std::size_t p = 0; p < n_properties; ++p)
      if (!within(targets, m, p))
        return false;
    return true;
  }

  double
  rescaled_modulus(const double modulus, const double measured, const double target)
  {
    return measured > 0. ? modulus * target / measured : modulus;
  }

  double
  strength_factor(const double measured_uts, const double target_uts)
  {
    return measured_uts > 0. ? target_uts / measured_uts : 1.;
  }

  double
  next_stiffness_ratio(const std::vector<std::pair<double, double>> &points, const double target,
                       const unsigned int dimension, const std::pair<double, double> &bounds)
  {
    if (points.empty())
      return std::clamp(lattice_stiffness_ratio(target, dimension), bounds.first, bounds.second);
    // the two evaluated points nearest the target in nu, with different kappa
    std::vector<std::pair<double, double>> sorted = points;
    std::sort(sorted.begin(), sorted.end(), [&](const auto &a, const auto &b) {
      return std::abs(a.second - target) < std::abs(b.second - target);
    });
    const auto &a = sorted.front();
    for (std::size_t i = 1; i < sorted.size(); ++i)
      {
        const auto &b = sorted[i];
        if (std::abs(b.first - a.first) > 1e-9 * a.first && std::abs(b.second - a.second) > 1e-12)
          {
            const double slope = (b.second - a.second) / (b.first - a.first);
            if (slope > 0.) // nu grows with kappa; a noisy pair of the other sign is not followed
              return std::clamp(a.first + (target - a.second) / slope, bounds.first, bounds.second);
          }
      }
    // one point (or no usable pair): a power law nu ~ kappa^s with the local exponent s of the
    // lattice relation at that kappa (the measured nu of a random packing differs from the
    // lattice's value, its sensitivity less)
    const double k0 = std::max(a.first, 1.05);
    const double c  = dimension == 2 ? 3. : 4.;
    const double s  = (c + 1.) * k0 / ((k0 - 1.) * (c * k0 + 1.)); // d ln nu / d ln kappa
    const double k  = a.second > 0. ? a.first * std::pow(target / a.second, 1. / s) : a.first;
    return std::clamp(k, bounds.first, bounds.second);
  }

  std::string
  scatter_refusal(const Targets &targets, const Measurement &m)
  {
    std::string out;
    for (std::size_t p = 0; p < n_properties; ++p)
      {
        if (m.per_seed[p].size() < 2 || m.mean[p] == 0.)
          continue;
        const double relative = m.scatter[p] / std::abs(m.mean[p]);
        if (relative > targets[p].tolerance)
          out += std::string(out.empty() ? "" : " ") + property_name(p) + " tolerance " +
                 percent(targets[p].tolerance) + " is tighter than the seed-to-seed scatter of " + property_name(p) +
                 " (sample standard deviation " + num(m.scatter[p]) + " " + property_unit(p) + " = " +
                 percent(relative) + " of the mean " + num(m.mean[p]) + " over " +
                 std::to_string(m.per_seed[p].size()) + " seeds): unreachable; loosen the tolerance to at least " +
                 percent(relative) + " or use larger specimens (Specimens/Width, Height).";
      }
    return out;
  }

  std::string
  bound_refusal(const std::size_t parameter, const double required, const std::pair<double, double> &bounds,
                const std::size_t property, const double target, const double at_bound)
  {
    if (required >= bounds.first && required <= bounds.second)
      return "";
    const bool low = required < bounds.first;
    return std::string(property_name(property)) + " = " + num(target) + " " + property_unit(property) +
           " is not reachable: it needs " + parameter_name(parameter) + " = " + num(required) + ", " +
           (low ? "below its lower" : "above its upper") + " bound " + num(low ? bounds.first : bounds.second) +
           "; the closest achievable is " + property_name(property) + " = " + num(at_bound) + " " +
           property_unit(property) + " (at the bound). Widen Parameters/" + parameter_name(parameter) +
           " bounds or change the target.";
  }

  Outcome
  calibrate(const Targets &targets, const Bounds &bounds, const MicroParameters &start, const Settings &settings,
            const Evaluator &evaluate)
  {
    Search s{targets, bounds, settings, evaluate, {}};
    try
      {
        // ---- stage 1 (and 3): rescaling (E <- modulus, nu <- stiffness ratio, UTS <- strengths) ----
        // false: not converged within max_iterations (the outcome says why)
        auto rescaling = [&](MicroParameters &p, Measurement &m, const std::string &label,
                             const unsigned int max_iterations) {
          std::vector<std::pair<double, double>> nu_points; // (kappa, nu) at the current beta, tau_c/sigma_c
          for (unsigned int i = 0;; ++i)
            {
              nu_points.emplace_back(p[stiffness_ratio], m.mean[poisson_ratio]);
              if (within(targets, m, youngs_modulus) && within(targets, m, poisson_ratio) && within(targets, m, uts))
                return true;
              if (i >= max_iterations)
                {
                  s.outcome.status = Outcome::not_converged;
                  s.outcome.reason = "the " + label + " stage did not bring E, nu and UTS within tolerance in " +
                                     std::to_string(max_iterations) +
                                     " evaluations (Search/Maximum rescaling iterations, Maximum final iterations).";
                  return false;
                }
              MicroParameters next = s.rescale(p, m, true);
              if (!within(targets, m, poisson_ratio))
                {
                  const auto  &b     = bounds[stiffness_ratio];
                  const double kappa = next_stiffness_ratio(nu_points, targets[poisson_ratio].value,
                                                            settings.dimension, b);
                  // the bound was evaluated and nu is still on the wrong side: unreachable
                  for (const auto &[k, nu] : nu_points)
                    if (k == kappa && (kappa == b.first || kappa == b.second))
                      s.refuse_if(std::string("nu = ") + num(targets[poisson_ratio].value) +
                                    " is not reachable: the stiffness ratio at its " +
                                    (kappa == b.first ? "lower" : "upper") + " bound " + num(kappa) +
                                    " gives nu = " + num(nu) + "; the closest achievable is nu = " + num(nu) +
                                    ". Widen Parameters/Stiffness ratio bounds or change the target.",
                                  m);
                  next[stiffness_ratio] = kappa;
                }
              p = next;
              m = s.run(p, label);
            }
        };

        MicroParameters p = start;
        Measurement     m = s.run(p, "rescale");
        s.refuse_if(scatter_refusal(targets, m), m);
        for (unsigned int round = 0;; ++round)
          {
            // nu measured over 10-50 % of the peak moves with the strengths: rescaled after each stage 2
            if (!rescaling(p, m, round == 0 ? "rescale" : "final",
                           round == 0 ? settings.max_rescaling_iterations - 1 : settings.max_final_iterations))
              return s.outcome;
            if (within_tolerance(targets, m))
              break;
            if (round >= settings.max_rounds)
              {
                s.outcome.status = Outcome::not_converged;
                s.outcome.reason = "UCS is outside its tolerance after " + std::to_string(round + 1) +
                                   " rounds of stage 2 and the rescaling (Search/Maximum rounds).";
                return s.outcome;
              }
        // ---- stage 2: UCS/UTS against beta and tau_c/sigma_c (NLopt) ----
        const double target_ratio = targets[ucs].value / targets[uts].value;
        const double ratio_tol    = 0.5 * targets[ucs].tolerance;
        if (std::abs(std::log(ratio(m) / target_ratio)) > ratio_tol)
          {
            const double sigma = p[tensile_strength];
            const double r0    = p[shear_strength] / sigma;
            const double r_lo  = bounds[shear_strength].first / sigma, r_hi = bounds[shear_strength].second / sigma;
            const auto  &bb    = bounds[softening];
            // the corner toward the target (UCS/UTS decreases with beta, grows with tau_c/sigma_c)
            const bool      up = ratio(m) < target_ratio;
            MicroParameters corner = p;
            corner[softening]      = up ? bb.first : bb.second;
            corner[shear_strength] = (up ? r_hi : std::max(r_lo, 1e-3)) * sigma;
            const Measurement mc   = round == 0 ? s.run(corner, "corner") : m;
            if (round == 0 &&
                (up ? ratio(mc) < target_ratio * (1. - ratio_tol) : ratio(mc) > target_ratio * (1. + ratio_tol)))
              {
                // the closest achievable: the corner's ratio with UTS rescaled to its target
                Measurement closest = mc;
                closest.mean[uts]   = targets[uts].value;
                closest.mean[ucs]   = ratio(mc) * targets[uts].value;
                closest.mean[youngs_modulus] = mc.mean[youngs_modulus];
                s.refuse_if("UCS/UTS = " + num(target_ratio) + " (UCS " + num(targets[ucs].value) + " Pa, UTS " +
                              num(targets[uts].value) + " Pa) is not reachable within the bounds: the " +
                              (up ? "largest" : "smallest") + " UCS/UTS is " + num(ratio(mc)) + " at " +
                              "Softening coefficient = " + num(corner[softening]) + ", Shear strength = " +
                              num(corner[shear_strength]) + " Pa (tau_c/sigma_c = " +
                              num(corner[shear_strength] / sigma) + ", the " +
                              (up ? "upper" : "lower") + " bound of Parameters/Shear strength bounds); the closest "
                              "achievable values are UCS = " + num(closest.mean[ucs]) + " Pa with UTS = " +
                              num(targets[uts].value) + " Pa. Widen Parameters/Shear strength bounds or "
                              "Softening coefficient bounds, or change the targets.",
                            closest);
              }
            if (round == 0 && std::abs(std::log(ratio(mc) / target_ratio)) <= ratio_tol)
              p = corner, m = mc;
            else
              {
                // NLopt on x = (ln beta, ln r); every evaluation keeps E and UTS rescaled
                const std::string    a   = settings.algorithm;
                const nlopt::algorithm algorithm = a == "cobyla"     ? nlopt::LN_COBYLA :
                                                   a == "neldermead" ? nlopt::LN_NELDERMEAD :
                                                   a == "sbplx"      ? nlopt::LN_SBPLX :
                                                                       nlopt::LN_BOBYQA;
                nlopt::opt           opt(algorithm, 2);
                const std::vector<double> lo{std::log(bb.first), std::log(std::max(r_lo, 1e-3))},
                  hi{std::log(bb.second), std::log(r_hi)};
                opt.set_lower_bounds(lo);
                opt.set_upper_bounds(hi);
                // first steps of a factor 2 in beta and 1.5 in tau_c/sigma_c (or a quarter of a
                // narrower range): a quarter of wide bounds (tau_c from 0.1 MPa to 10 GPa) jumped
                // to degenerate specimens
                opt.set_initial_step({std::min(0.25 * (hi[0] - lo[0]), std::log(2.)),
                                      std::min(0.25 * (hi[1] - lo[1]), std::log(1.5))});
                opt.set_maxeval(settings.max_optimiser_evaluations);
                opt.set_stopval(ratio_tol * ratio_tol);
                opt.set_xtol_rel(1e-3);
                MicroParameters current = s.rescale(p, m, true);
                double          best    = std::numeric_limits<double>::infinity();
                MicroParameters best_p  = p;
                Measurement     best_m  = m;
                std::string     failure;
                auto objective = [&](const std::vector<double> &x) {
                  MicroParameters q = current;
                  q[softening]      = std::exp(x[0]);
                  q[shear_strength] = std::exp(x[1]) * q[tensile_strength];
                  try
                    {
                      const Measurement &mq = s.run(q, "optimise");
                      const double       e  = std::log(ratio(mq) / target_ratio);
                      if (e * e < best)
                        best = e * e, best_p = q, best_m = mq;
                      // E and UTS follow by the exact rescaling, for the next evaluation
                      MicroParameters r = q;
                      r[modulus]        = rescaled_modulus(q[modulus], mq.mean[youngs_modulus],
                                                    targets[youngs_modulus].value);
                      const double f = strength_factor(mq.mean[uts], targets[uts].value);
                      if (q[tensile_strength] * f >= bounds[tensile_strength].first &&
                          q[tensile_strength] * f <= bounds[tensile_strength].second)
                        current[tensile_strength] = q[tensile_strength] * f;
                      current[modulus] = std::clamp(r[modulus], bounds[modulus].first, bounds[modulus].second);
                      return e * e;
                    }
                  catch (const Search::Failed &f)
                    {
                      failure = f.what;
                      throw nlopt::forced_stop();
                    }
                };
                auto trampoline = [](unsigned, const double *x, double *, void *data) {
                  auto &f = *static_cast<decltype(objective) *>(data);
                  return f(std::vector<double>(x, x + 2));
                };
                std::vector<double> x{std::log(std::clamp(p[softening], bb.first, bb.second)),
                                      std::log(std::clamp(r0, std::max(r_lo, 1e-3), r_hi))};
                double              f_min = 0.;
                try
                  {
                    opt.set_min_objective(trampoline, &objective);
                    opt.optimize(x, f_min);
                  }
                catch (const nlopt::forced_stop &)
                  {
                    throw Search::Failed{failure};
                  }
                catch (const std::exception &)
                  {
                    // roundoff-limited or similar: the best point so far is taken
                  }
                if (!failure.empty())
                  throw Search::Failed{failure};
                p = best_p;
                m = best_m;
                if (std::sqrt(best) > ratio_tol * 2.)
                  {
                    s.outcome.status = Outcome::not_converged;
                    s.outcome.reason = "stage 2 (NLopt " + a + ") reached UCS/UTS = " + num(ratio(m)) +
                                       " against the target " + num(target_ratio) + " in " +
                                       std::to_string(settings.max_optimiser_evaluations) +
                                       " evaluations (Search/Maximum optimiser evaluations).";
                    return s.outcome;
                  }
              }
          }

          }
        // the scatter moves with the parameters (UCS spreads more at other beta and tau_c/sigma_c):
        // checked again where the search ended, so that a tolerance below the final scatter is
        // refused as the first evaluation's would be
        s.refuse_if(scatter_refusal(targets, m), m);
        s.outcome.status           = Outcome::calibrated;
        s.outcome.best             = p;
        s.outcome.best_measurement = m;
        // ---- validation on seeds the search did not use ----
        s.outcome.validation = evaluate(p, "validation", true);
        s.outcome.validated  = true;
      }
    catch (const Search::Refused &r)
      {
        s.outcome.status = Outcome::refused;
        s.outcome.reason = r.what;
      }
    catch (const Search::Failed &f)
      {
        s.outcome.status = Outcome::failed;
        s.outcome.reason = f.what;
      }
    return s.outcome;
  }
} // namespace Scenes::Calibration
