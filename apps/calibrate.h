/**
 * @file calibrate.h
 * `carneiro calibrate TARGETS.prm [--jobs N] [--output DIR]`: the micro-parameters of the
 * bonded material (E_c = Ē_c, kappa = kappa_bar, sigma_bar_c, tau_bar_c, beta) that reproduce
 * measured E, nu, UCS and UTS, by the staged search of apps/scenes/calibration_search.h on the
 * uniaxial-compression and direct-tension scenes (each evaluation: both specimens on every seed,
 * run as carneiro processes through the sweep's pool, Sweep::run_processes, --jobs at once).
 *
 * TARGETS.prm (deal.II parameter file; `carneiro calibrate --help` lists the entries):
 *   set Output directory = calibration_out
 *   subsection Targets            # value and relative tolerance of each property
 *     set Young's modulus = 30e9  # Pa
 *     set Young's modulus tolerance = 0.05
 *     ... Poisson's ratio, UCS, UTS (Pa) and their tolerances
 *   end
 *   subsection Specimens          # scenes relative to TARGETS.prm
 *     set Uniaxial compression scene = uniaxial_2d.prm
 *     set Direct tension scene       = direct_tension_2d.prm
 *     set Width = ..., Height = ..., Minimum radius = ...  (empty: as the scenes set them)
 *     set Seeds = 1, 2, 3
 *     set Validation seeds = 11
 *   end
 *   subsection Parameters         # start values and bounds "lower, upper"
 *     set Modulus = 50e9
 *     set Modulus bounds = 1e9, 500e9
 *     ... Stiffness ratio, Tensile strength, Shear strength, Softening coefficient
 *   end
 *
 * Output (DIR): material.prm (the Material block to include in a scene), calibration.md,
 * convergence.png, stress_strain.png, summary.json, history.csv, eval_NNN_<stage>/ (the runs).
 * Exit codes: 0 calibrated, 1 bad input, 2 a run failed, not converged or interrupted,
 * 3 refused (a target unreachable within the bounds, or a tolerance below the scatter).
 */
#pragma once

namespace Calibrate
{
  /** Run the calibration; @p argv[1] is "calibrate". */
  int
  main(int argc, char **argv);
} // namespace Calibrate
