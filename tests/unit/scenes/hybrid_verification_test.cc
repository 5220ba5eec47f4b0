// The hybrid elastic verification (issue 4): the Hondros arc pressure on a
// DEM core inside an FE far field against the all-particle disk built from
// the same packing (DESIGN.md §9, rung 5).
//
// Measured (Release, this machine): see the comments at the assertions; about 11 s.
#include <apps/scenes/elastic_verification_scene.h>

#include "../temporary_directory.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

using namespace Scenes;

namespace
{
  /** D = 30 mm, default particle size (d ~ 1.33 mm): about 450 particles in the whole disk. */
  ElasticVerificationParameters
  small_hondros_disk(const std::string &dir, const ElasticVerificationParameters::Model model)
  {
    ElasticVerificationParameters p;
    p.model                      = model;
    p.shared.dimension           = 2;
    p.shared.diameter            = 0.03;
    p.shared.thickness           = 0.025;
    p.shared.packing.min_radius  = 0.5e-3;
    p.shared.packing.seed        = 1;
    p.shared.output_directory    = dir;
    p.shared.write_vtu           = false;
    p.shared.quiet               = true;
    p.shared.plots               = false;
    p.shared.statistics_interval = 100;
    // the hybrid: a DEM core of radius 9 mm, overlap 4.5 mm (3.4 mean diameters)
    auto &h                   = p.shared.hybrid;
    h.region.shape            = DemRegion::Shape::disk;
    h.region.zone_radius      = 0.009;
    h.region.overlap_width    = 0.0045;
    h.region.disk_diameter    = p.shared.diameter;
    h.refinements             = 3;
    h.constraint              = BridgingConstraint::strong; // weak: singular multiplier system at this size
    p.elements_per_arc        = 4;
    return p;
  }

  /** max(|d sigma_xx|, |d sigma_yy|) / sigma0 of a DEM point against its circle average. */
  double
  error(const ProfilePoint &q, const double sigma0)
  {
    return std::max(std::abs(q.sigma_xx - q.hondros_avg_xx), std::abs(q.sigma_yy - q.hondros_avg_yy)) / sigma0;
  }

  /** The largest error at the core circles (DEM points) of a hybrid result. */
  double
  worst_core_error(const ElasticVerificationResult &r)
  {
    double worst = 0.;
    for (const auto &q : r.profile)
      if (q.dem)
        worst = std::max(worst, error(q, r.sigma0));
    return worst;
  }
} // namespace

TEST(HybridElasticVerification, CoreStressesNoWorseThanTheAllParticleDisk)
{
  // MPI: started once for this binary (tests/unit/mpi_environment.h, fe_platens_test.cc)
  const Testing::TemporaryDirectory scratch;
  const std::string                 dir = scratch.path().string();
  using Model                           = ElasticVerificationParameters::Model;

  ElasticVerification dem_scene(small_hondros_disk(dir + "/dem", Model::dem));
  const auto          dem = dem_scene.run();
  ElasticVerification hybrid_scene(small_hondros_disk(dir + "/hybrid", Model::hybrid));
  const auto          hybrid = hybrid_scene.run();

  ASSERT_TRUE(dem.equilibrium);
  ASSERT_TRUE(hybrid.equilibrium);
  EXPECT_EQ(hybrid.broken_bonds, 0u);
  EXPECT_EQ(hybrid.n_particles_whole_disk, dem.n_particles); // the same packing, then cut
  EXPECT_LT(hybrid.n_particles, dem.n_particles);
  EXPECT_GT(hybrid.n_fe_dofs, 0u);
  EXPECT_DOUBLE_EQ(hybrid.measurement_radius, dem.measurement_radius); // the same circles
  EXPECT_LT(hybrid.energy_balance_error, 0.01);
  EXPECT_TRUE(std::filesystem::exists(dir + "/hybrid/profiles.csv"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/hybrid/summary.json"));

  // the core circles and the same circles of the all-particle disk
  double      worst_hybrid = 0., worst_dem = 0., noise = 0.;
  std::size_t n_core = 0, n_noise = 0;
  for (const auto &q : hybrid.profile)
    {
      if (!q.dem)
        continue;
      const auto same = std::find_if(dem.profile.begin(), dem.profile.end(), [&q](const ProfilePoint &d) {
        return d.loaded_diameter == q.loaded_diameter && std::abs(d.rho - q.rho) < 1e-12;
      });
      ASSERT_NE(same, dem.profile.end());
      ++n_core;
      worst_hybrid = std::max(worst_hybrid, error(q, hybrid.sigma0));
      worst_dem    = std::max(worst_dem, error(*same, dem.sigma0));
      if (q.rho > 0.) // the centre is its own mirror
        {
          noise += std::max(q.noise_xx, q.noise_yy) / hybrid.sigma0 + std::max(same->noise_xx, same->noise_yy) / dem.sigma0;
          n_noise += 2;
        }
    }
  noise /= std::max<std::size_t>(n_noise, 1);
  EXPECT_GE(n_core, 4u);
  // Margin: the measured seed-to-seed scatter of the difference between the
  // two models, not this run's own mirror-circle noise (before: worst_dem +
  // noise, noise 0.048 computed by the scene from the same circles).  Packing
  // seeds 1-6 (Release), worst core error hybrid / all-particle:
  //   0.075/0.104  0.118/0.111  0.138/0.145  0.262/0.263  0.176/0.169  0.074/0.109
  // difference hybrid - all-particle: -0.029 +0.007 -0.007 -0.001 +0.007 -0.035,
  // mean -0.010, std 0.018.  A difference within one standard deviation of the
  // seed scatter, 0.018, is not a difference in accuracy.  Seed 1 (this
  // test): 0.074 against 0.104; 6 core circles, 353 of 418 particles, 810 FE
  // DoFs, energy balance 5.8e-5.
  const double margin = 0.018;
  std::cout << "core circles " << n_core << ": max error hybrid " << worst_hybrid << ", all-particle " << worst_dem
            << ", mirror-circle noise " << noise << " (sigma0 = " << hybrid.sigma0 << " Pa); particles "
            << hybrid.n_particles << " of " << dem.n_particles << ", " << hybrid.n_fe_dofs
            << " FE DoFs, energy balance " << hybrid.energy_balance_error << std::endl;
  EXPECT_LE(worst_hybrid, worst_dem + margin);

  // the check can fail: a far field three times softer than the packing lets
  // the core carry more of the load (measured: core error 0.074 -> 0.27)
  auto soft                          = small_hondros_disk(dir + "/soft", Model::hybrid);
  soft.shared.hybrid.youngs_modulus  = hybrid.measured_youngs_modulus / 3.;
  soft.shared.hybrid.poisson_ratio   = hybrid.measured_poisson_ratio;
  ElasticVerification soft_scene(soft);
  const auto          r_soft = soft_scene.run();
  EXPECT_FALSE(r_soft.far_field_warning.empty());
  std::cout << "far field E / 3: core error " << worst_core_error(r_soft) << std::endl;
  EXPECT_GT(worst_core_error(r_soft), worst_dem + margin);
}
