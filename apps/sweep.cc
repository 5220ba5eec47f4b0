/**
 * @file sweep.cc
 * `carneiro sweep`: variants of a base scene as separate processes (see sweep.h).
 */
#include "sweep.h"

#include "run_record.h"

#include <apps/scenes/brazilian_scene.h>
#include <apps/scenes/output/scene_output.h>

#include <deal.II/base/exceptions.h>
#include <deal.II/base/parameter_handler.h>

#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <functional>
#include <vector>

extern char **environ;

namespace Sweep
{
  namespace
  {
    namespace fs = std::filesystem;

    const char *usage =
      "Usage: carneiro sweep SWEEP.prm [--jobs N] [--output DIR]\n"
      "  --jobs N       variants run at once (default 1; each runs with --threads 1)\n"
      "  --output DIR   sweep output directory (overrides 'Output directory' of SWEEP.prm)\n"
      "  --help, -h     this text\n"
      "Exit codes: 0 all variants succeeded, 1 bad input (nothing run), 2 some variant failed or the\n"
      "sweep was interrupted (SIGINT/SIGTERM: the running variants write checkpoints; the same command\n"
      "again resumes them, runs the rest and skips the finished ones whose parameters are unchanged).\n";

    /** Set by SIGINT/SIGTERM: the sweep passes the signal on to its running variants and stops. */
    volatile std::sig_atomic_t stop_signal = 0;

    extern "C" void
    on_sweep_stop_signal(int signal)
    {
      stop_signal = signal;
    }

    /** Thrown for problems in the sweep file; the message is shown as is. */
    struct BadSweep : std::runtime_error
    {
      using std::runtime_error::runtime_error;
    };

    std::string
    trim(const std::string &s)
    {
      const auto b = s.find_first_not_of(" \t\r\n");
      if (b == std::string::npos)
        return "";
      const auto e = s.find_last_not_of(" \t\r\n");
      return s.substr(b, e - b + 1);
    }

    std::vector<std::string>
    split(const std::string &s, char sep)
    {
      std::vector<std::string> out;
      std::size_t              start = 0, pos;
      while ((pos = s.find(sep, start)) != std::string::npos)
        {
          out.push_back(trim(s.substr(start, pos - start)));
          start = pos + 1;
        }
      out.push_back(trim(s.substr(start)));
      return out;
    }

    struct Variable
    {
      std::string              name; ///< "Variable N"
      std::string              path; ///< Section/Entry
      std::vector<std::string> values;
    };

    struct Variant
    {
      std::string              name;   ///< variant_NNN
      std::vector<std::string> values;  ///< one per variable
      std::string              status;  ///< ok, failed, bad summary, interrupted, not run
      std::string              problem; ///< why the status is not ok (empty when ok)
      std::vector<std::string> summary; ///< the summary_keys cells (read when the run ended ok)
      bool                     skipped   = false;
      bool                     resume    = false; ///< continue from the checkpoint of an interrupted run
      int                      exit_code = 0;
    };

    struct SweepSpec
    {
      std::string              base_scene; ///< absolute
      std::string              output;     ///< absolute
      bool                     grid = true;
      std::vector<std::string> fixed; ///< Section/Entry=value
      std::vector<Variable>    variables;
      std::vector<Variant>     variants;
      std::string              scene = "brazilian"; ///< the Scene entry of the base file (validate())
    };

    void
    declare(dealii::ParameterHandler &prm)
    {
      using namespace dealii::Patterns;
      prm.declare_entry("Base scene", "", FileName(), "Scene parameter file; relative paths are relative to the sweep file.");
      prm.declare_entry("Output directory", "sweep_out", FileName(),
                        "Sweep output: one variant_NNN directory per variant, sweep.csv, sweep.png.");
      prm.declare_entry("Mode", "grid", Selection("grid|list"),
                        "grid: every combination of the variables' values; list: the i-th values of every "
                        "variable together (all lists the same length).");
      prm.declare_entry("Fixed", "", Anything(),
                        "Overrides for every variant, 'Section/Entry=value' separated by semicolons.");
      prm.enter_subsection("Variables");
      for (unsigned int i = 1; i <= max_variables; ++i)
        prm.declare_entry("Variable " + std::to_string(i), "", Anything(),
                          "'Section/Entry: value, value, ...' (empty: unused).");
      prm.leave_subsection();
    }

    /** Read the sweep file and build the list of variants (not yet checked against the scene). */
    SweepSpec
    read_spec(const std::string &file, const std::string &output_override)
    {
      dealii::ParameterHandler prm;
      declare(prm);
      std::ifstream in(file);
      if (!in.good())
        throw BadSweep("cannot open the sweep file '" + file + "'.");
      try
        {
          prm.parse_input(in, file);
        }
      catch (const std::exception &e)
        {
          throw BadSweep(DEM::readable_message(e.what()));
        }

      SweepSpec         s;
      const std::string base = prm.get("Base scene");
      if (base.empty())
        throw BadSweep("'Base scene' is empty: give the scene parameter file to vary.");
      fs::path base_path(base);
      if (base_path.is_relative())
        base_path = fs::absolute(file).parent_path() / base_path;
      s.base_scene = base_path.lexically_normal().string();
      if (!fs::is_regular_file(s.base_scene))
        throw BadSweep("Base scene = '" + base + "': no such file (" + s.base_scene + ").");
      s.output = fs::absolute(output_override.empty() ? prm.get("Output directory") : output_override)
                   .lexically_normal()
                   .string();
      s.grid = prm.get("Mode") == "grid";
      for (const auto &f : split(prm.get("Fixed"), ';'))
        if (!f.empty())
          {
            if (f.find('=') == std::string::npos)
              throw BadSweep("Fixed: '" + f + "': expected Section/Entry=value.");
            s.fixed.push_back(f);
          }

      prm.enter_subsection("Variables");
      for (unsigned int i = 1; i <= max_variables; ++i)
        {
          const std::string name = "Variable " + std::to_string(i);
          const std::string text = trim(prm.get(name));
          if (text.empty())
            continue;
          const auto colon = text.find(':');
          if (colon == std::string::npos || trim(text.substr(0, colon)).empty())
            throw BadSweep(name + " = '" + text + "': expected 'Section/Entry: value, value, ...'.");
          Variable v{name, trim(text.substr(0, colon)), split(text.substr(colon + 1), ',')};
          for (const auto &value : v.values)
            if (value.empty())
              throw BadSweep(name + " (" + v.path + "): empty value in '" + text + "'.");
          for (const auto &other : s.variables)
            if (other.path == v.path)
              throw BadSweep(name + " and " + other.name + " both vary " + v.path + ".");
          s.variables.push_back(v);
        }
      prm.leave_subsection();
      if (s.variables.empty())
        throw BadSweep("no variables: set at least 'Variable 1' in subsection Variables.");

      std::vector<std::vector<std::string>> rows;
      if (s.grid)
        {
          rows.push_back({});
          for (const auto &v : s.variables)
            {
              std::vector<std::vector<std::string>> next;
              for (const auto &r : rows)
                for (const auto &value : v.values)
                  {
                    auto row = r;
                    row.push_back(value);
                    next.push_back(row);
                  }
              rows = next;
            }
        }
      else
        {
          const std::size_t n = s.variables.front().values.size();
          for (const auto &v : s.variables)
            if (v.values.size() != n)
              throw BadSweep("Mode = list: " + v.name + " (" + v.path + ") has " + std::to_string(v.values.size()) +
                             " values, " + s.variables.front().name + " has " + std::to_string(n) +
                             "; every list must have the same length.");
          for (std::size_t i = 0; i < n; ++i)
            {
              std::vector<std::string> row;
              for (const auto &v : s.variables)
                row.push_back(v.values[i]);
              rows.push_back(row);
            }
        }
      for (std::size_t i = 0; i < rows.size(); ++i)
        {
          std::ostringstream name;
          name << "variant_" << std::setw(3) << std::setfill('0') << i + 1;
          s.variants.push_back(Variant{name.str(), rows[i], "", "", {}, false, false, 0});
        }
      return s;
    }

    /** The overrides of variant @p v: the fixed ones, then its variables. */
    std::vector<std::string>
    overrides(const SweepSpec &s, const Variant &v)
    {
      std::vector<std::string> o = s.fixed;
      for (std::size_t k = 0; k < s.variables.size(); ++k)
        o.push_back(s.variables[k].path + "=" + v.values[k]);
      return o;
    }

    /** Parse the base scene with @p sets applied (and an Accuracy preset, as carneiro applies it);
     *  throws with a readable message.  @return its Scene entry. */
    std::string
    check_scene(const std::string &base, const std::vector<std::string> &sets)
    {
      dealii::ParameterHandler prm;
      Scenes::declare_scene_parameters(prm);
      for (int pass = 0; pass < 2; ++pass)
        {
          std::ifstream in(base);
          prm.parse_input(in, base);
          for (const auto &a : sets)
            Scenes::set_parameter(prm, a);
          if (pass == 1 || !Scenes::apply_accuracy_preset(prm))
            break;
        }
      Scenes::BrazilianParameters p;
      p.parse(prm);
      return prm.get("Scene");
    }

    /** Check everything before running: the base scene with the fixed
     *  overrides, every value of every variable alone, and every variant. */
    void
    validate(SweepSpec &s)
    {
      try
        {
          s.scene = check_scene(s.base_scene, s.fixed);
        }
      catch (const std::exception &e)
        {
          throw BadSweep("the base scene " + s.base_scene + " with the Fixed overrides: " +
                         DEM::readable_message(e.what()));
        }
      for (const auto &v : s.variables)
        for (const auto &value : v.values)
          try
            {
              auto sets = s.fixed;
              sets.push_back(v.path + "=" + value);
              check_scene(s.base_scene, sets);
            }
          catch (const std::exception &e)
            {
              throw BadSweep(v.name + " = " + v.path + ": value '" + value +
                             "' is not allowed: " + DEM::readable_message(e.what()));
            }
      for (const auto &variant : s.variants)
        try
          {
            const std::string scene = check_scene(s.base_scene, overrides(s, variant));
            if (scene != s.scene)
              throw BadSweep("Scene = " + scene + " differs from the base scene's " + s.scene +
                             ": a sweep runs one scene (its sweep.csv has that scene's columns); make one sweep "
                             "per scene.");
          }
        catch (const std::exception &e)
          {
            std::string which;
            for (std::size_t k = 0; k < s.variables.size(); ++k)
              which += (k ? ", " : "") + s.variables[k].path + "=" + variant.values[k];
            throw BadSweep(variant.name + " (" + which + ") is not a valid scene: " +
                           DEM::readable_message(e.what()));
          }
    }

    /** The whole parameter set variant @p v runs with: the base scene as parsed
     *  now, its overrides and its output directory, printed as carneiro writes
     *  it into the variant's parameters.prm (defaults included). */
    std::string
    resolved_parameters(const SweepSpec &s, const Variant &v)
    {
      dealii::ParameterHandler prm;
      Scenes::declare_scene_parameters(prm);
      std::ifstream in(s.base_scene);
      prm.parse_input(in, s.base_scene);
      for (const auto &a : overrides(s, v))
        Scenes::set_parameter(prm, a);
      prm.enter_subsection("Output");
      prm.set("Directory", s.output + "/" + v.name);
      prm.leave_subsection();
      std::ostringstream out;
      prm.print_parameters(out, dealii::ParameterHandler::PRM);
      return out.str();
    }

    /** The entries (Section/Entry = value) of a printed parameter file. */
    std::map<std::string, std::string>
    entries(const std::string &text)
    {
      std::map<std::string, std::string> m;
      std::vector<std::string>           sections;
      std::istringstream                 in(text);
      std::string                        line;
      while (std::getline(in, line))
        {
          line = trim(line.substr(0, line.find('#')));
          if (line.rfind("subsection ", 0) == 0)
            sections.push_back(trim(line.substr(11)));
          else if (line == "end" && !sections.empty())
            sections.pop_back();
          else if (line.rfind("set ", 0) == 0 && line.find('=') != std::string::npos)
            {
              std::string path;
              for (const auto &section : sections)
                path += section + "/";
              const auto eq = line.find('=');
              m[path + trim(line.substr(4, eq - 4))] = trim(line.substr(eq + 1));
            }
        }
      return m;
    }

    /** The entries that differ between two printed parameter files, "Section/Entry: old -> new; ...". */
    std::string
    changed_entries(const std::string &before, const std::string &now)
    {
      const auto  a = entries(before), b = entries(now);
      std::string out;
      auto        add = [&](const std::string &path, const std::string &x, const std::string &y) {
        out += (out.empty() ? "" : "; ") + path + ": " + (x.empty() ? "(empty)" : x) + " -> " +
               (y.empty() ? "(empty)" : y);
      };
      for (const auto &[path, value] : b)
        {
          const auto it = a.find(path);
          if (it == a.end())
            add(path, "(absent)", value);
          else if (it->second != value)
            add(path, it->second, value);
        }
      for (const auto &[path, value] : a)
        if (b.find(path) == b.end())
          add(path, value, "(absent)");
      return out.empty() ? "the printed parameter file differs in its comments or layout" : out;
    }

    /** What a restart finds of an earlier run of a variant. */
    struct Earlier
    {
      enum Kind
      {
        none,      ///< no earlier run (or one that left neither summary nor checkpoint): run it
        finished,  ///< summary.json, the same parameters: skipped
        resumable, ///< a checkpoint and no summary.json, the same parameters: continued with --resume
        changed    ///< the parameters differ: run again from the start
      } kind = none;
      std::string what; ///< for changed: the entries that differ
    };

    /** A restarted sweep compares the whole resolved parameter set (the base
     *  scene's content, Fixed, the variables' values, the defaults) with the
     *  parameters.prm the variant's earlier run wrote, not only the overrides:
     *  an edited base scene or a changed value is not taken for finished. */
    Earlier
    earlier_run(const SweepSpec &s, const Variant &v)
    {
      const std::string dir = s.output + "/" + v.name;
      if (!fs::exists(dir + "/parameters.prm"))
        return {};
      std::ifstream      in(dir + "/parameters.prm");
      std::ostringstream text;
      text << in.rdbuf();
      const std::string now = resolved_parameters(s, v);
      if (text.str() != now)
        return {Earlier::changed, changed_entries(text.str(), now)};
      if (fs::exists(dir + "/summary.json"))
        return {Earlier::finished, ""};
      if (fs::exists(Scenes::checkpoint_file(dir)))
        return {Earlier::resumable, ""};
      return {};
    }

    /** The columns taken from summary.json and the JSON type each must have. */
    enum class Type
    {
      number,
      string,
      boolean
    };
    using SummaryKeys = std::vector<std::pair<std::string, Type>>;

    /** The columns of sweep.csv for the scene the base file runs (its Scene entry): each scene
     *  writes its own summary.json, and a key another scene writes is not missing from it. */
    const SummaryKeys &
    summary_keys_for(const std::string &scene)
    {
      static const SummaryKeys brazilian = {{"n_particles", Type::number},
                                            {"peak_load_N", Type::number},
                                            {"nominal_strength_Pa", Type::number},
                                            {"platen_displacement_at_peak_m", Type::number},
                                            {"failure_scenario", Type::string},
                                            {"failed", Type::boolean},
                                            {"valid", Type::boolean},
                                            {"wall_time_s", Type::number}};
      static const SummaryKeys uniaxial = {{"n_particles", Type::number},   {"peak_load_N", Type::number},
                                           {"peak_stress_Pa", Type::number}, {"youngs_modulus_Pa", Type::number},
                                           {"poisson_ratio", Type::number},  {"failed", Type::boolean},
                                           {"valid", Type::boolean},         {"wall_time_s", Type::number}};
      static const SummaryKeys tension = {{"n_particles", Type::number},    {"peak_load_N", Type::number},
                                          {"peak_stress_Pa", Type::number}, {"youngs_modulus_Pa", Type::number},
                                          {"failed", Type::boolean},        {"valid", Type::boolean},
                                          {"wall_time_s", Type::number}};
      static const SummaryKeys elastic = {{"n_particles", Type::number},
                                          {"max_error_loaded_diameter", Type::number},
                                          {"max_error_horizontal_diameter", Type::number},
                                          {"valid", Type::boolean},
                                          {"wall_time_s", Type::number}};
      static const SummaryKeys packing = {{"n_particles", Type::number},      {"porosity", Type::number},
                                          {"mean_coordination", Type::number}, {"floater_fraction", Type::number},
                                          {"valid", Type::boolean},            {"wall_time_s", Type::number}};
      return scene == "uniaxial compression" ? uniaxial :
             scene == "direct tension"       ? tension :
             scene == "elastic verification" ? elastic :
             scene == "packing"              ? packing :
                                               brazilian;
    }

    /** The summary_keys cells of a variant's row, empty where a value is
     *  missing or unusable, and what was wrong: a summary.json that does not
     *  parse (NaN and Infinity are not JSON, and 1e999 overflows: the parser
     *  refuses them, so a number it returns is finite), a missing key, null (a
     *  non-finite number as the scenes write it), or a value of another type. */
    struct SummaryRow
    {
      std::vector<std::string> cells;
      std::string              problem;
    };

    SummaryRow
    read_summary(const std::string &file, const SummaryKeys &summary_keys)
    {
      SummaryRow row;
      row.cells.assign(summary_keys.size(), "");
      auto add = [&](const std::string &p) { row.problem += (row.problem.empty() ? "" : "; ") + p; };
      std::ifstream  in(file);
      nlohmann::json j;
      if (!in.good())
        {
          add("no summary.json");
          return row;
        }
      try
        {
          j = nlohmann::json::parse(in);
        }
      catch (const nlohmann::json::exception &e)
        {
          add("summary.json does not parse (" + std::string(e.what()) + ")");
          return row;
        }
      if (!j.is_object())
        {
          add("summary.json is not a JSON object");
          return row;
        }
      for (std::size_t k = 0; k < summary_keys.size(); ++k)
        {
          const auto &[key, type] = summary_keys[k];
          const auto it           = j.find(key);
          if (it == j.end())
            add(key + " missing");
          else if (it->is_null())
            add(key + " is null (not a finite number)");
          else if (type == Type::number && !it->is_number())
            add(key + " = " + it->dump() + ": not a number");
          else if (type == Type::string && !it->is_string())
            add(key + " = " + it->dump() + ": not a string");
          else if (type == Type::boolean && !it->is_boolean())
            add(key + " = " + it->dump() + ": not true or false");
          else
            row.cells[k] = it->is_string() ? it->get<std::string>() : it->dump();
        }
      return row;
    }

    std::string
    csv_field(const std::string &s)
    {
      if (s.find_first_of(",\"\n") == std::string::npos)
        return s;
      std::string q = "\"";
      for (char c : s)
        q += c == '"' ? std::string("\"\"") : std::string(1, c);
      return q + "\"";
    }

    /** sweep.csv: one row per variant. status is ok, failed (the run failed),
     *  bad summary (the run exited 0 but its summary.json does not parse or a
     *  value is missing, null, NaN or inf: that cell stays empty), interrupted
     *  or not run (the sweep was stopped); problem says why a row is not ok. */
    void
    write_csv(const SweepSpec &s, const std::string &file)
    {
      const SummaryKeys       &summary_keys = summary_keys_for(s.scene);
      std::vector<std::string> columns{"variant"};
      for (const auto &v : s.variables)
        columns.push_back(csv_field(v.path));
      columns.insert(columns.end(), {"status", "skipped", "exit_code", "problem"});
      for (const auto &k : summary_keys)
        columns.push_back(k.first);
      Scenes::CsvWriter out(file, columns);
      for (const auto &v : s.variants)
        {
          out << v.name;
          for (const auto &value : v.values)
            out << csv_field(value);
          out << v.status << (v.skipped ? "yes" : "no") << v.exit_code << csv_field(v.problem);
          for (std::size_t k = 0; k < summary_keys.size(); ++k)
            out << (k < v.summary.size() ? csv_field(v.summary[k]) : std::string());
          out.end_row();
        }
    }

    void
    plot(const SweepSpec &s)
    {
      const std::string python = fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
      const std::string cmd    = python + " " + Apps::shell_quote(Apps::script_path("plot_sweep.py")) + " " +
                              Apps::shell_quote(s.output + "/sweep.csv") + " " +
                              Apps::shell_quote(s.output + "/sweep.png") + " " + std::to_string(s.variables.size());
      if (std::system(cmd.c_str()) != 0)
        std::cout << "plot skipped: '" << cmd << "' failed (needs python3-matplotlib)\n";
      else
        std::cout << "plot: " << s.output << "/sweep.png\n";
    }
  } // namespace

  std::string
  self_executable()
  {
    std::error_code ec;
    const auto      p = fs::read_symlink("/proc/self/exe", ec);
    return ec ? std::string("carneiro") : p.string();
  }

  pid_t
  launch(const Run &run, const std::string &exe)
  {
    const std::string &dir = run.directory;
    std::error_code    ec;
    fs::remove(dir + "/summary.json", ec);
    std::vector<std::string> args;
    if (run.resume)
      args = {exe, "--resume", dir, "--threads", "1"};
    else
      {
        // a fresh start: nothing of an earlier run may be taken for this one's
        fs::remove(Scenes::checkpoint_file(dir), ec);
        fs::remove(dir + "/parameters.prm", ec);
        fs::create_directories(dir, ec);
        args = {exe, run.scene, "--output", dir, "--threads", "1"};
        for (const auto &o : run.overrides)
          {
            args.push_back("--set");
            args.push_back(o);
          }
      }
    std::vector<char *> argv;
    for (auto &a : args)
      argv.push_back(a.data());
    argv.push_back(nullptr);

    const std::string          log = dir + "/run.log";
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(),
                                     O_WRONLY | O_CREAT | (run.resume ? O_APPEND : O_TRUNC), 0644);
    posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
    posix_spawn_file_actions_addclose(&actions, STDIN_FILENO);
    pid_t     pid = -1;
    const int rc  = posix_spawn(&pid, exe.c_str(), &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    if (rc != 0)
      {
        std::cout << "  " << fs::path(dir).filename().string() << ": cannot start " << exe << " ("
                  << std::strerror(rc) << ")\n";
        return -1;
      }
    return pid;
  }

  bool
  run_processes(std::vector<Run>                       &runs,
                const int                               jobs,
                const std::string                      &exe,
                const std::function<bool(std::size_t)> &before_start,
                const std::function<void(std::size_t)> &on_end)
  {
    using clock = std::chrono::steady_clock;
    std::map<pid_t, std::pair<std::size_t, clock::time_point>> running;
    const std::size_t                                          n    = runs.size();
    std::size_t                                                next = 0;
    // SIGINT/SIGTERM: no new run starts, the running ones get the same signal (they write
    // checkpoints and exit 2) and are waited for
    stop_signal             = 0;
    struct sigaction action = {}, old_int = {}, old_term = {};
    action.sa_handler       = on_sweep_stop_signal;
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, &old_int);
    sigaction(SIGTERM, &action, &old_term);
    bool passed_on = false;
    while ((next < n && stop_signal == 0) || !running.empty())
      {
        while (stop_signal == 0 && next < n && running.size() < static_cast<std::size_t>(jobs))
          {
            const std::size_t i = next++;
            Run              &r = runs[i];
            r.started = r.interrupted = false;
            if (!before_start(i))
              continue;
            const pid_t pid = launch(r, exe);
            if (pid < 0)
              {
                r.exit_code = 127;
                on_end(i);
                continue;
              }
            r.started    = true;
            running[pid] = {i, clock::now()};
          }
        if (stop_signal != 0 && !passed_on)
          {
            passed_on = true;
            std::cout << "sweep: " << (stop_signal == SIGINT ? "SIGINT" : "SIGTERM") << " received: stopping the "
                      << running.size() << " running variants (each writes a checkpoint)" << std::endl;
            for (const auto &r : running)
              kill(r.first, stop_signal);
          }
        if (running.empty())
          continue;
        int         status = 0;
        const pid_t pid    = waitpid(-1, &status, WNOHANG);
        if (pid == 0)
          {
            // polled rather than blocking: a signal that came between the
            // check above and a blocking wait would be passed on only when a
            // run ends
            std::this_thread::sleep_for(std::chrono::milliseconds(50));
            continue;
          }
        if (pid < 0)
          {
            if (errno == EINTR)
              continue;
            std::cerr << "carneiro sweep: waitpid failed: " << std::strerror(errno) << std::endl;
            break;
          }
        const auto it = running.find(pid);
        if (it == running.end())
          continue;
        Run &r      = runs[it->second.first];
        r.seconds   = std::chrono::duration<double>(clock::now() - it->second.second).count();
        r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
        r.interrupted = passed_on;
        const std::size_t i = it->second.first;
        running.erase(it);
        on_end(i);
      }
    sigaction(SIGINT, &old_int, nullptr);
    sigaction(SIGTERM, &old_term, nullptr);
    return passed_on;
  }

  int
  parse_pool_command_line(const int argc, char **argv, const std::string &noun, const std::string &usage,
                          const std::function<void()> &more_help, std::string &file, std::string &output, int &jobs)
  {
    const std::string who = "carneiro " + std::string(argc > 1 ? argv[1] : "sweep") + ": ";
    for (int i = 2; i < argc; ++i)
      {
        const std::string a = argv[i];
        if (a == "--help" || a == "-h")
          {
            std::cout << usage;
            more_help();
            return 0;
          }
        if (a == "--jobs" || a == "--output")
          {
            if (i + 1 >= argc)
              {
                std::cerr << who << "option " << a << " needs a value\n" << usage;
                return 1;
              }
            const std::string v = argv[++i];
            if (a == "--output")
              output = v;
            else
              {
                jobs = positive_integer(v);
                if (jobs < 1)
                  {
                    std::cerr << who << "--jobs " << v << ": expected a positive integer\n";
                    return 1;
                  }
              }
          }
        else if (!a.empty() && a[0] == '-')
          {
            std::cerr << who << "unknown option " << a << "\n" << usage;
            return 1;
          }
        else if (file.empty())
          file = a;
        else
          {
            std::cerr << who << "more than one " << noun << " given (" << file << ", " << a << ")\n";
            return 1;
          }
      }
    if (file.empty())
      {
        std::cerr << who << "no " << noun << " given\n" << usage;
        return 1;
      }
    return -1;
  }

  std::string
  last_line(const std::string &file)
  {
    std::ifstream in(file);
    std::string   line, last;
    while (std::getline(in, line))
      if (!trim(line).empty())
        last = trim(line);
    return last.empty() ? "(empty log)" : last;
  }

  int
  positive_integer(const std::string &text)
  {
    try
      {
        std::size_t used  = 0;
        const int   value = std::stoi(text, &used);
        return used == text.size() && value > 0 ? value : -1;
      }
    catch (const std::exception &)
      {
        return -1;
      }
  }

  int
  validate_file(const std::string &file)
  {
    try
      {
        SweepSpec s = read_spec(file, "");
        validate(s);
        std::cout << "carneiro: " << file << " is a valid sweep: " << s.variants.size() << " variants of "
                  << s.base_scene << " (" << (s.grid ? "grid" : "list")
                  << "), each a valid scene; nothing was run." << std::endl;
        return 0;
      }
    catch (const std::exception &e)
      {
        std::cerr << "carneiro sweep: bad input: " << e.what() << std::endl;
        return 1;
      }
  }

  bool
  is_sweep_file(const std::string &file)
  {
    std::ifstream in(file);
    std::string   line;
    while (std::getline(in, line))
      {
        const std::string code = line.substr(0, line.find('#'));
        const auto        at   = code.find("set");
        if (at != std::string::npos && code.find("Base scene", at) != std::string::npos)
          return true;
      }
    return false;
  }

  int
  main(int argc, char **argv)
  {
    std::string file, output;
    int         jobs = 1;
    if (const int code = parse_pool_command_line(argc, argv, "sweep file", usage, [] {}, file, output, jobs);
        code >= 0)
      return code;

    SweepSpec s;
    try
      {
        s = read_spec(file, output);
        validate(s);
        std::error_code ec;
        fs::create_directories(s.output, ec);
        if (ec || !std::ofstream(s.output + "/.writable").good())
          throw BadSweep("Output directory = '" + s.output + "' is not writable.");
        fs::remove(s.output + "/.writable", ec);
      }
    catch (const std::exception &e)
      {
        std::cerr << "carneiro sweep: bad input: " << e.what() << std::endl;
        return 1;
      }

    const std::size_t n = s.variants.size();
    std::cout << "sweep: " << n << " variants of " << s.base_scene << " (" << (s.grid ? "grid" : "list") << "), "
              << jobs << " at once, into " << s.output << "/\n";
    const std::string exe = self_executable();
    std::size_t       done = 0;
    auto report = [&](const Variant &v, const std::string &what) {
      ++done;
      std::cout << "[" << done << "/" << n << "] " << v.name;
      for (std::size_t k = 0; k < s.variables.size(); ++k)
        std::cout << (k ? ", " : " (") << s.variables[k].path << "=" << v.values[k];
      std::cout << "): " << what << std::endl;
    };
    // a run that exited 0 counts only with a summary.json that gives every column
    auto collect = [&](Variant &v) {
      const auto summary = read_summary(s.output + "/" + v.name + "/summary.json", summary_keys_for(s.scene));
      v.summary          = summary.cells;
      v.status           = summary.problem.empty() ? "ok" : "bad summary";
      v.problem          = summary.problem;
    };

    std::vector<Run> runs;
    for (const auto &v : s.variants)
      runs.push_back(Run{s.base_scene, s.output + "/" + v.name, overrides(s, v)});
    auto before_start = [&](const std::size_t i) {
      Variant   &v       = s.variants[i];
      const auto earlier = earlier_run(s, v);
      if (earlier.kind == Earlier::finished)
        {
          v.skipped = true;
          collect(v);
          report(v, v.status == "ok" ? "skipped (finished earlier)" :
                                       "skipped (finished earlier), BAD SUMMARY: " + v.problem);
          return false;
        }
      v.resume = runs[i].resume = earlier.kind == Earlier::resumable;
      if (v.resume)
        std::cout << "  " << v.name << ": continuing the interrupted run from its checkpoint" << std::endl;
      if (earlier.kind == Earlier::changed)
        std::cout << "  " << v.name << ": the parameters changed since the earlier run (" << earlier.what
                  << "): running it again" << std::endl;
      return true;
    };
    auto on_end = [&](const std::size_t i) {
      Variant   &v = s.variants[i];
      const Run &r = runs[i];
      v.exit_code  = r.exit_code;
      if (!r.started)
        {
          v.status  = "failed";
          v.problem = "could not start " + exe;
          report(v, "FAILED (could not start)");
          return;
        }
      const std::string  dir = r.directory;
      std::ostringstream time;
      time << std::fixed << std::setprecision(1) << r.seconds << " s";
      if (v.exit_code == 0 && fs::exists(dir + "/summary.json"))
        {
          collect(v);
          report(v, (v.status == "ok" ? "ok (" : "BAD SUMMARY (") + time.str() + ")" +
                      (v.problem.empty() ? "" : ": " + v.problem));
        }
      else if (r.interrupted)
        {
          v.status  = "interrupted";
          v.problem = fs::exists(Scenes::checkpoint_file(dir)) ? "interrupted; checkpoint written" :
                                                                    "interrupted before its first checkpoint";
          report(v, "interrupted, exit code " + std::to_string(v.exit_code) + " (" + time.str() + "): " + v.problem);
        }
      else
        {
          v.status = "failed";
          if (v.exit_code == 0)
            v.exit_code = 2; // exited 0 without a summary
          v.problem = last_line(dir + "/run.log");
          report(v, "FAILED, exit code " + std::to_string(v.exit_code) + " (" + time.str() + "): " + v.problem +
                      "  [log: " + dir + "/run.log]");
        }
    };
    const bool passed_on = run_processes(runs, jobs, exe, before_start, on_end);
    for (auto &v : s.variants)
      if (v.status.empty())
        {
          v.status  = "not run";
          v.problem = "the sweep was interrupted before it started";
        }

    write_csv(s, s.output + "/sweep.csv");
    std::size_t failed = 0, skipped = 0;
    for (const auto &v : s.variants)
      {
        failed += v.status != "ok";
        skipped += v.skipped;
      }
    std::cout << "sweep: " << n - failed << " ok (" << skipped << " finished earlier), " << failed
              << " not ok; table: " << s.output << "/sweep.csv\n";
    for (const auto &v : s.variants)
      if (v.status != "ok")
        std::cout << "  " << v.status << ": " << v.name << " (exit code " << v.exit_code << "): " << v.problem
                  << "\n";
    if (passed_on)
      {
        std::cout << "sweep: interrupted; run the same command again to complete it (interrupted variants "
                     "continue from their checkpoints, finished ones are skipped)"
                  << std::endl;
        return 2;
      }
    plot(s);
    return failed == 0 ? 0 : 2;
  }
} // namespace Sweep
