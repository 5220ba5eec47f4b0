// Uniaxial compression and direct tension (calibration_scene.h): the specimen, platens or
// grips and a strain gauge, then run(): set_up | restore, open_outputs, the time loop
// (advance, record, check_stop, write_checkpoint), finish (strength, E and nu over 10-50 %
// of the peak) and write_results. Calls dem/ and the scene output (output/).
#include <apps/scenes/calibration_scene.h>
#include <apps/scenes/packing_scene.h>
#include <apps/scenes/output/scene_output.h>
#include <dem/state_arrays.h>

#include <deal.II/base/exceptions.h>
#include <deal.II/base/parameter_handler.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>

namespace Scenes
{
  void
  CalibrationParameters::parse(dealii::ParameterHandler &prm, const std::string &scene)
  {
    test = scene == "direct tension" ? Test::direct_tension : Test::uniaxial_compression;
    shared.parse(prm);
    specimen.parse(prm, shared.dimension);
    AssertThrow(specimen.shape != SpecimenParameters::Shape::disk,
                dealii::ExcMessage("Specimen/Shape = disk: Scene = " + scene +
                                   " needs a box (2D rectangle, 3D prism) or a 3D cylinder."));
    AssertThrow(specimen.height >= 2. * specimen.width,
                dealii::ExcMessage("Specimen/Height = " + std::to_string(specimen.height) +
                                   " m is less than twice Specimen/Width = " + std::to_string(specimen.width) +
                                   " m; calibration tests need Height/Width >= 2 (PHYSICS.md 6)."));
    const double speed_limit = 0.05 * specimen.height / 1e-4;
    AssertThrow(shared.platen_speed <= speed_limit,
                dealii::ExcMessage("Platens/Speed = " + std::to_string(shared.platen_speed) +
                                   " m/s is far from quasi-static for this specimen (more than 5% of the height per "
                                   "0.1 ms); lower it below " + std::to_string(speed_limit) + " m/s."));
    if (test == Test::direct_tension)
      {
        const double d_mean = shared.packing.min_radius * (1. + shared.packing.radius_ratio);
        AssertThrow(specimen.height > 4. * specimen.grip_thickness * d_mean,
                    dealii::ExcMessage("Specimen/Grip thickness = " + std::to_string(specimen.grip_thickness) +
                                       " particle diameters leaves less than half of Specimen/Height free; "
                                       "lower it or enlarge the specimen."));
      }
  }

  double
  least_squares_slope(const std::vector<double> &x, const std::vector<double> &y)
  {
    const std::size_t n = std::min(x.size(), y.size());
    if (n < 2)
      return 0.;
    double mx = 0., my = 0.;
    for (std::size_t i = 0; i < n; ++i)
      {
        mx += x[i];
        my += y[i];
      }
    mx /= n;
    my /= n;
    double sxx = 0., sxy = 0.;
    for (std::size_t i = 0; i < n; ++i)
      {
        sxx += (x[i] - mx) * (x[i] - mx);
        sxy += (x[i] - mx) * (y[i] - my);
      }
    return sxx > 0. ? sxy / sxx : 0.;
  }

  namespace
  {
    /** Middle-third strain gauge: slopes of the displacements against the initial positions. */
    template <int dim>
    struct StrainGauge
    {
      unsigned int               axis = 1;
      std::vector<std::uint32_t> particles;
      std::vector<DEM::Vector<dim>> x0;

      /** Axial strain (tension positive) and mean lateral strain (tension positive). */
      std::pair<double, double>
      measure(const DEM::ParticleStore<dim> &P, std::vector<double> &xs, std::vector<double> &us) const
      {
        double lateral = 0.;
        double axial   = 0.;
        for (unsigned int d = 0; d < dim; ++d)
          {
            xs.clear();
            us.clear();
            for (std::size_t k = 0; k < particles.size(); ++k)
              {
                xs.push_back(x0[k][d]);
                us.push_back(P.position[particles[k]][d] - x0[k][d]);
              }
            const double slope = least_squares_slope(xs, us);
            if (d == axis)
              axial = slope;
            else
              lateral += slope / (dim - 1);
          }
        return {axial, lateral};
      }
    };
  } // namespace

  template <int dim>
  CalibrationScene<dim>::CalibrationScene(const CalibrationParameters &parameters)
    : prm_(parameters)
    , assembly_(assembly_settings<dim>(parameters.shared), std::vector<DEM::Material>{parameters.shared.material})
  {
    AssertThrow(parameters.shared.dimension == dim,
                dealii::ExcMessage("Internal: CalibrationScene<" + std::to_string(dim) + "> built for dimension " +
                                   std::to_string(parameters.shared.dimension)));
  }

  /** The time loop's state: the specimen's geometry, gauge and loading devices, the loop's
   *  numbers (checkpointed by name: fields()) and what this process keeps on the side. */
  template <int dim>
  struct CalibrationScene<dim>::Loop
  {
    explicit Loop(const CalibrationParameters &prm)
      : tension(prm.test == CalibrationParameters::Test::direct_tension)
      , sign(tension ? 1. : -1.)
      , axis(prm.specimen.shape == SpecimenParameters::Shape::cylinder ? 2 : 1)
      , test_of_checkpoint(static_cast<double>(prm.test))
      , series({"step", "time_s", "platen_displacement_m", "axial_strain", "load_top_N", "load_bottom_N",
                "axial_stress_Pa", "internal_axial_strain", "lateral_strain", "internal_axial_stress_Pa",
                "bonds_intact", "bonds_softening", "bonds_broken", "kinetic_J", "stored_J", "boundary_work_J",
                "dissipated_J", "energy_balance_error"})
    {
      gauge.axis = axis;
    }

    CalibrationResult  result;
    const bool         tension;
    const double       sign; ///< loading sense of the axial strain and stress
    const unsigned int axis;

    // the specimen, its geometry, gauge and loading devices (kept in checkpoints)
    DEM::Vector<dim>           lo, hi, centre;
    StrainGauge<dim>           gauge;
    std::vector<std::uint32_t> top_grip, bottom_grip;
    // the loop's own state, kept in checkpoints
    double              peak = 0., strain_at_peak = 0., wall_time_before = 0.;
    double              load_top = 0., load_bottom = 0., displacement = 0.;
    std::uint64_t       peak_step = 0, resumed_from_step = 0;
    std::size_t         broken_now = 0, n_events_done = 0;
    std::vector<int>    crack_type;
    std::vector<double> event_annotation; // (strain, stress) per event
    std::vector<double> frames;           // (time, step) per VTU frame
    double              test_of_checkpoint, bonds_of_checkpoint = 0.;
    TimeSeries          series;

    // this process only
    std::vector<double>                   xs, us; // the gauge's scratch
    double                                stress_radius = 0.;
    std::unique_ptr<VtuFrames<dim>>       vtu;
    CsvWriter                             events;
    std::chrono::steady_clock::time_point t_run;
    double                                last_print = 0.;
    std::unique_ptr<EtaEstimate>          eta;
    // this step (advance())
    double load = 0., strain = 0.;
    bool   dropped = false;

    /** What a checkpoint holds of the loop's numbers, by name (DEM::save_fields(), load_fields()):
     *  one list for both directions; a checkpoint without one of them is refused naming it. */
    template <typename F>
    void
    fields(F &&f)
    {
      f("test", test_of_checkpoint);
      f("peak", peak);
      f("strain_at_peak", strain_at_peak);
      f("peak_step", peak_step);
      f("broken_bonds", broken_now);
      f("n_events_done", n_events_done);
      f("broken_bonds_at_peak", result.broken_at_peak);
      f("failed", result.failed);
      f("displacement", displacement);
      f("load_top", load_top);
      f("load_bottom", load_bottom);
      f("wall_time", wall_time_before); // written as the wall time up to the checkpoint
      f("genesis_wall_time", result.genesis_wall_time);
      f("n_particles", result.n_particles);
      f("n_bonds", result.n_bonds);
      f("n_grip_particles", result.n_grip_particles);
      f("width", result.width);
      f("height", result.height);
      f("area", result.area);
      f("gauge_length", result.gauge_length);
      f("affine_tensile_estimate", result.affine_tensile_estimate);
      f("packing_porosity", result.packing.porosity);
      f("packing_mean_stress", result.packing.mean_stress);
      f("packing_mean_coordination", result.packing.mean_coordination);
      f("packing_floater_fraction", result.packing.floater_fraction);
      for (unsigned int d = 0; d < dim; ++d)
        {
          const std::string c = std::to_string(d);
          f("specimen_low_" + c, lo[d]);
          f("specimen_high_" + c, hi[d]);
          f("specimen_centre_" + c, centre[d]);
        }
      f("bonds_in_assembly", bonds_of_checkpoint);
    }
    static constexpr char prefix[] = "calibration.";
  };

  // ---------------------------------------------------------------------------
  // The run: a fresh or resumed specimen, the time loop until it fails or a
  // limit is reached, then the elastic constants, the strength and the files.
  // ---------------------------------------------------------------------------
  template <int dim>
  CalibrationResult
  CalibrationScene<dim>::run(const std::string &resume_from)
  {
    ensure_output_directory(prm_.shared.output_directory);
    Loop loop(prm_);
    if (resume_from.empty())
      set_up(loop);
    else
      restore(loop, resume_from);
    open_outputs(loop);
    try
      {
        do
          {
            advance(loop);
            record(loop);
          }
        while (!check_stop(loop));
      }
    catch (const std::exception &e)
      {
        loop.events.flush();
        if (dynamic_cast<const RunInterrupted *>(&e) != nullptr)
          throw;
        throw RunFailed(e.what()); // after the start: the run failed (exit code 2)
      }
    finish(loop);
    write_results(loop);
    return std::move(loop.result);
  }

  template <int dim>
  void
  CalibrationScene<dim>::set_up(Loop &L)
  {
    const auto &sp     = prm_.shared;
    auto       &a      = assembly_;
    auto       &P      = a.particles;
    auto       &result = L.result;
    auto       &lo = L.lo, &hi = L.hi, &centre = L.centre;
    const auto  axis = L.axis;
    const auto t_genesis     = std::chrono::steady_clock::now();
    result.packing           = make_specimen<dim>(sp, prm_.specimen, a);
    result.genesis_wall_time = seconds_since(t_genesis);
    result.n_particles       = P.size();
    result.n_bonds           = a.bonds.size();
    AssertThrow(P.size() > 0, dealii::ExcMessage("The specimen has no particles."));

    // geometry measured from the particles
    for (unsigned int d = 0; d < dim; ++d)
      {
        lo[d] = 1e300;
        hi[d] = -1e300;
      }
    double mean_radius = 0.;
    for (std::size_t i = 0; i < P.size(); ++i)
      {
        for (unsigned int d = 0; d < dim; ++d)
          {
            lo[d] = std::min(lo[d], P.position[i][d] - P.radius[i]);
            hi[d] = std::max(hi[d], P.position[i][d] + P.radius[i]);
          }
        mean_radius += P.radius[i] / P.size();
      }
    centre        = 0.5 * (lo + hi);
    result.width  = hi[0] - lo[0];
    result.height = hi[axis] - lo[axis];
    if (dim == 2)
      result.area = result.width * sp.thickness;
    else if (axis == 2)
      result.area = 0.25 * M_PI * result.width * result.width;
    else
      result.area = result.width * (hi[2] - lo[2]);

    for (std::size_t i = 0; i < P.size(); ++i)
      if (std::abs(P.position[i][axis] - centre[axis]) <= result.height / 6.)
        {
          L.gauge.particles.push_back(static_cast<std::uint32_t>(i));
          L.gauge.x0.push_back(P.position[i]);
        }

    // loading devices: platens (compression) or grips (tension)
    if (L.tension)
      {
        const double g = prm_.specimen.grip_thickness * 2. * mean_radius;
        for (std::size_t i = 0; i < P.size(); ++i)
          {
            const double y = P.position[i][axis];
            if (y + P.radius[i] > hi[axis] - g)
              L.top_grip.push_back(static_cast<std::uint32_t>(i));
            else if (y - P.radius[i] < lo[axis] + g)
              L.bottom_grip.push_back(static_cast<std::uint32_t>(i));
          }
        for (const auto *grip : {&L.top_grip, &L.bottom_grip})
          for (const auto i : *grip)
            {
              P.fixed[i]            = 1;
              P.velocity[i]         = DEM::Vector<dim>();
              P.angular_velocity[i] = {};
            }
        result.n_grip_particles = L.top_grip.size() + L.bottom_grip.size();
        result.gauge_length     = result.height - 2. * g;
        a.walls.clear();
      }
    else
      {
        DEM::Wall<dim> top, bottom;
        top.name              = "top platen";
        bottom.name           = "bottom platen";
        top.friction = bottom.friction = sp.platen_friction;
        top.ramp_time = bottom.ramp_time = sp.ramp_time;
        top.point[axis]       = hi[axis];
        top.normal[axis]      = -1.;
        top.velocity[axis]    = -sp.platen_speed;
        bottom.point[axis]    = lo[axis];
        bottom.normal[axis]   = 1.;
        bottom.velocity[axis] = sp.platen_speed;
        a.walls               = {top, bottom};
        result.gauge_length   = result.height;
      }
    a.initialize();
    if (sp.time_step > 0.)
      a.set_time_step(sp.time_step);
    a.reset_clock();
    a.reset_energy_accounting();
    result.time_step = a.time_step();

    // affine (Voigt) estimate of the stress at the first bond break in tension
    {
      const auto &bm  = a.materials()[0].bond;
      double      sum = 0.;
      for (const auto &b : a.bonds)
        {
          const DEM::Vector<dim> l  = P.position[b.b] - P.position[b.a];
          const double           len = l.norm();
          const double           rb = bm.radius_multiplier * std::min(P.radius[b.a], P.radius[b.b]);
          const double           A  = dim == 2 ? 2. * rb * sp.thickness : M_PI * rb * rb;
          const double           n  = l[axis] / len;
          sum += bm.tensile_strength * A * len * n * n * n * n;
        }
      result.affine_tensile_estimate = sum / (result.area * result.height);
    }
    L.crack_type.assign(a.bonds.size(), -1);
  }

  template <int dim>
  void
  CalibrationScene<dim>::restore(Loop &L, const std::string &file)
  {
    auto &a = assembly_;
    auto  x = load_checkpoint(a, file, std::string(Loop::prefix) + "peak"); // output/scene_output.h
    L.resumed_from_step = a.step_number();
    std::cout << "resuming from step " << L.resumed_from_step << " (" << file << ")" << std::endl;
    DEM::load_fields(x, Loop::prefix, [&](auto &&f) { L.fields(f); });
    AssertThrow(static_cast<int>(L.test_of_checkpoint) == static_cast<int>(prm_.test),
                dealii::ExcMessage("The checkpoint '" + file + "' was written by the other calibration "
                                   "test; resume it with its own Scene."));
    AssertThrow(static_cast<std::size_t>(L.bonds_of_checkpoint) == a.bonds.size(),
                dealii::ExcMessage("The checkpoint '" + file + "' is inconsistent."));
    for (const double i : x.at("gauge_particles"))
      L.gauge.particles.push_back(static_cast<std::uint32_t>(i));
    const auto unflatten = [](const std::vector<double> &flat) {
      std::vector<DEM::Vector<dim>> v(flat.size() / dim);
      for (std::size_t i = 0; i < v.size(); ++i)
        for (unsigned int d = 0; d < dim; ++d)
          v[i][d] = flat[dim * i + d];
      return v;
    };
    L.gauge.x0 = unflatten(x.at("gauge_x0"));
    for (const double i : x.at("top_grip"))
      L.top_grip.push_back(static_cast<std::uint32_t>(i));
    for (const double i : x.at("bottom_grip"))
      L.bottom_grip.push_back(static_cast<std::uint32_t>(i));
    for (const double v : x.at("crack_type"))
      L.crack_type.push_back(static_cast<int>(v));
    L.event_annotation = x.at("event_annotation");
    L.frames           = x.at("frames");
    append_rows(L.series, x.at("statistics"));
    // the time step at the start of the loading (the automatic one follows the bonds since)
    L.result.time_step = DEM::state_array(x, "time_step_at_start", 1)[0];
    AssertThrow(L.crack_type.size() == a.bonds.size() && L.event_annotation.size() == 2 * L.n_events_done &&
                  L.gauge.x0.size() == L.gauge.particles.size(),
                dealii::ExcMessage("The checkpoint '" + file + "' is inconsistent."));
  }

  template <int dim>
  void
  CalibrationScene<dim>::open_outputs(Loop &L)
  {
    const auto        &sp  = prm_.shared;
    const std::string &dir = sp.output_directory;
    auto              &a   = assembly_;
    L.stress_radius        = 0.4 * L.result.width;
    L.xs.reserve(L.gauge.particles.size());
    L.us.reserve(L.gauge.particles.size());
    if (sp.write_vtu)
      {
        L.vtu = std::make_unique<VtuFrames<dim>>(dir, a.materials(), a.settings().thickness);
        for (std::size_t k = 0; k + 1 < L.frames.size(); k += 2)
          L.vtu->add_existing(L.frames[k], static_cast<std::uint64_t>(L.frames[k + 1]));
      }
    if (L.resumed_from_step == 0)
      write_frame(L);
    std::vector<std::string> event_columns{"step", "time_s", "type", "x_m", "y_m"};
    if (dim == 3)
      event_columns.push_back("z_m");
    event_columns.insert(event_columns.end(), {"bond_radius_m", "axial_strain", "axial_stress_Pa"});
    L.events.open(dir + "/events.csv", event_columns);
    for (std::size_t k = 0; k < L.n_events_done; ++k)
      write_event(L, a.events()[k], L.event_annotation[2 * k], L.event_annotation[2 * k + 1]);
    L.events.flush();
    L.t_run = std::chrono::steady_clock::now();
    L.eta   = std::make_unique<EtaEstimate>(sp.max_platen_strain * L.result.gauge_length);
  }

  template <int dim>
  void
  CalibrationScene<dim>::write_event(Loop &L, const DEM::BondEvent<dim> &e, const double strain,
                                    const double stress)
  {
    L.events << e.step << e.time << DEM::to_string(e.type);
    for (unsigned int d = 0; d < dim; ++d)
      L.events << e.position[d];
    L.events << e.radius << strain << stress;
    L.events.end_row();
  }

  template <int dim>
  void
  CalibrationScene<dim>::write_frame(Loop &L)
  {
    if (!L.vtu)
      return;
    L.frames.push_back(assembly_.time());
    L.frames.push_back(static_cast<double>(assembly_.step_number()));
    L.vtu->write(assembly_, L.crack_type);
  }

  template <int dim>
  void
  CalibrationScene<dim>::add_record(Loop &L)
  {
    auto        &a      = assembly_;
    const auto   e      = a.energy();
    const auto   c      = a.bond_counts();
    const auto   strain = L.gauge.measure(a.particles, L.xs, L.us);
    const double s_int  = L.sign * a.average_stress(L.centre, L.stress_radius)[L.axis][L.axis];
    L.series.add_row({static_cast<double>(a.step_number()), a.time(), L.displacement,
                      L.displacement / L.result.gauge_length, L.load_top, L.load_bottom,
                      0.5 * (L.load_top + L.load_bottom) / L.result.area, L.sign * strain.first, strain.second,
                      s_int, static_cast<double>(c.intact), static_cast<double>(c.softening),
                      static_cast<double>(c.broken), e.kinetic, e.stored_contacts + e.stored_bonds, e.boundary_work,
                      e.total_dissipated(), e.balance_error()});
  }

  template <int dim>
  void
  CalibrationScene<dim>::write_checkpoint(Loop &L)
  {
    auto          &a = assembly_;
    DEM::StateArrays x;
    x["time_step_at_start"] = {L.result.time_step};
    {
      const double before = L.wall_time_before;
      L.wall_time_before += seconds_since(L.t_run); // checkpointed: the wall time up to now
      L.bonds_of_checkpoint = static_cast<double>(a.bonds.size());
      DEM::save_fields(x, Loop::prefix, [&](auto &&f) { L.fields(f); });
      L.wall_time_before = before;
    }
    const auto flat = [](const std::vector<DEM::Vector<dim>> &v) {
      std::vector<double> out;
      for (const auto &p : v)
        for (unsigned int d = 0; d < dim; ++d)
          out.push_back(p[d]);
      return out;
    };
    x["gauge_particles"].assign(L.gauge.particles.begin(), L.gauge.particles.end());
    x["gauge_x0"] = flat(L.gauge.x0);
    x["top_grip"].assign(L.top_grip.begin(), L.top_grip.end());
    x["bottom_grip"].assign(L.bottom_grip.begin(), L.bottom_grip.end());
    x["crack_type"].assign(L.crack_type.begin(), L.crack_type.end());
    x["event_annotation"] = L.event_annotation;
    x["frames"]           = L.frames;
    x["statistics"]       = flatten(L.series);
    a.save_state(checkpoint_file(prm_.shared.output_directory), x);
    L.events.flush();
  }

  template <int dim>
  void
  CalibrationScene<dim>::advance(Loop &L)
  {
    const auto &sp   = prm_.shared;
    auto       &a    = assembly_;
    auto       &P    = a.particles;
    const auto  axis = L.axis;
    const auto  ramp = [&](const double t) {
      if (sp.ramp_time <= 0. || t >= sp.ramp_time)
        return 1.;
      const double x = t / sp.ramp_time;
      return x * x * (3. - 2. * x);
    };
    const double dt = a.time_step();
    double       v  = 0.;
    if (L.tension)
      {
        // grips: prescribed velocity over this step (drift uses it; kicks skip fixed particles)
        v                     = sp.platen_speed * ramp(a.time() + 0.5 * dt);
        double kinetic_change = 0.;
        for (const auto *grip : {&L.top_grip, &L.bottom_grip})
          {
            const double vi = grip == &L.top_grip ? v : -v;
            for (const auto i : *grip)
              {
                kinetic_change += 0.5 * P.mass[i] * (vi * vi - P.velocity[i].norm_square());
                P.velocity[i]       = DEM::Vector<dim>();
                P.velocity[i][axis] = vi;
              }
          }
        a.add_boundary_work(kinetic_change);
      }
    a.step();
    if (L.tension)
      {
        // (the work of the grips' supports, -F.v over each step, is in the
        // assembly's boundary work: the grip particles are prescribed)
        double f_top = 0., f_bottom = 0.;
        for (const auto *grip : {&L.top_grip, &L.bottom_grip})
          for (const auto i : *grip)
            (grip == &L.top_grip ? f_top : f_bottom) += P.force[i][axis];
        L.load_top    = -f_top;
        L.load_bottom = f_bottom;
        L.displacement += 2. * v * dt;
      }
    else
      {
        L.load_top     = a.walls[0].force[axis];
        L.load_bottom  = -a.walls[1].force[axis];
        L.displacement = a.walls[1].displacement[axis] - a.walls[0].displacement[axis];
      }
    L.load      = 0.5 * (L.load_top + L.load_bottom);
    L.strain    = L.displacement / L.result.gauge_length;
    const auto &ev = a.events();
    for (; L.n_events_done < ev.size(); ++L.n_events_done)
      {
        const auto &e = ev[L.n_events_done];
        if (e.type != DEM::BondEventType::soft_onset)
          {
            ++L.broken_now;
            L.crack_type[e.bond] = static_cast<int>(e.type);
          }
        write_event(L, e, L.strain, L.load / L.result.area);
        L.event_annotation.push_back(L.strain);
        L.event_annotation.push_back(L.load / L.result.area);
      }
    if (L.load > L.peak)
      {
        L.peak                  = L.load;
        L.strain_at_peak        = L.strain;
        L.peak_step             = a.step_number();
        L.result.broken_at_peak = L.broken_now;
      }
  }

  template <int dim>
  void
  CalibrationScene<dim>::record(Loop &L)
  {
    const auto &sp = prm_.shared;
    const auto &a  = assembly_;
    if (a.step_number() % sp.statistics_interval == 0)
      add_record(L);
    if (sp.vtu_interval > 0 && a.step_number() % sp.vtu_interval == 0)
      write_frame(L);
    if (!sp.quiet && seconds_since(L.t_run) - L.last_print > 2.)
      {
        L.last_print           = seconds_since(L.t_run);
        const double remaining = L.eta->update(L.wall_time_before + L.last_print, L.displacement, L.load, L.peak,
                                               sp.stop_load_fraction * L.peak);
        std::cout << "  t = " << std::setprecision(4) << a.time() << " s, strain " << L.strain << ", stress "
                  << L.load / L.result.area / 1e6 << " MPa (peak " << L.peak / L.result.area / 1e6
                  << " MPa), broken bonds " << L.broken_now << ", wall " << std::setprecision(3) << L.last_print
                  << " s, " << EtaEstimate::format(remaining) << std::endl;
      }
  }

  template <int dim>
  bool
  CalibrationScene<dim>::check_stop(Loop &L)
  {
    const auto &sp = prm_.shared;
    const auto &a  = assembly_;
    L.dropped = L.peak > 0. && L.load < sp.stop_load_fraction * L.peak && L.broken_now > 0 &&
                a.step_number() > L.peak_step;
    L.result.failed = L.result.failed || L.dropped;
    if (sp.checkpoint_interval > 0 && a.step_number() % sp.checkpoint_interval == 0)
      write_checkpoint(L);
    if (interrupted_ && interrupted_())
      {
        write_checkpoint(L);
        throw RunInterrupted(interruption_message(a.step_number(), sp.output_directory));
      }
    if (!L.dropped && L.strain <= sp.max_platen_strain && a.step_number() >= sp.max_steps)
      {
        write_checkpoint(L); // stopped by the step limit: can be continued
        return true;
      }
    return L.dropped || L.strain > sp.max_platen_strain;
  }

  template <int dim>
  void
  CalibrationScene<dim>::finish(Loop &L)
  {
    const auto &sp     = prm_.shared;
    auto       &a      = assembly_;
    auto       &result = L.result;
    const auto &series = L.series;
    add_record(L);
    write_frame(L);
    result.wall_time            = L.wall_time_before + seconds_since(L.t_run);
    result.steps                = a.step_number();
    result.peak_load            = L.peak;
    result.peak_stress          = L.peak / result.area;
    result.strain_at_peak       = L.strain_at_peak;
    result.broken_at_end        = L.broken_now;
    result.energy_balance_error = a.energy().balance_error();
    // elastic constants over 10-50 % of the peak, before the peak
    {
      const std::size_t   j_step = series.column_index("step"), j_s = series.column_index("axial_stress_Pa"),
                        j_e = series.column_index("axial_strain"), j_ie = series.column_index("internal_axial_strain"),
                        j_lat = series.column_index("lateral_strain"),
                        j_is  = series.column_index("internal_axial_stress_Pa");
      std::vector<double> s, e, ie, lat, is;
      double              prev_s = 0., prev_e = 0.;
      bool                secant_done = false;
      for (std::size_t r = 0; r < series.n_rows(); ++r)
        {
          const auto &row = series.row(r);
          if (row[j_step] > L.peak_step)
            break;
          if (!secant_done && row[j_s] >= 0.5 * result.peak_stress)
            {
              const double w     = row[j_s] > prev_s ? (0.5 * result.peak_stress - prev_s) / (row[j_s] - prev_s) : 1.;
              const double e50   = prev_e + w * (row[j_e] - prev_e);
              result.youngs_modulus_secant = e50 > 0. ? 0.5 * result.peak_stress / e50 : 0.;
              secant_done        = true;
            }
          prev_s = row[j_s];
          prev_e = row[j_e];
          if (row[j_s] >= 0.1 * result.peak_stress && row[j_s] <= 0.5 * result.peak_stress)
            {
              s.push_back(row[j_s]);
              e.push_back(row[j_e]);
              ie.push_back(row[j_ie]);
              lat.push_back(row[j_lat]);
              is.push_back(row[j_is]);
            }
        }
      if (s.size() < 2)
        std::cerr << "Warning: " << s.size() << " statistics row(s) between 10 and 50 % of the peak stress: E and "
                  << "nu are not measured (reported as 0). Lower Output/Statistics interval (now "
                  << sp.statistics_interval << " steps; the peak came at step " << L.peak_step
                  << ") or Platens/Speed." << std::endl;
      result.youngs_modulus_tangent  = least_squares_slope(e, s);
      result.youngs_modulus_internal = least_squares_slope(ie, is);
      // lateral strain is tension positive, the internal axial strain positive in the loading sense
      result.poisson_ratio = -L.sign * least_squares_slope(ie, lat);
    }

  }

  template <int dim>
  void
  CalibrationScene<dim>::write_results(const Loop &L) const
  {
    const auto        &sp     = prm_.shared;
    const std::string &dir    = sp.output_directory;
    const auto        &result = L.result;
    const auto        &series = L.series;
    series.write(dir, dim, {{"width_m", result.width}, {"height_m", result.height}, {"area_m2", result.area}});
    // validity (Validity/ entries, as for the Brazilian scene): a result a calibration may use
    std::vector<std::string> invalid;
    {
      const auto num = [](const double v) {
        std::ostringstream o;
        o << std::setprecision(3) << v;
        return o.str();
      };
      if (!result.failed)
        invalid.push_back("stopped by a limit (Loading/Maximum steps or Maximum platen strain) before the specimen "
                          "failed");
      if (!(result.youngs_modulus_tangent > 0.))
        invalid.push_back("E not measured (fewer than 2 statistics rows between 10 and 50 % of the peak)");
      if (!(std::abs(result.energy_balance_error) <= sp.validity_max_energy_error))
        invalid.push_back("energy-balance error " + num(result.energy_balance_error) +
                          " > Validity/Maximum energy error = " + num(sp.validity_max_energy_error));
      for (const auto &w : invalid)
        std::cerr << "Warning: this run is not valid: " << w << std::endl;
    }
    const bool  ucs = !L.tension;
    JsonSummary j;
    j.add("scene", ucs ? "uniaxial compression" : "direct tension");
    j.add("dimension", dim);
    j.add("contact_stiffness_convention", DEM::contact_stiffness_convention<dim>());
    j.add("specimen_shape", prm_.specimen.shape_name());
    j.add("width_m", result.width);
    j.add("height_m", result.height);
    j.add("thickness_m", dim == 2 ? sp.thickness : L.hi[2] - L.lo[2]);
    j.add("area_m2", result.area);
    j.add("gauge_length_m", result.gauge_length);
    j.add_model_size(result.n_particles, result.n_bonds, 0);
    j.add("n_grip_particles", result.n_grip_particles);
    j.add("packing_porosity", result.packing.porosity);
    j.add("packing_mean_coordination", result.packing.mean_coordination);
    j.add("softening_coefficient", sp.material.bond.softening);
    j.add("bond_tensile_strength_Pa", sp.material.bond.tensile_strength);
    j.add("time_step_s", result.time_step);
    j.add("steps", static_cast<std::size_t>(result.steps));
    j.add("resumed_from_step", static_cast<std::size_t>(L.resumed_from_step));
    j.add("wall_time_s", result.wall_time);
    j.add("genesis_wall_time_s", result.genesis_wall_time);
    j.add("peak_load_N", result.peak_load);
    j.add(ucs ? "ucs_Pa" : "uts_Pa", result.peak_stress);
    j.add("peak_stress_Pa", result.peak_stress);
    j.add("axial_strain_at_peak", result.strain_at_peak);
    j.add("youngs_modulus_Pa", result.youngs_modulus_tangent);
    j.add("youngs_modulus_tangent_10_50_Pa", result.youngs_modulus_tangent);
    j.add("youngs_modulus_secant_50_Pa", result.youngs_modulus_secant);
    j.add("youngs_modulus_internal_Pa", result.youngs_modulus_internal);
    j.add("poisson_ratio", result.poisson_ratio);
    if (L.tension)
      {
        j.add("affine_tensile_estimate_Pa", result.affine_tensile_estimate);
        j.add("uts_over_affine_estimate",
              result.affine_tensile_estimate > 0. ? result.peak_stress / result.affine_tensile_estimate : 0.);
      }
    {
      nlohmann::ordered_json imported = nlohmann::ordered_json::object();
      add_imported_overlap_summary(imported, result.packing.imported); // nothing for a generated packing
      j.merge(imported);
    }
    j.add("broken_bonds_at_peak", result.broken_at_peak);
    j.add("broken_bonds_at_end", result.broken_at_end);
    j.add("failed", result.failed);
    j.add("valid", invalid.empty());
    j.add("validity_reasons", invalid);
    j.add("energy_balance_error", result.energy_balance_error);
    j.write(dir + "/summary.json"); // last: its presence means the run finished
  }

  template class CalibrationScene<2>;
  template class CalibrationScene<3>;
} // namespace Scenes
