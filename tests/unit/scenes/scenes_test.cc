// The scenes beside the Brazilian test: packing (generate, save, reuse),
// uniaxial compression and direct tension (PHYSICS.md 6), elastic
// verification against Hondros (PHYSICS.md 5) with FE and DEM disks.
//
// Measured (Release, this machine; see also BENCHMARKS.md):
//   UCS 12.5 x 25 mm, 190 particles, beta 0.1: E tangent 55.6 GPa, internal 66.6 GPa, nu 0.37
//   UTS brittle: UTS / affine estimate 0.60; beta 0.1: 0.97; UCS/UTS 3.2 (brittle), 11.1 (beta 0.1)
//   Hondros FE (Q2, 4 refinements, 6464 DoFs): max error / sigma0 (rho <= 0.5) 2.2e-3 loaded, 1.4e-3 horizontal
//   Hondros DEM (D 50 mm, 1150 particles): 0.43 loaded, 0.32 horizontal; noise (mirror circles) 0.09, 0.14;
//     seeds 1-6: loaded 0.225 +- 0.119, horizontal 0.191 +- 0.097 (mean +- std)
#include <apps/scenes/calibration_scene.h>
#include <apps/scenes/elastic_verification_scene.h>
#include <apps/scenes/packing_scene.h>
#include <apps/scenes/output/build_info.h>
#include <apps/scenes/output/scene_output.h>
#include <dem/particle_io.h>

#include <nlohmann/json.hpp>

#include "../temporary_directory.h"

#include <mpi.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

using namespace Scenes;

namespace
{
  /** The shared entries of a small, quick specimen. */
  BrazilianParameters
  small_material(const std::string &dir)
  {
    BrazilianParameters p;
    p.dimension           = 2;
    p.diameter            = 0.02;
    p.thickness           = 0.01;
    p.packing.min_radius  = 0.4e-3;
    p.packing.seed        = 3;
    p.output_directory    = dir;
    p.write_vtu           = false;
    p.quiet               = true;
    p.statistics_interval = 20;
    p.platen_speed        = 0.01;
    p.stop_load_fraction  = 0.5;
    return p;
  }

  CalibrationParameters
  small_specimen(const std::string &dir, const CalibrationParameters::Test test)
  {
    CalibrationParameters c;
    c.test                   = test;
    c.shared                 = small_material(dir);
    c.shared.packing.min_radius = 0.5e-3;
    c.shared.thickness       = 0.025;
    c.shared.platen_speed    = 0.0025; // peak after >~ 100 wave transits of the height
    c.specimen.shape         = SpecimenParameters::Shape::box;
    c.specimen.width         = 0.0125;
    c.specimen.height        = 0.025;
    return c;
  }

  /** The particles of @p g and @p l, their motion and forces, and the time step, bit for bit. */
  void
  expect_same_particles(const DEM::BondedAssembly<2> &g, const DEM::BondedAssembly<2> &l)
  {
    ASSERT_EQ(g.particles.size(), l.particles.size());
    for (std::size_t i = 0; i < g.particles.size(); ++i)
      {
        EXPECT_EQ(g.particles.position[i], l.particles.position[i]) << i;
        EXPECT_EQ(g.particles.velocity[i], l.particles.velocity[i]) << i;
        EXPECT_EQ(g.particles.force[i], l.particles.force[i]) << i;
        EXPECT_EQ(g.particles.torque[i], l.particles.torque[i]) << i;
        EXPECT_EQ(g.particles.angular_velocity[i], l.particles.angular_velocity[i]) << i;
        if (::testing::Test::HasFailure())
          break;
      }
    EXPECT_EQ(g.time_step(), l.time_step());
  }

  std::string
  read(const std::string &file)
  {
    std::ifstream     in(file);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
} // namespace

TEST(SceneOutput, JsonAndEta)
{
  const Testing::TemporaryDirectory scratch;
  const std::string dir = scratch.path().string();
  JsonSummary       j;
  j.add("scene", "a \"quoted\" name");
  j.add("value", 1.5);
  j.add("none", std::numeric_limits<double>::infinity());
  j.add("list", std::vector<double>{1., 2.});
  j.add("nan_in_list", std::vector<double>{std::nan(""), 3.});
  j.write(dir + "/s.json");
  // read back by a JSON parser: the quoted string survives, a non-finite number is null
  // (never a number), the entries keep their order, and the provenance is this build's
  const auto r = read_json_file(dir + "/s.json");
  EXPECT_EQ(r.at("scene").get<std::string>(), "a \"quoted\" name");
  EXPECT_EQ(r.at("value").get<double>(), 1.5);
  EXPECT_TRUE(r.at("none").is_null());
  EXPECT_EQ(r.at("list"), nlohmann::ordered_json::parse("[1.0, 2.0]"));
  EXPECT_TRUE(r.at("nan_in_list")[0].is_null());
  EXPECT_EQ(r.begin().key(), "scene");
  EXPECT_EQ(r.at("provenance").at("commit").get<std::string>(), build_info().commit);
  EXPECT_EQ(r.at("provenance").at("threads").get<int>(), thread_count());
  EXPECT_NE(read(dir + "/s.json").find("\"none\": null"), std::string::npos);

  // before the peak: linear extrapolation to the displacement limit
  EtaEstimate eta(10.);
  EXPECT_NEAR(eta.update(2., 1., 5., 5., 0.), 18., 1e-12);
  // after the peak: the load fell 0.5 N/s; 2 N left to the stop load: 4 s (< 22.7 s to the limit)
  EXPECT_NEAR(eta.update(4., 1.5, 4., 5., 2.), 4., 1e-12);
  EXPECT_EQ(EtaEstimate::format(75.), "ETA <= 1 min 15 s");
  EXPECT_EQ(EtaEstimate::format(-1.), "ETA unknown");
}

TEST(PackingScene, SavedPackingGivesTheSameBrazilianResult)
{
  const Testing::TemporaryDirectory scratch;
  const std::string      dir = scratch.path().string();
  PackingSceneParameters pp;
  pp.shared                   = small_material(dir + "/packing");
  pp.specimen.shape           = SpecimenParameters::Shape::disk;
  pp.packing_file             = dir + "/packing.h5";
  pp.shared.save_packing_file = pp.packing_file;
  pp.text_file                = dir + "/packing.txt";
  const auto report           = run_packing_scene<2>(pp);
  ASSERT_TRUE(std::filesystem::exists(pp.packing_file));
  ASSERT_TRUE(std::filesystem::exists(pp.text_file));
  const std::string summary = read(dir + "/packing/summary.json");
  EXPECT_NE(summary.find("\"n_particles\": " + std::to_string(report.n_particles)), std::string::npos);
  EXPECT_NE(summary.find("\"porosity\""), std::string::npos);
  // PHYSICS.md 3.6: 2D disks jam near n = 0.16; few floaters
  EXPECT_GT(report.porosity, 0.1);
  EXPECT_LT(report.porosity, 0.22);
  EXPECT_LE(report.floater_fraction, pp.shared.packing.max_floater_fraction);
  EXPECT_GT(report.mean_coordination, 3.);

  // the same particles, bonds and forces as a fresh genesis with the same seed
  {
    DEM::BondedAssembly<2> g(assembly_settings<2>(pp.shared), {pp.shared.material});
    DEM::BondedAssembly<2> l(assembly_settings<2>(pp.shared), {pp.shared.material});
    SpecimenParameters     disk;
    disk.shape                    = SpecimenParameters::Shape::disk;
    BrazilianParameters from_file = pp.shared;
    from_file.save_packing_file   = "";
    from_file.packing_source      = BrazilianParameters::PackingSource::hdf5;
    from_file.packing_file        = pp.packing_file;
    BrazilianParameters fresh     = from_file;
    fresh.packing_source          = BrazilianParameters::PackingSource::generate;
    make_specimen<2>(fresh, disk, g);
    make_specimen<2>(from_file, disk, l);
    g.initialize();
    l.initialize();
    // bit for bit: evaluating the forces again in the same configuration leaves the
    // bond histories as they are (rotate_into_plane, rotate_bond_history)
    expect_same_particles(g, l);
  }
  // and the same test result
  BrazilianParameters generated = pp.shared;
  generated.save_packing_file   = "";
  generated.output_directory    = dir + "/generated";
  BrazilianParameters loaded    = generated;
  loaded.packing_source         = BrazilianParameters::PackingSource::hdf5;
  loaded.packing_file           = pp.packing_file;
  loaded.output_directory       = dir + "/loaded";
  BrazilianScene<2> a(generated), b(loaded);
  const auto       ra = a.run();
  const auto       rb = b.run();
  ASSERT_EQ(ra.n_particles, rb.n_particles);
  EXPECT_EQ(ra.n_bonds, rb.n_bonds);
  EXPECT_EQ(rb.n_particles, report.n_particles);
  // the same run, bit for bit (before the bond histories were kept exactly, rounding
  // differences grew in the breakage cascade: peaks 3.4e-5 apart, other step counts)
  EXPECT_GT(ra.peak_load, 0.);
  EXPECT_EQ(rb.peak_load, ra.peak_load);
  EXPECT_EQ(rb.displacement_at_peak, ra.displacement_at_peak);
  EXPECT_EQ(rb.steps, ra.steps);
  EXPECT_EQ(ra.failure_scenario, rb.failure_scenario);

  // the text packing holds the same positions
  DEM::ParticleStore<2> text;
  DEM::import_packing_text<2>(pp.text_file, pp.shared.material.density, pp.shared.thickness, text);
  ASSERT_EQ(text.size(), report.n_particles);
  DEM::ParticleStore<2> saved;
  DEM::BondStore<2>     bonds;
  DEM::PackingInfo      info;
  DEM::load_packing<2>(pp.packing_file, saved, bonds, info);
  EXPECT_EQ(info.shape, "disk");
  for (std::size_t i = 0; i < text.size(); ++i)
    EXPECT_EQ(text.position[i], saved.position[i]);

  // a box packing is refused by a scene that expects a disk
  SpecimenParameters box;
  box.shape = SpecimenParameters::Shape::box;
  DEM::BondedAssembly<2> other(assembly_settings<2>(loaded), {loaded.material});
  EXPECT_THROW(make_specimen<2>(loaded, box, other), dealii::ExceptionBase);
}

// 3D: the same bit for bit after a save and a load (bond shear forces and
// moments, with twist, evaluated again in the same configuration unchanged)
TEST(PackingScene, SavedPacking3DGivesTheSameForces)
{
  const Testing::TemporaryDirectory scratch;
  BrazilianParameters fresh = small_material(scratch.path().string()); // generated and saved
  fresh.dimension          = 3;
  fresh.diameter           = 0.012;
  fresh.thickness          = 0.006;
  fresh.packing.min_radius = 0.5e-3;
  fresh.packing.porosity   = 0.4;
  fresh.save_packing_file  = scratch.path().string() + "/packing.h5";
  BrazilianParameters from_file = fresh;
  from_file.save_packing_file   = "";
  from_file.packing_source      = BrazilianParameters::PackingSource::hdf5;
  from_file.packing_file        = fresh.save_packing_file;
  SpecimenParameters disk;
  disk.shape = SpecimenParameters::Shape::disk;
  DEM::BondedAssembly<3> g(assembly_settings<3>(fresh), {fresh.material});
  DEM::BondedAssembly<3> l(assembly_settings<3>(fresh), {fresh.material});
  make_specimen<3>(fresh, disk, g);
  make_specimen<3>(from_file, disk, l);
  ASSERT_EQ(g.particles.size(), l.particles.size());
  ASSERT_EQ(g.bonds.size(), l.bonds.size());
  ASSERT_GT(g.bonds.size(), 100u);
  std::size_t loaded_moments = 0;
  for (std::size_t k = 0; k < g.bonds.size(); ++k)
    {
      EXPECT_EQ(g.bonds[k].state.shear_force, l.bonds[k].state.shear_force) << k;
      EXPECT_EQ(g.bonds[k].state.moment, l.bonds[k].state.moment) << k;
      loaded_moments += g.bonds[k].state.moment.norm() > 0. ? 1 : 0;
      if (::testing::Test::HasFailure())
        break;
    }
  EXPECT_GT(loaded_moments, g.bonds.size() / 2); // the genesis leaves moments locked in
  for (std::size_t i = 0; i < g.particles.size(); ++i)
    {
      EXPECT_EQ(g.particles.force[i], l.particles.force[i]) << i;
      EXPECT_EQ(g.particles.torque[i], l.particles.torque[i]) << i;
      if (::testing::Test::HasFailure())
        break;
    }
}

// A packing read from a file lends its own radii, porosity and stress to a
// companion specimen (the 3D hybrid's calibration cylinder), not the Packing
// entries it may not match.
TEST(PackingScene, StatisticsOfAFilePackingAreItsOwn)
{
  DEM::PackingParameters entries; // R_min 0.5 mm, ratio 1.66, porosity 0.16, 0.1 MPa
  DEM::ParticleStore<3>  particles;
  const double           radii[] = {1.2e-3, 0.8e-3, 2.0e-3, 1.0e-3};
  for (int i = 0; i < 4; ++i)
    particles.add(DEM::Vector<3>({0.01 * i, 0., 0.}), radii[i], 2650., 1.);
  DEM::PackingReport report; // a text packing: nothing stored
  auto p = packing_statistics_of<3>(entries, particles, report);
  EXPECT_DOUBLE_EQ(p.min_radius, 0.8e-3);
  EXPECT_DOUBLE_EQ(p.radius_ratio, 2.5);
  EXPECT_DOUBLE_EQ(p.porosity, entries.porosity);
  EXPECT_DOUBLE_EQ(p.isotropic_stress, entries.isotropic_stress);
  report.porosity    = 0.38; // an HDF5 packing's stored figures
  report.mean_stress = 0.25e6;
  p                  = packing_statistics_of<3>(entries, particles, report);
  EXPECT_DOUBLE_EQ(p.porosity, 0.38);
  EXPECT_DOUBLE_EQ(p.isotropic_stress, 0.25e6);
  EXPECT_EQ(p.seed, entries.seed);
}

namespace
{
  /** Radius factor of the overlapped copy of a genesis packing: a touching pair
   *  overlaps by (f - 1)(R_a + R_b), 0.6-0.8 % of the smaller radius for
   *  R_max/R_min = 1.66, the overlaps of a packing from another DEM program. */
  constexpr double overlap_radius_factor = 1.003;

  /** Standard deviation over mean of the small disk's Brazilian peak load over
   *  packing seeds 1-8 (measured: 4942 +- 1651 N). */
  constexpr double peak_seed_scatter = 0.33;

  SpecimenParameters
  disk_specimen()
  {
    SpecimenParameters disk;
    disk.shape = SpecimenParameters::Shape::disk;
    return disk;
  }

  /** The genesis disk packing of @p genesis saved as HDF5 (DIR/packing.h5)
   *  and, radii times overlap_radius_factor, as text (DIR/overlapped.txt);
   *  the parameters of the genesis reading the one or the other (@p source:
   *  hdf5 or text). */
  template <int dim>
  BrazilianParameters
  overlapped_packing(const std::string &dir, const BrazilianParameters::PackingSource source,
                     const BrazilianParameters &genesis)
  {
    BrazilianParameters p = genesis;
    p.save_packing_file   = dir + "/packing.h5";
    DEM::BondedAssembly<dim> g(assembly_settings<dim>(p), {p.material});
    make_specimen<dim>(p, disk_specimen(), g);
    DEM::ParticleStore<dim> enlarged = g.particles;
    for (auto &r : enlarged.radius)
      r *= overlap_radius_factor;
    DEM::export_packing_text<dim>(dir + "/overlapped.txt", enlarged);
    p.packing_file      = source == BrazilianParameters::PackingSource::hdf5 ? p.save_packing_file :
                                                                                dir + "/overlapped.txt";
    p.packing_source    = source;
    p.save_packing_file = "";
    return p;
  }

  /** overlapped_packing() of the 2D small_material() disk. */
  BrazilianParameters
  overlapped_packing(const std::string &dir, const BrazilianParameters::PackingSource source)
  {
    return overlapped_packing<2>(dir, source, small_material(dir));
  }

  /** Overlaps delta/min(R_a, R_b) > 0 of every pair of @p P, by brute force over all pairs. */
  std::vector<double>
  all_overlaps(const DEM::ParticleStore<2> &P)
  {
    std::vector<double> o;
    for (std::size_t i = 0; i < P.size(); ++i)
      for (std::size_t j = i + 1; j < P.size(); ++j)
        {
          const double d = std::hypot(P.position[j][0] - P.position[i][0], P.position[j][1] - P.position[i][1]);
          const double delta = P.radius[i] + P.radius[j] - d;
          if (delta > 0.)
            o.push_back(delta / std::min(P.radius[i], P.radius[j]));
        }
    return o;
  }
} // namespace

// A packing made by another program overlaps a little (here a genesis packing
// with its radii enlarged by 0.3 %): with Imported overlaps = keep the
// overlaps are locked-in contact forces that break the bonds, and the packing
// is refused naming the entry; with stress free it starts unstressed and
// breaks no bond.  The reported statistics are those computed here from the
// positions and radii by brute force.
TEST(PackingScene, ImportedOverlapsAreRefusedOrStartStressFree)
{
  const Testing::TemporaryDirectory scratch;
  BrazilianParameters      p    = overlapped_packing(scratch.path().string(), BrazilianParameters::PackingSource::text);
  const SpecimenParameters disk = disk_specimen();

  // the statistics, computed independently
  DEM::ParticleStore<2> text;
  DEM::import_packing_text<2>(p.packing_file, p.material.density, p.thickness, text);
  std::vector<double> o = all_overlaps(text);
  ASSERT_GT(o.size(), text.size()); // dense: more than one overlapping pair per particle
  const double max_overlap = *std::max_element(o.begin(), o.end());
  std::nth_element(o.begin(), o.begin() + o.size() / 2, o.end());
  double median = o[o.size() / 2];
  if (o.size() % 2 == 0)
    median = 0.5 * (median + *std::max_element(o.begin(), o.begin() + o.size() / 2));
  std::nth_element(o.begin(), o.begin() + (std::ceil(0.95 * o.size()) - 1), o.end());
  const double p95 = o[std::ceil(0.95 * o.size()) - 1];
  // the overlaps of a packing from another program: 0.1-1 % of the radius
  EXPECT_GT(median, 1e-3);
  EXPECT_LT(max_overlap, 2e-2);

  // keep: refused, naming the entry, the source, the broken bonds and the fix
  {
    DEM::BondedAssembly<2> a(assembly_settings<2>(p), {p.material});
    try
      {
        make_specimen<2>(p, disk, a);
        FAIL() << "an overlapped text packing with Imported overlaps = keep was accepted";
      }
    catch (const dealii::ExceptionBase &e)
      {
        const std::string what = DEM::readable_message(e.what());
        for (const char *s : {"Packing/Imported overlaps = keep", "Packing/Source = text", "bonds", "stress free"})
          EXPECT_NE(what.find(s), std::string::npos) << s << " not in: " << what;
      }
  }
  // what keep locks in, for the scale of the checks below
  DEM::BondedAssembly<2> kept(assembly_settings<2>(p), {p.material});
  DEM::import_packing_text<2>(p.packing_file, p.material.density, p.thickness, kept.particles);
  kept.install_bonds(p.packing.bond_gap_tolerance);
  const auto locked = DEM::check_imported_packing<2>(kept);
  EXPECT_GT(locked.broken_fraction, DEM::max_genesis_broken_fraction);
  // K_n delta over the contact area 2 R t: about E_c times the overlap strain, tens of MPa
  EXPECT_GT(locked.mean_stress, 0.1 * p.material.contact.contact_modulus * median);
  double max_kept_force = 0.;
  for (const auto &f : kept.particles.force)
    max_kept_force = std::max(max_kept_force, f.norm());

  // stress free: accepted, no force, no stress, no broken bond
  p.imported_overlaps = BrazilianParameters::ImportedOverlaps::stress_free;
  DEM::BondedAssembly<2> a(assembly_settings<2>(p), {p.material});
  const auto             report = make_specimen<2>(p, disk, a);
  const auto &           s      = report.imported;
  ASSERT_TRUE(s.checked);
  EXPECT_EQ(s.n_overlapping_pairs, o.size());
  EXPECT_NEAR(s.median_overlap, median, 1e-12 * median);
  EXPECT_NEAR(s.p95_overlap, p95, 1e-12 * p95);
  EXPECT_NEAR(s.max_overlap, max_overlap, 1e-12 * max_overlap);
  EXPECT_EQ(s.n_bonds, report.n_bonds);
  EXPECT_EQ(s.n_broken, 0u);
  EXPECT_EQ(s.broken_fraction, 0.);
  // zero force at the reference: every contact force vanishes, the bonds carry none yet
  double max_force = 0.;
  for (const auto &f : a.particles.force)
    max_force = std::max(max_force, f.norm());
  EXPECT_GT(max_kept_force, 0.);
  EXPECT_LE(max_force, 1e-12 * max_kept_force);
  EXPECT_LE(std::abs(s.mean_stress), 1e-12 * locked.mean_stress);
  EXPECT_EQ(a.contact_reference_overlaps().size(), a.contact_pairs().size());
  // the steps of keep's check relaxation, with the scene's damping: keep breaks the bonds, stress free none
  for (std::uint64_t k = 0; k < locked.relaxation_steps; ++k)
    {
      a.step();
      kept.step();
    }
  EXPECT_EQ(a.bond_counts().broken, 0u);
  EXPECT_GT(kept.bond_counts().broken, DEM::max_genesis_broken_fraction * kept.bonds.size());

  // the summary entries (null where undefined)
  nlohmann::ordered_json j;
  add_imported_overlap_summary(j, s);
  EXPECT_EQ(j["imported_overlapping_pairs"].get<std::size_t>(), o.size());
  EXPECT_EQ(j["imported_max_overlap"].get<double>(), s.max_overlap);
  DEM::ImportedOverlapStatistics none;
  none.checked = true;
  nlohmann::ordered_json k;
  add_imported_overlap_summary(k, none);
  EXPECT_NE(k.dump().find("\"imported_median_overlap\":null"), std::string::npos) << k.dump();
  nlohmann::ordered_json generated;
  add_imported_overlap_summary(generated, DEM::ImportedOverlapStatistics());
  EXPECT_TRUE(generated.empty());
}

// 3D: the overlapped packing (radii x 1.003) imported stress free starts
// without force (the bond moments and twists of 3D start at zero too) and
// breaks no bond in the check's relaxation.
TEST(PackingScene, StressFreeImported3DPackingStartsWithoutForce)
{
  const Testing::TemporaryDirectory scratch;
  BrazilianParameters genesis = small_material(scratch.path().string());
  genesis.dimension           = 3;
  genesis.diameter            = 0.012;
  genesis.thickness           = 0.006;
  genesis.packing.min_radius  = 0.5e-3;
  genesis.packing.porosity    = 0.4;
  BrazilianParameters p =
    overlapped_packing<3>(scratch.path().string(), BrazilianParameters::PackingSource::text, genesis);
  p.imported_overlaps = BrazilianParameters::ImportedOverlaps::stress_free;
  DEM::BondedAssembly<3> a(assembly_settings<3>(p), {p.material});
  const auto             report = make_specimen<3>(p, disk_specimen(), a);
  EXPECT_GT(report.imported.n_overlapping_pairs, a.particles.size()); // dense
  EXPECT_GT(report.imported.median_overlap, 1e-3);
  EXPECT_EQ(report.imported.n_broken, 0u);
  for (std::size_t i = 0; i < a.particles.size(); ++i)
    {
      EXPECT_EQ(a.particles.force[i].norm(), 0.) << i;
      EXPECT_EQ(a.particles.torque[i].norm(), 0.) << i;
      if (::testing::Test::HasFailure())
        break;
    }
}

// A genuine genesis packing read back from HDF5 passes the check, which runs
// on a copy: the specimen is the packing as saved, bit for bit.
TEST(PackingScene, GenesisPackingPassesTheImportCheckUnchanged)
{
  const Testing::TemporaryDirectory scratch;
  const BrazilianParameters p = overlapped_packing(scratch.path().string(), BrazilianParameters::PackingSource::hdf5);
  DEM::BondedAssembly<2>    checked(assembly_settings<2>(p), {p.material});
  const auto                report = make_specimen<2>(p, disk_specimen(), checked);
  EXPECT_TRUE(report.imported.checked);
  EXPECT_LE(report.imported.broken_fraction, DEM::max_genesis_broken_fraction);
  EXPECT_GT(report.imported.n_overlapping_pairs, 0u); // the genesis's 0.1 MPa leaves small overlaps
  EXPECT_TRUE(checked.contact_reference_overlaps().empty());
  // the same packing loaded without any check
  DEM::BondedAssembly<2> plain(assembly_settings<2>(p), {p.material});
  DEM::PackingInfo       info;
  DEM::load_packing<2>(p.packing_file, plain.particles, plain.bonds, info);
  plain.initialize();
  expect_same_particles(checked, plain);
  ASSERT_EQ(checked.bonds.size(), plain.bonds.size());
  for (std::size_t k = 0; k < plain.bonds.size(); ++k)
    {
      EXPECT_EQ(checked.bonds[k].state.shear_force, plain.bonds[k].state.shear_force) << k;
      EXPECT_EQ(checked.bonds[k].state.moment, plain.bonds[k].state.moment) << k;
      EXPECT_EQ(checked.bonds[k].state.status, plain.bonds[k].state.status) << k;
      if (::testing::Test::HasFailure())
        break;
    }
}

// Brazilian test on the stress-free overlapped packing: the peak load of the
// packing it was made from, and a run stopped by the step limit
// and resumed from its checkpoint gives the uninterrupted run bit for bit
// (the reference overlaps are state kept in the checkpoint).
TEST(PackingScene, StressFreeImportedPackingBreaksLikeItsOriginalAndResumesExactly)
{
  const Testing::TemporaryDirectory scratch;
  const std::string                 dir = scratch.path().string();
  BrazilianParameters original      = overlapped_packing(dir, BrazilianParameters::PackingSource::hdf5);
  original.output_directory         = dir + "/original";
  BrazilianParameters imported      = overlapped_packing(dir, BrazilianParameters::PackingSource::text);
  imported.imported_overlaps        = BrazilianParameters::ImportedOverlaps::stress_free;
  imported.output_directory         = dir + "/imported";
  const auto ro = BrazilianScene<2>(original).run();
  const auto ri = BrazilianScene<2>(imported).run();
  EXPECT_TRUE(ro.failed);
  EXPECT_TRUE(ri.failed);
  EXPECT_EQ(ri.packing.imported.n_broken, 0u);
  // the same packing, its radii 0.3 % larger and force free: within the scatter of the
  // peak over packings, measured over seeds 1-8 of this disk (294 particles): 4942 N mean,
  // standard deviation 1651 N (0.33 of the mean; seed 3, this packing: 7478 N).  Measured
  // 0.995.  With the overlaps kept, the specimen broke before loading (a few newtons).
  EXPECT_NEAR(ri.peak_load / ro.peak_load, 1., peak_seed_scatter);

  BrazilianParameters cut = imported;
  cut.output_directory    = dir + "/cut";
  cut.max_steps           = ri.steps / 2;
  const auto first        = BrazilianScene<2>(cut).run();
  ASSERT_EQ(first.steps, cut.max_steps);
  cut.max_steps          = imported.max_steps;
  const auto resumed     = BrazilianScene<2>(cut).run(dir + "/cut/checkpoint.h5");
  EXPECT_EQ(resumed.steps, ri.steps);
  EXPECT_EQ(resumed.peak_load, ri.peak_load);
  EXPECT_EQ(resumed.displacement_at_peak, ri.displacement_at_peak);
  EXPECT_EQ(resumed.broken_at_end, ri.broken_at_end);
}

TEST(UniaxialCompression2D, StrengthElasticConstantsAndEnergy)
{
  const Testing::TemporaryDirectory scratch;
  const std::string dir = scratch.path().string();
  auto              c   = small_specimen(dir, CalibrationParameters::Test::uniaxial_compression);
  c.shared.write_vtu    = true;
  c.shared.platen_speed = 0.025; // peak (strain 3e-3) after ~250 wave transits of the height
  CalibrationScene<2> test(c);
  const auto         r = test.run();
  EXPECT_TRUE(r.failed);
  EXPECT_GT(r.peak_stress, 0.);
  for (const char *f : {"summary.json", "statistics.csv", "results.h5", "events.csv", "cracks.pvd"})
    EXPECT_TRUE(std::filesystem::exists(dir + "/" + f)) << f;
  // geometry measured from the particles
  EXPECT_NEAR(r.height / 0.025, 1., 0.02);
  EXPECT_NEAR(r.area, r.width * c.shared.thickness, 1e-15);
  // secant at 50 % and tangent over 10-50 % agree in the linear range
  EXPECT_NEAR(r.youngs_modulus_secant / r.youngs_modulus_tangent, 1., 0.05);
  // independent estimate: average stress in a central circle over the strain of
  // the middle third from the particle displacements.  The platen strain also
  // holds the compliance of the unbonded particle-platen contacts at the ends, so
  // the platen modulus is lower, by 10-20 % at this size (measured 17 %).
  EXPECT_GT(r.youngs_modulus_tangent / r.youngs_modulus_internal, 0.75);
  EXPECT_LT(r.youngs_modulus_tangent / r.youngs_modulus_internal, 1.0);
  // Poisson's ratio of a 2D bonded disk assembly with kappa = 2.5: between 0 and 0.5 (measured 0.37)
  EXPECT_GT(r.poisson_ratio, 0.1);
  EXPECT_LT(r.poisson_ratio, 0.5);
  EXPECT_LT(r.energy_balance_error, 0.02);
  // compression is much stronger than the bond tensile strength
  EXPECT_GT(r.peak_stress, 2. * c.shared.material.bond.tensile_strength);
}

TEST(DirectTension2D, BrittleUtsAgainstAffineEstimateAndUcsOverUtsGrowsAsBetaDecreases)
{
  const Testing::TemporaryDirectory scratch;
  const std::string dir = scratch.path().string();
  auto brittle = small_specimen(dir + "/brittle", CalibrationParameters::Test::direct_tension);
  brittle.shared.material.bond.softening = std::numeric_limits<double>::infinity();
  CalibrationScene<2> tb(brittle);
  const auto         rb = tb.run();
  EXPECT_TRUE(rb.failed);
  EXPECT_GT(rb.n_grip_particles, 20u);
  // Voigt (affine) estimate of the stress at the first bond break: an upper bound
  // on the brittle UTS, since the real bond forces scatter around the affine ones
  // and the first break starts the failure; the chain of breaks starts at
  // 0.3-1 times it (measured 0.60 at this size; 0.42 for 25 x 50 mm: weakest
  // link, more bonds near the extreme of the force distribution)
  const double ratio = rb.peak_stress / rb.affine_tensile_estimate;
  EXPECT_GT(ratio, 0.3);
  EXPECT_LT(ratio, 1.0);
  // the energy of the grips' work is accounted for
  EXPECT_LT(rb.energy_balance_error, 0.02);
  // E from the grips and from the interior agree (no contact compliance at bonded grips)
  EXPECT_NEAR(rb.youngs_modulus_tangent / rb.youngs_modulus_internal, 1., 0.1);

  // softening bonds carry load beyond the onset: a higher UTS
  auto soft = small_specimen(dir + "/soft", CalibrationParameters::Test::direct_tension);
  soft.shared.material.bond.softening = 0.1;
  CalibrationScene<2> ts(soft);
  const auto         rs = ts.run();
  EXPECT_GT(rs.peak_stress, 1.2 * rb.peak_stress);
  EXPECT_NEAR(rs.youngs_modulus_tangent / rb.youngs_modulus_tangent, 1., 0.05); // same elastic bonds

  // PHYSICS.md 6 / Ma & Huang 2018: UCS/UTS grows as beta decreases (measured at this
  // size: 3.2 brittle, 11.1 at beta = 0.1; BENCHMARKS.md has the sweep)
  double ucs[2];
  for (const bool is_brittle : {true, false})
    {
      auto c = small_specimen(dir + (is_brittle ? "/ucs_brittle" : "/ucs_soft"),
                              CalibrationParameters::Test::uniaxial_compression);
      c.shared.platen_speed            = 0.025;
      c.shared.material.bond.softening = is_brittle ? std::numeric_limits<double>::infinity() : 0.1;
      CalibrationScene<2> t(c);
      ucs[is_brittle ? 0 : 1] = t.run().peak_stress;
    }
  const double ratio_brittle = ucs[0] / rb.peak_stress, ratio_soft = ucs[1] / rs.peak_stress;
  EXPECT_GT(ratio_brittle, 1.5);
  EXPECT_GT(ratio_soft, 2. * ratio_brittle);
}

TEST(ElasticVerification, FeDiskAgainstHondros)
{
  int initialized = 0;
  MPI_Initialized(&initialized);
  if (!initialized)
    MPI_Init(nullptr, nullptr);
  const Testing::TemporaryDirectory scratch;
  const std::string             dir = scratch.path().string();
  ElasticVerificationParameters p;
  p.shared.output_directory = dir;
  p.model                   = ElasticVerificationParameters::Model::fe;
  p.n_points                = 11;
  p.refinements             = 4;
  ElasticVerification scene(p);
  const auto          r = scene.run();
  // PHYSICS.md 5.5: < 1 % of sigma0 for rho <= 0.5 (measured 2.2e-3 and 1.4e-3)
  EXPECT_LT(r.max_error_loaded, 0.01);
  EXPECT_LT(r.max_error_horizontal, 0.01);
  EXPECT_GT(r.n_fe_dofs, 1000u);
  EXPECT_NEAR(r.sigma0, 2. * p.half_angle * p.arc_pressure / M_PI, 1e-9 * r.sigma0);
  EXPECT_TRUE(std::filesystem::exists(dir + "/profiles.csv"));
  // coarser mesh: larger error (the check can fail)
  p.refinements = 2;
  p.shared.output_directory = dir + "/coarse";
  ElasticVerification coarse(p);
  EXPECT_GT(coarse.run().max_error_loaded, r.max_error_loaded);
}

TEST(ElasticVerification, DemDiskAgainstHondros)
{
  const Testing::TemporaryDirectory scratch;
  const std::string             dir = scratch.path().string();
  ElasticVerificationParameters p;
  p.shared                    = small_material(dir);
  p.shared.diameter           = 0.05;
  p.shared.thickness          = 0.025;
  p.shared.packing.min_radius = 0.5e-3;
  p.shared.packing.seed       = 1;
  p.shared.statistics_interval = 100;
  p.model                     = ElasticVerificationParameters::Model::dem;
  ElasticVerification scene(p);
  const auto          r = scene.run();
  EXPECT_TRUE(r.equilibrium);
  EXPECT_EQ(r.broken_bonds, 0u); // elastic
  EXPECT_LT(r.energy_balance_error, 0.01);
  // the arc forces sum to the exact resultant of the radial pressure, 2 p R t sin(alpha)
  const double R = 0.5 * p.shared.diameter;
  EXPECT_NEAR(r.applied_resultant / (2. * p.arc_pressure * R * p.shared.thickness * std::sin(p.half_angle)), 1.,
              0.02);
  // Bound from the measured seed-to-seed scatter, not from this run's own
  // mirror-circle noise (before: 0.41 + r.noise_*, i.e. 0.50 / 0.55 here).
  // Packing seeds 1-6 (this test, Release), max error / sigma0 at rho <= 0.5:
  //   loaded     0.428 0.078 0.271 0.151 0.203 0.219  mean 0.225, std 0.119
  //   horizontal 0.321 0.091 0.245 0.064 0.202 0.224  mean 0.191, std 0.097
  // Bound: mean + 2 std of the seeds, 0.46 / 0.39; a program whose error is
  // two seed standard deviations worse than the packings' spread fails.
  // Target missed: PHYSICS.md 5.5 expects +-5-10 % of the local stress;
  // 10 % of |sigma_yy| = 4.1 sigma0 at rho = 0.5 is 0.41, and seed 1 (this
  // test) reaches 0.428 on the loaded diameter (sigma_yy 14 % too compressive
  // at rho = 0.15; 11 % at the centre, where the seed mean is +5 %).  That
  // +5 % is settled in docs/tradeoff.md (centre circles of R/4, 3 packings
  // per resolution): bonds only it is a discretisation error (+5.1 % at
  // D/d <= 50, +0.7 +- 0.7 % at D/d = 100); the contacts add a bimodular
  // part that resolution does not remove (+1.8 % sigma_yy, -5.0 % sigma_xx
  // at D/d = 100).
  EXPECT_LT(r.max_error_loaded, 0.225 + 2. * 0.119);
  EXPECT_LT(r.max_error_horizontal, 0.191 + 2. * 0.097);
  // the centre: transverse tension and axial compression of the right size
  const auto &c = r.profile.front();
  EXPECT_NEAR(c.sigma_xx / c.hondros_avg_xx, 1., 0.2);
  EXPECT_NEAR(c.sigma_yy / c.hondros_avg_yy, 1., 0.2);
}

