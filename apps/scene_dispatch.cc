#include "scene_dispatch.h"

#include "run_record.h"

#include <apps/scenes/calibration_scene.h>
#include <apps/scenes/elastic_verification_scene.h>
#include <dem/mpi_ranks.h>
#include <apps/scenes/packing_scene.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>

namespace Apps
{
  void
  make_plots(const std::string &dir)
  {
    // Debian's python3 has python3-matplotlib (a python3 earlier on PATH may not)
    const std::string python = std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
    const std::string cmd    = python + " " + shell_quote(script_path("plot_results.py")) + " " + shell_quote(dir);
    if (run_and_print(cmd) != 0)
      std::cout << "  plots skipped: '" << cmd << "' failed (needs python3-matplotlib)\n";
  }

  namespace
  {
    class CalibrationScene : public Scene
    {
    public:
      CalibrationScene(dealii::ParameterHandler &prm, const std::string &name)
      {
        p.parse(prm, name);
        directory = p.shared.output_directory;
        name_     = name;
      }
      int
      run(const std::function<bool()> &interrupted, const std::string &resume_from) override
      {
        DEM::require_one_rank("Scene = " + name_);
        return p.shared.dimension == 2 ? run_dim<2>(interrupted, resume_from) : run_dim<3>(interrupted, resume_from);
      }
      bool
      resumable() const override
      {
        return true;
      }

    private:
      template <int dim>
      int
      run_dim(const std::function<bool()> &interrupted, const std::string &resume_from)
      {
        Scenes::CalibrationScene<dim> test(p);
        test.set_interrupt_check(interrupted);
        const auto r   = test.run(resume_from);
        const bool ucs = p.test == Scenes::CalibrationParameters::Test::uniaxial_compression;
        std::cout << (ucs ? "Uniaxial compression" : "Direct tension") << " (" << dim << "D): " << r.n_particles
                  << " particles, " << r.n_bonds << " bonds, specimen " << r.width * 1e3 << " x "
                  << r.height * 1e3 << " mm\n"
                  << "  " << (ucs ? "UCS" : "UTS") << "                  " << r.peak_stress / 1e6 << " MPa at strain "
                  << r.strain_at_peak << "\n"
                  << "  Young's modulus      " << r.youngs_modulus_tangent / 1e9 << " GPa (tangent 10-50 %), "
                  << r.youngs_modulus_secant / 1e9 << " GPa (secant 50 %), " << r.youngs_modulus_internal / 1e9
                  << " GPa (internal)\n"
                  << "  Poisson's ratio      " << r.poisson_ratio << "\n"
                  << "  broken bonds         " << r.broken_at_peak << " at peak, " << r.broken_at_end << " at end\n"
                  << "  failed               " << (r.failed ? "yes" : "no (stopped by a limit)") << "\n"
                  << "  steps                " << r.steps << " (dt = " << r.time_step << " s), wall time "
                  << r.genesis_wall_time << " s genesis, " << r.wall_time << " s loading\n"
                  << "  energy balance error " << r.energy_balance_error << "\n"
                  << "  output               " << p.shared.output_directory << "/\n";
        if (p.shared.plots)
          make_plots(p.shared.output_directory);
        return 0;
      }
      Scenes::CalibrationParameters p;
      std::string                     name_; ///< the Scene entry
    };

    class VerificationScene : public Scene
    {
    public:
      explicit VerificationScene(dealii::ParameterHandler &prm)
      {
        p.parse(prm);
        directory = p.shared.output_directory;
      }
      int
      run(const std::function<bool()> &interrupted, const std::string &) override
      {
        // the FE solid lives on MPI_COMM_WORLD, initialised by main(); Model = FE runs on any number of ranks
        Scenes::ElasticVerification scene(p);
        scene.set_interrupt_check(interrupted);
        const auto                    r = scene.run();
        std::cout << "Elastic verification (Hondros, alpha = " << p.half_angle << " rad, p = " << p.arc_pressure / 1e6
                  << " MPa), "
                  << (p.model == Scenes::ElasticVerificationParameters::Model::fe     ? "FE" :
                      p.model == Scenes::ElasticVerificationParameters::Model::hybrid ? "hybrid" :
                                                                                          "DEM")
                  << ": " << r.n_fe_dofs << " FE DoFs, " << r.n_particles << " particles\n"
                  << "  max |error|/sigma0, rho <= 0.5: loaded diameter " << r.max_error_loaded
                  << ", horizontal diameter " << r.max_error_horizontal << "\n"
                  << "  max |error|/sigma0, all points: loaded diameter " << r.max_error_loaded_all
                  << ", horizontal diameter " << r.max_error_horizontal_all << "\n"
                  << "  output               " << p.shared.output_directory << "/\n";
        if (!r.equilibrium)
          std::cerr << "Warning: the relaxation stopped at Elastic verification/DEM/Maximum steps = " << p.max_steps
                    << " before equilibrium (kinetic/stored energy " << r.kinetic_over_stored
                    << " > Equilibrium tolerance " << p.equilibrium_tolerance
                    << "): the stresses above are not static; raise Maximum steps (summary.json: "
                       "equilibrium_reached = false)."
                    << std::endl;
        if (p.shared.plots && DEM::is_output_rank())
          make_plots(p.shared.output_directory);
        return 0;
      }

    private:
      Scenes::ElasticVerificationParameters p;
    };

    class PackingScene : public Scene
    {
    public:
      explicit PackingScene(dealii::ParameterHandler &prm)
      {
        p.parse(prm);
        directory = p.shared.output_directory;
      }
      int
      run(const std::function<bool()> &, const std::string &) override
      {
        DEM::require_one_rank("Scene = packing");
        const auto r = p.shared.dimension == 2 ? Scenes::run_packing_scene<2>(p) : Scenes::run_packing_scene<3>(p);
        std::cout << "Packing (" << p.shared.dimension << "D, " << p.specimen.shape_name() << "): " << r.n_particles
                  << " particles, " << r.n_bonds << " bonds, porosity " << r.porosity << ", mean coordination "
                  << r.mean_coordination << ", floaters " << r.floater_fraction << "\n"
                  << "  saved to             " << p.packing_file << (p.text_file.empty() ? "" : " and " + p.text_file)
                  << "\n";
        return 0;
      }

    private:
      Scenes::PackingSceneParameters p;
    };
  } // namespace

  std::unique_ptr<Scene>
  make_scene(dealii::ParameterHandler &prm, const std::string &name)
  {
    if (name == "uniaxial compression" || name == "direct tension")
      return std::make_unique<CalibrationScene>(prm, name);
    if (name == "elastic verification")
      return std::make_unique<VerificationScene>(prm);
    return std::make_unique<PackingScene>(prm);
  }
} // namespace Apps
