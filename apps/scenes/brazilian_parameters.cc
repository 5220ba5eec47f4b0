#include <apps/scenes/accuracy_presets.h>
#include <apps/scenes/brazilian_scene.h>
#include <apps/scenes/elastic_verification_scene.h>
#include <apps/scenes/packing_scene.h>
#include <dem/parameters.h>

#include <deal.II/base/exceptions.h>
#include <deal.II/base/parameter_handler.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

namespace Scenes
{
  using dealii::Patterns::Bool;
  using dealii::Patterns::Double;
  using dealii::Patterns::FileName;
  using dealii::Patterns::Integer;
  using dealii::Patterns::Selection;

  void
  declare_scene_parameters(dealii::ParameterHandler &prm)
  {
    prm.declare_entry("Dimension", "2", Integer(2, 3), "2 (disks of thickness t) or 3 (spheres).");
    prm.declare_entry("Scene", "brazilian",
                      Selection("brazilian|uniaxial compression|direct tension|elastic verification|packing"),
                      "brazilian: a bonded disk between two rigid platens loaded to failure; uniaxial compression: "
                      "UCS, E and nu of a Specimen between rigid platens; direct tension: UTS and E of a Specimen "
                      "pulled by grips; elastic verification: the Hondros arc pressure on an FE or DEM disk; "
                      "packing: generate a packing (Specimen/Shape) and save it for reuse (Packing/Source = hdf5).");
    prm.declare_entry("Accuracy", "custom", Selection("custom|draft|standard|fine"),
                      "Brazilian scene: custom (the entries as written) or a preset measured by apps/tradeoff.py "
                      "(docs/tradeoff.md): it multiplies Platens/Speed and sets DEM/Time step safety factor "
                      "unless the file or --set gives it; the run reports the preset's measured error band of "
                      "sigma_B against fine and its cost (summary.json accuracy_*). Particle size is not changed: "
                      "in a bonded packing it is a material parameter.");
    BrazilianParameters::declare(prm);
    // the other scenes' own entries (the shared subsections above are reused)
    SpecimenParameters::declare(prm);
    PackingSceneParameters::declare(prm);
    ElasticVerificationParameters::declare(prm);
  }

  namespace
  {
    const AccuracyPreset *
    find_accuracy_preset(const std::string &name)
    {
      for (const auto &p : accuracy_presets)
        if (name == p.name)
          return &p;
      return nullptr;
    }
  } // namespace

  bool
  apply_accuracy_preset(dealii::ParameterHandler &prm)
  {
    const std::string name = prm.get("Accuracy");
    if (name == "custom")
      return false;
    const AccuracyPreset *p = find_accuracy_preset(name);
    AssertThrow(p != nullptr,
                dealii::ExcMessage("Accuracy = " + name + ": this preset is not offered (docs/tradeoff.md: its "
                                   "measured band is missing or above 10 %); use custom, or another preset."));
    AssertThrow(prm.get("Scene") == "brazilian",
                dealii::ExcMessage("Accuracy = " + name + " is measured for Scene = brazilian only "
                                   "(docs/tradeoff.md); set Accuracy = custom for Scene = " + prm.get("Scene") + "."));
    prm.enter_subsection("DEM");
    prm.set("Time step safety factor", p->time_step_safety);
    prm.leave_subsection();
    return true;
  }

  void
  set_parameter(dealii::ParameterHandler &prm, const std::string &assignment)
  {
    const auto eq = assignment.find('=');
    AssertThrow(eq != std::string::npos && eq > 0,
                dealii::ExcMessage("--set '" + assignment + "': expected Section/Entry=value."));
    const std::string        path  = assignment.substr(0, eq);
    const std::string        value = assignment.substr(eq + 1);
    std::vector<std::string> parts;
    std::size_t              start = 0, slash;
    while ((slash = path.find('/', start)) != std::string::npos)
      {
        parts.push_back(path.substr(start, slash - start));
        start = slash + 1;
      }
    const std::string entry = path.substr(start);
    // through the file parser, whose messages name the entry, the value and the pattern
    std::string text;
    for (const auto &s : parts)
      text += "subsection " + s + "\n";
    text += "set " + entry + " = " + value + "\n";
    for (std::size_t i = 0; i < parts.size(); ++i)
      text += "end\n";
    try
      {
        prm.parse_input_from_string(text, "--set " + assignment, false);
      }
    catch (const dealii::ExceptionBase &e)
      {
        AssertThrow(false, dealii::ExcMessage("--set " + assignment + ": " + DEM::readable_message(e.what())));
      }
  }

  void
  BrazilianParameters::declare(dealii::ParameterHandler &prm)
  {
    prm.enter_subsection("Disk");
    prm.declare_entry("Diameter", "0.05", Double(0.), "Disk diameter D, m.");
    prm.declare_entry("Thickness", "0.025", Double(0.),
                      "Disk thickness t, m: the out-of-plane thickness in 2D (used for masses, bond areas and "
                      "2P/(pi D t)), the cylinder height in 3D.");
    prm.leave_subsection();

    DEM::declare_packing_parameters(prm);
    prm.enter_subsection("Packing");
    prm.declare_entry("Source", "generate", Selection("generate|hdf5|text"),
                      "generate: dense random packing from the entries below; hdf5: a packing saved by Carneiro; "
                      "text: one particle per line 'x y r' (2D) or 'x y z r' (3D), metres, bonded here.");
    prm.declare_entry("File", "", FileName(), "Packing file for Source = hdf5 or text.");
    prm.declare_entry("Imported overlaps", "keep", Selection("keep|stress free"),
                      "Source = hdf5 or text: what the overlaps of the packing read mean. keep: contact forces "
                      "K_n delta locked in (a packing made by another program typically overlaps by 0.1-1 % of "
                      "the radius: tens to hundreds of MPa); the packing is relaxed on a copy as the genesis does after "
                      "bonding and refused if more than 5 % of its bonds break. stress free: each initial "
                      "overlap delta_0 is the contact's reference, normal force K_n max(0, delta - delta_0), "
                      "remembered while the pair touches and forgotten when it separates (PFC's linear contact "
                      "with a reference gap): the packing starts unstressed.");
    prm.declare_entry("Save to", "", FileName(), "Save the generated packing (HDF5) to this file; empty: do not.");
    prm.declare_entry("Position perturbation", "0", Double(0., 1e-3),
                      "Displace every particle by up to this fraction of its radius (uniform random per component) "
                      "once the packing is made or read: a sensitivity check of the results (the reference tests "
                      "measure their spread under 1e-12). 0: none.");
    prm.declare_entry("Perturbation seed", "1", Integer(1), "Random seed of Position perturbation.");
    prm.leave_subsection();

    DEM::declare_material_parameters(prm);
    DEM::declare_dem_parameters(prm);

    prm.enter_subsection("Platens");
    prm.declare_entry("Type", "rigid flat", Selection("rigid flat|rigid jaw|FE flat|FE jaw|mesh"),
                      "rigid flat: two flat rigid platens (ASTM); rigid jaw: curved rigid jaws (ISRM); "
                      "FE flat / FE jaw: the same shapes as elastic FE platens (subsection FE); mesh: FE "
                      "platens from a gmsh file (FE/Mesh file).");
    FePlatenParameters::declare(prm);
    prm.declare_entry("Jaw radius ratio", "1.5", Double(1.01, 100.), "Jaw face radius / disk radius (ISRM: 1.5).");
    prm.declare_entry("Jaw half angle", "0.5", Double(0.01, 1.5),
                      "Angular half-extent of the jaw face seen from its own axis, rad.");
    prm.declare_entry("Friction coefficient", "0", Double(0., 10.), "Coulomb friction between particles and platens.");
    prm.declare_entry("Speed", "0.05", Double(0.),
                      "Speed of each platen toward the centre, m/s (nominal strain rate 2v/D).");
    prm.declare_entry("Ramp time", "1e-4", Double(0.), "Smooth start of the platen speed, s.");
    prm.leave_subsection();

    prm.enter_subsection("DEM region");
    prm.declare_entry("Shape", "whole disk", Selection("whole disk|automatic|band|disk"),
                      "whole disk: particles everywhere (no far field); automatic: particles where the elastic "
                      "stresses of the disk at a trial peak load reach 'Threshold' of a Mohr-Coulomb criterion with "
                      "a tension cut-off, plus crushed zones under the platens and 'Margin', plus the overlap "
                      "(coupling/automatic_region.h); band: particles only in a band of "
                      "'Band width' along the loaded diameter joined to crushed zones of 'Zone radius' under the "
                      "platens, plus the overlap; an elastic FE far field (subsection Far field) elsewhere (2D); "
                      "disk: particles only in a central disk of radius 'Zone radius' plus the overlap (Scene = "
                      "elastic verification, Model = hybrid: the FE far field carries the arc pressure).");
    prm.declare_entry("Band width", "0.01", Double(0.), "Width w of the DEM band along the loaded diameter, m.");
    prm.declare_entry("Zone radius", "0.005", Double(0.),
                      "Radius r of the DEM zones around the platen contacts (band) or of the DEM disk (disk), m.");
    prm.declare_entry("Overlap width", "0.004", Double(0.),
                      "Width W of the bridging overlap around the DEM region, m (>= 3 mean particle diameters).");
    prm.declare_entry("Ramp", "cubic", Selection("linear|cubic"),
                      "Bridging weight across the overlap: linear or cubic (zero slope at both edges).");
    {
      const AutomaticRegionParameters d;
      prm.declare_entry("Threshold", std::to_string(d.threshold), Double(0., 10.),
                        "Shape = automatic: particles where the criterion index f = max(s1/T0, s1/T0 - s2/C0) "
                        "(in-plane principal stresses s1 >= s2, tension +) reaches this fraction of its limit at the "
                        "trial load (the load at which the Hondros centre stress equals T0), in (0, 10].");
      prm.declare_entry("Strength ratio", std::to_string(d.strength_ratio), Double(1., 1e6),
                        "Shape = automatic: C0/T0 of the criterion (8: Griffith's UCS/UTS; use the packing's measured "
                        "UCS/UTS, e.g. from the calibration scenes).");
      prm.declare_entry("Tensile strength", "0", Double(0.),
                        "Shape = automatic: T0, Pa; 0: estimated from the packing as Material/Bond/Tensile strength "
                        "x E / Material/Bond/Modulus (E measured on the packing): the first-onset stress.");
      prm.declare_entry("Margin", std::to_string(d.margin), Double(0., 50.),
                        "Shape = automatic: growth of the criterion's region, mean particle diameters, in [0, 50].");
      prm.declare_entry("Crushed zone", std::to_string(d.crushed_zone), Double(1., 50.),
                        "Shape = automatic: radius of the DEM zones around the platen contacts beyond twice the "
                        "Hertz half-width b, mean particle diameters, in [1, 50].");
      prm.declare_entry("Grid spacing", std::to_string(d.grid_spacing), Double(0.01, 1.),
                        "Shape = automatic: node spacing of the region's map, mean particle diameters, in (0, 1].");
    }
    {
      const GrowthParameters g;
      prm.declare_entry("Growth", "false", Bool(),
                        "Shape = automatic: grow the DEM region during the run ahead of the damage: the whole "
                        "packing is kept, the particles outside the region are dormant and are activated from the "
                        "far field's displacement, velocity and strain where a bond event comes within 'Growth "
                        "trigger distance' of the region's edge or the far field's stress next to it reaches "
                        "'Growth threshold' (coupling/hybrid_disk.h). The damage watch stays on.");
      prm.declare_entry("Growth trigger distance", std::to_string(g.trigger_distance), Double(0., 50.),
                        "A softening onset or break within this distance of the DEM-only region's edge grows the "
                        "region, mean particle diameters, in (0, 50].");
      prm.declare_entry("Growth radius", std::to_string(g.radius), Double(0., 100.),
                        "Radius of the disc added to the region around each trigger, mean particle diameters (at "
                        "least the trigger distance + 1, at most 100).");
      prm.declare_entry("Growth threshold", std::to_string(g.threshold), Double(0., 10.),
                        "The far-field cells next to the region grow it where the criterion index of 'Threshold' "
                        "(with the same T0 and strength ratio) of their current stress reaches this, in (0, 10] "
                        "(1: the estimated first-onset strength).");
      prm.declare_entry("Growth check interval", std::to_string(g.check_interval), Integer(1),
                        "Steps between the checks of the far field's stresses (bond events are checked every step).");
      prm.declare_entry("Growth relaxation steps", std::to_string(g.relaxation_steps), Integer(0, 100000),
                        "Steps of a relaxation of the particles that join the DEM-only region at a growth event "
                        "(local damping 0.9, everything else held, the clock still): they are activated with the "
                        "far field's affine strain, which a random packing's relaxed state does not have; 0: none.");
    }
    prm.leave_subsection();
    prm.enter_subsection("Far field");
    prm.declare_entry("Constraint", "weak", Selection("weak|strong"),
                      "Lagrange-multiplier tie of the velocities in the overlap: weak (one multiplier per FE node) "
                      "or strong (one per overlap particle).");
    prm.declare_entry("Mesh refinements", "4", Integer(1, 8),
                      "Uniform refinements of the far-field disk mesh (4: cells of about D/40).");
    prm.declare_entry("Young's modulus", "0", Double(0.),
                      "E of the far field, Pa (plane stress); 0: measured on the packing (recommended).");
    prm.declare_entry("Poisson's ratio", "-1", Double(-1., 0.49),
                      "nu of the far field; -1: measured on the packing (recommended).");
    prm.declare_entry("Calibration strain", "1e-4", Double(1e-7, 1e-3),
                      "Strain amplitude of the elastic calibration of the packing.");
    prm.declare_entry("Calibration diameter", "40", Double(0.),
                      "Diameter of the central sub-disk of the packing on which the far field's E and nu are "
                      "measured, in mean particle diameters (>= 20); 0 or more than the disk: the whole packing. "
                      "The calibration cost grows as N^1.5: 40 diameters measure the same constants as a "
                      "100-diameter disk to about 1 % at 1/15 of the cost.");
    prm.declare_entry("Stop on damage", "true", Bool(),
                      "Stop when a bond softens or breaks in the overlap (the far field is elastic), until the load "
                      "has fallen by Loading/Failure load drop after the peak; from then on such events are "
                      "counted (summary.json hybrid_overlap_damage_events_after_peak), not fatal, and a run in "
                      "which one falls before P_f is not valid.");
    prm.leave_subsection();
    prm.enter_subsection("Loading");
    prm.declare_entry("Stop load fraction", "0.5", Double(0., 1.),
                      "Stop after the peak once the load falls below this fraction of the peak load.");
    prm.declare_entry("Stop drop displacement", "1", Double(0., 10.),
                      "Brazilian: without a crack spanning the disk, the load must stay below Stop load fraction "
                      "of P_f while both platens touch the disk and close by this multiple of the displacement at "
                      "P_f before the run stops (a particle at a contact point that breaks loose drops the load, "
                      "the disk may even bounce between the platens; an undamaged disk then reloads along its "
                      "elastic slope and needs up to the displacement at P_f to carry P_f again). 0: stop at the "
                      "first such drop.");
    prm.declare_entry("Maximum platen strain", "0.05", Double(0., 1.),
                      "Stop when the platen-to-platen displacement exceeds this fraction of D.");
    prm.declare_entry("Maximum steps", "10000000", Integer(1), "Hard limit on the number of time steps.");
    prm.declare_entry("Failure load drop", "0.2", Double(0.01, 0.99),
                      "Once a crack spans the disk (platen zone to platen zone), a fall of the load by this fraction "
                      "of the maximum so far marks failure; the failure load (peak_load_N) is the maximum before "
                      "it. Without a spanning crack the failure load is the global maximum.");
    prm.leave_subsection();
    prm.enter_subsection("Validity");
    prm.declare_entry("Maximum platen imbalance", "0.05", Double(0., 1.),
                      "A run whose mean |P_top - P_bottom|/P_f before the peak exceeds this is not valid (not "
                      "quasi-static).");
    prm.declare_entry("Minimum time to peak", "100", Double(0.),
                      "A run whose time to the peak is shorter than this many elastic wave transit times D/c, "
                      "c = sqrt(E/rho), is not valid (PHYSICS.md 3.5: >~ 100 for a quasi-static test).");
    prm.declare_entry("Maximum energy error", "0.01", Double(0., 1.),
                      "A run whose energy-balance error at the end exceeds this is not valid.");
    prm.leave_subsection();

    prm.enter_subsection("Output");
    prm.declare_entry("Directory", "output", FileName(), "Output directory (created if needed).");
    prm.declare_entry("Statistics interval", "100", Integer(1), "Steps between rows of statistics.csv.");
    prm.declare_entry("VTU interval", "5000", Integer(0),
                      "Steps between VTU frames (particles, bonds, cracks); 0: first and last frame only.");
    prm.declare_entry("Write VTU", "true", Bool(), "Write ParaView files.");
    prm.declare_entry("Quiet", "false", Bool(), "No progress line on the terminal.");
    prm.declare_entry("Plots", "true", Bool(),
                      "Write PNG plots (load-displacement, crack map, energies) into plots/ at the end "
                      "(apps/plot_results.py, needs python3-matplotlib).");
    prm.declare_entry("Checkpoint interval", "0", Integer(0),
                      "Steps between checkpoints (checkpoint.h5; --resume continues from it). A checkpoint is "
                      "also written when the run is interrupted (SIGINT/SIGTERM) or reaches Loading/Maximum steps.");
    prm.leave_subsection();
  }

  void
  BrazilianParameters::parse(dealii::ParameterHandler &prm)
  {
    dimension = prm.get_integer("Dimension");
    prm.enter_subsection("Disk");
    diameter  = prm.get_double("Diameter");
    thickness = prm.get_double("Thickness");
    prm.leave_subsection();
    AssertThrow(diameter > 0., dealii::ExcMessage("Disk/Diameter = " + std::to_string(diameter) + " m: must be > 0."));
    AssertThrow(thickness > 0.,
                dealii::ExcMessage("Disk/Thickness = " + std::to_string(thickness) + " m: must be > 0."));

    packing = DEM::parse_packing_parameters(prm);
    prm.enter_subsection("Packing");
    const std::string source = prm.get("Source");
    packing_source           = source == "generate" ? PackingSource::generate :
                               source == "hdf5"     ? PackingSource::hdf5 :
                                                      PackingSource::text;
    packing_file      = prm.get("File");
    save_packing_file = prm.get("Save to");
    position_perturbation = prm.get_double("Position perturbation");
    perturbation_seed     = prm.get_integer("Perturbation seed");
    imported_overlaps =
      prm.get("Imported overlaps") == "keep" ? ImportedOverlaps::keep : ImportedOverlaps::stress_free;
    prm.leave_subsection();
    AssertThrow(packing_source == PackingSource::generate || !packing_file.empty(),
                dealii::ExcMessage("Packing/Source = " + source + " needs Packing/File (now empty)."));

    material = DEM::parse_material_parameters(prm);
    {
      const auto s     = DEM::parse_dem_settings<2>(prm, thickness);
      local_damping    = s.local_damping;
      time_step_safety = s.time_step_safety;
      skin_fraction    = s.skin_fraction;
      check_interval   = s.check_interval;
      time_step        = DEM::parse_time_step(prm);
    }

    prm.enter_subsection("Platens");
    {
      const std::string type = prm.get("Type");
      platen_type            = type == "rigid flat" ? PlatenType::flat :
                               type == "rigid jaw"  ? PlatenType::jaw :
                               type == "FE flat"    ? PlatenType::fe_flat :
                               type == "FE jaw"     ? PlatenType::fe_jaw :
                                                      PlatenType::mesh;
      fe_platens.parse(prm);
    }
    jaw_radius_ratio = prm.get_double("Jaw radius ratio");
    jaw_half_angle   = prm.get_double("Jaw half angle");
    platen_friction  = prm.get_double("Friction coefficient");
    platen_speed     = prm.get_double("Speed");
    ramp_time        = prm.get_double("Ramp time");
    prm.leave_subsection();
    accuracy = prm.get("Accuracy");
    if (accuracy != "custom")
      {
        const AccuracyPreset *p = find_accuracy_preset(accuracy);
        AssertThrow(p != nullptr, dealii::ExcMessage("Accuracy = " + accuracy + ": this preset is not offered "
                                                     "(docs/tradeoff.md); use custom, or another preset."));
        accuracy_speed_factor   = p->speed_factor;
        accuracy_band_sigma_B   = p->band_sigma_B;
        accuracy_cost_over_fine = p->cost_over_fine;
        accuracy_table_transits = p->transits;
        platen_speed *= p->speed_factor;
      }
    AssertThrow(platen_speed > 0.,
                dealii::ExcMessage("Platens/Speed = " + std::to_string(platen_speed) + " m/s: must be > 0."));
    AssertThrow(platen_speed <= 0.05 * diameter / 1e-4,
                dealii::ExcMessage("Platens/Speed = " + std::to_string(platen_speed) +
                                   " m/s is far from quasi-static for this disk (more than 5% of D per 0.1 ms); "
                                   "lower it."));
    {
      // quasi-static loading needs the platens to close far slower than
      // elastic waves cross the specimen: the strain added per wave transit
      // is 2v/c (rock, c ~ 4 km/s: 6e-6 in the examples).  A heavy or soft
      // material (Density 1e12, or moduli of 1 MPa) made 2v/c ~ 1: the run
      // crossed the strain limit in 5 steps and reported a peak as if static.
      const std::string scene = prm.get("Scene");
      const double      modulus = std::max(material.bond.modulus, material.contact.contact_modulus);
      const double      wave_speed = std::sqrt(modulus / material.density);
      if (scene != "elastic verification" && scene != "packing" &&
          2. * platen_speed > max_platen_speed_over_wave_speed * wave_speed)
        {
          std::ostringstream s;
          s << "Platens/Speed = " << platen_speed << " m/s: the platens close at 2v = "
            << 2. * platen_speed / wave_speed * 100. << " % of the elastic wave speed c = sqrt(E/rho) = " << wave_speed
            << " m/s (E = " << modulus << " Pa, the larger of Material/Bond/Modulus and "
            << "Material/Contact/Contact modulus; rho = Material/Density = " << material.density
            << " kg/m^3): the specimen would be loaded dynamically, not quasi-statically. Lower the speed below "
            << 0.5 * max_platen_speed_over_wave_speed * wave_speed << " m/s.";
          AssertThrow(false, dealii::ExcMessage(s.str()));
        }
    }

    prm.enter_subsection("DEM region");
    {
      const std::string shape = prm.get("Shape");
      hybrid.region.shape     = shape == "band"      ? DemRegion::Shape::band :
                                shape == "disk"      ? DemRegion::Shape::disk :
                                shape == "automatic" ? DemRegion::Shape::automatic :
                                                       DemRegion::Shape::whole_disk;
    }
    hybrid.region.band_width    = prm.get_double("Band width");
    hybrid.region.zone_radius   = prm.get_double("Zone radius");
    hybrid.region.overlap_width = prm.get_double("Overlap width");
    hybrid.region.ramp = prm.get("Ramp") == "linear" ? DemRegion::Ramp::linear : DemRegion::Ramp::cubic;
    hybrid.region.disk_diameter = diameter;
    hybrid.automatic.threshold        = prm.get_double("Threshold");
    hybrid.automatic.strength_ratio   = prm.get_double("Strength ratio");
    hybrid.automatic.tensile_strength = prm.get_double("Tensile strength");
    hybrid.automatic.margin           = prm.get_double("Margin");
    hybrid.automatic.crushed_zone     = prm.get_double("Crushed zone");
    hybrid.automatic.grid_spacing     = prm.get_double("Grid spacing");
    if (hybrid.region.shape == DemRegion::Shape::automatic)
      hybrid.automatic.validate();
    hybrid.growth.enabled          = prm.get_bool("Growth");
    hybrid.growth.trigger_distance = prm.get_double("Growth trigger distance");
    hybrid.growth.radius           = prm.get_double("Growth radius");
    hybrid.growth.threshold        = prm.get_double("Growth threshold");
    hybrid.growth.check_interval   = static_cast<unsigned int>(prm.get_integer("Growth check interval"));
    hybrid.growth.relaxation_steps = static_cast<unsigned int>(prm.get_integer("Growth relaxation steps"));
    if (hybrid.growth.enabled)
      {
        AssertThrow(hybrid.region.shape == DemRegion::Shape::automatic,
                    dealii::ExcMessage("DEM region/Growth = true grows the automatic region; set DEM region/Shape = "
                                       "automatic (a band, a disk or the whole disk does not grow), or Growth = "
                                       "false."));
        hybrid.growth.validate();
      }
    // the contact width of the trial load: the platens' shape and stiffness
    hybrid.platens.jaw_radius_ratio =
      platen_type == PlatenType::jaw || platen_type == PlatenType::fe_jaw ? jaw_radius_ratio : 0.;
    hybrid.platens.compliance = platen_type == PlatenType::flat || platen_type == PlatenType::jaw ?
                                  0. :
                                  (1. - fe_platens.poisson_ratio * fe_platens.poisson_ratio) / fe_platens.youngs_modulus;
    prm.leave_subsection();
    prm.enter_subsection("Far field");
    hybrid.constraint = prm.get("Constraint") == "strong" ? BridgingConstraint::strong : BridgingConstraint::weak;
    hybrid.refinements        = static_cast<unsigned int>(prm.get_integer("Mesh refinements"));
    hybrid.youngs_modulus     = prm.get_double("Young's modulus");
    hybrid.poisson_ratio      = prm.get_double("Poisson's ratio");
    hybrid.calibration_strain = prm.get_double("Calibration strain");
    hybrid.calibration_diameter = prm.get_double("Calibration diameter");
    if (hybrid.calibration_diameter > 0. && hybrid.calibration_diameter < 20.)
      {
        std::ostringstream s;
        s << "Far field/Calibration diameter = " << hybrid.calibration_diameter
          << ": a sub-disk under 20 mean particle diameters is too small to measure the packing's constants; use "
             "at least 20, or 0 for the whole packing.";
        AssertThrow(false, dealii::ExcMessage(s.str()));
      }
    hybrid.stop_on_damage     = prm.get_bool("Stop on damage");
    prm.leave_subsection();
    prm.enter_subsection("Loading");
    stop_load_fraction = prm.get_double("Stop load fraction");
    stop_drop_displacement = prm.get_double("Stop drop displacement");
    max_platen_strain  = prm.get_double("Maximum platen strain");
    max_steps          = prm.get_integer("Maximum steps");
    failure_load_drop  = prm.get_double("Failure load drop");
    prm.leave_subsection();
    prm.enter_subsection("Validity");
    validity_max_platen_imbalance = prm.get_double("Maximum platen imbalance");
    validity_min_time_to_peak     = prm.get_double("Minimum time to peak");
    validity_max_energy_error     = prm.get_double("Maximum energy error");
    prm.leave_subsection();
    AssertThrow(max_platen_strain > 0.,
                dealii::ExcMessage("Loading/Maximum platen strain = 0: the run would stop at its first step, with no "
                                   "load; give the platen-to-platen displacement limit as a fraction of the specimen "
                                   "size (> 0; the peak comes at a few 1e-3, default 0.05)."));

    prm.enter_subsection("Output");
    output_directory    = prm.get("Directory");
    statistics_interval = prm.get_integer("Statistics interval");
    vtu_interval        = prm.get_integer("VTU interval");
    write_vtu           = prm.get_bool("Write VTU");
    quiet               = prm.get_bool("Quiet");
    plots               = prm.get_bool("Plots");
    checkpoint_interval = prm.get_integer("Checkpoint interval");
    prm.leave_subsection();
    AssertThrow(!output_directory.empty(), dealii::ExcMessage("Output/Directory is empty; name a directory."));
  }
} // namespace Scenes
