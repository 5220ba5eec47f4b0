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
 *
 * A restart (the same command again) compares each variant's whole resolved
 * parameter set (the base scene as it reads now, Fixed, its values of the
 * variables, defaults included) with the parameters.prm of its earlier run:
 * a variant with the same set and a summary.json is skipped, one with the same
 * set and a checkpoint but no summary (an interrupted run) continues with
 * --resume, and one whose set changed runs again from the start (the changed
 * entries are printed). SIGINT/SIGTERM stops the sweep: no new variant starts,
 * the running ones get the signal (they write checkpoints), sweep.csv is
 * written with their status, exit code 2.
 *
 * OUT/sweep.csv: variant, the variables, status (ok; failed: the run failed;
 * bad summary: the run exited 0 but its summary.json does not parse, or a
 * column's key is missing, null (a non-finite number), NaN, inf or of another
 * type, and that cell stays empty; interrupted; not run), skipped, exit_code,
 * problem (why the row is not ok), then the summary columns. Any row not ok
 * makes the exit code 2.
 */
#pragma once

#include <string>

namespace Sweep
{
  /** Maximum number of "Variable N" entries. */
  constexpr unsigned int max_variables = 6;

  /** @p text as a positive integer (--threads, --jobs), or -1 for anything
   *  else: 0, -1, "abc", "1.5", "2x", "". */
  int
  positive_integer(const std::string &text);

  /** True if @p file is a sweep file (it sets "Base scene"). */
  bool
  is_sweep_file(const std::string &file);

  /** `carneiro --validate SWEEP.prm`: read and check the sweep file (the base scene with
   *  the fixed overrides, every value of every variable, every variant) without running;
   *  prints the verdict. @return 0 valid, 1 bad input. */
  int
  validate_file(const std::string &file);

  /** Run the sweep; @p argv[1] is "sweep". Exit codes: 0 every variant
   *  succeeded (or had finished earlier), 1 bad input (nothing run), 2 some
   *  variant failed or gave a bad summary (the others ran), or the sweep was
   *  interrupted. */
  int
  main(int argc, char **argv);
} // namespace Sweep
