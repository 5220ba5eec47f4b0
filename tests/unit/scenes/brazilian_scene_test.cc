// The first end-to-end scene: a small bonded disk between rigid flat platens.
#include <apps/scenes/brazilian_scene.h>
#include <dem/hdf5_file.h>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <unistd.h> // getpid: scratch names unique per process (concurrent suites)

using namespace Scenes;

namespace
{
  std::string
  temp_dir(const std::string &name)
  {
    const auto d = std::filesystem::temp_directory_path() / ("carneiro_test_" + name + "_" + std::to_string(::getpid()));
    std::filesystem::remove_all(d);
    std::filesystem::create_directories(d);
    return d.string();
  }

  BrazilianParameters
  small_disk(const std::string &dir)
  {
    BrazilianParameters p;
    p.dimension            = 2;
    p.diameter             = 0.025;
    p.thickness            = 0.01;
    p.packing.min_radius   = 0.4e-3;
    p.packing.seed         = 3;
    p.output_directory     = dir;
    p.write_vtu            = false;
    p.quiet                = true;
    p.statistics_interval  = 20;
    p.platen_speed         = 0.00625; // time to peak ~800 wave transits (PHYSICS.md 3.5)
    p.stop_load_fraction   = 0.3;
    return p;
  }

  double
  load_at(const BrazilianRecord &r)
  {
    return 0.5 * (r.load_top + r.load_bottom);
  }
} // namespace

TEST(BrazilianTest2D, SplitsAtPeakAndPeakIsRateIndependent)
{
  const std::string dir = temp_dir("brazilian_small");
  // generate once, save, and reuse the same packing for both speeds
  BrazilianParameters p = small_disk(dir + "/fast");
  p.save_packing_file   = dir + "/packing.h5";
  BrazilianScene<2> fast(p);
  const auto       r1 = fast.run();
  ASSERT_LE(r1.n_particles, 2000u);
  ASSERT_GT(r1.n_particles, 200u);
  ASSERT_TRUE(std::filesystem::exists(p.save_packing_file));

  // elastic before the peak: after the platens have seated, the tangent
  // stiffness between 20 % and 35 % of the peak equals that between 35 % and
  // 50 %, and no bond has broken below half the peak; bonds soften before the
  // peak (the process zone of the softening law) and some break
  const double pmax = r1.peak_load;
  ASSERT_GT(pmax, 0.);
  auto first_above = [&](const double fraction) {
    for (const auto &r : r1.records)
      if (load_at(r) > fraction * pmax)
        return r;
    return r1.records.back();
  };
  auto slope = [&](const BrazilianRecord &a, const BrazilianRecord &b) {
    return (load_at(b) - load_at(a)) / ((b.displacement_top + b.displacement_bottom) -
                                        (a.displacement_top + a.displacement_bottom));
  };
  const auto r20 = first_above(0.2), r35 = first_above(0.35), r50 = first_above(0.5), r99 = first_above(0.99);
  EXPECT_NEAR(slope(r35, r50) / slope(r20, r35), 1., 0.05);
  EXPECT_EQ(r50.broken, 0u) << "bonds broke in the elastic range";
  EXPECT_GT(r99.softening, r50.softening);
  EXPECT_GT(r1.peak_time_over_transit_time, 200.);

  // the disk splits: the load drops below the stop fraction and the broken-bond
  // count after the peak is several times the count at the peak
  EXPECT_TRUE(r1.failed);
  EXPECT_GT(r1.broken_at_end, 2 * r1.broken_at_peak + 10);

  // quasi-static: halving the platen speed changes the peak by less than 2 %
  BrazilianParameters q = small_disk(dir + "/slow");
  q.packing_source      = BrazilianParameters::PackingSource::hdf5;
  q.packing_file        = p.save_packing_file;
  q.platen_speed        = 0.5 * p.platen_speed;
  BrazilianScene<2> slow(q);
  const auto       r2 = slow.run();
  EXPECT_EQ(r2.n_particles, r1.n_particles);
  EXPECT_NEAR(r2.peak_load / r1.peak_load, 1., 0.02)
    << "peak " << r1.peak_load << " N at v, " << r2.peak_load << " N at v/2";

  // both platens carry the same load before the peak (quasi-static)
  EXPECT_LT(r1.mean_platen_imbalance_before_peak, 0.02);
  // outputs exist; results.h5 holds the same time series as the records
  for (const char *f : {"statistics.csv", "events.csv", "summary.json", "results.h5"})
    EXPECT_TRUE(std::filesystem::exists(dir + "/fast/" + f)) << f;
  {
    DEM::internal::hdf5::Reader in(dir + "/fast/results.h5");
    std::vector<double>         load;
    in.read_rows("/statistics/load_N", r1.records.size(), "the records", load);
    ASSERT_EQ(load.size(), r1.records.size());
    for (std::size_t k = 0; k < load.size(); ++k)
      EXPECT_EQ(load[k], load_at(r1.records[k]));
  }
  std::filesystem::remove_all(dir);
}
