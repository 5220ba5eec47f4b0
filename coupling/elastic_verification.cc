#include <coupling/elastic_verification.h>
#include <coupling/mpi_ranks.h>
#include <coupling/packing_scene.h>
#include <coupling/scene_output.h>
#include <fem/analytical/hondros.h>
#include <fem/elastic_solid.h>
#include <fem/meshes.h>

#include <deal.II/base/exceptions.h>
#include <deal.II/base/parameter_handler.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>

namespace Coupling
{
  void
  ElasticVerificationParameters::declare(dealii::ParameterHandler &prm)
  {
    using namespace dealii::Patterns;
    prm.enter_subsection("Elastic verification");
    prm.declare_entry("Model", "FE", Selection("FE|DEM"),
                      "FE: FE-only disk (FEM::ElasticSolid); DEM: bonded-particle disk (the Packing subsection).");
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
    prm.declare_entry("Elements per arc", "10", Integer(1, 200), "Boundary faces across each loaded arc.");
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
    model        = prm.get("Model") == "FE" ? Model::fe : Model::dem;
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
    if (model == Model::dem)
      {
        const double d_mean = shared.packing.min_radius * (1. + shared.packing.radius_ratio);
        AssertThrow(measurement_radius * d_mean < 0.25 * shared.diameter,
                    dealii::ExcMessage("Elastic verification/DEM/Measurement radius = " +
                                       std::to_string(measurement_radius) + " mean diameters (" +
                                       std::to_string(measurement_radius * d_mean) +
                                       " m) leaves no profile inside the disk of Disk/Diameter = " +
                                       std::to_string(shared.diameter) + " m; lower it or refine the packing."));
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
      require_one_rank("Elastic verification/Model = DEM");
    if (is_output_rank()) // under mpirun rank 0 writes (mpi_ranks.h)
      ensure_output_directory(prm_.shared.output_directory);
    synchronize_ranks();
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
      }
    r.wall_time = seconds_since(t0);
    errors(r);
    if (!is_output_rank())
      return r;

    const std::string &dir = prm_.shared.output_directory;
    {
      std::ofstream s(dir + "/profiles.csv");
      AssertThrow(s.good(), dealii::ExcMessage("Cannot write " + dir + "/profiles.csv"));
      s << "diameter,rho,x_m,y_m,sigma_xx_Pa,sigma_yy_Pa,hondros_sigma_xx_Pa,hondros_sigma_yy_Pa,"
           "hondros_circle_sigma_xx_Pa,hondros_circle_sigma_yy_Pa,noise_sigma_xx_Pa,noise_sigma_yy_Pa\n"
        << std::setprecision(10);
      const double R = 0.5 * prm_.shared.diameter;
      for (const auto &q : r.profile)
        s << (q.loaded_diameter ? "loaded" : "horizontal") << ',' << q.rho << ','
          << (q.loaded_diameter ? 0. : q.rho * R) << ',' << (q.loaded_diameter ? q.rho * R : 0.) << ','
          << q.sigma_xx << ',' << q.sigma_yy << ',' << q.hondros_xx << ',' << q.hondros_yy << ','
          << q.hondros_avg_xx << ',' << q.hondros_avg_yy << ',' << q.noise_xx << ',' << q.noise_yy << '\n';
    }
    const bool  fe = prm_.model == ElasticVerificationParameters::Model::fe;
    JsonSummary j;
    j.add("scene", "elastic verification");
    j.add("dimension", 2);
    j.add("model", fe ? "FE" : "DEM");
    j.add("diameter_m", prm_.shared.diameter);
    j.add("thickness_m", prm_.shared.thickness);
    j.add("half_angle_rad", prm_.half_angle);
    j.add("arc_pressure_Pa", prm_.arc_pressure);
    j.add("hondros_load_N", 2. * prm_.arc_pressure * prm_.half_angle * 0.5 * prm_.shared.diameter *
                              prm_.shared.thickness);
    j.add("sigma0_Pa", r.sigma0);
    j.add("error_normalisation", "sigma0 = 2P/(pi D t), P = 2 p alpha R t");
    j.add("error_reference", fe ? "Hondros at the point" : "Hondros averaged over the measurement circle");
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

  ElasticVerificationResult
  ElasticVerification::run_dem()
  {
    const auto &sp = prm_.shared;
    const double R = 0.5 * sp.diameter, t = sp.thickness, p = prm_.arc_pressure, alpha = prm_.half_angle;
    const auto   h = FEM::Analytical::Hondros::from_arc_pressure(R, t, alpha, p);
    DEM::BondedAssembly<2> a(assembly_settings<2>(sp), {sp.material});
    SpecimenParameters     disk;
    disk.shape             = SpecimenParameters::Shape::disk;
    const auto packing     = make_specimen<2>(sp, disk, a);
    auto &     P           = a.particles;
    a.walls.clear();
    a.initialize();
    if (sp.time_step > 0.)
      a.set_time_step(sp.time_step);
    a.reset_clock();
    a.reset_energy_accounting();

    ElasticVerificationResult r;
    r.sigma0      = h.sigma0();
    r.n_particles = P.size();
    r.n_bonds     = a.bonds.size();
    double mean_d = 0., max_r = 0.;
    for (const double radius : P.radius)
      {
        mean_d += 2. * radius / P.size();
        max_r = std::max(max_r, radius);
      }

    // the loaded particles: per arc segment of about one mean diameter, the
    // outermost particle nearest to the segment's mid-angle carries the
    // segment's resultant p t R 2 sin(dtheta/2) along -e_r(mid-angle)
    const unsigned int n_segments = std::max(1u, static_cast<unsigned int>(std::lround(2. * alpha * R / mean_d)));
    const double       dtheta     = 2. * alpha / n_segments;
    std::vector<std::uint32_t> loaded;
    std::vector<dealii::Tensor<1, 2>> force;
    std::vector<std::uint32_t> rim;
    for (std::size_t i = 0; i < P.size(); ++i)
      if (P.position[i].norm() + P.radius[i] >= R - 2. * max_r)
        rim.push_back(static_cast<std::uint32_t>(i));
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
    const auto remove_rigid_motion = [&]() {
      double               M = 0., J = 0., L = 0.;
      dealii::Tensor<1, 2> momentum, xc;
      for (std::size_t i = 0; i < P.size(); ++i)
        {
          M += P.mass[i];
          momentum += P.mass[i] * P.velocity[i];
          xc += P.mass[i] * P.position[i];
        }
      const dealii::Tensor<1, 2> vc = momentum / M;
      xc /= M;
      for (std::size_t i = 0; i < P.size(); ++i)
        {
          const dealii::Tensor<1, 2> d = P.position[i] - xc, v = P.velocity[i] - vc;
          L += P.mass[i] * (d[0] * v[1] - d[1] * v[0]) + P.inertia[i] * P.angular_velocity[i];
          J += P.mass[i] * d.norm_square() + P.inertia[i];
        }
      const double omega = L / J;
      for (std::size_t i = 0; i < P.size(); ++i)
        {
          const dealii::Tensor<1, 2> d = P.position[i] - xc;
          P.velocity[i] -= vc + omega * dealii::Tensor<1, 2>({-d[1], d[0]});
          P.angular_velocity[i] -= omega;
        }
      a.add_boundary_work(-(0.5 * M * vc.norm_square() + 0.5 * J * omega * omega));
    };

    const auto ramp = [&](const double time) {
      if (prm_.ramp_time <= 0. || time >= prm_.ramp_time)
        return 1.;
      const double x = time / prm_.ramp_time;
      return x * x * (3. - 2. * x);
    };
    TimeSeries series({"step", "time_s", "pressure_fraction", "kinetic_J", "stored_J", "boundary_work_J",
                       "dissipated_J", "bonds_broken", "energy_balance_error"});
    std::vector<dealii::Tensor<1, 2>> x_old(loaded.size());
    double                            s_old = 0.;
    while (true)
      {
        for (std::size_t k = 0; k < loaded.size(); ++k)
          x_old[k] = P.position[loaded[k]];
        a.begin_step();
        const double s_new = ramp(a.time() + a.time_step());
        double       work  = 0.;
        for (std::size_t k = 0; k < loaded.size(); ++k)
          {
            P.force[loaded[k]] += s_new * force[k];
            work += 0.5 * (s_old + s_new) * (force[k] * (P.position[loaded[k]] - x_old[k]));
          }
        a.add_boundary_work(work);
        s_old = s_new;
        a.end_step();
        const bool check = a.step_number() % sp.statistics_interval == 0;
        if (check || a.step_number() >= prm_.max_steps)
          {
            remove_rigid_motion();
            const auto e      = a.energy();
            const auto c      = a.bond_counts();
            const double stored = e.stored_contacts + e.stored_bonds;
            series.add_row({static_cast<double>(a.step_number()), a.time(), s_new, e.kinetic, stored,
                            e.boundary_work, e.total_dissipated(), static_cast<double>(c.broken), e.balance_error()});
            r.kinetic_over_stored = stored > 0. ? e.kinetic / stored : 1.;
            if (a.time() > prm_.ramp_time && r.kinetic_over_stored < prm_.equilibrium_tolerance)
              break;
            if (a.step_number() >= prm_.max_steps)
              {
                r.equilibrium = false;
                break;
              }
          }
      }
    r.steps                = a.step_number();
    r.time_step            = a.time_step();
    r.energy_balance_error = a.energy().balance_error();
    r.broken_bonds         = a.bond_counts().broken;
    series.write(sp.output_directory, 2, {{"diameter_m", sp.diameter}, {"thickness_m", t}});

    r.measurement_radius = prm_.measurement_radius * mean_d;
    const double rho_max = std::min(prm_.max_rho, 1. - r.measurement_radius / R);
    for (const auto &[on_loaded, rho] : profile_points(prm_.n_points, rho_max))
      {
        const dealii::Point<2> c      = profile_point(on_loaded, rho, R);
        const auto             plus   = a.average_stress(c, r.measurement_radius);
        const auto             minus  = a.average_stress(-c, r.measurement_radius);
        const auto             exact  = on_loaded ? h.loaded_diameter_stress(rho) : h.horizontal_diameter_stress(rho);
        const auto             avg    = circle_average(h, c, r.measurement_radius);
        const auto             s      = 0.5 * (plus + minus);
        const auto             spread = 0.5 * (plus - minus);
        r.profile.push_back({on_loaded, rho, s[0][0], s[1][1], exact.transverse, exact.axial, avg[0][0], avg[1][1],
                             std::abs(spread[0][0]), std::abs(spread[1][1])});
      }
    if (sp.write_vtu)
      {
        VtuFrames<2> vtu(sp.output_directory);
        vtu.write(a, std::vector<int>(a.bonds.size(), -1));
      }
    (void)packing;
    return r;
  }
} // namespace Coupling
