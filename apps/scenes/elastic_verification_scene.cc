#include <apps/scenes/elastic_verification_scene.h>
#include <coupling/hybrid_setup.h>
#include <dem/mpi_ranks.h>
#include <apps/scenes/packing_scene.h>
#include <apps/scenes/output/scene_output.h>
#include <fem/analytical/hondros.h>
#include <fem/elastic_solid.h>
#include <fem/meshes.h>

#include <deal.II/base/exceptions.h>
#include <deal.II/base/parameter_handler.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>

namespace Scenes
{
  void
  ElasticVerificationParameters::declare(dealii::ParameterHandler &prm)
  {
    using namespace dealii::Patterns;
    prm.enter_subsection("Elastic verification");
    prm.declare_entry("Model", "FE", Selection("FE|DEM|hybrid"),
                      "FE: FE-only disk (FEM::ElasticSolid); DEM: bonded-particle disk (the Packing subsection); "
                      "hybrid: a DEM core (DEM region/Shape = disk) in an FE far field with the packing's measured "
                      "constants (Far field subsection) that carries the arc pressure.");
    prm.declare_entry("Half angle", "0.1745329251994330", Double(0.001, 0.7853981633974483),
                      "Half-angle alpha of each loaded arc, rad (PHYSICS.md 5: Hondros).");
    prm.declare_entry("Arc pressure", "5e6", Double(0.), "Uniform radial pressure p on the arcs, Pa (> 0).");
    prm.declare_entry("Profile points", "11", Integer(2, 1000), "Points per half diameter in profiles.csv.");
    prm.declare_entry("Maximum rho", "0.9", Double(0., 0.99),
                      "Last profile point, r/R (DEM: also at most 1 - measurement radius / R).");
    prm.enter_subsection("FE");
    prm.declare_entry("Youngs modulus", "30e9", Double(0.), "E of the FE disk, Pa (stresses do not depend on it).");
    prm.declare_entry("Poisson ratio", "0.25", Double(-0.99, 0.49), "nu of the FE disk.");
    prm.declare_entry("Plane model", "plane stress", Selection("plane stress|plane strain"), "2D idealisation.");
    prm.declare_entry("Degree", "2", Integer(1, 2), "Polynomial degree of the FE_Q element.");
    prm.declare_entry("Global refinements", "4", Integer(0, 8), "Uniform refinements of the quarter disk.");
    prm.declare_entry("Elements per arc", "10", Integer(1, 200),
                      "Boundary faces across each loaded arc (also the hybrid far field's, whose uniform "
                      "refinements are Far field/Mesh refinements).");
    prm.leave_subsection();
    prm.enter_subsection("DEM");
    prm.declare_entry("Measurement radius", "5", Double(1., 50.),
                      "Radius of the measurement circles in mean particle diameters (PHYSICS.md 5.5: >= 5).");
    prm.declare_entry("Ramp time", "2e-4", Double(0.), "Smooth rise of the arc pressure, s.");
    prm.declare_entry("Equilibrium tolerance", "1e-5", Double(0., 1.),
                      "Equilibrium: kinetic energy below this fraction of the stored energy.");
    prm.declare_entry("Maximum steps", "500000", Integer(1), "Step limit of the relaxation.");
    prm.leave_subsection();
    prm.leave_subsection();
  }

  void
  ElasticVerificationParameters::parse(dealii::ParameterHandler &prm)
  {
    shared.parse(prm);
    AssertThrow(shared.dimension == 2,
                dealii::ExcMessage("Dimension = 3: Scene = elastic verification compares with Hondros, a plane "
                                   "solution; set Dimension = 2."));
    prm.enter_subsection("Elastic verification");
    {
      const std::string m = prm.get("Model");
      model               = m == "FE" ? Model::fe : m == "DEM" ? Model::dem : Model::hybrid;
    }
    half_angle   = prm.get_double("Half angle");
    arc_pressure = prm.get_double("Arc pressure");
    n_points     = prm.get_integer("Profile points");
    max_rho      = prm.get_double("Maximum rho");
    prm.enter_subsection("FE");
    youngs_modulus   = prm.get_double("Youngs modulus");
    poisson_ratio    = prm.get_double("Poisson ratio");
    plane_stress     = prm.get("Plane model") == "plane stress";
    degree           = prm.get_integer("Degree");
    refinements      = prm.get_integer("Global refinements");
    elements_per_arc = prm.get_integer("Elements per arc");
    prm.leave_subsection();
    prm.enter_subsection("DEM");
    measurement_radius    = prm.get_double("Measurement radius");
    ramp_time             = prm.get_double("Ramp time");
    equilibrium_tolerance = prm.get_double("Equilibrium tolerance");
    max_steps             = prm.get_integer("Maximum steps");
    prm.leave_subsection();
    prm.leave_subsection();
    AssertThrow(arc_pressure > 0., dealii::ExcMessage("Elastic verification/Arc pressure = " +
                                                      std::to_string(arc_pressure) + " Pa: must be > 0."));
    AssertThrow(youngs_modulus > 0., dealii::ExcMessage("Elastic verification/FE/Youngs modulus = " +
                                                        std::to_string(youngs_modulus) + " Pa: must be > 0."));
    // the particle size from the Packing entries: a packing read from a file has its own, checked
    // once it is read (check_particle_size())
    const bool generated = shared.packing_source == BrazilianParameters::PackingSource::generate;
    if (model == Model::dem && generated)
      check_particle_size(shared.packing.min_radius * (1. + shared.packing.radius_ratio));
    if (model == Model::hybrid)
      {
        const auto &region = shared.hybrid.region;
        AssertThrow(region.shape == DemRegion::Shape::disk,
                    dealii::ExcMessage("Elastic verification/Model = hybrid needs DEM region/Shape = disk (a DEM "
                                       "core of radius DEM region/Zone radius inside the FE far field that carries "
                                       "the arc pressure); the band reaches the loaded arcs, which the far field "
                                       "must carry."));
        if (generated)
          check_particle_size(shared.packing.min_radius * (1. + shared.packing.radius_ratio));
      }
  }

  void
  ElasticVerificationParameters::check_particle_size(const double d_mean) const
  {
    if (model == Model::dem)
      {
        // the pressure goes to the outermost particles under each arc: an arc
        // narrower than a particle loads one particle at most (0.001 rad on a
        // 30 mm disk: errors of 2.7 sigma0, reported as a verification)
        const double arc    = 2. * half_angle * 0.5 * shared.diameter;
        if (arc < d_mean)
          {
            std::ostringstream s;
            s << "Elastic verification/Half angle = " << half_angle << " rad: the loaded arc (2 alpha R = " << arc
              << " m) is narrower than a particle (mean diameter " << d_mean
              << " m) and cannot carry the Hondros pressure on the DEM disk; use at least " << d_mean / shared.diameter
              << " rad (or Model = FE).";
            AssertThrow(false, dealii::ExcMessage(s.str()));
          }
      }
    if (model != Model::fe)
      {
        AssertThrow(measurement_radius * d_mean < 0.25 * shared.diameter,
                    dealii::ExcMessage("Elastic verification/DEM/Measurement radius = " +
                                       std::to_string(measurement_radius) + " mean diameters (" +
                                       std::to_string(measurement_radius * d_mean) +
                                       " m) leaves no profile inside the disk of Disk/Diameter = " +
                                       std::to_string(shared.diameter) + " m; lower it or refine the packing."));
      }
    if (model == Model::hybrid)
      {
        const auto &region = shared.hybrid.region;
        region.check(d_mean);
        AssertThrow(measurement_radius * d_mean < region.zone_radius,
                    dealii::ExcMessage("Elastic verification/DEM/Measurement radius = " +
                                       std::to_string(measurement_radius) + " mean diameters (" +
                                       std::to_string(measurement_radius * d_mean) +
                                       " m) is larger than the DEM core, DEM region/Zone radius = " +
                                       std::to_string(region.zone_radius) +
                                       " m: no circle fits in the core; enlarge the core or lower the radius."));
      }
  }

  ElasticVerification::ElasticVerification(const ElasticVerificationParameters &parameters)
    : prm_(parameters)
  {}

  namespace
  {
    /** Hondros stress averaged over the circle of radius @p r around @p c (polar Gauss-type rule). */
    dealii::SymmetricTensor<2, 2>
    circle_average(const FEM::Analytical::Hondros &h, const dealii::Point<2> &c, const double r)
    {
      constexpr unsigned int n_r = 6, n_t = 24;
      dealii::SymmetricTensor<2, 2> sum;
      double                        weight = 0.;
      for (unsigned int i = 0; i < n_r; ++i)
        {
          const double s = r * (i + 0.5) / n_r; // midpoint rule in r, weight r dr
          for (unsigned int j = 0; j < n_t; ++j)
            {
              const double          phi = 2. * M_PI * (j + 0.5) / n_t;
              const dealii::Point<2> x(c[0] + s * std::cos(phi), c[1] + s * std::sin(phi));
              sum += s * h.stress(x, 1e-9);
              weight += s;
            }
        }
      return sum / weight;
    }

    void
    errors(ElasticVerificationResult &r)
    {
      for (const auto &q : r.profile)
        {
          const double e = std::max(std::abs(q.sigma_xx - q.hondros_avg_xx), std::abs(q.sigma_yy - q.hondros_avg_yy)) /
                           r.sigma0;
          double &all = q.loaded_diameter ? r.max_error_loaded_all : r.max_error_horizontal_all;
          all         = std::max(all, e);
          if (q.rho <= 0.5 + 1e-12)
            {
              double &half = q.loaded_diameter ? r.max_error_loaded : r.max_error_horizontal;
              half         = std::max(half, e);
              double &noise = q.loaded_diameter ? r.noise_loaded : r.noise_horizontal;
              noise         = std::max(noise, std::max(q.noise_xx, q.noise_yy) / r.sigma0);
            }
        }
    }
  } // namespace

  ElasticVerificationResult
  ElasticVerification::run()
  {
    if (prm_.model == ElasticVerificationParameters::Model::dem)
      DEM::require_one_rank("Elastic verification/Model = DEM");
    if (prm_.model == ElasticVerificationParameters::Model::hybrid)
      DEM::require_one_rank("Elastic verification/Model = hybrid");
    if (DEM::is_output_rank()) // under mpirun rank 0 writes (mpi_ranks.h)
      ensure_output_directory(prm_.shared.output_directory);
    DEM::synchronize_ranks();
    const auto                t0 = std::chrono::steady_clock::now();
    ElasticVerificationResult r;
    switch (prm_.model)
      {
        case ElasticVerificationParameters::Model::fe:
          r = run_fe();
          break;
        case ElasticVerificationParameters::Model::dem:
          r = run_dem();
          break;
        case ElasticVerificationParameters::Model::hybrid:
          r = run_hybrid();
          break;
      }
    r.wall_time = seconds_since(t0);
    errors(r);
    if (!DEM::is_output_rank())
      return r;

    const std::string &dir = prm_.shared.output_directory;
    {
      CsvWriter    s(dir + "/profiles.csv",
                     {"diameter", "rho", "x_m", "y_m", "sigma_xx_Pa", "sigma_yy_Pa", "hondros_sigma_xx_Pa",
                      "hondros_sigma_yy_Pa", "hondros_circle_sigma_xx_Pa", "hondros_circle_sigma_yy_Pa",
                      "noise_sigma_xx_Pa", "noise_sigma_yy_Pa", "model"});
      const double R = 0.5 * prm_.shared.diameter;
      for (const auto &q : r.profile)
        {
          s << (q.loaded_diameter ? "loaded" : "horizontal") << q.rho << (q.loaded_diameter ? 0. : q.rho * R)
            << (q.loaded_diameter ? q.rho * R : 0.) << q.sigma_xx << q.sigma_yy << q.hondros_xx << q.hondros_yy
            << q.hondros_avg_xx << q.hondros_avg_yy << q.noise_xx << q.noise_yy << (q.dem ? "DEM" : "FE");
          s.end_row();
        }
    }
    using Model     = ElasticVerificationParameters::Model;
    const bool  fe  = prm_.model == Model::fe;
    const bool  hyb = prm_.model == Model::hybrid;
    JsonSummary j;
    j.add("scene", "elastic verification");
    j.add("dimension", 2);
    j.add("model", fe ? "FE" : hyb ? "hybrid" : "DEM");
    j.add("diameter_m", prm_.shared.diameter);
    j.add("thickness_m", prm_.shared.thickness);
    j.add("half_angle_rad", prm_.half_angle);
    j.add("arc_pressure_Pa", prm_.arc_pressure);
    j.add("hondros_load_N", 2. * prm_.arc_pressure * prm_.half_angle * 0.5 * prm_.shared.diameter *
                              prm_.shared.thickness);
    j.add("sigma0_Pa", r.sigma0);
    j.add("error_normalisation", "sigma0 = 2P/(pi D t), P = 2 p alpha R t");
    j.add("error_reference", fe  ? "Hondros at the point" :
                             hyb ? "DEM core: Hondros averaged over the measurement circle; FE far field: "
                                   "Hondros at the point" :
                                   "Hondros averaged over the measurement circle");
    j.add("max_error_loaded_diameter", r.max_error_loaded);
    j.add("max_error_horizontal_diameter", r.max_error_horizontal);
    j.add("max_error_rho_limit", 0.5);
    j.add("measurement_noise_loaded_diameter", r.noise_loaded);
    j.add("measurement_noise_horizontal_diameter", r.noise_horizontal);
    j.add("max_error_loaded_diameter_all_points", r.max_error_loaded_all);
    j.add("max_error_horizontal_diameter_all_points", r.max_error_horizontal_all);
    j.add_model_size(r.n_particles, r.n_bonds, r.n_fe_dofs);
    j.add("n_loaded_particles", r.n_loaded_particles);
    j.add("measurement_radius_m", r.measurement_radius);
    j.add("applied_resultant_N", r.applied_resultant);
    j.add("broken_bonds", r.broken_bonds);
    j.add("time_step_s", r.time_step);
    j.add("steps", static_cast<std::size_t>(r.steps));
    j.add("equilibrium_reached", r.equilibrium);
    j.add("kinetic_over_stored_energy", r.kinetic_over_stored);
    j.add("wall_time_s", r.wall_time);
    j.add("energy_balance_error", r.energy_balance_error);
    {
      nlohmann::ordered_json imported = nlohmann::ordered_json::object();
      add_imported_overlap_summary(imported, r.imported); // nothing for a generated packing
      j.merge(imported);
    }
    {
      // validity: a verification is read at static equilibrium, with no bond broken
      std::vector<std::string> invalid;
      if (!r.equilibrium)
        invalid.push_back("stopped before equilibrium (raise Maximum steps)");
      if (r.broken_bonds > 0)
        invalid.push_back(std::to_string(r.broken_bonds) + " bonds broke: the disk is not elastic (lower the load)");
      j.add("valid", invalid.empty());
      j.add("validity_reasons", invalid);
    }
    if (hyb)
      {
        const auto &region = prm_.shared.hybrid.region;
        j.add("hybrid_core_radius_m", region.zone_radius);
        j.add("hybrid_overlap_width_m", region.overlap_width);
        j.add("hybrid_constraint", prm_.shared.hybrid.constraint == BridgingConstraint::strong ? "strong" : "weak");
        j.add("hybrid_particles_of_the_whole_disk", r.n_particles_whole_disk);
        j.add("hybrid_overlap_particles", r.n_overlap_particles);
        j.add("far_field_youngs_modulus_Pa", r.far_field_youngs_modulus);
        j.add("far_field_poisson_ratio", r.far_field_poisson_ratio);
        j.add("measured_youngs_modulus_Pa", r.measured_youngs_modulus);
        j.add("measured_poisson_ratio", r.measured_poisson_ratio);
        j.add("far_field_warning", r.far_field_warning);
        std::size_t n_dem = 0, n_fe = 0;
        for (const auto &q : r.profile)
          (q.dem ? n_dem : n_fe) += 1;
        j.add("profile_points_dem_core", n_dem);
        j.add("profile_points_fe_far_field", n_fe);
      }
    j.write(dir + "/summary.json");
    return r;
  }

  namespace
  {
    /** Profile positions: n points from 0 to rho_max on each diameter. */
    std::vector<std::pair<bool, double>>
    profile_points(const unsigned int n, const double rho_max)
    {
      std::vector<std::pair<bool, double>> out;
      for (const bool loaded : {true, false})
        for (unsigned int k = 0; k < n; ++k)
          out.emplace_back(loaded, rho_max * k / (n - 1));
      return out;
    }

    dealii::Point<2>
    profile_point(const bool loaded, const double rho, const double R)
    {
      return loaded ? dealii::Point<2>(0., rho * R) : dealii::Point<2>(rho * R, 0.);
    }
  } // namespace

  ElasticVerificationResult
  ElasticVerification::run_fe()
  {
    const double R = 0.5 * prm_.shared.diameter, t = prm_.shared.thickness, p = prm_.arc_pressure;
    const auto   h = FEM::Analytical::Hondros::from_arc_pressure(R, t, prm_.half_angle, p);
    FEM::ElasticSolidParameters ep;
    ep.youngs_modulus = prm_.youngs_modulus;
    ep.poisson_ratio  = prm_.poisson_ratio;
    ep.density        = prm_.shared.material.density;
    ep.degree         = prm_.degree;
    ep.plane_model    = prm_.plane_stress ? FEM::Analytical::PlaneModel::plane_stress :
                                            FEM::Analytical::PlaneModel::plane_strain;
    ep.thickness      = t;
    FEM::ElasticSolid<2> solid(ep);
    FEM::DiskMeshParameters mesh;
    mesh.radius               = R;
    mesh.thickness            = t;
    mesh.half_angle           = prm_.half_angle;
    mesh.n_global_refinements = prm_.refinements;
    mesh.min_elements_per_arc = prm_.elements_per_arc;
    mesh.quarter              = true;
    FEM::make_disk<2>(solid.triangulation(), mesh);
    const auto fixed = [](const dealii::Point<2> &, const double) { return dealii::Tensor<1, 2>(); };
    solid.prescribe_displacement(FEM::DiskBoundary::symmetry_x, {true, false}, fixed);
    solid.prescribe_displacement(FEM::DiskBoundary::symmetry_y, {false, true}, fixed);
    solid.prescribe_traction(FEM::DiskBoundary::top_arc,
                             [p](const dealii::Point<2> &x, const dealii::Tensor<1, 2> &, const double) {
                               return dealii::Tensor<1, 2>(-p / x.norm() * x); // radial pressure
                             });
    solid.setup();
    solid.solve_static();

    ElasticVerificationResult r;
    r.sigma0    = h.sigma0();
    r.n_fe_dofs = solid.n_dofs();
    for (const auto &[loaded, rho] : profile_points(prm_.n_points, prm_.max_rho))
      {
        const auto s     = solid.stress(profile_point(loaded, rho, R));
        const auto exact = loaded ? h.loaded_diameter_stress(rho) : h.horizontal_diameter_stress(rho);
        r.profile.push_back({loaded, rho, s[0][0], s[1][1], exact.transverse, exact.axial, exact.transverse,
                             exact.axial});
      }
    return r;
  }

  namespace
  {
    /** The free bonded disk of the Packing subsection, no walls, ready to step. */
    DEM::PackingReport
    make_free_disk(const BrazilianParameters &sp, DEM::BondedAssembly<2> &a)
    {
      SpecimenParameters disk;
      disk.shape         = SpecimenParameters::Shape::disk;
      const auto packing = make_specimen<2>(sp, disk, a);
      a.walls.clear();
      a.initialize();
      if (sp.time_step > 0.)
        a.set_time_step(sp.time_step);
      return packing;
    }

    /** Smooth rise (3 x^2 - 2 x^3) of the arc pressure over @p ramp_time. */
    double
    pressure_ramp(const double time, const double ramp_time)
    {
      if (ramp_time <= 0. || time >= ramp_time)
        return 1.;
      const double x = time / ramp_time;
      return x * x * (3. - 2. * x);
    }

    /** Energies of a relaxing model at a check, J. */
    struct RelaxationEnergies
    {
      double kinetic = 0., stored = 0., boundary_work = 0., dissipated = 0., balance_error = 0.;
    };

    /**
     * Step until the kinetic energy falls below the equilibrium tolerance
     * times the stored energy (after the ramp) or the step limit; a row of
     * @p series every statistics interval.  @p step advances one step and
     * returns the pressure fraction at its end; @p energies is called at
     * each check.
     */
    template <typename Step, typename Energies>
    void
    relax(const ElasticVerificationParameters &prm, const DEM::BondedAssembly<2> &a, const Step &step,
          const Energies &energies, const std::function<bool()> &interrupted, TimeSeries &series,
          ElasticVerificationResult &r)
    {
      try
      {
      while (true)
        {
          const double fraction = step();
          if (interrupted && interrupted())
            throw RunInterrupted("interrupted at step " + std::to_string(a.step_number()) +
                                 " (the elastic verification writes no checkpoint; run it again)");
          const bool   check    = a.step_number() % prm.shared.statistics_interval == 0;
          if (!check && a.step_number() < prm.max_steps)
            continue;
          const RelaxationEnergies e = energies();
          series.add_row({static_cast<double>(a.step_number()), a.time(), fraction, e.kinetic, e.stored,
                          e.boundary_work, e.dissipated, static_cast<double>(a.bond_counts().broken),
                          e.balance_error});
          r.kinetic_over_stored = e.stored > 0. ? e.kinetic / e.stored : 1.;
          if (a.time() > prm.ramp_time && r.kinetic_over_stored < prm.equilibrium_tolerance)
            break;
          if (a.step_number() >= prm.max_steps)
            {
              r.equilibrium = false;
              break;
            }
        }
      }
      catch (const RunFailed &)
        {
          throw;
        }
      catch (const std::exception &e)
        {
          // a watch of the stepping (instability): the run failed, the input was read well
          const auto         broken = a.bond_counts().broken;
          std::ostringstream s;
          s << DEM::readable_message(e.what());
          if (broken > 0)
            s << " " << broken << " bonds had broken by then: the arc pressure (Elastic verification/Arc pressure = "
              << prm.arc_pressure << " Pa) is more than the bonds hold, and this verification is elastic; lower it.";
          throw RunFailed(s.str());
        }
      r.steps        = a.step_number();
      r.time_step    = a.time_step();
      r.broken_bonds = a.bond_counts().broken;
    }

    TimeSeries
    relaxation_series()
    {
      return TimeSeries({"step", "time_s", "pressure_fraction", "kinetic_J", "stored_J", "boundary_work_J",
                         "dissipated_J", "bonds_broken", "energy_balance_error"});
    }

    /** Mean of the DEM average stresses in the circles at +c and -c (Hondros is symmetric), with the
     *  half difference as the noise and the Hondros circle average as the reference. */
    ProfilePoint
    dem_circle_point(const DEM::BondedAssembly<2> &a, const FEM::Analytical::Hondros &h, const bool on_loaded,
                     const double rho, const double R, const double radius)
    {
      const dealii::Point<2> c      = profile_point(on_loaded, rho, R);
      const auto             plus   = a.average_stress(c, radius);
      const auto             minus  = a.average_stress(-c, radius);
      const auto             exact  = on_loaded ? h.loaded_diameter_stress(rho) : h.horizontal_diameter_stress(rho);
      const auto             avg    = circle_average(h, c, radius);
      const auto             s      = 0.5 * (plus + minus);
      const auto             spread = 0.5 * (plus - minus);
      ProfilePoint q{on_loaded, rho, s[0][0], s[1][1], exact.transverse, exact.axial, avg[0][0], avg[1][1],
                     std::abs(spread[0][0]), std::abs(spread[1][1])};
      q.dem = true;
      return q;
    }

    /** The FE nodal DoFs of a free body (hybrid far field): index, component, support point, lumped mass. */
    struct FreeBodyDofs
    {
      std::vector<dealii::types::global_dof_index> dofs;
      std::vector<unsigned int>                    component;
      std::vector<dealii::Point<2>>                point;
      std::vector<double>                          mass;
      std::vector<double>                          velocity, delta; ///< work space
    };

    FreeBodyDofs
    free_body_dofs(const FEM::ElasticSolid<2> &fe)
    {
      FreeBodyDofs out;
      const auto   mass = fe.lumped_mass();
      for (const auto &d : fe.dofs_in_region([](const dealii::Point<2> &) { return true; }))
        if (mass[d.dof] > 0.) // constrained DoFs (zero weight, hanging) carry no mass
          {
            out.dofs.push_back(d.dof);
            out.component.push_back(d.component);
            out.point.push_back(d.point);
            out.mass.push_back(mass[d.dof]);
          }
      out.velocity.resize(out.dofs.size());
      out.delta.resize(out.dofs.size());
      return out;
    }

    /**
     * Remove the rigid-body velocity (translation and rotation about the
     * centre of mass) of a free body made of the particles @p P and the FE
     * DoFs @p f (may be empty) — a support that does not load the body: the
     * disk is free, and local damping, proportional to the unbalanced force,
     * does not damp a rigid motion at equilibrium.  The rigid field is linear,
     * so FE interpolation reproduces it exactly and the bridging constraints
     * stay satisfied.  Returns the kinetic energy removed, J.
     */
    double
    remove_rigid_motion(DEM::ParticleStore<2> &P, FreeBodyDofs &f, FEM::ElasticSolid<2> *fe = nullptr)
    {
      if (fe)
        fe->read_velocities(f.dofs, f.velocity);
      // per component: mass, momentum and centre of mass (FE DoFs carry one component each)
      std::array<double, 2> M{{0., 0.}}, momentum{{0., 0.}}, xm{{0., 0.}};
      for (std::size_t i = 0; i < P.size(); ++i)
        for (unsigned int c = 0; c < 2; ++c)
          {
            M[c] += P.mass[i];
            momentum[c] += P.mass[i] * P.velocity[i][c];
            xm[c] += P.mass[i] * P.position[i][c];
          }
      for (std::size_t k = 0; k < f.dofs.size(); ++k)
        {
          const unsigned int c = f.component[k];
          M[c] += f.mass[k];
          momentum[c] += f.mass[k] * f.velocity[k];
          xm[c] += f.mass[k] * f.point[k][c];
        }
      const dealii::Tensor<1, 2> vc({momentum[0] / M[0], momentum[1] / M[1]});
      const dealii::Point<2>     xc(xm[0] / M[0], xm[1] / M[1]);
      // angular momentum and moment of inertia about the centre of mass
      double L = 0., J = 0.;
      for (std::size_t i = 0; i < P.size(); ++i)
        {
          const dealii::Tensor<1, 2> d = P.position[i] - xc, v = P.velocity[i] - vc;
          L += P.mass[i] * (d[0] * v[1] - d[1] * v[0]) + P.inertia[i] * P.angular_velocity[i];
          J += P.mass[i] * d.norm_square() + P.inertia[i];
        }
      for (std::size_t k = 0; k < f.dofs.size(); ++k)
        {
          const unsigned int c = f.component[k];
          const double       d = c == 0 ? -(f.point[k][1] - xc[1]) : f.point[k][0] - xc[0]; // (e_z x d)_c
          L += f.mass[k] * d * (f.velocity[k] - vc[c]);
          J += f.mass[k] * d * d;
        }
      const double omega   = L / J;
      const double removed = 0.5 * (M[0] * vc[0] * vc[0] + M[1] * vc[1] * vc[1]) + 0.5 * J * omega * omega;
      for (std::size_t i = 0; i < P.size(); ++i)
        {
          const dealii::Tensor<1, 2> d = P.position[i] - xc;
          P.velocity[i] -= vc + omega * dealii::Tensor<1, 2>({-d[1], d[0]});
          P.angular_velocity[i] -= omega;
        }
      if (fe)
        {
          for (std::size_t k = 0; k < f.dofs.size(); ++k)
            {
              const unsigned int c = f.component[k];
              const double       d = c == 0 ? -(f.point[k][1] - xc[1]) : f.point[k][0] - xc[0];
              f.delta[k]           = -(vc[c] + omega * d);
            }
          fe->add_to_velocities(f.dofs, f.delta);
        }
      return removed;
    }

    /** The Hondros solution of the scene's disk and arc pressure. */
    FEM::Analytical::Hondros
    hondros(const ElasticVerificationParameters &prm)
    {
      return FEM::Analytical::Hondros::from_arc_pressure(0.5 * prm.shared.diameter, prm.shared.thickness,
                                                         prm.half_angle, prm.arc_pressure);
    }

    /** Mean of the DEM particles' mean diameter and largest radius, m. */
    std::pair<double, double>
    particle_sizes(const DEM::ParticleStore<2> &P)
    {
      double mean_d = 0., max_r = 0.;
      for (const double radius : P.radius)
        {
          mean_d += 2. * radius / P.size();
          max_r = std::max(max_r, radius);
        }
      return {mean_d, max_r};
    }
  } // namespace

  ElasticVerificationResult
  ElasticVerification::run_dem()
  {
    const auto &sp = prm_.shared;
    const double R = 0.5 * sp.diameter, t = sp.thickness, p = prm_.arc_pressure, alpha = prm_.half_angle;
    const auto   h = hondros(prm_);
    DEM::BondedAssembly<2> a(assembly_settings<2>(sp), {sp.material});
    const auto             packing = make_free_disk(sp, a);
    auto &P = a.particles;
    a.reset_clock();
    a.reset_energy_accounting();

    ElasticVerificationResult r;
    r.imported = packing.imported;
    r.sigma0      = h.sigma0();
    r.n_particles = P.size();
    r.n_particles_whole_disk = P.size();
    r.n_bonds     = a.bonds.size();
    const auto [mean_d, max_r] = particle_sizes(P);
    if (sp.packing_source != BrazilianParameters::PackingSource::generate)
      prm_.check_particle_size(mean_d);

    // the loaded particles: per arc segment of about one mean diameter, the
    // outermost particle nearest to the segment's mid-angle carries the
    // segment's resultant p t R 2 sin(dtheta/2) along -e_r(mid-angle)
    const unsigned int n_segments = std::max(1u, static_cast<unsigned int>(std::lround(2. * alpha * R / mean_d)));
    const double       dtheta     = 2. * alpha / n_segments;
    std::vector<std::uint32_t> loaded;
    std::vector<dealii::Tensor<1, 2>> force;
    // only bonded particles carry a load: an unbonded one (a floater) is held by its contacts
    // alone, and with soft contacts (the bonds-only control, Material/Contact/Contact modulus =
    // 1e6 against bonds of 50 GPa) its arc force pushed it through the disk and out of the far
    // side, where the stability watch stopped it at 500 m/s (BENCHMARKS.md, the stability gap)
    std::vector<std::uint8_t> bonded(P.size(), 0);
    for (const auto &bd : a.bonds)
      if (bd.state.status != DEM::BondStatus::broken)
        bonded[bd.a] = bonded[bd.b] = 1;
    std::vector<std::uint32_t> rim;
    for (std::size_t i = 0; i < P.size(); ++i)
      if (bonded[i] && P.position[i].norm() + P.radius[i] >= R - 2. * max_r)
        rim.push_back(static_cast<std::uint32_t>(i));
    AssertThrow(!rim.empty(), dealii::ExcMessage("Elastic verification: no particle within 2 radii of the rim has a "
                                                 "bond, and only bonded particles carry the arc pressure; bond the "
                                                 "packing (Packing/Bond gap tolerance, or the packing file)."));
    for (const double side : {1., -1.})
      for (unsigned int k = 0; k < n_segments; ++k)
        {
          const double theta = -alpha + (k + 0.5) * dtheta; // from the load axis
          const dealii::Tensor<1, 2> er({std::sin(theta), side * std::cos(theta)});
          std::uint32_t best = 0;
          double        best_score = -1e300;
          for (const auto i : rim)
            {
              // outermost along e_r, penalised by the distance from the segment's ray
              const dealii::Tensor<1, 2> x     = P.position[i];
              const double               along = x * er + P.radius[i];
              const double               off   = std::abs(x[0] * er[1] - x[1] * er[0]);
              const double               score = along - off;
              if (score > best_score)
                {
                  best_score = score;
                  best       = i;
                }
            }
          // directed at the centre from the particle: no moment about the centre
          loaded.push_back(best);
          const dealii::Tensor<1, 2> x = P.position[best];
          force.push_back(-p * t * R * 2. * std::sin(0.5 * dtheta) / x.norm() * x);
        }
    {
      // the few particles are not placed symmetrically: remove the small net force
      dealii::Tensor<1, 2> net;
      for (const auto &f : force)
        net += f;
      for (auto &f : force)
        f -= net / static_cast<double>(force.size());
      for (std::size_t k = 0; k < force.size(); ++k)
        if (P.position[loaded[k]][1] > 0.)
          r.applied_resultant -= force[k][1];
    }
    r.n_loaded_particles = loaded.size();
    // the disk is free: rigid-body motion excited by the (tiny) residual moment is
    // removed at each check (a support), its kinetic energy booked as boundary work
    FreeBodyDofs no_fe;
    TimeSeries                        series = relaxation_series();
    std::vector<dealii::Tensor<1, 2>> x_old(loaded.size());
    double                            s_old = 0.;
    const auto                        step  = [&]() {
      for (std::size_t k = 0; k < loaded.size(); ++k)
        x_old[k] = P.position[loaded[k]];
      a.begin_step();
      const double s_new = pressure_ramp(a.time() + a.time_step(), prm_.ramp_time);
      double       work  = 0.;
      for (std::size_t k = 0; k < loaded.size(); ++k)
        {
          P.force[loaded[k]] += s_new * force[k];
          work += 0.5 * (s_old + s_new) * (force[k] * (P.position[loaded[k]] - x_old[k]));
        }
      a.add_boundary_work(work);
      s_old = s_new;
      a.end_step();
      return s_new;
    };
    const auto energies = [&]() {
      a.add_boundary_work(-remove_rigid_motion(P, no_fe));
      const auto e = a.energy();
      return RelaxationEnergies{e.kinetic, e.stored_contacts + e.stored_bonds, e.boundary_work,
                                e.total_dissipated(), e.balance_error()};
    };
    relax(prm_, a, step, energies, interrupted_, series, r);
    r.energy_balance_error = a.energy().balance_error();
    series.write(sp.output_directory, 2, {{"diameter_m", sp.diameter}, {"thickness_m", t}});

    r.measurement_radius = prm_.measurement_radius * mean_d;
    const double rho_max = std::min(prm_.max_rho, 1. - r.measurement_radius / R);
    for (const auto &[on_loaded, rho] : profile_points(prm_.n_points, rho_max))
      r.profile.push_back(dem_circle_point(a, h, on_loaded, rho, R, r.measurement_radius));
    if (sp.write_vtu)
      {
        VtuFrames<2> vtu(sp.output_directory, a.materials(), a.settings().thickness);
        vtu.write(a, std::vector<int>(a.bonds.size(), -1));
      }
    return r;
  }

  ElasticVerificationResult
  ElasticVerification::run_hybrid()
  {
    const auto &sp = prm_.shared;
    const double R = 0.5 * sp.diameter, t = sp.thickness, p = prm_.arc_pressure, alpha = prm_.half_angle;
    const auto   h = hondros(prm_);
    // Relaxation by kinetic damping, not local damping: in the coupled step,
    // local damping acts on the unbalanced DEM and FE forces without the
    // multipliers' share, and the projection removes what it adds, which
    // left a kinetic-energy floor of ~1e-4 of the stored energy (D = 30 mm,
    // strong constraints: no equilibrium after 5e5 steps, a negative
    // "dissipated" energy).  Kinetic damping (every velocity set to zero
    // when the total kinetic energy passes a peak; Cundall's dynamic
    // relaxation) keeps the constraints (G 0 = 0) and reaches the same
    // static state.
    // The elastic calibration relaxes with the local damping of the DEM
    // subsection: it measures on the whole (damped) disk, the undamped copy steps.
    DEM::BondedAssembly<2> whole(assembly_settings<2>(sp), {sp.material});
    const auto             packing = make_free_disk(sp, whole);
    BrazilianParameters    undamped = sp;
    undamped.local_damping          = 0.;
    DEM::BondedAssembly<2> a(assembly_settings<2>(undamped), {sp.material});
    a.particles = whole.particles;
    a.bonds     = whole.bonds;
    a.initialize();
    if (sp.time_step > 0.)
      a.set_time_step(sp.time_step);
    // the circles are those of the DEM model (same packing, same mean diameter)
    const double mean_d = particle_sizes(a.particles).first;
    if (sp.packing_source != BrazilianParameters::PackingSource::generate)
      prm_.check_particle_size(mean_d);

    // DEM core + FE far field carrying the arc pressure on its rim arcs
    FEM::DiskMeshParameters mesh;
    mesh.half_angle           = alpha;
    mesh.min_elements_per_arc = prm_.elements_per_arc;
    const double ramp_time    = prm_.ramp_time;
    auto far = make_hybrid_far_field<2>(
      sp.hybrid, a, sp.diameter, t, packing.porosity, 0., mesh, [p, ramp_time](FEM::ElasticSolid<2> &fe) {
        const auto pressure = [p, ramp_time](const dealii::Point<2> &x, const dealii::Tensor<1, 2> &, const double time) {
          return dealii::Tensor<1, 2>(-p * pressure_ramp(time, ramp_time) / x.norm() * x); // radial
        };
        fe.prescribe_traction(FEM::DiskBoundary::top_arc, pressure);
        fe.prescribe_traction(FEM::DiskBoundary::bottom_arc, pressure);
      },
      &whole);
    auto &fe   = *far.solid;
    auto &zone = *far.zone;
    if (!far.warning.empty())
      std::cerr << far.warning << std::endl;
    if (!far.resolution_warning.empty())
      std::cerr << far.resolution_warning << std::endl;
    a.reset_clock();
    a.reset_energy_accounting();
    const double initial_energy = zone.total_energy() + zone.dissipated_energy();

    ElasticVerificationResult r;
    r.imported                 = packing.imported;
    r.sigma0                   = h.sigma0();
    r.n_particles              = a.particles.size();
    r.n_bonds                  = a.bonds.size();
    r.n_fe_dofs                = fe.n_dofs();
    r.n_particles_whole_disk   = far.n_particles_all;
    r.n_overlap_particles      = zone.n_overlap_particles();
    r.far_field_youngs_modulus = far.youngs_modulus;
    r.far_field_poisson_ratio  = far.poisson_ratio;
    r.measured_youngs_modulus  = far.measured.youngs_modulus;
    r.measured_poisson_ratio   = far.measured.poisson_ratio;
    r.far_field_warning        = far.warning;
    r.applied_resultant        = 2. * p * R * t * std::sin(alpha); // exact resultant of the FE traction

    // the free disk's rigid-body motion is removed at each check (as in the DEM model)
    FreeBodyDofs free_dofs = free_body_dofs(fe);
    double       removed   = 0.; // kinetic energy taken out by the relaxation, J
    // energy: initial + traction work = coupled energy + dissipated + removed
    const auto balance = [&]() {
      const double lhs   = initial_energy + fe.energy_balance().external_work;
      const double rhs   = zone.total_energy() + zone.dissipated_energy() + removed;
      const double scale = std::max({std::abs(lhs), std::abs(rhs), 1e-300});
      return std::abs(lhs - rhs) / scale;
    };
    TimeSeries series   = relaxation_series();
    auto &     P            = a.particles;
    double     last_kinetic = 0.;
    double     peak_kinetic = 0.; // since the last check: the equilibrium test (right after a stop K = 0)
    const auto step         = [&]() {
      zone.step();
      double kinetic = fe.kinetic_energy(); // weighted masses on both sides
      for (std::size_t i = 0; i < P.size(); ++i)
        kinetic += 0.5 * (P.mass[i] * P.velocity[i].norm_square() +
                          P.inertia[i] * P.angular_velocity[i] * P.angular_velocity[i]);
      peak_kinetic = std::max(peak_kinetic, kinetic);
      if (kinetic < last_kinetic) // past a peak: stop every DoF
        {
          for (std::size_t i = 0; i < P.size(); ++i)
            {
              P.velocity[i]         = dealii::Tensor<1, 2>();
              P.angular_velocity[i] = 0.;
            }
          fe.read_velocities(free_dofs.dofs, free_dofs.velocity);
          for (std::size_t k = 0; k < free_dofs.dofs.size(); ++k)
            free_dofs.delta[k] = -free_dofs.velocity[k];
          fe.add_to_velocities(free_dofs.dofs, free_dofs.delta);
          removed += kinetic;
          kinetic = 0.;
        }
      last_kinetic = kinetic;
      return pressure_ramp(fe.time(), ramp_time);
    };
    const auto energies = [&]() {
      removed += remove_rigid_motion(P, free_dofs, &fe);
      const auto e = a.energy();
      const RelaxationEnergies out{peak_kinetic, e.stored_contacts + e.stored_bonds + fe.strain_energy(),
                                   fe.energy_balance().external_work, zone.dissipated_energy() + removed, balance()};
      peak_kinetic = 0.;
      return out;
    };
    relax(prm_, a, step, energies, interrupted_, series, r);
    r.energy_balance_error = balance();
    series.write(sp.output_directory, 2, {{"diameter_m", sp.diameter}, {"thickness_m", t}});

    // DEM circles inside the DEM-only core; FE point values where alpha = 0
    const auto &region   = sp.hybrid.region;
    r.measurement_radius = prm_.measurement_radius * mean_d;
    const double rho_max = std::min(prm_.max_rho, 1. - r.measurement_radius / R);
    for (const auto &[on_loaded, rho] : profile_points(prm_.n_points, rho_max))
      {
        const dealii::Point<2> c = profile_point(on_loaded, rho, R);
        if (c.norm() + r.measurement_radius <= region.zone_radius)
          r.profile.push_back(dem_circle_point(a, h, on_loaded, rho, R, r.measurement_radius));
        else if (region.alpha(c) == 0.)
          {
            const auto plus = fe.stress(c), minus = fe.stress(-c);
            const auto exact = on_loaded ? h.loaded_diameter_stress(rho) : h.horizontal_diameter_stress(rho);
            r.profile.push_back({on_loaded, rho, 0.5 * (plus[0][0] + minus[0][0]), 0.5 * (plus[1][1] + minus[1][1]),
                                 exact.transverse, exact.axial, exact.transverse, exact.axial,
                                 0.5 * std::abs(plus[0][0] - minus[0][0]), 0.5 * std::abs(plus[1][1] - minus[1][1])});
          }
      }
    if (sp.write_vtu)
      {
        VtuFrames<2> vtu(sp.output_directory, a.materials(), a.settings().thickness);
        vtu.write(a, std::vector<int>(a.bonds.size(), -1));
        const std::string   record = fe.write_vtu(sp.output_directory + "/vtu", "far_field", 0);
        DEM::PvdCollection pvd(sp.output_directory + "/far_field.pvd");
        pvd.add(a.time(), record.substr(sp.output_directory.size() + 1));
      }
    return r;
  }
} // namespace Scenes
