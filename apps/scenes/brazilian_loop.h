/**
 * @file brazilian_loop.h
 * The state of the Brazilian scene's time loop (BrazilianScene<dim>::Loop),
 * shared by the two units of the scene: brazilian_scene.cc (set-up, restore,
 * the loop: advance, record, check_stop, checkpoint) and
 * brazilian_scene_results.cc (what the run reports: timings, validity,
 * failure scenario, statistics.csv, results.h5, summary.json).
 *
 * What a checkpoint holds of the scene is listed once, by name
 * (Loop::scalar_fields(), record_fields()): save and restore go through the same
 * list (DEM::save_fields(), load_fields()), so a new field cannot shift the
 * others, and a checkpoint that lacks one is refused naming it.
 * Internal to apps/scenes/; include it from nothing else.
 */
#pragma once

#include <apps/scenes/brazilian_scene.h>
#include <apps/scenes/output/failure_classifier.h>
#include <apps/scenes/output/scene_output.h>

#include <array>
#include <chrono>
#include <cstdint>
#include <fstream>
#include <memory>
#include <vector>

namespace Scenes
{
  /** The names of the scene's checkpointed numbers begin with this. */
  constexpr char brazilian_checkpoint_prefix[] = "brazilian.";

  template <int dim>
  struct BrazilianScene<dim>::Loop
  {
    BrazilianResult result;

    // --- checkpointed (scalar_fields(), the arrays in BrazilianScene::write_checkpoint()) ---
    std::size_t   n_events_done = 0; ///< bond events annotated and written to events.csv
    std::size_t   broken_now    = 0; ///< bonds broken so far
    /** P_f so far and where it was reached (the maximum before failure, brazilian_scene.cc "Failure load") */
    double        peak = 0., disp_at_peak = 0., peak_time = 0.;
    std::uint64_t peak_step = 0;
    /** the maximum of the whole run, beside P_f */
    double        global_peak = 0., disp_at_global_peak = 0.;
    bool          failure_declared = false;
    /** hybrid: the load fell by Failure load drop after the peak; overlap damage no longer stops */
    bool          overlap_watch_relaxed = false;
    double        relaxed_at_peak = 0.;              ///< the peak load when it was relaxed, N
    std::size_t   overlap_events_at_relax = 0;       ///< overlap damage events then
    std::int64_t  span_step = -1, failure_step = -1;
    /** platen displacement when the load last fell below the stop fraction (-1: it is above), m */
    double        below_stop_since = -1.;
    /** hybrid: particles of the DEM at the failure load (a growing region: active then) */
    std::size_t   active_at_peak = 0;
    /** wall time of the loading stage in the processes before this one (a resumed run), s */
    double        wall_time_before = 0.;
    std::vector<double> rim_speed;        ///< per record: rigid-rotation rim speed, m/s
    std::vector<int>    crack_type;       ///< per bond: -1 intact, else DEM::BondEventType of its break
    std::vector<double> event_annotation; ///< (displacement, load) per event
    std::vector<double> frames;           ///< (time, step) per VTU frame
    /** (time, step, label: 0 first break, 1 failure load) per VTU frame of a moment */
    std::vector<double> moment_frames;
    /** step of the last capture of the frame at the failure load (a new maximum, at most one
     *  capture per Output/Statistics interval), + 1; 0: none */
    std::uint64_t       peak_frame_capture = 0;
    /** the stresses against Hondros during the loading: per statistics row, (sigma_xx, sigma_yy)
     *  in each measurement circle of StressProbe (the centre, then the loaded and the horizontal
     *  diameter), Pa */
    std::vector<double> stress_rows;
    double              stress_centre_z = 0.; ///< 3D: the mid-plane of the cylinder, m

    // --- this process only ---
    bool                              resumed     = false;
    bool                              spin_warned = false;
    std::unique_ptr<CrackSpanTracker> span;
    std::unique_ptr<VtuFrames<dim>>   vtu;
    /** the frame at the newest maximum before failure, not yet written (written when the
     *  failure is declared, at a checkpoint and at the end) */
    std::unique_ptr<FrameData<dim>>   peak_frame;
    CsvWriter                         events; ///< events.csv (opened on rank 0 only: the others write nothing)
    std::chrono::steady_clock::time_point t_run;
    double                            last_print = 0.;
    std::unique_ptr<StepForecast>     forecast;
    /** where the stresses are measured during the loading (open_outputs()) */
    struct StressProbe
    {
      double                        radius = 0.;   ///< of the measurement circles, m
      std::vector<DEM::Vector<dim>> points;        ///< their centres
      std::vector<double>           rho;           ///< position along its diameter over R
      std::vector<int>              axis;          ///< 0 centre, 1 loaded diameter, 2 horizontal
      /** the circle lies in the DEM-only region (always, unless the disk is hybrid: then a
       *  circle reaching into the overlap or the far field measures weighted particles only) */
      std::vector<int>              dem_only;
    } probe;
    double time_stepping = 0., time_statistics = 0., time_vtu = 0., time_checkpoint = 0.;

    // --- this step (advance()) ---
    std::array<double, 4> platens{}; ///< displacement top, bottom; load top, bottom
    double                load = 0., disp = 0., contact_load = 0.;
    bool                  dropped = false, reloaded = false;

    // --- after the loop (finish()) ---
    FailureClassification verdict;
    double                disp_end = 0.; ///< platen–platen displacement at the end, m

    /** The checkpointed numbers, by name: f(name, member) for each. */
    template <typename Self, typename F>
    static void
    scalar_fields(Self &s, F &&f)
    {
      f("n_events_done", s.n_events_done);
      f("broken_bonds", s.broken_now);
      f("peak_load", s.peak);
      f("displacement_at_peak", s.disp_at_peak);
      f("peak_step", s.peak_step);
      f("peak_time", s.peak_time);
      f("global_peak_load", s.global_peak);
      f("displacement_at_global_peak", s.disp_at_global_peak);
      f("failure_declared", s.failure_declared);
      f("overlap_watch_relaxed", s.overlap_watch_relaxed);
      f("relaxed_at_peak", s.relaxed_at_peak);
      f("overlap_events_at_relax", s.overlap_events_at_relax);
      f("crack_span_step", s.span_step);
      f("failure_step", s.failure_step);
      f("displacement_below_stop_fraction", s.below_stop_since);
      f("active_particles_at_peak", s.active_at_peak);
      f("wall_time", s.wall_time_before); // written as the wall time up to the checkpoint
      f("broken_bonds_at_peak", s.result.broken_at_peak);
      f("genesis_wall_time", s.result.genesis_wall_time);
      f("n_particles", s.result.n_particles);
      f("n_bonds", s.result.n_bonds);
      f("packing_porosity", s.result.packing.porosity);
      f("packing_mean_stress", s.result.packing.mean_stress);
      f("packing_mean_coordination", s.result.packing.mean_coordination);
      f("packing_floater_fraction", s.result.packing.floater_fraction);
      f("peak_contact_load", s.result.peak_contact_load);
      f("peak_frame_capture", s.peak_frame_capture);
      f("stress_centre_z", s.stress_centre_z);
    }

    /** The columns of a statistics row, by name: f(name, member) for each. */
    template <typename Row, typename F>
    static void
    record_fields(Row &r, F &&f)
    {
      f("step", r.step);
      f("time", r.time);
      f("displacement_top", r.displacement_top);
      f("displacement_bottom", r.displacement_bottom);
      f("load_top", r.load_top);
      f("load_bottom", r.load_bottom);
      f("bonds_intact", r.intact);
      f("bonds_softening", r.softening);
      f("bonds_broken", r.broken);
      f("kinetic", r.kinetic);
      f("stored", r.stored);
      f("boundary_work", r.boundary_work);
      f("dissipated", r.dissipated);
      f("local_damping", r.local_damping);
      f("viscous", r.viscous);
      f("friction", r.friction);
      f("bond_damage", r.bond_damage);
      f("balance_error", r.balance_error);
      f("contact_load_top", r.contact_load_top);
      f("contact_load_bottom", r.contact_load_bottom);
      f("forecast_steps", r.forecast_steps);
      f("centre_sigma_xx", r.centre_sigma_xx);
      f("centre_sigma_yy", r.centre_sigma_yy);
      f("contact_half_width", r.contact_half_width);
    }
  };
} // namespace Scenes
