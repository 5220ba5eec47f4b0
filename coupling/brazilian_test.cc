#include <coupling/brazilian_test.h>
#include <coupling/failure_classifier.h>
#include <coupling/packing_scene.h>
#include <coupling/mpi_ranks.h>
#include <coupling/scene_output.h>
#include <coupling/state_arrays.h>
#include <dem/hdf5_file.h>
#include <dem/particle_io.h>
#include <dem/particle_output.h>
#include <dem/vtu_writer.h>

#include <deal.II/base/exceptions.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <limits>
#include <sstream>

namespace Coupling
{
  namespace
  {
    /** Rigid-body spin of the particles about the z axis through their mass
     *  centre (the disk axis), rad/s: sum m (r x v)_z / sum m (r_x^2 + r_y^2). */
    template <int dim>
    double
    rigid_rotation_rate(const DEM::BondedAssembly<dim> &a)
    {
      const auto &P = a.particles;
      double      m = 0., cx = 0., cy = 0., px = 0., py = 0.;
      for (std::size_t i = 0; i < P.size(); ++i)
        {
          m += P.mass[i];
          cx += P.mass[i] * P.position[i][0];
          cy += P.mass[i] * P.position[i][1];
          px += P.mass[i] * P.velocity[i][0];
          py += P.mass[i] * P.velocity[i][1];
        }
      if (m <= 0.)
        return 0.;
      cx /= m;
      cy /= m;
      double L = 0., J = 0.;
      for (std::size_t i = 0; i < P.size(); ++i)
        {
          const double rx = P.position[i][0] - cx, ry = P.position[i][1] - cy;
          const double vx = P.velocity[i][0] - px / m, vy = P.velocity[i][1] - py / m;
          L += P.mass[i] * (rx * vy - ry * vx);
          J += P.mass[i] * (rx * rx + ry * ry);
        }
      return J > 0. ? L / J : 0.;
    }
  } // namespace

  template <int dim>
  BrazilianTest<dim>::BrazilianTest(const BrazilianParameters &parameters)
    : prm_(parameters)
    , assembly_(assembly_settings<dim>(parameters), std::vector<DEM::Material>{parameters.material})
  {
    AssertThrow(parameters.dimension == dim,
                dealii::ExcMessage("Internal: BrazilianTest<" + std::to_string(dim) + "> built for dimension " +
                                   std::to_string(parameters.dimension)));
    AssertThrow(parameters.platen_speed > 0.,
                dealii::ExcMessage("Platens/Speed = " + std::to_string(parameters.platen_speed) +
                                   " m/s: must be > 0."));
  }

  template <int dim>
  void
  BrazilianTest<dim>::build_specimen(BrazilianResult &result)
  {
    SpecimenParameters disk; // generated, loaded (HDF5) or bonded here (text)
    disk.shape     = SpecimenParameters::Shape::disk;
    auto &a        = assembly_;
    result.packing = make_specimen<dim>(prm_, disk, a);
    result.n_particles = a.particles.size();
    result.n_bonds     = a.bonds.size();
  }

  template <int dim>
  void
  BrazilianTest<dim>::place_platens()
  {
    auto &     a  = assembly_;
    const auto &P = a.particles;
    AssertThrow(P.size() > 0, dealii::ExcMessage("The specimen has no particles."));
    if (fe_platens())
      {
        a.walls.clear();
        a.initialize();
        platens_ = std::make_unique<FePlatens<dim>>(prm_.fe_platens, fe_platen_scene(), a);
        return;
      }
    DEM::Wall<dim> top, bottom;
    top.name = "top platen";
    bottom.name = "bottom platen";
    top.friction = bottom.friction = prm_.platen_friction;
    top.velocity[1]    = -prm_.platen_speed;
    bottom.velocity[1] = prm_.platen_speed;
    top.ramp_time = bottom.ramp_time = prm_.ramp_time;
    if (prm_.platen_type == BrazilianParameters::PlatenType::flat)
      {
        double ymax = -1e300, ymin = 1e300;
        for (std::size_t i = 0; i < P.size(); ++i)
          {
            ymax = std::max(ymax, P.position[i][1] + P.radius[i]);
            ymin = std::min(ymin, P.position[i][1] - P.radius[i]);
          }
        top.point[1]     = ymax;
        top.normal[1]    = -1.;
        bottom.point[1]  = ymin;
        bottom.normal[1] = 1.;
      }
    else
      {
        const double Rj = prm_.jaw_radius_ratio * 0.5 * prm_.diameter;
        {
          // the rigid jaw is its curved face only: a face narrower than a
          // particle let the particles under the jaw axis pass its edges, and
          // the jaws sank into the disk with no load (0.03 rad, R_j = 15 mm)
          double mean_r = 0.;
          for (std::size_t i = 0; i < P.size(); ++i)
            mean_r += P.radius[i] / P.size();
          const double half_width = Rj * std::sin(prm_.jaw_half_angle);
          if (half_width < mean_r)
            {
              std::ostringstream s;
              s << "Platens/Jaw half angle = " << prm_.jaw_half_angle << " rad: the rigid jaw face (half-width R_j sin "
                << "angle = " << half_width << " m, R_j = Jaw radius ratio x R = " << Rj
                << " m) is narrower than a particle (mean radius " << mean_r
                << " m); the particles would pass its edges and the jaws sink into the disk without load. Use at "
                   "least "
                << std::asin(std::min(1., mean_r / Rj)) << " rad.";
              AssertThrow(false, dealii::ExcMessage(s.str()));
            }
        }
        double       ct = -1e300, cb = 1e300;
        for (std::size_t i = 0; i < P.size(); ++i)
          {
            const double x = P.position[i][0], y = P.position[i][1];
            const double h = std::sqrt(std::max(0., (Rj - P.radius[i]) * (Rj - P.radius[i]) - x * x));
            ct             = std::max(ct, y - h);
            cb             = std::min(cb, y + h);
          }
        for (auto *w : {&top, &bottom})
          {
            w->shape          = DEM::Wall<dim>::Shape::cylinder;
            w->radius         = Rj;
            w->inside         = true;
            w->arc_half_angle = prm_.jaw_half_angle;
          }
        top.point[1]            = ct;
        top.arc_direction[1]    = 1.;
        bottom.point[1]         = cb;
        bottom.arc_direction[1] = -1.;
      }
    a.walls.clear();
    a.walls.push_back(top);
    a.walls.push_back(bottom);
    top_    = 0;
    bottom_ = 1;
    a.initialize();
  }

  template <int dim>
  FePlatenScene
  BrazilianTest<dim>::fe_platen_scene() const
  {
    FePlatenScene scene;
    scene.diameter             = prm_.diameter;
    scene.thickness            = prm_.thickness;
    scene.speed                = prm_.platen_speed;
    scene.ramp_time            = prm_.ramp_time;
    scene.friction             = prm_.platen_friction;
    scene.jaw_radius_ratio     = prm_.jaw_radius_ratio;
    scene.jaw_half_angle       = prm_.jaw_half_angle;
    scene.dem_time_step_safety = prm_.time_step_safety;
    return scene;
  }

  template <int dim>
  bool
  BrazilianTest<dim>::fe_platens() const
  {
    using T = BrazilianParameters::PlatenType;
    return prm_.platen_type == T::fe_flat || prm_.platen_type == T::fe_jaw || prm_.platen_type == T::mesh;
  }

  template <int dim>
  std::array<double, 4>
  BrazilianTest<dim>::platen_state() const
  {
    if (platens_)
      return {{platens_->displacement(true), platens_->displacement(false), platens_->load(true),
               platens_->load(false)}};
    const auto &wt = assembly_.walls[top_];
    const auto &wb = assembly_.walls[bottom_];
    return {{-wt.displacement[1], wb.displacement[1], wt.force[1], -wb.force[1]}};
  }

  template <int dim>
  std::string
  BrazilianTest<dim>::platen_name() const
  {
    using T = BrazilianParameters::PlatenType;
    switch (prm_.platen_type)
      {
        case T::flat:
          return "rigid flat";
        case T::jaw:
          return "rigid jaw";
        case T::fe_flat:
          return "FE flat";
        case T::fe_jaw:
          return "FE jaw";
        default:
          return "mesh";
      }
  }

  template <int dim>
  double
  BrazilianTest<dim>::balance_error() const
  {
    if (hybrid_)
      {
        const auto p = platens_ ? platens_->energy_outside_assembly() : std::array<double, 2>{};
        return hybrid_->balance_error(p[0], p[1]);
      }
    return platens_ ? platens_->energy(assembly_).balance_error : assembly_.energy().balance_error();
  }

  template <int dim>
  void
  BrazilianTest<dim>::add_fe_platen_summary(JsonSummary &s, const double peak_contact_load) const
  {
    if (!platens_)
      return;
    const auto e = platens_->energy(assembly_);
    s.add("fe_platen_time_step_limit_s", platens_->time_step_limit());
    s.add("fe_platen_peak_contact_load_N", peak_contact_load);
    s.add("fe_platen_contact_load_top_N", platens_->contact_load(true));
    s.add("fe_platen_contact_load_bottom_N", platens_->contact_load(false));
    s.add("fe_platen_kinetic_J", e.fe_kinetic);
    s.add("fe_platen_strain_J", e.fe_strain);
    s.add("fe_platen_contact_stored_J", e.contact_stored);
    s.add("fe_platen_contact_friction_J", e.contact_friction);
  }

  template <int dim>
  std::unique_ptr<DEM::BondedAssembly<dim>>
  BrazilianTest<dim>::hybrid_calibration_cylinder(const DEM::BondedAssembly<dim> &whole,
                                                  const DEM::PackingReport &report) const
  {
    if (dim != 3)
      return nullptr;
    // the calibration (coupling/elastic_calibration.h, boundary layer of one
    // mean diameter in 3D) needs a free sphere of 3 diameters inside the
    // layer: a half-thickness of at least 4 diameters; a thinner cylinder is
    // measured on a cylinder of the same packing statistics (Packing
    // subsection: radii, porosity, stress, seed; a packing read from a file
    // gives its own radii, porosity and stress) with D = t = 9.5 diameters
    const auto  &P      = whole.particles;
    double       mean_d = 0.;
    for (std::size_t i = 0; i < P.size(); ++i)
      mean_d += 2. * P.radius[i] / P.size();
    constexpr double minimum_half_thickness = 4.5, calibration_size = 9.5; // mean diameters
    if (0.5 * prm_.thickness >= minimum_half_thickness * mean_d)
      return nullptr;
    SpecimenParameters cylinder;
    cylinder.shape  = SpecimenParameters::Shape::cylinder;
    cylinder.width  = calibration_size * mean_d;
    cylinder.height = calibration_size * mean_d;
    auto c = std::make_unique<DEM::BondedAssembly<dim>>(whole.settings(), whole.materials());
    DEM::PackingParameters geometry = packing_geometry(prm_, cylinder);
    const bool from_file = prm_.packing_source != BrazilianParameters::PackingSource::generate;
    if (from_file)
      geometry = packing_statistics_of<dim>(geometry, P, report);
    const auto made = DEM::generate_packing<dim>(geometry, *c);
    if (!prm_.quiet)
      std::cout << "  hybrid disk: t = " << prm_.thickness << " m is less than " << 2. * minimum_half_thickness
                << " mean particle diameters; the far-field constants are measured on a cylinder D = t = "
                << cylinder.width << " m of the same packing statistics ("
                << (from_file ? "those of Packing/File: R_min = " + std::to_string(geometry.min_radius) +
                                  " m, R_max/R_min = " + std::to_string(geometry.radius_ratio) + "; " :
                                std::string())
                << made.n_particles << " particles, porosity " << made.porosity << ")" << std::endl;
    return c;
  }

  template <int dim>
  BrazilianResult
  BrazilianTest<dim>::run(const std::string &resume_from)
  {
    BrazilianResult result;
    const std::string &dir = prm_.output_directory;
    // under mpirun: FE platens only; the DEM is replicated, rank 0 writes (mpi_ranks.h)
    if (prm_.hybrid.enabled())
      require_one_rank("A hybrid disk (DEM region/Shape = band, the bridging zone)");
    if (!fe_platens())
      require_one_rank("A Brazilian test with rigid platens (no FE part)");
    if (is_output_rank())
      ensure_output_directory(dir);
    synchronize_ranks();
    auto &a = assembly_;
    // the loop's own state, kept in checkpoints
    std::size_t   n_events_done = 0, broken_now = 0;
    double        peak = 0., disp_at_peak = 0., peak_time = 0., wall_time_before = 0.;
    std::uint64_t peak_step = 0;
    // failure load (see "failure load" below): the maximum of the whole run beside P_f
    double        global_peak = 0., disp_at_global_peak = 0.;
    bool          failure_declared = false;
    std::int64_t  span_step = -1, failure_step = -1;
    // a rim speed of the rigid spin above this many platen speeds is reported:
    // frictionless flat platens let the default disk spin up to ~20x, while
    // bond breaks in a held disk give samples up to ~2x (D = 100 mm hybrid)
    constexpr double    spin_warning_factor = 5.;
    std::vector<double> rim_speed; // per record: rigid-rotation rim speed, m/s
    bool                spin_warned = false;
    std::vector<int>    crack_type;
    std::vector<double> event_annotation; // (displacement, load) per event
    std::vector<double> frames;           // (time, step) per VTU frame
    if (resume_from.empty())
      {
        const auto t_genesis = std::chrono::steady_clock::now();
        build_specimen(result);
        result.genesis_wall_time = seconds_since(t_genesis);
        place_platens();
        if (prm_.time_step > 0.)
          a.set_time_step(prm_.time_step);
        if (prm_.hybrid.enabled())
          {
            const auto calibration = hybrid_calibration_cylinder(a, result.packing);
            hybrid_ = std::make_unique<HybridDisk<dim>>(prm_.hybrid, a, prm_.diameter, prm_.thickness,
                                                        result.packing.porosity, prm_.local_damping,
                                                        calibration.get());
            if (!hybrid_->warning().empty())
              std::cerr << hybrid_->warning() << std::endl;
            if (!prm_.quiet)
              std::cout << "  hybrid disk: " << a.particles.size() << " of " << hybrid_->n_particles_all()
                        << " particles kept, " << hybrid_->n_overlap_particles() << " in the overlap, "
                        << hybrid_->n_dofs() << " far-field DoFs; far field E = " << hybrid_->youngs_modulus() / 1e9
                        << " GPa, nu = " << hybrid_->poisson_ratio() << " (measured: " << hybrid_->measured().summary()
                        << ")" << std::endl;
            result.n_particles = a.particles.size();
            result.n_bonds     = a.bonds.size();
          }
        a.reset_clock();
        a.reset_energy_accounting();
        if (hybrid_)
          hybrid_->reset_energy_accounting();
        crack_type.assign(a.bonds.size(), -1);
      }
    else
      {
        auto x = load_checkpoint(a, resume_from, "scene"); // coupling/scene_output.h
        result.resumed_from_step = a.step_number();
        std::cout << "resuming from step " << result.resumed_from_step << " (" << resume_from << ")" << std::endl;
        AssertThrow(x.count("failure_load") && x.at("failure_load").size() == 5,
                    dealii::ExcMessage("The checkpoint '" + resume_from +
                                       "' was written by an older Carneiro, without the failure-load state "
                                       "(failure_load); it cannot be continued exactly: run the scene again."));
        {
          const auto &f       = x.at("failure_load");
          global_peak         = f[0];
          disp_at_global_peak = f[1];
          failure_declared    = f[2] != 0.;
          span_step           = static_cast<std::int64_t>(f[3]);
          failure_step        = static_cast<std::int64_t>(f[4]);
        }
        AssertThrow(x.at("scene").size() == 15,
                    dealii::ExcMessage("The checkpoint '" + resume_from + "' holds no Brazilian-test state."));
        const auto &s            = x.at("scene");
        peak                     = s[0];
        disp_at_peak             = s[1];
        peak_step                = static_cast<std::uint64_t>(s[2]);
        peak_time                = s[3];
        result.broken_at_peak    = static_cast<std::size_t>(s[4]);
        broken_now               = static_cast<std::size_t>(s[5]);
        n_events_done            = static_cast<std::size_t>(s[6]);
        result.genesis_wall_time = s[7];
        result.n_particles       = static_cast<std::size_t>(s[8]);
        result.n_bonds           = static_cast<std::size_t>(s[9]);
        result.packing.porosity          = s[10];
        result.packing.mean_stress       = s[11];
        result.packing.mean_coordination = s[12];
        result.packing.floater_fraction  = s[13];
        wall_time_before                 = s[14];
        const auto &rec = x.at("records");
        for (std::size_t k = 0; k + 18 <= rec.size(); k += 18)
          {
            const double *q = &rec[k];
            result.records.push_back({static_cast<std::uint64_t>(q[0]), q[1], q[2], q[3], q[4], q[5],
                                      static_cast<std::size_t>(q[6]), static_cast<std::size_t>(q[7]),
                                      static_cast<std::size_t>(q[8]), q[9], q[10], q[11], q[12], q[13], q[14],
                                      q[15], q[16], q[17]});
          }
        for (const double v : x.at("crack_type"))
          crack_type.push_back(static_cast<int>(v));
        if (x.count("rim_speed"))
          rim_speed = x.at("rim_speed");
        event_annotation = x.at("event_annotation");
        frames           = x.at("frames");
        AssertThrow(crack_type.size() == a.bonds.size() && event_annotation.size() == 2 * n_events_done,
                    dealii::ExcMessage("The checkpoint '" + resume_from + "' is inconsistent."));
        top_    = 0;
        bottom_ = 1;
        // the FE parts: rebuilt from the parameters, their state from the checkpoint
        const bool has_platens = x.count("fe_platen_placement") > 0, has_far_field = x.count("hybrid_setup") > 0;
        AssertThrow(has_platens == fe_platens() && has_far_field == prm_.hybrid.enabled(),
                    dealii::ExcMessage("--resume: the checkpoint '" + resume_from + "' was written by a run " +
                                       (has_platens ? "with" : "without") + " FE platens and " +
                                       (has_far_field ? "with" : "without") +
                                       " a hybrid far field, but Platens/Type and DEM region/Shape now ask " +
                                       (fe_platens() ? "for" : "for no") + " FE platens and " +
                                       (prm_.hybrid.enabled() ? "for" : "for no") +
                                       " far field; resume with the parameters of that run."));
        if (fe_platens())
          {
            platens_ = std::make_unique<FePlatens<dim>>(prm_.fe_platens, fe_platen_scene(), a, x);
            result.peak_contact_load = state_array(x, "fe_platen_peak_contact_load", 1)[0];
            const auto &loads = state_array(x, "record_contact_loads", 2 * result.records.size());
            for (std::size_t k = 0; k < result.records.size(); ++k)
              {
                result.records[k].contact_load_top    = loads[2 * k];
                result.records[k].contact_load_bottom = loads[2 * k + 1];
              }
          }
        if (prm_.hybrid.enabled())
          {
            // far field and multipliers built on the reference configuration (HybridDisk), then the
            // state of the checkpoint read again over what that setup did to the particles
            hybrid_ = std::make_unique<HybridDisk<dim>>(prm_.hybrid, a, prm_.diameter, prm_.thickness,
                                                        result.packing.porosity, prm_.local_damping, x);
            load_checkpoint(a, resume_from, "scene");
            hybrid_->load_state(x);
          }
      }
    result.time_step = a.time_step();

    // Failure load.  A laboratory reads the strength of a Brazilian disk at the
    // maximum before the splitting crack crosses it: after that the two halves
    // may carry load again between flat platens (a high shear strength makes
    // them reload beyond the first peak), and that load measures no tensile
    // strength.  The rule:
    // - the span: a connected cluster of breaks reaches both platen zones
    //   (CrackSpanTracker: the classifier's rule, PHYSICS.md 4.5 item 5);
    // - failure: at the first step at or after the span where the load P has
    //   fallen to (1 - Loading/Failure load drop) of the maximum so far
    //   (default 0.2: the 20 % drop a load frame's break detection uses);
    // - the failure load P_f is the maximum before that step (reported as
    //   peak_load_N, with the global maximum beside it).
    // Without such a span and drop, P_f is the global maximum (a disk that
    // crushes, or a crack that stops short of a platen zone).  After failure the
    // run stops when P falls below Loading/Stop load fraction of P_f, as before,
    // or when the halves carry more than P_f again (reloaded_after_failure).
    double mean_radius = 0.;
    for (const double r : a.particles.radius)
      mean_radius += r;
    mean_radius /= std::max<std::size_t>(1, a.particles.size());
    CrackSpanTracker span(0.5 * prm_.diameter, 2. * mean_radius);
    for (std::size_t k = 0; k < n_events_done; ++k) // a resumed run: the breaks before the checkpoint
      if (a.events()[k].type != DEM::BondEventType::soft_onset)
        span.add_break(a.events()[k].position[0], a.events()[k].position[1]);
    AssertThrow(span.spanned() == (span_step >= 0),
                dealii::ExcMessage("The checkpoint '" + resume_from + "' is inconsistent (crack span)."));

    std::unique_ptr<VtuFrames<dim>> vtu;
    if (prm_.write_vtu && is_output_rank())
      {
        vtu = std::make_unique<VtuFrames<dim>>(dir);
        for (std::size_t k = 0; k + 1 < frames.size(); k += 2)
          vtu->add_existing(frames[k], static_cast<std::uint64_t>(frames[k + 1]));
        std::vector<double> times; // of the frames before a resume: the FE parts wrote one each
        for (std::size_t k = 0; k + 1 < frames.size(); k += 2)
          times.push_back(frames[k]);
        if (platens_)
          platens_->add_existing_frames(dir, times);
        if (hybrid_)
          hybrid_->add_existing_frames(dir, times);
      }
    synchronize_ranks(); // dir/vtu exists for the FE pieces of every rank
    auto frame = [&]() {
      if (!prm_.write_vtu)
        return;
      frames.push_back(a.time());
      frames.push_back(static_cast<double>(a.step_number()));
      if (vtu)
        vtu->write(a, crack_type);
      if (platens_)
        platens_->write_vtu(dir, a.time());
      if (hybrid_)
        hybrid_->write_vtu(dir, a.time());
    };

    std::ofstream events; // rank 0 only: writes to a closed stream do nothing
    if (is_output_rank())
      {
        events.open(dir + "/events.csv");
        AssertThrow(events.good(), dealii::ExcMessage("Cannot write " + dir + "/events.csv"));
      }
    events << "step,time_s,type,x_m,y_m" << (dim == 3 ? ",z_m" : "") << ",nx,ny" << (dim == 3 ? ",nz" : "")
           << ",bond_radius_m,id_a,id_b,platen_displacement_m,load_N\n";
    events << std::setprecision(10);
    auto write_event = [&](const DEM::BondEvent<dim> &e, const double disp, const double load) {
      events << e.step << ',' << e.time << ',' << DEM::to_string(e.type);
      for (int d = 0; d < dim; ++d)
        events << ',' << e.position[d];
      for (int d = 0; d < dim; ++d)
        events << ',' << e.normal[d];
      events << ',' << e.radius << ',' << e.id_a << ',' << e.id_b << ',' << disp << ',' << load << '\n';
    };
    for (std::size_t k = 0; k < n_events_done; ++k)
      write_event(a.events()[k], event_annotation[2 * k], event_annotation[2 * k + 1]);
    events.flush(); // the loading stage has begun: the file shows it

    const double D = prm_.diameter, t = prm_.thickness;
    const auto   t_run = std::chrono::steady_clock::now();
    if (resume_from.empty())
      frame();
    auto checkpoint = [&]() {
      StateArrays x;
      x["scene"] = {peak, disp_at_peak, static_cast<double>(peak_step), peak_time,
                    static_cast<double>(result.broken_at_peak), static_cast<double>(broken_now),
                    static_cast<double>(n_events_done), result.genesis_wall_time,
                    static_cast<double>(result.n_particles), static_cast<double>(result.n_bonds),
                    result.packing.porosity, result.packing.mean_stress, result.packing.mean_coordination,
                    result.packing.floater_fraction, wall_time_before + seconds_since(t_run)};
      x["failure_load"] = {global_peak, disp_at_global_peak, failure_declared ? 1. : 0.,
                           static_cast<double>(span_step), static_cast<double>(failure_step)};
      auto &rec = x["records"];
      for (const auto &r : result.records)
        rec.insert(rec.end(), {static_cast<double>(r.step), r.time, r.displacement_top, r.displacement_bottom,
                               r.load_top, r.load_bottom, static_cast<double>(r.intact),
                               static_cast<double>(r.softening), static_cast<double>(r.broken), r.kinetic,
                               r.stored, r.boundary_work, r.dissipated, r.local_damping, r.viscous, r.friction,
                               r.bond_damage, r.balance_error});
      x["crack_type"].assign(crack_type.begin(), crack_type.end());
      x["rim_speed"] = rim_speed;
      x["event_annotation"] = event_annotation;
      x["frames"]           = frames;
      if (platens_)
        {
          platens_->save_state(x);
          x["fe_platen_peak_contact_load"] = {result.peak_contact_load};
          auto &loads                      = x["record_contact_loads"];
          for (const auto &r : result.records)
            loads.insert(loads.end(), {r.contact_load_top, r.contact_load_bottom});
        }
      if (hybrid_)
        hybrid_->save_state(x);
      if (is_output_rank()) // the state is the same on every rank (FE vectors and DEM replicated)
        a.save_state(checkpoint_file(dir), x);
      events.flush();
    };
    auto record = [&](const double disp_top, const double disp_bot, const double pt, const double pb) {
      const auto      e = a.energy();
      const auto      c = a.bond_counts();
      BrazilianRecord r{a.step_number(), a.time(), disp_top, disp_bot, pt, pb, c.intact, c.softening, c.broken,
                        e.kinetic, e.stored_contacts + e.stored_bonds, e.boundary_work, e.total_dissipated(),
                        e.local_damping, e.viscous_damping, e.friction, e.bond_damage, e.balance_error()};
      if (platens_)
        {
          r.contact_load_top    = platens_->contact_load(true);
          r.contact_load_bottom = platens_->contact_load(false);
        }
      r.balance_error = balance_error();
      result.records.push_back(r);
      {
        // before the peak (still loading): afterwards fragments may spin
        const double rim = 0.5 * D * std::abs(rigid_rotation_rate(a));
        rim_speed.push_back(rim);
        if (0.5 * (pt + pb) >= 0.95 * peak && !spin_warned && rim > spin_warning_factor * prm_.platen_speed)
          {
            spin_warned = true;
            std::cerr << "Warning: the disk rotates as a rigid body (rim speed " << rim << " m/s, "
                      << rim / prm_.platen_speed << "x the platen speed, at t = " << a.time()
                      << " s): the platens cannot hold its rotation (Platens/Friction coefficient = "
                      << prm_.platen_friction
                      << "); the load is then not quasi-static. Give the platens friction (rock on steel: "
                         "0.2-0.5)."
                      << std::endl;
          }
      }
    };
    double last_print = 0.;
    EtaEstimate eta(prm_.max_platen_strain * D);
    double time_stepping = 0., time_statistics = 0., time_vtu = 0., time_checkpoint = 0.;
    try
    {
    while (true)
      {
        const auto t_step = std::chrono::steady_clock::now();
        if (platens_ && hybrid_)
          hybrid_->step([&](const double dt) {
            platens_->advance_with(a, dt);
          });
        else if (platens_)
          platens_->step(a);
        else if (hybrid_)
          hybrid_->step();
        else
          a.step();
        time_stepping += seconds_since(t_step);
        const auto   pl   = platen_state();
        const double pt = pl[2], pb = pl[3];
        const double load = 0.5 * (pt + pb);
        const double disp = pl[0] + pl[1];
        // annotate new events with the current load and displacement
        const auto &ev = a.events();
        const bool  new_events = n_events_done < ev.size();
        for (; n_events_done < ev.size(); ++n_events_done)
          {
            const auto &e = ev[n_events_done];
            if (e.type != DEM::BondEventType::soft_onset)
              {
                ++broken_now;
                crack_type[e.bond] = static_cast<int>(e.type);
                if (span.add_break(e.position[0], e.position[1]) && span_step < 0)
                  span_step = static_cast<std::int64_t>(a.step_number());
              }
            write_event(e, disp, load);
            event_annotation.push_back(disp);
            event_annotation.push_back(load);
          }
        if (new_events)
          events.flush(); // a bond event shows in events.csv as it happens (a few hundred in a run)
        // elastic platens: the load on the disk (contact forces), beside the back-face reaction
        const double contact_load =
          platens_ ? 0.5 * (platens_->contact_load(true) + platens_->contact_load(false)) : load;
        if (platens_)
          result.peak_contact_load = std::max(result.peak_contact_load, contact_load);
        if (load > global_peak)
          {
            global_peak         = load;
            disp_at_global_peak = disp;
          }
        if (!failure_declared && load > peak)
          {
            peak           = load;
            disp_at_peak   = disp;
            peak_step      = a.step_number();
            peak_time      = a.time();
            result.broken_at_peak = broken_now;
          }
        if (a.step_number() % prm_.statistics_interval == 0)
          {
            const auto t_rec = std::chrono::steady_clock::now();
            record(pl[0], pl[1], pt, pb);
            time_statistics += seconds_since(t_rec);
          }
        if (prm_.vtu_interval > 0 && a.step_number() % prm_.vtu_interval == 0)
          {
            const auto t_vtu = std::chrono::steady_clock::now();
            frame();
            time_vtu += seconds_since(t_vtu);
          }
        if (!prm_.quiet && seconds_since(t_run) - last_print > 2.)
          {
            last_print = seconds_since(t_run);
            const double remaining =
              eta.update(wall_time_before + last_print, disp, load, peak, // whole run, also after --resume
                         peak > 0. ? prm_.stop_load_fraction * peak : 0.);
            std::cout << "  t = " << std::setprecision(4) << a.time() << " s, displacement " << disp * 1e6
                      << " um, load " << load << " N (peak " << peak << " N), broken bonds " << broken_now
                      << ", wall " << std::setprecision(3) << last_print << " s, " << EtaEstimate::format(remaining)
                      << std::endl;
          }
        if (!failure_declared && span_step >= 0 && load <= (1. - prm_.failure_load_drop) * peak)
          {
            failure_declared = true;
            failure_step     = static_cast<std::int64_t>(a.step_number());
          }
        // the load has fallen when the disk carries less too: the back face of an undamped elastic
        // platen rings after a break under it (a stress wave through the steel, a few dozen steps,
        // the reaction even pulling) while the contacts still carry the load; stopping on that
        // ended FE platen runs at their first break (issue 12)
        const bool dropped = peak > 0. && std::max(load, contact_load) < prm_.stop_load_fraction * peak &&
                             broken_now > 0 && a.step_number() > peak_step;
        const bool reloaded = failure_declared && load > peak; // the split halves carry more than P_f
        if (dropped || reloaded)
          {
            result.failed                 = true;
            result.reloaded_after_failure = reloaded;
            result.stop_reason            = dropped ? "the load fell below Loading/Stop load fraction of P_f" :
                                                      "the split halves carried more than P_f";
          }
        if (prm_.checkpoint_interval > 0 && a.step_number() % prm_.checkpoint_interval == 0)
          {
            const auto t_cp = std::chrono::steady_clock::now();
            checkpoint();
            time_checkpoint += seconds_since(t_cp);
          }
        // under mpirun the signal reaches the ranks in different steps: stop all in the same one
        if (on_any_rank(interrupted_ && interrupted_()))
          {
            checkpoint();
            throw RunInterrupted(interruption_message(a.step_number(), dir));
          }
        if (!dropped && !reloaded && disp <= prm_.max_platen_strain * D && a.step_number() >= prm_.max_steps)
          {
            checkpoint(); // stopped by the step limit: can be continued
            result.stop_reason = "Loading/Maximum steps reached";
            break;
          }
        if (dropped || reloaded)
          break;
        if (disp > prm_.max_platen_strain * D)
          {
            result.stop_reason = "Loading/Maximum platen strain reached";
            break;
          }
      }
    }
    catch (const RunInterrupted &)
      {
        throw;
      }
    catch (const std::exception &e)
      {
        events.flush();
        throw RunFailed(e.what());
      }
    const auto   pl_end   = platen_state();
    const double disp_end = pl_end[0] + pl_end[1];
    record(pl_end[0], pl_end[1], pl_end[2], pl_end[3]);
    frame();
    result.wall_time            = wall_time_before + seconds_since(t_run);
    result.timings = {{"genesis (this process)", result.genesis_wall_time},
                      {"time steps", time_stepping},
                      {"statistics rows", time_statistics},
                      {"VTU frames", time_vtu},
                      {"checkpoints", time_checkpoint},
                      {"loading stage, total (this process)", seconds_since(t_run)}};
    for (std::size_t k = 0; k < rim_speed.size() && k < result.records.size(); ++k)
      if (result.records[k].step <= peak_step)
        result.max_rigid_rim_speed = std::max(result.max_rigid_rim_speed, rim_speed[k]);
    result.steps                = a.step_number();
    result.peak_load            = peak;
    result.global_peak_load            = global_peak;
    result.displacement_at_global_peak = disp_at_global_peak;
    result.crack_span_step             = span_step;
    result.failure_step                = failure_step;
    {
      const std::string drop = std::to_string(static_cast<int>(std::lround(100. * prm_.failure_load_drop))) + " %";
      if (failure_declared)
        result.failure_load_rule = "maximum before the splitting crack: a crack spanned the disk at step " +
                                   std::to_string(span_step) + " and the load then fell " + drop +
                                   " below the maximum (step " + std::to_string(failure_step) + ")";
      else if (span_step >= 0)
        result.failure_load_rule = "global maximum: a crack spanned the disk at step " + std::to_string(span_step) +
                                   " but the load did not fall " + drop + " below the maximum after it";
      else
        result.failure_load_rule = "global maximum: no crack spanned the disk";
    }
    result.nominal_strength     = 2. * peak / (M_PI * D * t);
    result.displacement_at_peak = disp_at_peak;
    result.broken_at_end        = broken_now;
    result.energy_balance_error = balance_error();
    if (hybrid_)
      {
        const auto parts = hybrid_->timings();
        result.timings.insert(result.timings.begin() + 1, {"hybrid setup (calibration, mesh, multipliers)",
                                                           hybrid_->setup_wall_time()});
        result.timings.insert(result.timings.begin() + 3, {{"  of which DEM", parts[0]},
                                                           {"  of which FE far field", parts[1]},
                                                           {"  of which bridging constraints", parts[2]}});
      }
    if (platens_ && hybrid_) // under the time steps, after the far field's rows (which hold the DEM)
      {
        const auto parts = platens_->timings();
        result.timings.insert(result.timings.begin() + 6,
                              {{"  of which FE platens", parts[1]}, {"  of which platen contacts", parts[2]}});
      }
    else if (platens_)
      {
        const auto parts = platens_->timings();
        result.timings.insert(result.timings.begin() + 2, {{"  of which DEM", parts[0]},
                                                           {"  of which FE platens", parts[1]},
                                                           {"  of which platen contacts", parts[2]}});
      }
    result.time_step            = a.time_step();
    {
      std::size_t n_pre = 0;
      for (const auto &r : result.records)
        if (r.step <= peak_step && 0.5 * (r.load_top + r.load_bottom) > 0.5 * peak)
          {
            const double imbalance = std::abs(r.load_top - r.load_bottom) / peak;
            result.max_platen_imbalance_before_peak = std::max(result.max_platen_imbalance_before_peak, imbalance);
            result.mean_platen_imbalance_before_peak += imbalance;
            ++n_pre;
          }
      if (n_pre > 0)
        result.mean_platen_imbalance_before_peak /= n_pre;
      const double wave_speed = std::sqrt(prm_.material.bond.modulus / prm_.material.density);
      result.peak_time_over_transit_time = peak_time / (D / wave_speed);
    }

    // Validity: a result that a study may use (BrazilianParameters::validity_*)
    {
      auto                      &why = result.validity_reasons;
      const auto                 num = [](const double v) {
        std::ostringstream o;
        o << std::setprecision(3) << v;
        return o.str();
      };
      if (!result.failed)
        why.push_back("stopped (" + result.stop_reason + ") before the specimen failed");
      if (!(result.mean_platen_imbalance_before_peak <= prm_.validity_max_platen_imbalance))
        why.push_back("mean platen imbalance before the peak " + num(result.mean_platen_imbalance_before_peak) +
                      " > Validity/Maximum platen imbalance = " + num(prm_.validity_max_platen_imbalance) +
                      " (the load is not quasi-static: lower Platens/Speed)");
      if (!(result.peak_time_over_transit_time >= prm_.validity_min_time_to_peak))
        why.push_back("time to peak " + num(result.peak_time_over_transit_time) +
                      " wave transit times < Validity/Minimum time to peak = " + num(prm_.validity_min_time_to_peak) +
                      " (lower Platens/Speed)");
      if (!(std::abs(result.energy_balance_error) <= prm_.validity_max_energy_error))
        why.push_back("energy-balance error " + num(result.energy_balance_error) +
                      " > Validity/Maximum energy error = " + num(prm_.validity_max_energy_error) +
                      " (lower DEM/Time step safety factor)");
      result.valid = why.empty();
      if (!result.valid && is_output_rank())
        for (const auto &w : why)
          std::cerr << "Warning: this run is not valid: " << w << std::endl;
    }

    // failure scenario (PHYSICS.md 4.5) from the bond events
    FailureClassification verdict;
    {
      FailureClassifierInput in;
      in.radius = 0.5 * D;
      double mean_r = 0.;
      for (const double r : a.particles.radius)
        mean_r += r;
      in.d50       = 2. * mean_r / std::max<std::size_t>(1, a.particles.size());
      in.peak_time = std::max(peak_time, std::numeric_limits<double>::min());
      for (const auto &e : a.events())
        {
          const double x = e.position[0], y = e.position[1];
          if (x * x + y * y > 1.05 * 1.05 * in.radius * in.radius)
            continue; // a fragment thrown out of the disk after failure
          in.events.push_back({e.time, x, y, static_cast<int>(e.type)});
        }
      verdict = classify_failure(in);
      result.failure_scenario = verdict.scenario;
    }
    if (!is_output_rank())
      return result;
    // statistics.csv
    {
      std::ofstream s(dir + "/statistics.csv");
      AssertThrow(s.good(), dealii::ExcMessage("Cannot write " + dir + "/statistics.csv"));
      s << "step,time_s,displacement_top_m,displacement_bottom_m,platen_displacement_m,load_top_N,load_bottom_N,"
           "load_N,nominal_stress_Pa,bonds_intact,bonds_softening,bonds_broken,kinetic_J,stored_J,"
           "boundary_work_J,dissipated_J,dissipated_local_damping_J,dissipated_viscous_J,dissipated_friction_J,"
           "dissipated_bond_damage_J,energy_balance_error\n";
      s << std::setprecision(10);
      for (const auto &r : result.records)
        {
          const double load = 0.5 * (r.load_top + r.load_bottom);
          s << r.step << ',' << r.time << ',' << r.displacement_top << ',' << r.displacement_bottom << ','
            << r.displacement_top + r.displacement_bottom << ',' << r.load_top << ',' << r.load_bottom << ','
            << load << ',' << 2. * load / (M_PI * D * t) << ',' << r.intact << ',' << r.softening << ','
            << r.broken << ',' << r.kinetic << ',' << r.stored << ',' << r.boundary_work << ',' << r.dissipated
            << ',' << r.local_damping << ',' << r.viscous << ',' << r.friction << ',' << r.bond_damage << ','
            << r.balance_error << '\n';
        }
    }
    // results.h5: the same time series as columns, and the event log
    {
      using namespace DEM::internal::hdf5;
      SilenceHdf5Errors quiet;
      Writer            out(dir + "/results.h5");
      out.write_attribute<std::int32_t>(out.root(), "dimension", dim);
      out.write_attribute(out.root(), "diameter_m", D);
      out.write_attribute(out.root(), "thickness_m", t);
      const hid_t s = out.create_group("statistics");
      auto col = [&](const char *name, auto get) {
        std::vector<double> v;
        v.reserve(result.records.size());
        for (const auto &r : result.records)
          v.push_back(static_cast<double>(get(r)));
        out.write_rows(s, name, v);
      };
      col("step", [](const BrazilianRecord &r) { return r.step; });
      col("time_s", [](const BrazilianRecord &r) { return r.time; });
      col("displacement_top_m", [](const BrazilianRecord &r) { return r.displacement_top; });
      col("displacement_bottom_m", [](const BrazilianRecord &r) { return r.displacement_bottom; });
      col("load_top_N", [](const BrazilianRecord &r) { return r.load_top; });
      col("load_bottom_N", [](const BrazilianRecord &r) { return r.load_bottom; });
      col("load_N", [](const BrazilianRecord &r) { return 0.5 * (r.load_top + r.load_bottom); });
      col("bonds_intact", [](const BrazilianRecord &r) { return r.intact; });
      col("bonds_softening", [](const BrazilianRecord &r) { return r.softening; });
      col("bonds_broken", [](const BrazilianRecord &r) { return r.broken; });
      col("kinetic_J", [](const BrazilianRecord &r) { return r.kinetic; });
      col("stored_J", [](const BrazilianRecord &r) { return r.stored; });
      col("boundary_work_J", [](const BrazilianRecord &r) { return r.boundary_work; });
      col("dissipated_J", [](const BrazilianRecord &r) { return r.dissipated; });
      col("energy_balance_error", [](const BrazilianRecord &r) { return r.balance_error; });
      const hid_t              e = out.create_group("events");
      std::vector<double>      time, radius;
      std::vector<std::uint8_t> type;
      std::vector<DEM::Vector<dim>> position, normal;
      for (const auto &ev : a.events())
        {
          time.push_back(ev.time);
          radius.push_back(ev.radius);
          type.push_back(static_cast<std::uint8_t>(ev.type));
          position.push_back(ev.position);
          normal.push_back(ev.normal);
        }
      out.write_rows(e, "time_s", time);
      out.write_rows(e, "type", type); // 0 soft_onset, 1 break_tensile, 2 break_shear
      out.write_rows(e, "position_m", position);
      out.write_rows(e, "normal", normal);
      out.write_rows(e, "bond_radius_m", radius);
      out.write_rows(e, "platen_displacement_and_load", event_annotation);
      H5Gclose(e); // an open group keeps the file open: a second run in this process could not rewrite it
      H5Gclose(s);
      out.close();
    }

    // summary.json (last: its presence means the run finished)
    {
      JsonSummary s;
      s.add("scene", "brazilian");
      s.add("dimension", dim);
      s.add("contact_stiffness_convention", DEM::contact_stiffness_convention<dim>());
      s.add("platens", platen_name());
      s.add("diameter_m", D);
      s.add("thickness_m", t);
      s.add_model_size(result.n_particles, result.n_bonds,
                       (platens_ ? platens_->n_dofs() : 0) + (hybrid_ ? hybrid_->n_dofs() : 0));
      s.add("packing_porosity", result.packing.porosity);
      s.add("packing_mean_coordination", result.packing.mean_coordination);
      s.add("time_step_s", result.time_step);
      s.add("steps", result.steps);
      s.add("resumed_from_step", result.resumed_from_step);
      s.add("wall_time_s", result.wall_time);
      s.add("genesis_wall_time_s", result.genesis_wall_time);
      s.add("peak_load_N", result.peak_load);
      s.add("nominal_strength_Pa", result.nominal_strength);
      s.add("platen_displacement_at_peak_m", result.displacement_at_peak);
      s.add("failure_load_rule", result.failure_load_rule);
      s.add("global_peak_load_N", result.global_peak_load);
      s.add("platen_displacement_at_global_peak_m", result.displacement_at_global_peak);
      s.add("crack_span_step", result.crack_span_step);
      s.add("failure_step", result.failure_step);
      s.add("reloaded_after_failure", result.reloaded_after_failure);
      s.add("stop_reason", result.stop_reason);
      s.add("platen_displacement_at_end_m", disp_end);
      s.add("broken_bonds_at_peak", result.broken_at_peak);
      s.add("broken_bonds_at_end", result.broken_at_end);
      s.add("failed", result.failed);
      s.add("valid", result.valid);
      s.add("validity_reasons", result.validity_reasons);
      s.add("mean_platen_imbalance_before_peak", result.mean_platen_imbalance_before_peak);
      s.add("max_platen_imbalance_before_peak", result.max_platen_imbalance_before_peak);
      s.add("peak_time_over_wave_transit_time", result.peak_time_over_transit_time);
      s.add("max_rigid_rotation_rim_speed_m_s", result.max_rigid_rim_speed);
      s.add("failure_scenario", verdict.scenario);
      s.add("failure_reason", verdict.reason);
      s.add("failure_nucleus_zone", verdict.nucleus_zone);
      s.add("failure_nucleus_m", std::vector<double>{verdict.nucleus_x, verdict.nucleus_y});
      s.add("prepeak_breaks", verdict.prepeak_breaks);
      s.add("fraction_prepeak_breaks_near_platens", verdict.fraction_prepeak_breaks_near_platens);
      s.add("first_centre_break_time_over_peak_time", verdict.first_centre_break_time_over_peak_time);
      s.add("crack_spans_disk_before_peak", verdict.crack_spans_disk_before_peak);
      s.add("crack_front_direction", verdict.front_direction);
      {
        nlohmann::ordered_json imported = nlohmann::ordered_json::object();
        add_imported_overlap_summary(imported, result.packing.imported); // nothing for a generated packing
        s.merge(imported);
      }
      add_fe_platen_summary(s, result.peak_contact_load);
      if (hybrid_)
        hybrid_->add_summary(s);
      s.add("energy_balance_error", result.energy_balance_error);
      s.write(dir + "/summary.json");
    }
    return result;
  }

  template class BrazilianTest<2>;
  template class BrazilianTest<3>;
} // namespace Coupling
