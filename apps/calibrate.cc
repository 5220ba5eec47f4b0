/**
 * @file calibrate.cc
 * `carneiro calibrate`: micro-parameters from macro-properties (see calibrate.h).
 */
#include "calibrate.h"

#include "run_record.h"
#include "sweep.h"

#include <apps/scenes/brazilian_scene.h>
#include <apps/scenes/calibration_search.h>
#include <apps/scenes/output/scene_output.h>

#include <deal.II/base/exceptions.h>
#include <deal.II/base/parameter_handler.h>

#include <nlohmann/json.hpp>

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace Calibrate
{
  namespace
  {
    namespace fs = std::filesystem;
    namespace C  = Scenes::Calibration;

    const char *usage =
      "Usage: carneiro calibrate TARGETS.prm [--jobs N] [--output DIR]\n"
      "  --jobs N       specimen runs at once (default 1; each runs with --threads 1)\n"
      "  --output DIR   output directory (overrides 'Output directory' of TARGETS.prm)\n"
      "  --help, -h     this text and the entries of TARGETS.prm\n"
      "Exit codes: 0 calibrated (DIR/material.prm), 1 bad input (nothing run), 2 a specimen run failed,\n"
      "the search did not converge or was interrupted, 3 refused: a target is unreachable within the\n"
      "bounds or a tolerance is tighter than the seed-to-seed scatter (the reason and the closest\n"
      "achievable values are printed and written to DIR/summary.json).\n";

    struct BadInput : std::runtime_error
    {
      using std::runtime_error::runtime_error;
    };

    const char *target_entries[C::n_properties] = {"Young's modulus", "Poisson's ratio", "UCS", "UTS"};

    /** The default start and bounds of each parameter (Parameters subsection). */
    struct ParameterDefault
    {
      const char *start, *bounds, *doc;
    };
    const ParameterDefault parameter_defaults[C::n_parameters] = {
      {"50e9", "1e9, 500e9", "E_c = E_bar_c, Pa (Material/Contact/Contact modulus and Material/Bond/Modulus)"},
      {"2.5", "1, 5", "kappa = kappa_bar (Material/Contact/Stiffness ratio and Material/Bond/Stiffness ratio)"},
      {"20e6", "1e5, 1e9", "sigma_bar_c, Pa (Material/Bond/Tensile strength)"},
      {"100e6", "1e5, 1e10", "tau_bar_c, Pa (Material/Bond/Shear strength)"},
      {"0.1", "0.02, 2", "beta (Material/Bond/Softening coefficient)"}};

    void
    declare(dealii::ParameterHandler &prm)
    {
      using namespace dealii::Patterns;
      prm.declare_entry("Output directory", "calibration_out", FileName(),
                        "material.prm, calibration.md, the PNGs, summary.json, history.csv and the runs.");
      prm.enter_subsection("Targets");
      prm.declare_entry("Young's modulus", "0", Double(0.), "Target E, Pa (> 0).");
      prm.declare_entry("Poisson's ratio", "0", Double(0., 0.5), "Target nu (> 0).");
      prm.declare_entry("UCS", "0", Double(0.), "Target uniaxial compressive strength, Pa (> 0).");
      prm.declare_entry("UTS", "0", Double(0.), "Target direct tensile strength, Pa (> 0).");
      for (const auto *t : target_entries)
        prm.declare_entry(std::string(t) + " tolerance", "0.05", Double(1e-4, 1.),
                          "Relative tolerance of the mean over the seeds (0.05: 5 %).");
      prm.leave_subsection();
      prm.enter_subsection("Specimens");
      prm.declare_entry("Uniaxial compression scene", "uniaxial_2d.prm", FileName(),
                        "Scene file (Scene = uniaxial compression), relative to TARGETS.prm: E, nu, UCS.");
      prm.declare_entry("Direct tension scene", "direct_tension_2d.prm", FileName(),
                        "Scene file (Scene = direct tension), relative to TARGETS.prm: UTS.");
      prm.declare_entry("Width", "", Anything(), "Specimen/Width of both specimens, m (empty: as the scenes).");
      prm.declare_entry("Height", "", Anything(), "Specimen/Height of both specimens, m (empty: as the scenes).");
      prm.declare_entry("Minimum radius", "", Anything(),
                        "Packing/Minimum radius (the particle size), m (empty: as the scenes).");
      prm.declare_entry("Seeds", "1, 2, 3", List(Integer(1), 1, 100),
                        "Packing/Seed of the search's evaluations: each averages these (at least 3; fewer only "
                        "for a quick check, then the scatter is not measured).");
      prm.declare_entry("Validation seeds", "101", List(Integer(1), 1, 100),
                        "Packing seeds of the validation of the result (disjoint from Seeds).");
      prm.declare_entry("Fixed", "Output/Write VTU=false; Output/Plots=false", Anything(),
                        "More overrides of both scenes, 'Section/Entry=value' separated by semicolons; the "
                        "calibrated entries may not be among them.");
      prm.leave_subsection();
      prm.enter_subsection("Parameters");
      for (std::size_t k = 0; k < C::n_parameters; ++k)
        {
          prm.declare_entry(C::parameter_name(k), parameter_defaults[k].start, Double(0.),
                            std::string("Start value of ") + parameter_defaults[k].doc + ".");
          prm.declare_entry(std::string(C::parameter_name(k)) + " bounds", parameter_defaults[k].bounds,
                            List(Double(0.), 2, 2, ","), "Lower, upper bound of the search.");
        }
      prm.leave_subsection();
      prm.enter_subsection("Search");
      prm.declare_entry("Algorithm", "cobyla", Selection("cobyla|bobyqa|neldermead|sbplx"),
                        "NLopt derivative-free algorithm (LN_*) of the UCS/UTS stage.");
      prm.declare_entry("Maximum rescaling iterations", "6", Integer(1, 100), "Evaluations of stage 1.");
      prm.declare_entry("Maximum optimiser evaluations", "16", Integer(1, 1000), "Evaluations of stage 2 (NLopt).");
      prm.declare_entry("Maximum final iterations", "3", Integer(0, 100),
                        "Evaluations of each stage 3 (the rescaling after a stage 2).");
      prm.declare_entry("Maximum rounds", "2", Integer(1, 20), "Rounds of stage 2 followed by stage 3.");
      prm.leave_subsection();
    }

    std::string
    trim(const std::string &s)
    {
      const auto b = s.find_first_not_of(" \t\r\n");
      if (b == std::string::npos)
        return "";
      return s.substr(b, s.find_last_not_of(" \t\r\n") - b + 1);
    }

    std::vector<std::string>
    split(const std::string &s, const char sep)
    {
      std::vector<std::string> out;
      std::stringstream        in(s);
      std::string              item;
      while (std::getline(in, item, sep))
        if (!trim(item).empty())
          out.push_back(trim(item));
      return out;
    }

    std::string
    num(const double v, const int digits = 4)
    {
      std::ostringstream o;
      o << std::setprecision(digits) << v;
      return o.str();
    }

    /** The entries each calibrated parameter sets in a scene. */
    std::vector<std::string>
    material_entries(const std::size_t k)
    {
      switch (k)
        {
          case C::modulus:
            return {"Material/Contact/Contact modulus", "Material/Bond/Modulus"};
          case C::stiffness_ratio:
            return {"Material/Contact/Stiffness ratio", "Material/Bond/Stiffness ratio"};
          case C::tensile_strength:
            return {"Material/Bond/Tensile strength"};
          case C::shear_strength:
            return {"Material/Bond/Shear strength"};
          default:
            return {"Material/Bond/Softening coefficient"};
        }
    }

    std::vector<std::string>
    material_overrides(const C::MicroParameters &p)
    {
      std::vector<std::string> o;
      for (std::size_t k = 0; k < C::n_parameters; ++k)
        for (const auto &e : material_entries(k))
          {
            std::ostringstream v;
            v << std::setprecision(10) << p[k];
            o.push_back(e + "=" + v.str());
          }
      return o;
    }

    struct Spec
    {
      std::string                     output;
      std::string                     ucs_scene, tension_scene; // absolute
      std::vector<std::string>        fixed;                    // both scenes (specimen, packing, Fixed)
      std::vector<unsigned int>       seeds, validation_seeds;
      C::Targets                      targets{};
      C::Bounds                       bounds{};
      C::MicroParameters              start{};
      C::Settings                     settings;
      unsigned int                    dimension = 2;
    };

    /** Parse a scene with overrides; returns its Scene and Dimension; throws BadInput naming @p what. */
    std::pair<std::string, unsigned int>
    check_scene(const std::string &file, const std::vector<std::string> &sets, const std::string &what)
    {
      try
        {
          dealii::ParameterHandler prm;
          Scenes::declare_scene_parameters(prm);
          std::ifstream in(file);
          if (!in.good())
            throw BadInput("Specimens/" + what + " = '" + file + "': cannot open the file.");
          prm.parse_input(in, file);
          for (const auto &a : sets)
            Scenes::set_parameter(prm, a);
          Scenes::BrazilianParameters p;
          p.parse(prm);
          return {prm.get("Scene"), static_cast<unsigned int>(prm.get_integer("Dimension"))};
        }
      catch (const BadInput &)
        {
          throw;
        }
      catch (const std::exception &e)
        {
          throw BadInput("Specimens/" + what + " = " + file + " with the calibration's overrides: " +
                         DEM::readable_message(e.what()));
        }
    }

    Spec
    read_spec(const std::string &file, const std::string &output_override)
    {
      dealii::ParameterHandler prm;
      declare(prm);
      std::ifstream in(file);
      if (!in.good())
        throw BadInput("cannot open the targets file '" + file + "'.");
      try
        {
          prm.parse_input(in, file);
        }
      catch (const std::exception &e)
        {
          throw BadInput(DEM::readable_message(e.what()));
        }
      Spec s;
      s.output = fs::absolute(output_override.empty() ? prm.get("Output directory") : output_override)
                   .lexically_normal()
                   .string();
      prm.enter_subsection("Targets");
      for (std::size_t p = 0; p < C::n_properties; ++p)
        {
          s.targets[p].value     = prm.get_double(target_entries[p]);
          s.targets[p].tolerance = prm.get_double(std::string(target_entries[p]) + " tolerance");
          if (!(s.targets[p].value > 0.))
            throw BadInput("Targets/" + std::string(target_entries[p]) + " = " + num(s.targets[p].value) +
                           ": set the measured value (> 0; E, UCS and UTS in Pa).");
        }
      if (s.targets[C::ucs].value <= s.targets[C::uts].value)
        throw BadInput("Targets/UCS = " + num(s.targets[C::ucs].value) + " Pa is not above Targets/UTS = " +
                       num(s.targets[C::uts].value) + " Pa: rocks have UCS/UTS > 1 (typically 5-30); check the "
                       "units and the order.");
      prm.leave_subsection();

      prm.enter_subsection("Specimens");
      const fs::path dir = fs::absolute(file).parent_path();
      auto           resolve = [&](const std::string &entry) {
        fs::path p(prm.get(entry));
        if (p.is_relative())
          p = dir / p;
        p = p.lexically_normal();
        if (!fs::is_regular_file(p))
          throw BadInput("Specimens/" + entry + " = '" + prm.get(entry) + "': no such file (" + p.string() +
                         "); give a scene file, relative to " + file + ".");
        return p.string();
      };
      s.ucs_scene     = resolve("Uniaxial compression scene");
      s.tension_scene = resolve("Direct tension scene");
      const std::pair<const char *, const char *> geometry[] = {
        {"Width", "Specimen/Width"}, {"Height", "Specimen/Height"}, {"Minimum radius", "Packing/Minimum radius"}};
      for (const auto &[entry, path] : geometry)
        {
          const std::string v = trim(prm.get(entry));
          if (v.empty())
            continue;
          char        *end = nullptr;
          const double x   = std::strtod(v.c_str(), &end);
          if (end == v.c_str() || *end != '\0' || !(x > 0.))
            throw BadInput("Specimens/" + std::string(entry) + " = '" + v +
                           "': expected a length in m (> 0), or empty to keep the scenes' value.");
          s.fixed.push_back(std::string(path) + "=" + v);
        }
      for (const auto &f : split(prm.get("Fixed"), ';'))
        {
          if (f.find('=') == std::string::npos)
            throw BadInput("Specimens/Fixed: '" + f + "': expected Section/Entry=value.");
          const std::string path = trim(f.substr(0, f.find('=')));
          for (std::size_t k = 0; k < C::n_parameters; ++k)
            for (const auto &e : material_entries(k))
              if (path == e)
                throw BadInput("Specimens/Fixed: '" + f + "' sets " + e + ", which the calibration varies (" +
                               C::parameter_name(k) + "): give its start value and bounds in subsection "
                               "Parameters instead.");
          if (path == "Packing/Seed" || path == "Output/Directory")
            throw BadInput("Specimens/Fixed: '" + f + "': " + path + " is set by the calibration (Seeds, --output).");
          s.fixed.push_back(f);
        }
      auto seeds = [&](const std::string &entry) {
        std::vector<unsigned int> out;
        for (const auto &t : split(prm.get(entry), ','))
          out.push_back(static_cast<unsigned int>(std::stoul(t)));
        return out;
      };
      s.seeds            = seeds("Seeds");
      s.validation_seeds = seeds("Validation seeds");
      for (const auto v : s.validation_seeds)
        if (std::find(s.seeds.begin(), s.seeds.end(), v) != s.seeds.end())
          throw BadInput("Specimens/Validation seeds: seed " + std::to_string(v) +
                         " is also in Specimens/Seeds: the validation needs packings the search did not see; "
                         "choose other seeds.");
      if (std::set<unsigned int>(s.seeds.begin(), s.seeds.end()).size() != s.seeds.size())
        throw BadInput("Specimens/Seeds = " + prm.get("Seeds") + ": a seed is repeated; give distinct seeds.");
      prm.leave_subsection();

      prm.enter_subsection("Parameters");
      for (std::size_t k = 0; k < C::n_parameters; ++k)
        {
          const std::string name  = C::parameter_name(k);
          const auto        b     = split(prm.get(name + " bounds"), ',');
          s.bounds[k]             = {std::stod(b[0]), std::stod(b[1])};
          s.start[k]              = prm.get_double(name);
          if (!(s.bounds[k].first > 0. && s.bounds[k].first < s.bounds[k].second))
            throw BadInput("Parameters/" + name + " bounds = " + prm.get(name + " bounds") +
                           ": expected 'lower, upper' with 0 < lower < upper.");
          if (s.start[k] < s.bounds[k].first || s.start[k] > s.bounds[k].second)
            throw BadInput("Parameters/" + name + " = " + num(s.start[k]) + " is outside Parameters/" + name +
                           " bounds = " + prm.get(name + " bounds") + ": start within the bounds.");
        }
      if (s.bounds[C::stiffness_ratio].first < 1.)
        throw BadInput("Parameters/Stiffness ratio bounds = " + num(s.bounds[C::stiffness_ratio].first) + ", " +
                       num(s.bounds[C::stiffness_ratio].second) + ": kappa < 1 (shear stiffer than normal) gives "
                       "nu < 0 for bonded packings; use a lower bound of at least 1.");
      prm.leave_subsection();
      prm.enter_subsection("Search");
      s.settings.algorithm                 = prm.get("Algorithm");
      s.settings.max_rescaling_iterations  = prm.get_integer("Maximum rescaling iterations");
      s.settings.max_optimiser_evaluations = prm.get_integer("Maximum optimiser evaluations");
      s.settings.max_final_iterations      = prm.get_integer("Maximum final iterations");
      s.settings.max_rounds                = prm.get_integer("Maximum rounds");
      prm.leave_subsection();

      // the scenes must be the two calibration tests and accept every override
      auto sets = s.fixed;
      for (const auto &o : material_overrides(s.start))
        sets.push_back(o);
      sets.push_back("Packing/Seed=" + std::to_string(s.seeds.front()));
      const auto [ucs_scene, dim_a] = check_scene(s.ucs_scene, sets, "Uniaxial compression scene");
      const auto [dt_scene, dim_b]  = check_scene(s.tension_scene, sets, "Direct tension scene");
      if (ucs_scene != "uniaxial compression")
        throw BadInput("Specimens/Uniaxial compression scene = " + s.ucs_scene + " has Scene = " + ucs_scene +
                       ": give a scene with Scene = uniaxial compression.");
      if (dt_scene != "direct tension")
        throw BadInput("Specimens/Direct tension scene = " + s.tension_scene + " has Scene = " + dt_scene +
                       ": give a scene with Scene = direct tension.");
      if (dim_a != dim_b)
        throw BadInput("the two scenes have different Dimension (" + std::to_string(dim_a) + ", " +
                       std::to_string(dim_b) + "): calibrate one material in one dimension.");
      s.dimension          = dim_a;
      s.settings.dimension = dim_a;
      return s;
    }

    double
    cpu_seconds()
    {
      double t = 0.;
      for (const int who : {RUSAGE_SELF, RUSAGE_CHILDREN})
        {
          rusage u{};
          getrusage(who, &u);
          t += u.ru_utime.tv_sec + 1e-6 * u.ru_utime.tv_usec + u.ru_stime.tv_sec + 1e-6 * u.ru_stime.tv_usec;
        }
      return t;
    }

    /** The evaluations: both specimens on every seed through the sweep's process pool. */
    struct Runner
    {
      const Spec       &spec;
      int               jobs;
      std::string       exe;
      std::size_t       count       = 0;
      bool              interrupted = false;
      std::string       last_directory; ///< of the last evaluation (the final curves)
      std::vector<std::string> directories; ///< of every evaluation, in order

      /** The saved packing of search seed @p seed. */
      std::string
      packing_file(const unsigned int seed) const
      {
        return spec.output + "/packings/seed_" + std::to_string(seed) + "/packing.h5";
      }

      /** The packings of the search's seeds, generated once with the start material and saved
       *  (Scene = packing): every evaluation bonds the same particles, so the rescaling of the
       *  moduli is exact (a packing generated with each set's moduli moves the particles: a
       *  different specimen each time).  The validation generates its packings with the result. */
      std::string
      make_packings(const C::MicroParameters &start)
      {
        std::vector<Sweep::Run> runs;
        for (const auto seed : spec.seeds)
          {
            auto o = spec.fixed;
            for (const auto &m : material_overrides(start))
              o.push_back(m);
            o.push_back("Scene=packing");
            o.push_back("Packing/Seed=" + std::to_string(seed));
            runs.push_back(Sweep::Run{spec.ucs_scene, fs::path(packing_file(seed)).parent_path().string(), o});
          }
        std::cout << "packings: " << runs.size() << " seed(s) into " << spec.output << "/packings/" << std::endl;
        if (Sweep::run_processes(runs, jobs, exe, [](std::size_t) { return true; }, [](std::size_t) {}))
          {
            interrupted = true;
            return "interrupted (SIGINT/SIGTERM) while generating the packings";
          }
        for (const auto &r : runs)
          if (!r.started || r.exit_code != 0 || !fs::exists(r.directory + "/packing.h5"))
            return "the packing " + r.directory + " failed (exit code " + std::to_string(r.exit_code) +
                   "): " + Sweep::last_line(r.directory + "/run.log");
        return "";
      }

      C::Measurement
      operator()(const C::MicroParameters &p, const std::string &stage, const bool validation)
      {
        ++count;
        std::ostringstream name;
        name << "eval_" << std::setw(3) << std::setfill('0') << count << "_" << stage;
        const std::string dir = spec.output + "/" + name.str();
        directories.push_back(dir);
        last_directory = dir;
        const auto &seeds = validation ? spec.validation_seeds : spec.seeds;
        std::vector<Sweep::Run> runs;
        for (const auto seed : seeds)
          for (const bool tension : {false, true})
            {
              auto o = spec.fixed;
              for (const auto &m : material_overrides(p))
                o.push_back(m);
              if (validation)
                o.push_back("Packing/Seed=" + std::to_string(seed)); // generated, as a scene using material.prm does
              else
                {
                  o.push_back("Packing/Source=hdf5");
                  o.push_back("Packing/File=" + packing_file(seed));
                }
              runs.push_back(Sweep::Run{tension ? spec.tension_scene : spec.ucs_scene,
                                        dir + "/" + (tension ? "tension" : "ucs") + "_seed_" + std::to_string(seed),
                                        o});
            }
        C::Measurement m;
        m.ok = true;
        std::cout << "[" << count << "] " << stage << ": E_c " << num(p[C::modulus]) << " Pa, kappa "
                  << num(p[C::stiffness_ratio]) << ", sigma_c " << num(p[C::tensile_strength]) << " Pa, tau_c "
                  << num(p[C::shear_strength]) << " Pa, beta " << num(p[C::softening]) << " (" << runs.size()
                  << " runs)" << std::flush;
        const bool stopped = Sweep::run_processes(
          runs, jobs, exe, [](std::size_t) { return true; }, [](std::size_t) {});
        for (std::size_t i = 0; i < runs.size(); ++i)
          {
            const auto &r       = runs[i];
            const bool  tension = i % 2 == 1;
            std::string problem;
            if (!r.started || r.exit_code != 0 || !fs::exists(r.directory + "/summary.json"))
              problem = r.directory + ": exit code " + std::to_string(r.exit_code) + ": " +
                        Sweep::last_line(r.directory + "/run.log");
            else
              try
                {
                  const auto j = Scenes::read_json_file(r.directory + "/summary.json");
                  auto       get = [&](const char *key) {
                    if (!j.contains(key) || !j[key].is_number())
                      throw std::runtime_error(std::string(key) + " missing or not a finite number");
                    return j[key].get<double>();
                  };
                  if (!j.value("failed", false))
                    throw std::runtime_error("the specimen did not fail (Loading limits)");
                  if (tension)
                    m.per_seed[C::uts].push_back(get("peak_stress_Pa"));
                  else
                    {
                      m.per_seed[C::youngs_modulus].push_back(get("youngs_modulus_Pa"));
                      m.per_seed[C::poisson_ratio].push_back(get("poisson_ratio"));
                      m.per_seed[C::ucs].push_back(get("peak_stress_Pa"));
                    }
                }
              catch (const std::exception &e)
                {
                  problem = r.directory + "/summary.json: " + e.what();
                }
            if (!problem.empty())
              {
                m.ok = false;
                m.problem += (m.problem.empty() ? "" : "; ") + problem;
              }
          }
        if (stopped)
          {
            interrupted = true;
            m.ok        = false;
            m.problem   = "interrupted (SIGINT/SIGTERM)";
          }
        m.finish();
        if (m.ok)
          std::cout << ": E " << num(m.mean[C::youngs_modulus]) << " Pa, nu " << num(m.mean[C::poisson_ratio])
                    << ", UCS " << num(m.mean[C::ucs]) << " Pa, UTS " << num(m.mean[C::uts]) << " Pa" << std::endl;
        else
          std::cout << ": FAILED: " << m.problem << std::endl;
        return m;
      }
    };

    const char *
    status_name(const C::Outcome::Status s)
    {
      switch (s)
        {
          case C::Outcome::calibrated:
            return "calibrated";
          case C::Outcome::not_converged:
            return "not converged";
          case C::Outcome::refused:
            return "refused";
          default:
            return "failed";
        }
    }

    void
    write_history(const Spec &s, const C::Outcome &o, const std::vector<std::string> &dirs)
    {
      std::vector<std::string> columns{"iteration", "stage", "directory"};
      for (std::size_t k = 0; k < C::n_parameters; ++k)
        {
          std::string n = C::parameter_name(k);
          std::replace(n.begin(), n.end(), ' ', '_');
          columns.push_back(n);
        }
      for (std::size_t p = 0; p < C::n_properties; ++p)
        {
          columns.push_back(std::string(C::property_name(p)) + "_mean");
          columns.push_back(std::string(C::property_name(p)) + "_scatter");
          columns.push_back(std::string(C::property_name(p)) + "_target");
          columns.push_back(std::string(C::property_name(p)) + "_tolerance");
        }
      Scenes::CsvWriter out(s.output + "/history.csv", columns);
      auto              row = [&](const std::size_t index, const std::string &stage, const std::string &dir,
                     const C::MicroParameters &p, const C::Measurement &m) {
        out << std::to_string(index) << stage << fs::path(dir).filename().string();
        for (const double v : p)
          out << v;
        for (std::size_t q = 0; q < C::n_properties; ++q)
          out << m.mean[q] << m.scatter[q] << s.targets[q].value << s.targets[q].tolerance;
        out.end_row();
      };
      for (const auto &it : o.history)
        row(it.index, it.stage, it.index - 1 < dirs.size() ? dirs[it.index - 1] : "", it.parameters, it.measurement);
      if (o.validated)
        row(o.history.size() + 1, "validation", dirs.back(), o.best, o.validation);
    }

    void
    write_material(const Spec &s, const C::Outcome &o, const std::string &file)
    {
      std::ofstream out(file);
      const auto   &p = o.best;
      out << std::setprecision(10);
      out << "# Bonded material calibrated by `carneiro calibrate` (" << status_name(o.status) << ")\n"
          << "# targets: E " << s.targets[0].value << " Pa, nu " << s.targets[1].value << ", UCS "
          << s.targets[2].value << " Pa, UTS " << s.targets[3].value << " Pa\n"
          << "# achieved (mean of " << s.seeds.size() << " seeds): E " << o.best_measurement.mean[0] << " Pa, nu "
          << o.best_measurement.mean[1] << ", UCS " << o.best_measurement.mean[2] << " Pa, UTS "
          << o.best_measurement.mean[3] << " Pa\n"
          << "# specimens: " << s.ucs_scene << ", " << s.tension_scene << "; density, friction and the\n"
          << "# radius multiplier are those of these scenes, and the particle size too: keep them.\n"
          << "# Use: an `include /absolute/path/material.prm` line after the scene's own Material block\n"
          << "# (deal.II opens the file relative to the working directory), or the --set list:\n#  ";
      for (const auto &o2 : material_overrides(p))
        out << " --set '" << o2 << "'";
      out << "\nsubsection Material\n  subsection Contact\n    set Contact modulus = " << p[C::modulus]
          << "\n    set Stiffness ratio = " << p[C::stiffness_ratio] << "\n  end\n  subsection Bond\n"
          << "    set Modulus               = " << p[C::modulus] << "\n"
          << "    set Stiffness ratio       = " << p[C::stiffness_ratio] << "\n"
          << "    set Tensile strength      = " << p[C::tensile_strength] << "\n"
          << "    set Shear strength        = " << p[C::shear_strength] << "\n"
          << "    set Softening coefficient = " << p[C::softening] << "\n  end\nend\n";
    }

    nlohmann::ordered_json
    measurement_json(const C::Measurement &m)
    {
      nlohmann::ordered_json j = nlohmann::ordered_json::object();
      for (std::size_t p = 0; p < C::n_properties; ++p)
        {
          j[C::property_name(p)]["mean"]     = m.mean[p];
          j[C::property_name(p)]["scatter"]  = m.scatter[p];
          j[C::property_name(p)]["per_seed"] = m.per_seed[p];
        }
      return j;
    }

    nlohmann::ordered_json
    parameters_json(const C::MicroParameters &p)
    {
      nlohmann::ordered_json j = nlohmann::ordered_json::object();
      for (std::size_t k = 0; k < C::n_parameters; ++k)
        j[C::parameter_name(k)] = p[k];
      return j;
    }

    void
    write_summary(const Spec &s, const C::Outcome &o, const double cpu, const double wall)
    {
      Scenes::JsonSummary j;
      j.add("scene", "calibrate");
      j.add("dimension", static_cast<int>(s.dimension));
      j.add("status", status_name(o.status));
      j.add("reason", o.reason);
      nlohmann::ordered_json t = nlohmann::ordered_json::object();
      for (std::size_t p = 0; p < C::n_properties; ++p)
        t[C::property_name(p)] = {{"value", s.targets[p].value}, {"tolerance", s.targets[p].tolerance}};
      j.add("targets", t);
      j.add("seeds", std::vector<double>(s.seeds.begin(), s.seeds.end()));
      j.add("validation_seeds", std::vector<double>(s.validation_seeds.begin(), s.validation_seeds.end()));
      j.add("parameters", parameters_json(o.best));
      j.add("start", parameters_json(s.start));
      j.add("achieved", measurement_json(o.best_measurement));
      nlohmann::ordered_json rel = nlohmann::ordered_json::object();
      for (std::size_t p = 0; p < C::n_properties; ++p)
        rel[C::property_name(p)] = C::relative_error(o.best_measurement.mean[p], s.targets[p].value);
      j.add("achieved_relative_error", rel);
      if (o.status == C::Outcome::refused)
        {
          nlohmann::ordered_json c = nlohmann::ordered_json::object();
          for (std::size_t p = 0; p < C::n_properties; ++p)
            c[C::property_name(p)] = o.closest[p];
          j.add("closest_achievable", c);
        }
      j.add("validated", o.validated);
      if (o.validated)
        {
          j.add("validation", measurement_json(o.validation));
          j.add("validation_within_tolerance", C::within_tolerance(s.targets, o.validation));
        }
      j.add("iterations", o.history.size());
      std::size_t runs = 0;
      for (const auto &it : o.history)
        runs += it.measurement.per_seed[C::uts].size() + it.measurement.per_seed[C::ucs].size();
      j.add("specimen_runs", runs);
      j.add("cpu_time_s", cpu);
      j.add("wall_time_s", wall);
      j.write(s.output + "/summary.json");
    }

    void
    write_report(const Spec &s, const C::Outcome &o, const double cpu, const double wall, const bool plotted)
    {
      std::ofstream out(s.output + "/calibration.md");
      out << "# Calibration: " << status_name(o.status) << "\n\n";
      if (!o.reason.empty())
        out << "**" << o.reason << "**\n\n";
      out << o.history.size() << " evaluations (each: uniaxial compression and direct tension on seeds";
      for (const auto seed : s.seeds)
        out << " " << seed;
      out << "), CPU time " << num(cpu, 3) << " s, wall time " << num(wall, 3) << " s.\n\n"
          << "Specimens: `" << s.ucs_scene << "`, `" << s.tension_scene << "`";
      for (const auto &f : s.fixed)
        out << ", `" << f << "`";
      out << ".\n\n| property | target | tolerance | achieved (mean ± scatter, " << s.seeds.size()
          << " seeds) | error | validation (seeds";
      for (const auto seed : s.validation_seeds)
        out << " " << seed;
      out << ") |\n|---|---|---|---|---|---|\n";
      for (std::size_t p = 0; p < C::n_properties; ++p)
        {
          const auto &m = o.best_measurement;
          out << "| " << C::property_name(p) << " (" << C::property_unit(p) << ") | " << num(s.targets[p].value)
              << " | " << num(100. * s.targets[p].tolerance, 3) << " % | " << num(m.mean[p]) << " ± "
              << num(m.scatter[p], 2) << " | " << num(100. * C::relative_error(m.mean[p], s.targets[p].value), 3)
              << " % | " << (o.validated ? num(o.validation.mean[p]) : std::string("-")) << " |\n";
        }
      if (o.status == C::Outcome::refused)
        {
          out << "\nClosest achievable values:";
          for (std::size_t p = 0; p < C::n_properties; ++p)
            out << " " << C::property_name(p) << " = " << num(o.closest[p]) << ";";
          out << "\n";
        }
      out << "\n## Micro-parameters\n\n| parameter | start | bounds | result |\n|---|---|---|---|\n";
      for (std::size_t k = 0; k < C::n_parameters; ++k)
        out << "| " << C::parameter_name(k) << " | " << num(s.start[k]) << " | " << num(s.bounds[k].first) << " – "
            << num(s.bounds[k].second) << " | " << num(o.best[k], 6) << " |\n";
      out << "\n`material.prm` holds them as a Material block (include it with an absolute path, or use its "
             "--set list).\n\n## Iterations\n\n| # | stage | E | nu | UCS | UTS |\n|---|---|---|---|---|---|\n";
      for (const auto &it : o.history)
        {
          out << "| " << it.index << " | " << it.stage;
          for (std::size_t p = 0; p < C::n_properties; ++p)
            out << " | " << num(it.measurement.mean[p]);
          out << " |\n";
        }
      if (plotted)
        out << "\n![convergence](convergence.png)\n\n![stress-strain](stress_strain.png)\n";
    }

    bool
    plot(const Spec &s, const std::string &final_dir)
    {
      const std::string python = fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
      const std::string cmd    = python + " " + Apps::shell_quote(Apps::script_path("plot_calibration.py")) + " " +
                              Apps::shell_quote(s.output) + " " + Apps::shell_quote(final_dir);
      if (std::system(cmd.c_str()) != 0)
        {
          std::cout << "plots skipped: '" << cmd << "' failed (needs python3-matplotlib)\n";
          return false;
        }
      return true;
    }
  } // namespace

  int
  main(int argc, char **argv)
  {
    std::string file, output;
    int         jobs      = 1;
    const auto  more_help = [] {
      std::cout << "\nTARGETS.prm entries:\n";
      dealii::ParameterHandler prm;
      declare(prm);
      prm.print_parameters(std::cout, dealii::ParameterHandler::Text);
    };
    if (const int code = Sweep::parse_pool_command_line(argc, argv, "targets file", usage, more_help, file, output, jobs);
        code >= 0)
      return code;
    Spec s;
    try
      {
        s = read_spec(file, output);
        Scenes::ensure_output_directory(s.output);
      }
    catch (const std::exception &e)
      {
        std::cerr << "carneiro calibrate: bad input: " << DEM::readable_message(e.what()) << std::endl;
        return 1;
      }
    std::cout << "calibrate: E " << num(s.targets[0].value) << " Pa, nu " << num(s.targets[1].value) << ", UCS "
              << num(s.targets[2].value) << " Pa, UTS " << num(s.targets[3].value) << " Pa on " << s.seeds.size()
              << " seed(s), " << jobs << " run(s) at once, into " << s.output << "/" << std::endl;
    if (s.seeds.size() < 3)
      std::cout << "calibrate: warning: " << s.seeds.size() << " seed(s), fewer than the 3 a calibration needs"
                << (s.seeds.size() == 1 ? ": the seed-to-seed scatter is not measured" : "") << std::endl;
    const auto   wall0 = std::chrono::steady_clock::now();
    const double cpu0  = cpu_seconds();
    Runner       runner{s, jobs, Sweep::self_executable()};
    if (const std::string problem = runner.make_packings(s.start); !problem.empty())
      {
        std::cerr << "carneiro calibrate: " << problem << std::endl;
        return 2;
      }
    const auto   outcome = C::calibrate(s.targets, s.bounds, s.start, s.settings,
                                      [&](const C::MicroParameters &p, const std::string &stage, const bool v) {
                                        return runner(p, stage, v);
                                      });
    const double cpu  = cpu_seconds() - cpu0;
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    try
      {
        write_history(s, outcome, runner.directories);
        write_material(s, outcome, s.output + "/material.prm");
        // the final curves: the best set's evaluation (the last search evaluation when calibrated)
        std::string final_dir;
        for (std::size_t i = 0; i < outcome.history.size(); ++i)
          if (outcome.history[i].parameters == outcome.best && i < runner.directories.size())
            final_dir = runner.directories[i];
        const bool plotted = !final_dir.empty() && plot(s, final_dir);
        write_report(s, outcome, cpu, wall, plotted);
        write_summary(s, outcome, cpu, wall);
      }
    catch (const std::exception &e)
      {
        std::cerr << "carneiro calibrate: cannot write the output: " << e.what() << std::endl;
        return 2;
      }
    std::cout << "calibrate: " << status_name(outcome.status) << " after " << outcome.history.size()
              << " evaluations, CPU " << num(cpu, 3) << " s";
    if (!outcome.reason.empty())
      std::cout << ": " << outcome.reason;
    std::cout << "\n  result: " << s.output << "/material.prm, calibration.md, summary.json" << std::endl;
    if (outcome.validated)
      {
        std::cout << "  validation (seeds not searched):";
        for (std::size_t p = 0; p < C::n_properties; ++p)
          std::cout << " " << C::property_name(p) << " " << num(outcome.validation.mean[p]);
        std::cout << (C::within_tolerance(s.targets, outcome.validation) ? " (within tolerance)" :
                                                                           " (outside tolerance)")
                  << std::endl;
      }
    switch (outcome.status)
      {
        case C::Outcome::calibrated:
          return 0;
        case C::Outcome::refused:
          return 3;
        default:
          return 2;
      }
  }
} // namespace Calibrate
