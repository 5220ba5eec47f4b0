/**
 * @file run_record.h
 * The run as a record: what the carneiro program keeps beside a run's results
 * so that it can be read, repeated and audited later.
 *  - DIR/log.txt: everything the run printed (standard output and error, and
 *    the plot script's output), after the first line giving the command and
 *    the date; a resumed run appends to it.
 *  - DIR/original.prm: the parameter file exactly as given (comments kept), and
 *    each file it includes (`include FILE`, recursively) copied beside it under
 *    its own name; DIR/parameters.prm holds the expanded values.
 *  - --print-parameters as text, JSON or markdown; the scripts (plots) found
 *    next to the installed program or in the source tree; shell quoting of
 *    paths handed to a shell.
 */
#pragma once

#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

namespace dealii
{
  class ParameterHandler;
}

namespace Apps
{
  /** While it lives: std::cout and std::cerr also go to a log file. */
  class RunLog
  {
  public:
    /** Open @p file (appended to if @p append) and write the first line: @p command and the date. */
    RunLog(const std::string &file, const std::string &command, const bool append);
    ~RunLog();
    RunLog(const RunLog &) = delete;
    RunLog &
    operator=(const RunLog &) = delete;

  private:
    class Tee;
    std::unique_ptr<std::ofstream> file_;
    std::unique_ptr<Tee>           out_, err_;
    std::streambuf *               old_out_ = nullptr, *old_err_ = nullptr;
  };

  /** Copy @p prm_file to DIR/original.prm and every file it includes (`include F` lines,
   *  F relative to the working directory as deal.II reads it, recursively) to DIR/<name of F>.
   *  @return the included files copied (their paths as written). */
  std::vector<std::string>
  copy_original_parameters(const std::string &prm_file, const std::string &dir);

  /** Output format of --print-parameters. */
  enum class ParameterFormat
  {
    text,    ///< every entry with documentation and allowed values (deal.II's Description style)
    json,    ///< deal.II's JSON: the entries with value, default_value, documentation, pattern_description
    markdown ///< one table per section: entry, default, allowed values, documentation
  };

  /** @p text as a ParameterFormat; @throws for another word (naming the choices). */
  ParameterFormat
  parameter_format(const std::string &text);

  /** Print every declared entry of @p prm in @p format. */
  void
  print_parameters(const dealii::ParameterHandler &prm, const ParameterFormat format, std::ostream &out);

  /** @p s quoted for a POSIX shell (single quotes; a quote inside becomes '\''). */
  std::string
  shell_quote(const std::string &s);

  /** Path of the script @p name (e.g. "plot_results.py"): beside an installed program
   *  (EXE_DIR/../share/carneiro/NAME) if it is there, else in the source tree (apps/NAME). */
  std::string
  script_path(const std::string &name);

  /** Run @p command through the shell, its output printed on std::cout (so the run log
   *  holds it). @return its exit status (0: success). */
  int
  run_and_print(const std::string &command);
} // namespace Apps
