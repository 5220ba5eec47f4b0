#include <apps/scenes/packing_scene.h>
#include <apps/scenes/output/scene_output.h>
#include <dem/parameters.h>
#include <dem/particle_io.h>

#include <nlohmann/json.hpp>

#include <deal.II/base/exceptions.h>
#include <deal.II/base/parameter_handler.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <random>
#include <sstream>

namespace Scenes
{
  void
  SpecimenParameters::declare(dealii::ParameterHandler &prm)
  {
    using namespace dealii::Patterns;
    prm.enter_subsection("Specimen");
    prm.declare_entry("Shape", "box", Selection("disk|box|cylinder"),
                      "Specimen of the uniaxial compression, direct tension and packing scenes. disk: circle of "
                      "Disk/Diameter (3D: short cylinder of length Disk/Thickness, axis z); box: rectangle Width x "
                      "Height (2D, thickness Disk/Thickness) or prism Width x Height x Depth (3D), loaded along y; "
                      "cylinder (3D only): diameter Width, length Height, axis z = loading axis.");
    prm.declare_entry("Width", "0.025", Double(0.), "Specimen width (cylinder: diameter), m.");
    prm.declare_entry("Height", "0.05", Double(0.),
                      "Specimen height along the loading axis, m (calibration tests: Height/Width >= 2).");
    prm.declare_entry("Depth", "0.025", Double(0.), "3D box: extent along z, m.");
    prm.declare_entry("Grip thickness", "2.5", Double(1., 20.),
                      "Direct tension: thickness of each grip (particles with prescribed velocity at both ends), "
                      "in mean particle diameters (PHYSICS.md 6: 2-3).");
    prm.leave_subsection();
  }

  void
  SpecimenParameters::parse(dealii::ParameterHandler &prm, const int dimension)
  {
    prm.enter_subsection("Specimen");
    const std::string s = prm.get("Shape");
    shape               = s == "disk" ? Shape::disk : s == "box" ? Shape::box : Shape::cylinder;
    width               = prm.get_double("Width");
    height              = prm.get_double("Height");
    depth               = prm.get_double("Depth");
    grip_thickness      = prm.get_double("Grip thickness");
    prm.leave_subsection();
    AssertThrow(!(shape == Shape::cylinder && dimension == 2),
                dealii::ExcMessage("Specimen/Shape = cylinder needs Dimension = 3; in 2D use box."));
    for (const auto &e : {std::make_pair("Width", width), std::make_pair("Height", height),
                          std::make_pair("Depth", depth)})
      AssertThrow(e.second > 0., dealii::ExcMessage(std::string("Specimen/") + e.first + " = " +
                                                    std::to_string(e.second) + " m: must be > 0."));
  }

  std::string
  SpecimenParameters::shape_name() const
  {
    return shape == Shape::disk ? "disk" : shape == Shape::box ? "box" : "cylinder";
  }

  DEM::PackingParameters
  packing_geometry(const BrazilianParameters &shared, const SpecimenParameters &specimen)
  {
    DEM::PackingParameters p = shared.packing;
    using Shape              = SpecimenParameters::Shape;
    if (specimen.shape == Shape::box)
      {
        p.shape       = DEM::PackingParameters::Shape::box;
        p.box_size[0] = specimen.width;
        p.box_size[1] = specimen.height;
        p.box_size[2] = specimen.depth;
        p.thickness   = shared.thickness;
      }
    else
      {
        // generate_packing's disk vessel: circle (2D) or cylinder with axis z (3D)
        p.shape     = DEM::PackingParameters::Shape::disk;
        p.diameter  = specimen.shape == Shape::disk ? shared.diameter : specimen.width;
        p.thickness = specimen.shape == Shape::disk ? shared.thickness : specimen.height;
      }
    return p;
  }

  namespace
  {
    template <int dim>
    void
    save_generated(const std::string &file, const DEM::BondedAssembly<dim> &a, const DEM::PackingReport &report,
                   const BrazilianParameters &shared, const DEM::PackingParameters &geometry,
                   const SpecimenParameters &specimen)
    {
      DEM::PackingInfo info;
      info.shape     = specimen.shape_name();
      info.thickness = shared.thickness;
      info.density   = shared.material.density;
      info.seed      = geometry.seed;
      for (const auto &[key, value] : std::initializer_list<std::pair<const char *, double>>{
             {"diameter", geometry.diameter},
             {"width", geometry.box_size[0]},
             {"height", geometry.box_size[1]},
             {"depth", geometry.box_size[2]},
             {"cylinder_length", geometry.thickness},
             {"porosity", report.porosity},
             {"mean_coordination", report.mean_coordination},
             {"isotropic_stress", report.mean_stress},
             {"floater_fraction", report.floater_fraction},
             {"genesis_steps", static_cast<double>(report.steps)}})
        info.attributes[key] = value;
      DEM::save_packing<dim>(file, a.particles, a.bonds, info);
    }

    double
    attribute_or(const DEM::PackingInfo &info, const std::string &key, const double fallback)
    {
      const auto it = info.attributes.find(key);
      return it == info.attributes.end() ? fallback : it->second;
    }
  } // namespace

  template <int dim>
  typename DEM::BondedAssembly<dim>::Settings
  assembly_settings(const BrazilianParameters &shared)
  {
    typename DEM::BondedAssembly<dim>::Settings s;
    s.thickness        = shared.thickness;
    s.local_damping    = shared.local_damping;
    s.time_step_safety = shared.time_step_safety;
    s.skin_fraction    = shared.skin_fraction;
    s.check_interval   = shared.check_interval;
    return s;
  }

  template <int dim>
  DEM::PackingParameters
  packing_statistics_of(const DEM::PackingParameters &entries, const DEM::ParticleStore<dim> &particles,
                        const DEM::PackingReport &report)
  {
    AssertThrow(particles.size() > 0, dealii::ExcMessage("A packing without particles has no statistics."));
    DEM::PackingParameters p = entries;
    double r_min = particles.radius[0], r_max = particles.radius[0];
    for (std::size_t i = 1; i < particles.size(); ++i)
      {
        r_min = std::min(r_min, particles.radius[i]);
        r_max = std::max(r_max, particles.radius[i]);
      }
    p.min_radius   = r_min;
    p.radius_ratio = r_max / r_min;
    if (report.porosity > 0.)
      p.porosity = report.porosity;
    if (report.mean_stress > 0.)
      p.isotropic_stress = report.mean_stress;
    return p;
  }

  namespace
  {
    std::string
    source_name(const BrazilianParameters &shared)
    {
      return shared.packing_source == BrazilianParameters::PackingSource::hdf5 ? "hdf5" : "text";
    }

    /** Overlap statistics line of a packing read from a file. */
    std::string
    overlap_line(const DEM::ImportedOverlapStatistics &s)
    {
      std::ostringstream m;
      m << s.n_overlapping_pairs << " overlapping pairs, overlap/smaller radius median " << s.median_overlap
        << ", 95th percentile " << s.p95_overlap << ", max " << s.max_overlap << "; mean stress "
        << s.mean_stress << " Pa";
      return m.str();
    }

    /**
     * Packing/Imported overlaps on a packing read from a file: references
     * (stress free), statistics, and the genesis's locked-in-stress check
     * (refusal when more than DEM::max_genesis_broken_fraction of the bonds
     * break while it relaxes).
     */
    template <int dim>
    DEM::ImportedOverlapStatistics
    check_imported(const BrazilianParameters &shared, DEM::BondedAssembly<dim> &a)
    {
      const bool stress_free = shared.imported_overlaps == BrazilianParameters::ImportedOverlaps::stress_free;
      if (stress_free)
        a.set_contact_reference_overlaps();
      const auto s = DEM::check_imported_packing<dim>(a);
      if (!shared.quiet)
        std::cout << "Imported packing (Packing/Source = " << source_name(shared) << ", Imported overlaps = "
                  << (stress_free ? "stress free" : "keep") << "): " << overlap_line(s) << "; check relaxation: "
                  << s.n_broken << " of " << s.n_bonds << " bonds broke in " << s.relaxation_steps << " steps"
                  << std::endl;
      if (s.n_bonds > 0 && s.n_broken > DEM::max_genesis_broken_fraction * s.n_bonds)
        {
          std::ostringstream m;
          m << "Packing/Imported overlaps = " << (stress_free ? "stress free" : "keep") << ": " << s.n_broken
            << " of " << s.n_bonds << " bonds (" << 100. * s.broken_fraction << " %, more than "
            << 100. * DEM::max_genesis_broken_fraction << " %) broke while the locked-in contact forces of the "
            << "packing read with Packing/Source = " << source_name(shared) << " (File '" << shared.packing_file
            << "': " << overlap_line(s) << ") relaxed before any loading, as the genesis checks after bonding. ";
          if (stress_free)
            m << "The bonds cannot hold the packing even without its overlaps: raise Material/Bond strengths or "
                 "check the file.";
          else
            m << "Set Packing/Imported overlaps = stress free (each initial overlap becomes its contact's "
                 "reference: the packing starts unstressed), or remove the overlaps from the file.";
          AssertThrow(false, dealii::ExcMessage(m.str()));
        }
      return s;
    }
  } // namespace

  template <int dim>
  DEM::PackingReport
  make_specimen(const BrazilianParameters &shared, const SpecimenParameters &specimen,
                DEM::BondedAssembly<dim> &a)
  {
    using Source = BrazilianParameters::PackingSource;
    DEM::PackingReport report;
    if (shared.packing_source == Source::generate)
      {
        const DEM::PackingParameters geometry = packing_geometry(shared, specimen);
        report                                = DEM::generate_packing<dim>(geometry, a);
        if (!shared.save_packing_file.empty())
          save_generated<dim>(shared.save_packing_file, a, report, shared, geometry, specimen);
      }
    else if (shared.packing_source == Source::hdf5)
      {
        DEM::PackingInfo info;
        DEM::load_packing<dim>(shared.packing_file, a.particles, a.bonds, info);
        AssertThrow(info.shape == specimen.shape_name(),
                    dealii::ExcMessage("Packing file '" + shared.packing_file + "' holds a " + info.shape +
                                       " packing but Specimen/Shape = " + specimen.shape_name() +
                                       "; generate a matching packing (scene packing) or change Specimen/Shape."));
        if (dim == 2)
          AssertThrow(std::abs(info.thickness - shared.thickness) <= 1e-9 * shared.thickness,
                      dealii::ExcMessage("Packing file '" + shared.packing_file + "' has thickness " +
                                         std::to_string(info.thickness) + " m but Disk/Thickness = " +
                                         std::to_string(shared.thickness) + " m; make them equal."));
        report.porosity          = attribute_or(info, "porosity", 0.);
        report.mean_coordination = attribute_or(info, "mean_coordination", 0.);
        report.mean_stress       = attribute_or(info, "isotropic_stress", 0.);
        report.floater_fraction  = attribute_or(info, "floater_fraction", 0.);
        a.walls.clear();
        a.initialize();
      }
    else
      {
        DEM::import_packing_text<dim>(shared.packing_file, shared.material.density, shared.thickness, a.particles);
        a.walls.clear();
        a.install_bonds(shared.packing.bond_gap_tolerance);
      }
    if (shared.position_perturbation > 0.)
      {
        // a sensitivity check (Packing/Position perturbation): after bonding, so that
        // the bond network is that of the packing and only the positions move
        std::mt19937_64                        random(shared.perturbation_seed);
        std::uniform_real_distribution<double> u(-1., 1.);
        auto                                  &P = a.particles;
        for (std::size_t i = 0; i < P.size(); ++i)
          for (int d = 0; d < dim; ++d)
            P.position[i][d] += shared.position_perturbation * P.radius[i] * u(random);
      }
    // the check sees the packing the run starts from (perturbed, if asked)
    if (shared.packing_source != Source::generate)
      report.imported = check_imported<dim>(shared, a);
    report.n_particles = a.particles.size();
    report.n_bonds     = a.bonds.size();
    return report;
  }

  void
  add_imported_overlap_summary(nlohmann::ordered_json &summary, const DEM::ImportedOverlapStatistics &s)
  {
    if (!s.checked)
      return;
    // nlohmann writes NaN (no overlaps, no bonds) as null
    summary["imported_overlapping_pairs"]        = s.n_overlapping_pairs;
    summary["imported_median_overlap"]           = s.median_overlap;
    summary["imported_p95_overlap"]              = s.p95_overlap;
    summary["imported_max_overlap"]              = s.max_overlap;
    summary["imported_mean_stress_Pa"]           = s.mean_stress;
    summary["imported_check_broken_bonds"]       = s.n_broken;
    summary["imported_check_broken_fraction"]    = s.broken_fraction;
    summary["imported_check_relaxation_steps"]   = s.relaxation_steps;
  }

  void
  PackingSceneParameters::declare(dealii::ParameterHandler &prm)
  {
    prm.enter_subsection("Packing");
    prm.declare_entry("Save text to", "", dealii::Patterns::FileName(),
                      "Scene packing: also write the packing as text ('x y r' / 'x y z r' per line, metres); "
                      "empty: do not.");
    prm.leave_subsection();
  }

  void
  PackingSceneParameters::parse(dealii::ParameterHandler &prm)
  {
    shared.parse(prm);
    specimen.parse(prm, shared.dimension);
    prm.enter_subsection("Packing");
    text_file = prm.get("Save text to");
    prm.leave_subsection();
    AssertThrow(shared.packing_source == BrazilianParameters::PackingSource::generate,
                dealii::ExcMessage("Scene = packing generates a packing: Packing/Source must be generate (now " +
                                   std::string(shared.packing_source == BrazilianParameters::PackingSource::hdf5 ?
                                                 "hdf5" :
                                                 "text") +
                                   ", Packing/File = '" + shared.packing_file + "' is not read)."));
    packing_file = shared.save_packing_file.empty() ? shared.output_directory + "/packing.h5" :
                                                      shared.save_packing_file;
    shared.save_packing_file = packing_file;
  }

  template <int dim>
  DEM::PackingReport
  run_packing_scene(const PackingSceneParameters &p)
  {
    ensure_output_directory(p.shared.output_directory);
    const auto parent = std::filesystem::path(p.packing_file).parent_path();
    if (!parent.empty())
      ensure_output_directory(parent.string());
    DEM::BondedAssembly<dim> a(assembly_settings<dim>(p.shared), {p.shared.material});
    const auto               t0     = std::chrono::steady_clock::now();
    const DEM::PackingReport report = make_specimen<dim>(p.shared, p.specimen, a);
    const double             wall   = seconds_since(t0);
    if (!p.text_file.empty())
      DEM::export_packing_text<dim>(p.text_file, a.particles);

    JsonSummary s;
    s.add("scene", "packing");
    s.add("dimension", dim);
    s.add("shape", p.specimen.shape_name());
    s.add("packing_file", p.packing_file);
    s.add("text_file", p.text_file);
    s.add_model_size(report.n_particles, report.n_bonds, 0);
    s.add("porosity", report.porosity);
    s.add("mean_coordination", report.mean_coordination);
    s.add("bonds_per_particle", 2. * report.n_bonds / std::max<std::size_t>(1, report.n_particles));
    s.add("floater_fraction", report.floater_fraction);
    s.add("isotropic_stress_Pa", report.mean_stress);
    s.add("vessel_volume_m3", report.volume);
    s.add("genesis_steps", static_cast<std::size_t>(report.steps));
    s.add("time_step_s", a.time_step());
    s.add("wall_time_s", wall);
    // the genesis refuses a packing it cannot make (locked-in stress, memory): one written is valid
    s.add("valid", true);
    s.add("validity_reasons", std::vector<std::string>{});
    s.write(p.shared.output_directory + "/summary.json");
    return report;
  }

  template DEM::PackingReport make_specimen<2>(const BrazilianParameters &, const SpecimenParameters &,
                                               DEM::BondedAssembly<2> &);
  template DEM::PackingReport make_specimen<3>(const BrazilianParameters &, const SpecimenParameters &,
                                               DEM::BondedAssembly<3> &);
  template DEM::PackingParameters packing_statistics_of<2>(const DEM::PackingParameters &,
                                                           const DEM::ParticleStore<2> &, const DEM::PackingReport &);
  template DEM::PackingParameters packing_statistics_of<3>(const DEM::PackingParameters &,
                                                           const DEM::ParticleStore<3> &, const DEM::PackingReport &);
  template DEM::BondedAssembly<2>::Settings assembly_settings<2>(const BrazilianParameters &);
  template DEM::BondedAssembly<3>::Settings assembly_settings<3>(const BrazilianParameters &);
  template DEM::PackingReport run_packing_scene<2>(const PackingSceneParameters &);
  template DEM::PackingReport run_packing_scene<3>(const PackingSceneParameters &);
} // namespace Scenes
