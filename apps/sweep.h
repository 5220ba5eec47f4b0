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

#include <sys/types.h>

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace Sweep
{
  /** One carneiro process of a sweep (or of `carneiro calibrate`): a scene file with
   *  overrides, run with --threads 1 into its own directory (stdout and stderr to
   *  DIRECTORY/run.log). */
  struct Run
  {
    std::string              scene;     ///< the scene parameter file (absolute)
    std::string              directory; ///< its output directory (absolute; created)
    std::vector<std::string> overrides; ///< Section/Entry=value, passed as --set
    bool                     resume = false; ///< continue from the checkpoint in directory (--resume)
    // filled in by run_processes()
    int    exit_code   = 0;     ///< of the process (128 + signal if killed)
    double seconds     = 0.;    ///< wall time of the process
    bool   started     = false; ///< a process was started (false: skipped, or it could not start)
    bool   interrupted = false; ///< it ended after SIGINT/SIGTERM was passed on to it
  };

  /** The running program's path (/proc/self/exe), or "carneiro". */
  std::string
  self_executable();

  /** Start @p run as a process of @p exe (a fresh start removes the directory's summary.json,
   *  checkpoint and parameters.prm first); its pid, or -1 with a message if it could not start. */
  pid_t
  launch(const Run &run, const std::string &exe);

  /** The process pool of the sweep: runs @p runs as processes of @p exe, at most @p jobs at
   *  once, in order.  @p before_start(i) is called just before run i would start: false skips it
   *  (and may change runs[i], e.g. its resume flag); @p on_end(i) when it ended (or could not
   *  start: started = false, exit code 127).  SIGINT/SIGTERM: no new run starts, the running ones
   *  get the signal (they write checkpoints) and are waited for.
   *  @return true if the pool was interrupted by a signal. */
  bool
  run_processes(std::vector<Run>                          &runs,
                int                                        jobs,
                const std::string                         &exe,
                const std::function<bool(std::size_t)>    &before_start,
                const std::function<void(std::size_t)>    &on_end);

  /** Maximum number of "Variable N" entries. */
  constexpr unsigned int max_variables = 6;

  /** @p text as a positive integer (--threads, --jobs), or -1 for anything
   *  else: 0, -1, "abc", "1.5", "2x", "". */
  int
  positive_integer(const std::string &text);

  /** The command line of `carneiro sweep|calibrate FILE [--jobs N] [--output DIR]` (@p argv[1] is the
   *  command, @p noun names FILE in messages, @p more_help prints after @p usage for --help).
   *  @return -1 to go on, else the exit code: 0 after --help, 1 for a bad command line. */
  int
  parse_pool_command_line(int argc, char **argv, const std::string &noun, const std::string &usage,
                          const std::function<void()> &more_help, std::string &file, std::string &output,
                          int &jobs);

  /** The last non-empty line of @p file (a run's run.log), or "(empty log)". */
  std::string
  last_line(const std::string &file);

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
