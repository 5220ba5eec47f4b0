// The Brazilian scene with FE platens (coupling/fe_platens.h): a platen 1000x
// stiffer than the rock reproduces the rigid-platen load–displacement curve
// and peak; short runs at the extremes of platen modulus and mesh size stay
// stable with the automatic step; an unworkable combination is refused before
// stepping with a message that says why.
#include <apps/scenes/brazilian_scene.h>
#include <coupling/fe_platens.h>
#include <fem/analytical/hertz.h>

#include <deal.II/base/exceptions.h>

#include "../mpi_environment.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <unistd.h> // getpid: scratch names unique per process (concurrent suites)

using namespace Scenes;

// MPI once for the scenes_tests binary (FE platens and far fields build FEM::ElasticSolid objects)
namespace
{
  [[maybe_unused]] ::testing::Environment *const mpi_once = ::testing::AddGlobalTestEnvironment(new TestSupport::MpiOnce);
}

namespace
{
  std::string
  scratch(const std::string &name)
  {
    const auto d = std::filesystem::temp_directory_path() / ("carneiro_fe_platens_" + name + "_" + std::to_string(::getpid()));
    std::filesystem::remove_all(d);
    std::filesystem::create_directories(d);
    return d.string();
  }

  /** A small disk (D = 12.5 mm, ~120 particles) between flat platens. */
  BrazilianParameters
  tiny_disk(const std::string &dir)
  {
    BrazilianParameters p;
    p.dimension           = 2;
    p.diameter            = 0.0125;
    p.thickness           = 0.01;
    p.packing.min_radius  = 0.4e-3;
    p.packing.seed        = 5;
    p.output_directory    = dir;
    p.write_vtu           = false;
    p.quiet               = true;
    p.statistics_interval = 20;
    p.platen_speed        = 0.003;
    p.stop_load_fraction  = 0.3;
    return p;
  }

  double
  mean_load(const BrazilianRecord &r)
  {
    return 0.5 * (r.load_top + r.load_bottom);
  }

  double
  displacement(const BrazilianRecord &r)
  {
    return r.displacement_top + r.displacement_bottom;
  }

  /** Load of @p records at platen displacement @p u (linear interpolation). */
  double
  load_at(const std::vector<BrazilianRecord> &records, const double u)
  {
    for (std::size_t k = 1; k < records.size(); ++k)
      if (displacement(records[k]) >= u)
        {
          const double u0 = displacement(records[k - 1]), u1 = displacement(records[k]);
          const double s  = (u1 > u0) ? (u - u0) / (u1 - u0) : 1.;
          return mean_load(records[k - 1]) * (1. - s) + mean_load(records[k]) * s;
        }
    return mean_load(records.back());
  }
} // namespace

// Rigid platens against FE platens with E_p = 1000 E_rock (the rock's contact
// and bond moduli are 50 GPa), same packing and same time step. The density is
// scaled (rho_p = 100 rho) so that the FE step is not below the DEM's: the
// quasi-static platen response depends on E only. Asserted:
//  - the peak of the contact-force load (what a rigid wall measures) within 1 %
//    of the rigid peak;
//  - the load–displacement curve (contact load and back-face reaction) within
//    1 % of the peak from 10 % to 80 % of the displacement at the peak, where
//    the response is elastic (bond breaks before the peak make the rest
//    sensitive to any perturbation, e.g. the order of breaks);
//  - the back-face reaction's peak within 5 %: it carries the ringing of the
//    heavy (mass-scaled) platen when bonds break just before the peak.
// Measured: contact-load peak +0.07 %, back-face peak +2.2 %, curve errors
// in the elastic range 0.87 % (contact) and 0.95 % (back face) of the peak
// (largest where the records sample transients), energy balance 1.2e-3.
TEST(FePlatens, StiffPlatenReproducesRigidPlatens)
{
  const std::string dir = scratch("stiff");
  // the same time step in both runs (the coupled one; the DEM's own is larger),
  // so that the bond-breaking sequences can be compared
  constexpr double    dt    = 3.4e-8;
  BrazilianParameters rigid = tiny_disk(dir + "/rigid");
  rigid.save_packing_file   = dir + "/packing.h5";
  rigid.time_step           = dt;
  BrazilianScene<2> a(rigid);
  const auto       r = a.run();
  ASSERT_TRUE(r.failed);

  BrazilianParameters fe        = tiny_disk(dir + "/fe");
  fe.packing_source             = BrazilianParameters::PackingSource::hdf5;
  fe.packing_file               = dir + "/packing.h5";
  fe.platen_type                = BrazilianParameters::PlatenType::fe_flat;
  fe.fe_platens.youngs_modulus  = 1000. * 50e9;
  fe.fe_platens.density         = 100. * 2650.;
  fe.fe_platens.poisson_ratio   = 0.25;
  fe.fe_platens.mesh_size_ratio = 1.;
  fe.time_step                  = dt;
  BrazilianScene<2> b(fe);
  const auto       f = b.run();
  ASSERT_TRUE(f.failed);

  const double peak_error         = f.peak_load / r.peak_load - 1.;
  const double contact_peak_error = f.peak_contact_load / r.peak_load - 1.;
  EXPECT_LT(std::abs(contact_peak_error), 0.01);
  EXPECT_LT(std::abs(peak_error), 0.05);
  // the load–displacement curve in the elastic range, against the rigid one at the same displacement
  double max_curve_error = 0., max_contact_curve_error = 0.;
  for (const auto &rec : f.records)
    {
      if (displacement(rec) > 0.8 * r.displacement_at_peak || displacement(rec) < 0.1 * r.displacement_at_peak)
        continue;
      const double rigid_load = load_at(r.records, displacement(rec));
      const double contact    = 0.5 * (rec.contact_load_top + rec.contact_load_bottom);
      max_curve_error         = std::max(max_curve_error, std::abs(mean_load(rec) - rigid_load) / r.peak_load);
      max_contact_curve_error = std::max(max_contact_curve_error, std::abs(contact - rigid_load) / r.peak_load);
    }
  EXPECT_LT(max_curve_error, 0.01);
  EXPECT_LT(max_contact_curve_error, 0.01);
  EXPECT_LT(f.energy_balance_error, 0.02);
  std::cout << "  measured: peak contact load " << f.peak_contact_load << " N (error "
            << contact_peak_error << "), max contact-load curve error "
            << max_contact_curve_error << std::endl;
  std::cout << "  measured: rigid peak " << r.peak_load << " N, FE (1000x) peak " << f.peak_load
            << " N, peak error " << peak_error << ", max back-face curve error " << max_curve_error
            << " of the peak, energy balance " << f.energy_balance_error << ", dt rigid " << r.time_step
            << " s, dt FE " << f.time_step << " s" << std::endl;
}

// Short runs (2000 steps, the loading has started: the disk is under load)
// at platen/rock modulus ratios 0.1 and 1000 and platen mesh sizes 0.3x and 10x
// the mean particle diameter, with the automatic time step: no instability
// (the DEM's check would throw), finite loads, and the reaction of the back
// faces has the sign of compression.
TEST(FePlatens, StableAtTheExtremes)
{
  const std::string dir = scratch("extremes");
  BrazilianParameters base = tiny_disk(dir + "/genesis");
  base.save_packing_file   = dir + "/packing.h5";
  base.max_steps           = 1;
  BrazilianScene<2>(base).run();
  for (const double ratio : {0.1, 1000.})
    for (const double mesh : {0.3, 10.})
      {
        BrazilianParameters p        = tiny_disk(dir + "/run_" + std::to_string(ratio) + "_" + std::to_string(mesh));
        p.packing_source             = BrazilianParameters::PackingSource::hdf5;
        p.packing_file               = dir + "/packing.h5";
        p.platen_type                = BrazilianParameters::PlatenType::fe_flat;
        p.fe_platens.youngs_modulus  = ratio * 50e9;
        p.fe_platens.density         = 2650.;
        p.fe_platens.mesh_size_ratio = mesh;
        p.platen_speed               = 0.05; // reach a load within the short run
        p.ramp_time                  = 2e-5;
        p.max_steps                  = 2000;
        BrazilianResult res;
        ASSERT_NO_THROW(res = BrazilianScene<2>(p).run()) << "ratio " << ratio << " mesh " << mesh;
        const auto &last = res.records.back();
        EXPECT_TRUE(std::isfinite(mean_load(last)));
        EXPECT_GT(mean_load(last), 0.) << "ratio " << ratio << " mesh " << mesh;
        EXPECT_LT(res.energy_balance_error, 0.05) << "ratio " << ratio << " mesh " << mesh;
        std::cout << "  measured: E_p/E = " << ratio << ", h/d = " << mesh << ": dt " << res.time_step
                  << " s, load after 2000 steps " << mean_load(last) << " N, energy balance "
                  << res.energy_balance_error << std::endl;
      }
}

// A platen a million times stiffer than the rock at its normal density: the
// FE wave speed makes the coupled step ~800x smaller than the DEM's, more than
// Platens/FE/Maximum time step reduction (100); the run stops before stepping.
TEST(FePlatens, UnworkableCombinationIsRefusedBeforeStepping)
{
  const std::string dir = scratch("refused");
  BrazilianParameters p        = tiny_disk(dir);
  p.platen_type                = BrazilianParameters::PlatenType::fe_flat;
  p.fe_platens.youngs_modulus  = 1e6 * 50e9;
  p.fe_platens.density         = 2650.;
  p.fe_platens.mesh_size_ratio = 0.3;
  try
    {
      BrazilianScene<2>(p).run();
      FAIL() << "the run was not refused";
    }
  catch (const std::exception &e)
    {
      const std::string what = DEM::readable_message(e.what());
      EXPECT_NE(what.find("Maximum time step reduction"), std::string::npos) << what;
      EXPECT_NE(what.find("times smaller than the DEM"), std::string::npos) << what;
      EXPECT_NE(what.find("Coarsen the platen mesh"), std::string::npos) << what;
    }
  EXPECT_FALSE(std::filesystem::exists(dir + "/summary.json"));
}

// Checkpoints hold the FE platens' state: a run stopped by the step limit
// (which writes a checkpoint) and continued with --resume gives every record
// of the uninterrupted run bit for bit (loads from the back-face reactions and
// from the contact forces, displacements, energies, the combined energy
// balance), the same peak and the same events; a resume with a platen mesh
// that differs from the run's is refused naming the degrees of freedom.
TEST(FePlatens, ResumeContinuesExactly)
{
  const std::string   full_dir = scratch("resume_full"), cut_dir = scratch("resume_cut");
  BrazilianParameters p        = tiny_disk(full_dir);
  p.platen_type                = BrazilianParameters::PlatenType::fe_flat;
  p.platen_friction            = 0.3; // shear history in the platen contacts
  p.max_steps                  = 1200;
  const auto full              = BrazilianScene<2>(p).run();
  ASSERT_EQ(full.steps, 1200u);
  ASSERT_GT(full.peak_contact_load, 0.);

  BrazilianParameters q = p;
  q.output_directory    = cut_dir;
  q.max_steps           = 500;
  const auto first      = BrazilianScene<2>(q).run();
  ASSERT_EQ(first.steps, 500u);
  ASSERT_TRUE(std::filesystem::exists(cut_dir + "/checkpoint.h5"));
  q.max_steps         = 1200;
  const auto resumed  = BrazilianScene<2>(q).run(cut_dir + "/checkpoint.h5");
  ASSERT_EQ(resumed.steps, full.steps);
  // the first run's end row (step 500) is not in the checkpoint
  ASSERT_EQ(resumed.records.size(), full.records.size());
  for (std::size_t k = 0; k < full.records.size(); ++k)
    {
      const auto &a = full.records[k], &b = resumed.records[k];
      ASSERT_EQ(a.step, b.step);
      EXPECT_EQ(a.time, b.time) << "row " << k;
      EXPECT_EQ(a.displacement_top, b.displacement_top) << "row " << k;
      EXPECT_EQ(a.load_top, b.load_top) << "row " << k;
      EXPECT_EQ(a.load_bottom, b.load_bottom) << "row " << k;
      EXPECT_EQ(a.contact_load_top, b.contact_load_top) << "row " << k;
      EXPECT_EQ(a.contact_load_bottom, b.contact_load_bottom) << "row " << k;
      EXPECT_EQ(a.kinetic, b.kinetic) << "row " << k;
      EXPECT_EQ(a.stored, b.stored) << "row " << k;
      EXPECT_EQ(a.dissipated, b.dissipated) << "row " << k;
      EXPECT_EQ(a.balance_error, b.balance_error) << "row " << k;
    }
  EXPECT_EQ(resumed.peak_load, full.peak_load);
  EXPECT_EQ(resumed.peak_contact_load, full.peak_contact_load);
  EXPECT_EQ(resumed.displacement_at_peak, full.displacement_at_peak);
  EXPECT_EQ(resumed.energy_balance_error, full.energy_balance_error);
  EXPECT_EQ(resumed.broken_at_end, full.broken_at_end);

  // a platen mesh other than the run's: refused, nothing overwritten
  BrazilianParameters r           = q;
  r.fe_platens.mesh_size_ratio    = 2.;
  try
    {
      BrazilianScene<2>(r).run(cut_dir + "/checkpoint.h5");
      FAIL() << "a resume with another platen mesh was accepted";
    }
  catch (const dealii::ExceptionBase &e)
    {
      const std::string what = DEM::readable_message(e.what());
      EXPECT_NE(what.find("degrees of freedom"), std::string::npos) << what;
      EXPECT_NE(what.find("parameters of the run"), std::string::npos) << what;
    }
}

// Hertz line contact (PHYSICS.md §5.9, fem/analytical/hertz): a bonded disk
// with 100 particles across the diameter (D = 12.5 mm, r = D/200; a ring of
// touching particles on the circle around a hexagonal lattice, ~8800
// particles, unbreakable bonds) pressed elastically between flat FE platens 20x
// softer than the rock (E_p = 2.5 GPa, mesh 0.5 d at the contact) until the
// contact force on the top platen reaches the load at which Hertz predicts
// b = 4 particle diameters. Hertz: b = sqrt(4 q R (k_platen + k_disk)/pi),
// q = P/t, k = 1/E in plane stress; the disk's modulus is taken as its bond
// modulus (50 GPa): with the soft platen it carries 1/21 of the compliance
// sum, so a factor 2 error in it moves b by less than 2.5 %. Measured b: the
// loaded zone from the outermost contacts, each carrying the pressure over its
// own width 2r (b = (x_max - x_min)/2 + r); asserted within 20 %.
// Measured: 7 contacts, b = 0.88 b_Hertz (the second-moment estimate
// 2 sqrt(<s^2>), exact for an elliptical pressure, gives 0.80 b_Hertz).
// Cost: ~60 s (12 600 steps of 8800 particles): the 100 particles across the
// diameter are the requirement of issue 3.
TEST(FePlatens, HertzContactHalfWidthOnASoftPlaten)
{
  const double D = 0.0125, R = 0.5 * D, t = 0.01, r = D / 200.;
  DEM::Material m;
  m.density                 = 2650.;
  m.contact.contact_modulus = 50e9;
  m.contact.friction        = 0.5;
  m.bond.modulus            = 50e9;
  m.bond.tensile_strength   = 1e15; // unbreakable: an elastic test
  m.bond.shear_strength     = 1e15;
  typename DEM::BondedAssembly<2>::Settings s;
  s.thickness     = t;
  s.local_damping = 0.7;
  DEM::BondedAssembly<2> a(s, {m});
  // a ring of touching particles on the circle of radius R - r (a round
  // surface: a lattice alone would end in a flat row wider than the contact)
  // around a hexagonal lattice of touching disks cut at radius R - 3r
  const unsigned int n_ring = static_cast<unsigned int>(std::floor(M_PI * (R - r) / r));
  for (unsigned int k = 0; k < n_ring; ++k)
    {
      const double phi = M_PI / 2. + 2. * M_PI * k / n_ring; // particles at the top and bottom
      a.particles.add(DEM::Vector<2>({(R - r) * std::cos(phi), (R - r) * std::sin(phi)}), r, m.density, t);
    }
  const double dy = std::sqrt(3.) * r;
  for (int j = -static_cast<int>(R / dy) - 1; j <= static_cast<int>(R / dy) + 1; ++j)
    for (int i = -static_cast<int>(R / r) - 2; i <= static_cast<int>(R / r) + 2; ++i)
      {
        const double x = (2. * i + (j % 2 != 0 ? 1. : 0.)) * r, y = j * dy;
        if (x * x + y * y <= (R - 3. * r) * (R - 3. * r))
          a.particles.add(DEM::Vector<2>({x, y}), r, m.density, t);
      }
  ASSERT_GT(a.particles.size(), 8000u);
  a.install_bonds(0.5); // bonds the ring to the lattice across gaps < r/2 (stress free as built)

  FePlatenParameters fp;
  fp.shape           = FePlatenParameters::Shape::flat;
  fp.youngs_modulus  = 2.5e9;
  fp.poisson_ratio   = 0.25;
  fp.density         = 2650.;
  fp.mesh_size_ratio = 0.5;
  fp.width_ratio     = 0.5;
  FePlatenScene scene;
  scene.diameter  = D;
  scene.thickness = t;
  scene.speed     = 1.;  // fast but elastic: the load is reached after ~10 wave transits D/c
  scene.ramp_time = 2e-5;
  a.reset_clock();
  FePlatens<2> platens(fp, scene, a);
  a.reset_energy_accounting();
  // load until the contact half-width should be 4 particle diameters
  const double k_sum  = 1. / fp.youngs_modulus + 1. / m.bond.modulus;
  const double b_goal = 8. * r;
  const double q_goal = M_PI * b_goal * b_goal / (4. * R * k_sum);
  unsigned int steps  = 0;
  while (platens.contact_load(true) < q_goal * t && steps < 20000)
    {
      platens.step(a);
      ++steps;
    }
  ASSERT_LT(steps, 20000u) << "the load was not reached";
  // let the dynamics settle at fixed load level: a few more wave transits
  const auto &contacts = platens.contact(true).contacts();
  double      sum_f = 0., sum_fs = 0., sum_fs2 = 0.;
  for (const auto &c : contacts)
    {
      const double f = -c.normal_force;
      sum_f += f;
      sum_fs += f * c.point[0];
    }
  const double centre = sum_fs / sum_f;
  for (const auto &c : contacts)
    sum_fs2 += -c.normal_force * (c.point[0] - centre) * (c.point[0] - centre);
  const double b_moment   = 2. * std::sqrt(sum_fs2 / sum_f);
  // the loaded zone: from the outermost contacts, each carrying the pressure over its width 2r
  double x_min = 1e300, x_max = -1e300;
  for (const auto &c : contacts)
    {
      x_min = std::min(x_min, c.point[0]);
      x_max = std::max(x_max, c.point[0]);
    }
  const double b_measured = 0.5 * (x_max - x_min) + r;
  const double q          = sum_f / t;
  const auto   hertz      = FEM::Analytical::hertz_line_contact(q, R, k_sum);
  EXPECT_NEAR(b_measured / hertz.half_width, 1., 0.2);
  std::cout << "  measured: " << a.particles.size() << " particles, " << contacts.size()
            << " contacts on the top platen, q = " << q << " N/m, b = " << b_measured << " m (from the second moment "
            << b_moment << " m), Hertz b = "
            << hertz.half_width << " m, ratio " << b_measured / hertz.half_width << ", steps " << steps << std::endl;
}
