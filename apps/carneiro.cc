/**
 * carneiro — simulator of the Brazilian test on bonded-particle disks.
 *
 *   carneiro SCENE.prm [--output DIR] [--set Section/Entry=value]... [--threads N]
 *   carneiro sweep SWEEP.prm [--jobs N] [--output DIR]   variants of a scene (apps/sweep.h)
 *   carneiro --print-parameters     every entry with its documentation and range
 *   carneiro --help | --version
 *
 * Exit codes: 0 success; 1 bad input (nothing run); 2 the run failed, or was
 * interrupted by SIGINT/SIGTERM (checkpoint written; --resume DIR continues it).
 */
#include "scenes.h"
#include "sweep.h"

#include <coupling/brazilian_test.h>
#include <coupling/build_info.h>
#include <coupling/scene_output.h>
#include <coupling/mpi_ranks.h>

#include <deal.II/base/exceptions.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>

#include <omp.h>

#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

namespace
{
  const char *usage =
    "Usage: carneiro SCENE.prm [options]\n"
    "       carneiro sweep SWEEP.prm [--jobs N] [--output DIR]   run variants of a scene as separate\n"
    "                                processes and collect them into DIR/sweep.csv (carneiro sweep --help)\n"
    "  --output DIR                  output directory (overrides Output/Directory)\n"
    "  --set Section/Entry=value     override an entry of the file (repeatable)\n"
    "  --threads N                   threads for the particle loops (default: all cores)\n"
    "  --resume DIR                  continue the run in DIR from its checkpoint (DIR/parameters.prm\n"
    "                                and DIR/checkpoint.h5; --set may change e.g. Loading/Maximum steps;\n"
    "                                no parameter file and no --output: the run stays in DIR)\n"
    "  --print-parameters            print every entry with its documentation and allowed values\n"
    "  --help, -h                    this text\n"
    "  --version                     version, commit, build type, compiler and threads\n"
    "Exit codes: 0 success, 1 bad input (nothing run), 2 the run failed or was interrupted (SIGINT or\n"
    "SIGTERM: it writes a checkpoint; continue with --resume DIR).\n";

  /** Set by SIGINT/SIGTERM: the run writes a checkpoint and stops. */
  volatile std::sig_atomic_t stop_requested = 0;

  extern "C" void
  on_stop_signal(int)
  {
    stop_requested = 1;
  }

  template <int dim>
  int
  run_brazilian(const Coupling::BrazilianParameters &p, const std::string &resume_from)
  {
    Coupling::BrazilianTest<dim> scene(p);
    scene.set_interrupt_check([]() { return stop_requested != 0; });
    const auto r = scene.run(resume_from);
    std::cout << "Brazilian test (" << dim << "D): " << r.n_particles << " particles, " << r.n_bonds << " bonds\n"
              << "  failure load         " << r.peak_load << " N (" << r.failure_load_rule << ")\n"
              << "  global maximum load  " << r.global_peak_load << " N\n"
              << "  nominal strength     " << r.nominal_strength / 1e6 << " MPa (2P/(pi D t))\n"
              << "  displacement at peak " << r.displacement_at_peak * 1e6 << " um\n"
              << "  broken bonds         " << r.broken_at_peak << " at peak, " << r.broken_at_end << " at end\n"
              << "  failed               " << (r.failed ? "yes" : "no (stopped by a limit)") << "\n"
              << "  failure scenario     " << r.failure_scenario << " (see summary.json)\n"
              << "  stopped              " << r.stop_reason << "\n"
              << "  valid                " << (r.valid ? "yes" : "NO: see the warnings above (summary.json validity_reasons)")
              << "\n"
              << "  steps                " << r.steps << " (dt = " << r.time_step << " s)\n"
              << "  packing              porosity " << r.packing.porosity << ", mean coordination "
              << r.packing.mean_coordination << ", floaters " << r.packing.floater_fraction << ", "
              << r.packing.steps << " genesis steps\n"
              << "  wall time            " << r.genesis_wall_time << " s genesis, " << r.wall_time
              << " s loading\n"
              << "  energy balance error " << r.energy_balance_error << "\n"
              << "  output               " << p.output_directory << "/\n"
              << "  wall time by part:\n";
    for (const auto &t : r.timings)
      std::cout << "    " << std::left << std::setw(38) << t.first << std::right << std::setw(10)
                << std::setprecision(3) << std::fixed << t.second << " s\n"
                << std::defaultfloat;
    if (p.plots && Coupling::is_output_rank())
      Apps::make_plots(p.output_directory);
    return 0;
  }
} // namespace

int
main(int argc, char **argv)
{
  dealii::deal_II_exceptions::disable_abort_on_exception();
  dealii::deal_II_exceptions::suppress_stacktrace_in_exceptions();
  if (argc > 1 && std::string(argv[1]) == "sweep")
    return Sweep::main(argc, argv);
  // MPI starts after the command line and the parameters are read: a refusal
  // of bad input then costs no MPI start-up (about 1 s of a singleton
  // launch), and it needs no communication (every rank parses the same file)
  std::optional<dealii::Utilities::MPI::MPI_InitFinalize> mpi;
  std::string              file, output, resume;
  std::vector<std::string> sets;
  int                      threads = 0;
  bool                     print   = false;
  for (int i = 1; i < argc; ++i)
    {
      const std::string a = argv[i];
      auto              next = [&]() -> std::string {
        if (i + 1 >= argc)
          {
            std::cerr << "carneiro: option " << a << " needs a value\n" << usage;
            std::exit(1);
          }
        return argv[++i];
      };
      if (a == "--help" || a == "-h")
        {
          std::cout << usage;
          return 0;
        }
      else if (a == "--version")
        {
          const auto &b = Coupling::build_info();
          std::cout << "carneiro " << b.version << "\ncommit " << b.commit << "\nbuild type " << b.build_type
                    << "\ncompiler " << b.compiler << "\nthreads " << Coupling::thread_count()
                    << " (OpenMP; --threads N or OMP_NUM_THREADS sets it)\n";
          return 0;
        }
      else if (a == "--print-parameters")
        print = true;
      else if (a == "--output")
        output = next();
      else if (a == "--resume")
        resume = next();
      else if (a == "--set")
        sets.push_back(next());
      else if (a == "--threads")
        {
          const std::string v = next();
          threads             = Sweep::positive_integer(v);
          if (threads < 1)
            {
              std::cerr << "carneiro: --threads " << v << ": expected a positive integer\n";
              return 1;
            }
        }
      else if (!a.empty() && a[0] == '-')
        {
          std::cerr << "carneiro: unknown option " << a << "\n" << usage;
          return 1;
        }
      else if (file.empty())
        file = a;
      else
        {
          std::cerr << "carneiro: more than one parameter file given (" << file << ", " << a << ")\n";
          return 1;
        }
    }

  dealii::ParameterHandler prm;
  Coupling::declare_scene_parameters(prm);
  if (print)
    {
      prm.print_parameters(std::cout, dealii::ParameterHandler::OutputStyle(dealii::ParameterHandler::Description |
                                                                               dealii::ParameterHandler::KeepDeclarationOrder));
      return 0;
    }
  if (!resume.empty())
    {
      if (!file.empty() || !output.empty())
        {
          std::cerr << "carneiro: --resume DIR takes the parameters and the output directory from DIR; "
                       "give no parameter file and no --output\n";
          return 1;
        }
      if (!std::filesystem::is_directory(resume))
        {
          std::cerr << "carneiro: --resume " << resume
                    << ": no such directory (give the output directory of the interrupted run)\n";
          return 1;
        }
      file   = resume + "/parameters.prm";
      output = resume;
    }
  if (file.empty())
    {
      std::cerr << "carneiro: no parameter file given\n" << usage;
      return 1;
    }

  Coupling::BrazilianParameters p;
  std::unique_ptr<Apps::Scene>  other_scene; // every scene but brazilian (apps/scenes.h)
  try
    {
      std::ifstream in(file);
      AssertThrow(in.good(), dealii::ExcMessage("Cannot open the parameter file '" + file + "'."));
      prm.parse_input(in, file);
      // every malformed --set is reported, not just the first
      std::vector<std::string> refused;
      for (const auto &s : sets)
        try
          {
            Coupling::set_parameter(prm, s);
          }
        catch (const std::exception &e)
          {
            refused.push_back(Coupling::readable_message(e.what()));
          }
      if (!refused.empty())
        {
          for (const auto &r : refused)
            std::cerr << "carneiro: bad input: " << r << std::endl;
          return 1;
        }
      if (!output.empty())
        {
          prm.enter_subsection("Output");
          prm.set("Directory", output);
          prm.leave_subsection();
        }
      const std::string scene = prm.get("Scene");
      if (scene == "brazilian")
        p.parse(prm);
      else
        {
          other_scene = Apps::make_scene(prm, scene);
          AssertThrow(resume.empty() || other_scene->resumable(),
                      dealii::ExcMessage("--resume: Scene = " + scene +
                                         " writes no checkpoints (a short relaxation or generation); run it again "
                                         "instead."));
          p.output_directory = other_scene->output_directory();
        }
    }
  catch (const std::exception &e)
    {
      std::cerr << "carneiro: bad input: " << Coupling::readable_message(e.what()) << std::endl;
      return 1;
    }
  // MPI for every FE part (FEM::ElasticSolid's distributed mesh); under mpirun
  // only rank 0 prints (the DEM is replicated, coupling/mpi_ranks.h)
  mpi.emplace(argc, argv, 1);
  if (!Coupling::is_output_rank())
    std::cout.rdbuf(nullptr);
  if (threads > 0)
    omp_set_num_threads(threads);

  try
    {
      if (Coupling::is_output_rank())
        {
          std::error_code ec;
          std::filesystem::create_directories(p.output_directory, ec);
          std::ofstream used(p.output_directory + "/parameters.prm");
          if (!used.good())
            {
              std::cerr << "carneiro: bad input: Output/Directory = '" << p.output_directory
                        << "' is not writable; choose a writable directory." << std::endl;
              if (Coupling::n_mpi_ranks() > 1) // the other ranks would wait for rank 0
                MPI_Abort(MPI_COMM_WORLD, 1);
              return 1;
            }
          // the values used, defaults included
          prm.print_parameters(used, dealii::ParameterHandler::PRM);
          used.close();
        }
      std::signal(SIGINT, on_stop_signal);
      std::signal(SIGTERM, on_stop_signal);
      const std::string checkpoint = resume.empty() ? std::string() : Coupling::checkpoint_file(resume);
      if (other_scene)
        return other_scene->run([]() { return stop_requested != 0; }, checkpoint);
      return p.dimension == 2 ? run_brazilian<2>(p, checkpoint) : run_brazilian<3>(p, checkpoint);
    }
  catch (const Coupling::RunFailed &e)
    {
      std::cerr << "carneiro: the run failed: " << Coupling::readable_message(e.what()) << std::endl;
      return 2;
    }
  catch (const std::exception &e)
    {
      // problems found while setting up (files, packing, ranges): nothing was run
      std::cerr << "carneiro: bad input: " << Coupling::readable_message(e.what()) << std::endl;
      return 1;
    }
}
