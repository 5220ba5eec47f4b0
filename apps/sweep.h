/**
 * @file sweep.h
 * `carneiro sweep SWEEP.prm [--jobs N] [--output DIR]`: runs a grid or a list
 * of overrides of a base scene, each variant as a separate carneiro process,
 * and collects every summary.json into OUT/sweep.csv (and OUT/sweep.png).
 *
 * SWEEP.prm (deal.II parameter file):
 *   set Base scene       = brazilian_2d.prm     # relative to the sweep file
 *   set Output directory = sweep_out
 *   set Mode             = grid                 # grid: cartesian product; list: i-th values together
 *   set Fixed            = Output/Write VTU=false; Output/Plots=false
 *   subsection Variables
 *     set Variable 1 = Material/Bond/Softening coefficient: 0.05, 0.1, 0.2
 *   end
 */
#pragma once

namespace Sweep
{
  /** Maximum number of "Variable N" entries. */
  constexpr unsigned int max_variables = 6;

  /** Run the sweep; @p argv[1] is "sweep". Exit codes: 0 every variant
   *  succeeded (or had finished earlier), 1 bad input (nothing run), 2 some
   *  variant failed (the others ran). */
  int
  main(int argc, char **argv);
} // namespace Sweep
