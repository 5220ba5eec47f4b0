/**
 * @file scene_output.h
 * Output pieces shared by the scenes (Brazilian test, calibration tests,
 * elastic verification, packing): the output directory, summary.json, the
 * time series (statistics.csv and results.h5), VTU frames of the particles,
 * bonds and cracks, and the ETA of the progress line.
 */
#pragma once

#include <dem/assembly.h>
#include <dem/vtu_writer.h>

#include <nlohmann/json.hpp>

#include <chrono>
#include <functional>
#include <cstdint>
#include <fstream>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace DEM::internal::hdf5
{
  class Writer;
}

namespace Scenes
{
  /**
   * Create @p dir (and its parents) and check that a file can be written in it.
   * @throws dealii::ExceptionBase naming Output/Directory, the value and the fix.
   */
  void
  ensure_output_directory(const std::string &dir);

  /**
   * The summary.json of a scene: a JSON object (nlohmann-json) written in the
   * order the entries were added.  A number that is not finite is written as
   * null (JSON has no NaN or inf), so every reader sees it as missing, never as
   * a number.  write() appends "provenance": the version, commit, build type,
   * compiler and thread count of the program that wrote it (build_info.h).
   */
  class JsonSummary
  {
  public:
    using Json = nlohmann::ordered_json;
    void
    add(const std::string &key, const double value);
    void
    add(const std::string &key, const int value)
    {
      object_[key] = value;
    }
    void
    add(const std::string &key, const std::size_t value)
    {
      object_[key] = value;
    }
    void
    add(const std::string &key, const std::int64_t value)
    {
      object_[key] = value;
    }
    void
    add(const std::string &key, const bool value)
    {
      object_[key] = value;
    }
    void
    add(const std::string &key, const std::string &value)
    {
      object_[key] = value;
    }
    void
    add(const std::string &key, const char *value)
    {
      add(key, std::string(value));
    }
    void
    add(const std::string &key, const std::vector<double> &values);
    void
    add(const std::string &key, const std::vector<std::string> &values)
    {
      object_[key] = values;
    }
    /** Any JSON value (an object, an array of objects, ...); non-finite numbers in it become null. */
    void
    add(const std::string &key, const Json &value);
    /** Every entry of the JSON object @p object (non-finite numbers become null). */
    void
    merge(const Json &object)
    {
      for (auto it = object.begin(); it != object.end(); ++it)
        add(it.key(), it.value());
    }
    /** The sizes every summary carries: n_particles, n_bonds, n_fe_dofs. */
    void
    add_model_size(const std::size_t n_particles, const std::size_t n_bonds, const std::size_t n_fe_dofs)
    {
      add("n_particles", n_particles);
      add("n_bonds", n_bonds);
      add("n_fe_dofs", n_fe_dofs);
    }
    /** The object so far. */
    const Json &
    json() const
    {
      return object_;
    }
    /** Write the object and its provenance to @p filename. @throws if it cannot be written. */
    void
    write(const std::string &filename) const;

  private:
    Json object_ = Json::object();
  };

  /** Parse a summary.json (or any JSON file). @throws naming the file when it is missing or not JSON. */
  nlohmann::ordered_json
  read_json_file(const std::string &filename);

  /**
   * The CSV writer of every scene and of the sweep (statistics.csv, events.csv,
   * profiles.csv, sweep.csv): a header line of column names, then rows of
   * cells separated by commas, numbers with 10 significant digits.  A writer
   * that was never opened (the ranks other than 0 under mpirun) writes
   * nothing.  Cells are written as given: a text cell that may hold a comma
   * or a quote is quoted by the caller.
   */
  class CsvWriter
  {
  public:
    CsvWriter() = default;
    /** open() at once. */
    CsvWriter(const std::string &file, const std::vector<std::string> &columns)
    {
      open(file, columns);
    }
    /** Create @p file and write the header. @throws naming the file if it cannot be written. */
    void
    open(const std::string &file, const std::vector<std::string> &columns);
    /** The next cell of the current row. */
    template <typename T>
    CsvWriter &
    operator<<(const T &cell)
    {
      if (n_cells_++ > 0)
        out_ << ',';
      out_ << cell;
      return *this;
    }
    /** End the current row. */
    void
    end_row()
    {
      out_ << '\n';
      n_cells_ = 0;
    }
    /** Push what was written to the file (e.g. an event, so that the file shows it as it happens). */
    void
    flush()
    {
      out_.flush();
    }

  private:
    std::ofstream out_;
    std::size_t   n_cells_ = 0;
  };

  /**
   * A time series: named columns (SI units in the names, e.g. "time_s") and
   * rows of numbers.  write() produces DIR/statistics.csv (one row per record)
   * and DIR/results.h5 with one dataset per column in the group /statistics,
   * each with its unit as the string attribute "units" (units_of()).
   */
  class TimeSeries
  {
  public:
    explicit TimeSeries(std::vector<std::string> names)
      : names_(std::move(names))
    {}
    /** Append a row; its size must equal the number of columns. */
    void
    add_row(const std::vector<double> &row);
    std::size_t
    n_rows() const
    {
      return rows_.size();
    }
    std::size_t
    n_columns() const
    {
      return names_.size();
    }
    const std::vector<double> &
    row(const std::size_t i) const
    {
      return rows_[i];
    }
    /** The SI unit of a column from its name's last part: _s s, _m m, _N N, _J J, _Pa Pa,
     *  _m_s m/s; otherwise "1" (a count, a ratio, a strain). */
    static std::string
    units_of(const std::string &name);
    /** Index of column @p name. @throws if there is none. */
    std::size_t
    column_index(const std::string &name) const;
    /** The values of column @p name. */
    std::vector<double>
    column(const std::string &name) const;
    /** statistics.csv and results.h5 (attributes: dimension and @p attributes; the columns in the
     *  group /statistics) into @p dir; @p more adds the scene's other tables to results.h5
     *  (e.g. the Brazilian scene's /events) before it is closed. */
    void
    write(const std::string &dir, const int dimension,
          const std::vector<std::pair<std::string, double>> &attributes = {},
          const std::function<void(DEM::internal::hdf5::Writer &)> &more = {}) const;

  private:
    std::vector<std::string>         names_;
    std::vector<std::vector<double>> rows_;
  };

  /** What a VTU frame shows of an assembly, captured at one step (to write it later:
   *  the frame at the failure load is known only once the load has fallen). */
  template <int dim>
  struct FrameData
  {
    double                              time = 0.;
    std::uint64_t                       step = 0;
    DEM::ParticleStore<dim>             particles;
    DEM::BondStore<dim>                 bonds;
    std::vector<dealii::Tensor<2, dim>> stress; ///< Love–Weber, per particle
    std::vector<DEM::ContactForce<dim>> contacts;
    std::vector<int>                    crack_types;
  };

  /**
   * VTU frames of an assembly: particles (with the Love–Weber stress),
   * bonds (with their forces and damage), cracks and the contact network into
   * DIR/vtu/, collected by DIR/particles.pvd, DIR/bonds.pvd, DIR/cracks.pvd and
   * DIR/contacts.pvd in time order.  Frames every N steps are named by their
   * step (vtu/particles_00012000.vtu); frames of a moment (the first break, the
   * failure load) by its label (vtu/particles_peak.vtu), written again if the
   * moment moves (a later, higher peak candidate replaces the file and its
   * collection entry).
   */
  template <int dim>
  class VtuFrames
  {
  public:
    /** @param[in] dir output directory (vtu/ is created in it) */
    VtuFrames(const std::string &dir, const std::vector<DEM::Material> &materials, const double thickness);
    /** Register an existing frame (after a resume) without writing it; @p label empty:
     *  a frame named by its step. */
    void
    add_existing(const double time, const std::uint64_t step, const std::string &label = "");
    /** Write the frame of @p assembly now; @p crack_types as in DEM::write_cracks_vtu. */
    void
    write(const DEM::BondedAssembly<dim> &assembly, const std::vector<int> &crack_types);
    /** Capture what a frame of @p assembly shows now (copies; O(N)). */
    static FrameData<dim>
    capture(const DEM::BondedAssembly<dim> &assembly, const std::vector<int> &crack_types);
    /** Write @p frame under @p label (empty: named by its step). */
    void
    write(const FrameData<dim> &frame, const std::string &label = "");
    /** Relative path of a frame file, e.g. vtu/particles_00000100.vtu, or with a label
     *  vtu/particles_peak.vtu. */
    static std::string
    frame_name(const std::string &kind, const std::uint64_t step, const std::string &label = "");

  private:
    std::string                         dir_;
    std::vector<DEM::Material>          materials_;
    double                              thickness_ = 1.;
    std::unique_ptr<DEM::PvdCollection> particles_, bonds_, cracks_, contacts_;
  };

  /**
   * Estimate of the remaining wall time of a loading run whose end is not known
   * in advance (PHYSICS.md §6, DESIGN.md §7).  Before the peak the run ends at
   * the latest at the displacement limit: ETA <= wall time so far times
   * (limit - displacement) / displacement.  After the peak the load falls
   * toward the stop fraction: the rate of that fall over the last updates
   * gives a second bound, and the smaller one is shown, always as "ETA <= ..."
   * (the run may stop sooner: at the peak drop).
   */
  class EtaEstimate
  {
  public:
    /** @param[in] displacement_limit displacement (m) at which the run stops at the latest */
    explicit EtaEstimate(const double displacement_limit)
      : limit_(displacement_limit)
    {}
    /**
     * Update with the current state and return the bound, s (a negative value:
     * no estimate yet).
     * @param[in] wall_time  wall time of the loading stage so far, s
     * @param[in] displacement current displacement (> 0 in the loading direction), m
     * @param[in] load       current load, N
     * @param[in] peak       peak load so far, N
     * @param[in] stop_load  load below which the run stops after the peak, N
     */
    double
    update(const double wall_time, const double displacement, const double load, const double peak,
           const double stop_load);
    /** "ETA <= 1 min 20 s" or "ETA unknown". */
    static std::string
    format(const double seconds);

  private:
    double limit_;
    double last_wall_ = -1., last_load_ = 0.;
  };

  /**
   * Forecast of the number of steps of a Brazilian run, for the ETA of its progress
   * line (steps, not wall time: the forecast is deterministic and testable; it
   * depends only on the statistics rows, so a resumed run forecasts the same).
   * Before the failure: the load rises to a target, the larger of the expected
   * failure load (expected_peak(): the bond strength taken as the tensile
   * strength of the disk) and 1.05 times the maximum so far, at the mean rate so
   * far (the maximum over its step), then a post-peak part, a fixed fraction (given) of
   * the steps to the peak.  After the failure is declared: the load falls to the
   * stop load at the rate since the previous row (also once the load has fallen
   * 10 % below the maximum: a crack that never spans).  Either way at most the
   * steps to the displacement limit (at the mean displacement rate); the ETA
   * also caps it at Loading/Maximum steps, the recorded forecast does not (it
   * would differ between a run and its resume with another limit).
   */
  class StepForecast
  {
  public:
    /** @param expected_peak failure load expected, N (> 0; 0: the running trend only)
     *  @param post_peak_fraction steps after the peak over the steps to it
     *  @param displacement_limit platen displacement at which the run stops, m
     *  @param max_steps the run's step limit */
    StepForecast(const double expected_peak, const double post_peak_fraction, const double displacement_limit,
                 const double max_steps)
      : expected_(expected_peak)
      , post_(post_peak_fraction)
      , limit_(displacement_limit)
      , max_steps_(max_steps)
    {}
    /** The Brazilian disk's failure load if its tensile strength were the bond strength
     *  sigma_c: P = pi D t sigma_c / 2, N (the example scenes: sigma_B/sigma_c 0.8-1.1). */
    static double
    expected_peak(const double diameter, const double thickness, const double bond_strength)
    {
      return 0.5 * 3.14159265358979323846 * diameter * thickness * bond_strength;
    }
    /**
     * The forecast total number of steps of the loading stage (-1: none yet).
     * @param step steps so far; @param load the load now, N; @param peak the maximum so
     * far, N, reached at @p peak_step; @param failed the failure has been declared;
     * @param stop_load the run stops when the load falls below it after the failure, N;
     * @param displacement platen displacement now, m; @param previous_step and
     * @param previous_load those of the previous statistics row (-1: none)
     */
    double
    total_steps(const double step, const double load, const double peak, const double peak_step, bool failed,
                const double stop_load, const double displacement, const double previous_step,
                const double previous_load) const;
    /** "ETA ~ 1 min 20 s" from the forecast @p total_steps (capped at Loading/Maximum steps), the
     *  steps so far and the wall time per step, or "ETA unknown". */
    std::string
    format(const double total_steps, const double step, const double seconds_per_step) const;

  private:
    double expected_, post_, limit_, max_steps_;
  };

  /**
   * @name Checkpoints of a scene's loading loop (DESIGN.md §7)
   * A checkpoint is DEM::BondedAssembly::save_state() plus the scene's own
   * loop state as named arrays; `--resume DIR` reads DIR/checkpoint.h5.
   */
  //@{
  /** The checkpoint of an output directory: DIR/checkpoint.h5. */
  std::string
  checkpoint_file(const std::string &dir);

  /**
   * Restore @p assembly from the checkpoint @p file and return the scene's
   * arrays.  @throws dealii::ExceptionBase if the file does not exist (saying
   * when checkpoints are written) or holds no array @p key (the scene's own:
   * a checkpoint of another scene).
   */
  template <int dim>
  std::map<std::string, std::vector<double>>
  load_checkpoint(DEM::BondedAssembly<dim> &assembly, const std::string &file, const std::string &key);

  /** The text of a RunInterrupted after the checkpoint was written into @p dir. */
  std::string
  interruption_message(const std::uint64_t step, const std::string &dir);

  /** A time series flattened row by row (for a checkpoint), and back. */
  std::vector<double>
  flatten(const TimeSeries &series);
  /** Append the rows of @p flat (as written by flatten()) to @p series.
   *  @throws if the values do not fill whole rows. */
  void
  append_rows(TimeSeries &series, const std::vector<double> &flat);
  //@}

  /** Seconds since @p t0. */
  inline double
  seconds_since(const std::chrono::steady_clock::time_point &t0)
  {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
} // namespace Scenes
