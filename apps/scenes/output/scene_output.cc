#include <apps/scenes/output/build_info.h>
#include <apps/scenes/output/scene_output.h>
#include <dem/hdf5_file.h>
#include <dem/particle_output.h>

#include <deal.II/base/exceptions.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

namespace Scenes
{
  void
  ensure_output_directory(const std::string &dir)
  {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    AssertThrow(!ec && std::filesystem::is_directory(dir),
                dealii::ExcMessage("Output/Directory = '" + dir + "' cannot be created (" + ec.message() +
                                   "); choose a writable directory."));
    const std::string probe = dir + "/.carneiro_write_test";
    {
      std::ofstream f(probe);
      AssertThrow(f.good(), dealii::ExcMessage("Output/Directory = '" + dir +
                                               "' is not writable; choose a writable directory."));
    }
    std::filesystem::remove(probe, ec);
  }

  // ------------------------------------------------------------------ JSON
  namespace
  {
    nlohmann::ordered_json
    finite_or_null(const double v)
    {
      return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr);
    }

    // Non-finite numbers anywhere in @p j become null (nlohmann writes them as null
    // too; doing it here makes json() say what the file will say).
    void
    null_non_finite(nlohmann::ordered_json &j)
    {
      if (j.is_number_float() && !std::isfinite(j.get<double>()))
        j = nullptr;
      else if (j.is_structured())
        for (auto &v : j)
          null_non_finite(v);
    }
  } // namespace

  void
  JsonSummary::add(const std::string &key, const double value)
  {
    object_[key] = finite_or_null(value);
  }

  void
  JsonSummary::add(const std::string &key, const std::vector<double> &values)
  {
    Json a = Json::array();
    for (const double v : values)
      a.push_back(finite_or_null(v));
    object_[key] = std::move(a);
  }

  void
  JsonSummary::add(const std::string &key, const Json &value)
  {
    Json v = value;
    null_non_finite(v);
    object_[key] = std::move(v);
  }

  void
  JsonSummary::write(const std::string &filename) const
  {
    Json        out = object_;
    const auto &b   = build_info();
    out["provenance"] = {{"version", b.version},
                         {"commit", b.commit},
                         {"build_type", b.build_type},
                         {"compiler", b.compiler},
                         {"threads", thread_count()}};
    std::ofstream s(filename);
    AssertThrow(s.good(), dealii::ExcMessage("Cannot write " + filename));
    s << out.dump(2) << '\n';
    AssertThrow(s.good(), dealii::ExcMessage("Cannot write " + filename));
  }

  nlohmann::ordered_json
  read_json_file(const std::string &filename)
  {
    std::ifstream in(filename);
    AssertThrow(in.good(), dealii::ExcMessage("Cannot read " + filename + " (missing or not readable)."));
    try
      {
        return nlohmann::ordered_json::parse(in);
      }
    catch (const nlohmann::json::exception &e)
      {
        AssertThrow(false, dealii::ExcMessage(filename + " is not valid JSON: " + e.what()));
      }
    return {};
  }

  // ------------------------------------------------------------ time series
  void
  TimeSeries::add_row(const std::vector<double> &row)
  {
    Assert(row.size() == names_.size(), dealii::ExcDimensionMismatch(row.size(), names_.size()));
    rows_.push_back(row);
  }

  std::size_t
  TimeSeries::column_index(const std::string &name) const
  {
    for (std::size_t j = 0; j < names_.size(); ++j)
      if (names_[j] == name)
        return j;
    AssertThrow(false, dealii::ExcMessage("Internal: no column '" + name + "' in the time series."));
    return 0;
  }

  std::vector<double>
  TimeSeries::column(const std::string &name) const
  {
    const std::size_t   j = column_index(name);
    std::vector<double> v;
    v.reserve(rows_.size());
    for (const auto &r : rows_)
      v.push_back(r[j]);
    return v;
  }

  void
  CsvWriter::open(const std::string &file, const std::vector<std::string> &columns)
  {
    out_.open(file);
    AssertThrow(out_.good(), dealii::ExcMessage("Cannot write " + file));
    for (std::size_t j = 0; j < columns.size(); ++j)
      out_ << (j ? "," : "") << columns[j];
    out_ << '\n' << std::setprecision(10);
    n_cells_ = 0;
  }

  std::string
  TimeSeries::units_of(const std::string &name)
  {
    const auto ends_with = [&](const std::string &tail) {
      return name.size() > tail.size() && name.compare(name.size() - tail.size(), tail.size(), tail) == 0;
    };
    for (const char *u : {"_m_s", "_Pa", "_N", "_J", "_m", "_s"})
      if (ends_with(u))
        return std::string(u) == "_m_s" ? "m/s" : std::string(u + 1);
    return "1";
  }

  void
  TimeSeries::write(const std::string &dir, const int dimension,
                    const std::vector<std::pair<std::string, double>> &attributes,
                    const std::function<void(DEM::internal::hdf5::Writer &)> &more) const
  {
    {
      CsvWriter s(dir + "/statistics.csv", names_);
      for (const auto &r : rows_)
        {
          for (const double v : r)
            s << v;
          s.end_row();
        }
    }
    using namespace DEM::internal::hdf5;
    SilenceHdf5Errors quiet;
    Writer            out(dir + "/results.h5");
    out.write_attribute<std::int32_t>(out.root(), "dimension", dimension);
    for (const auto &a : attributes)
      out.write_attribute(out.root(), a.first, a.second);
    const hid_t group = out.create_group("statistics");
    for (const auto &name : names_)
      out.write_rows(group, name, column(name), units_of(name));
    H5Gclose(group);
    if (more)
      more(out);
    out.close();
  }

  // ----------------------------------------------------------------- VTU
  template <int dim>
  VtuFrames<dim>::VtuFrames(const std::string &dir, const std::vector<DEM::Material> &materials,
                            const double thickness)
    : dir_(dir)
    , materials_(materials)
    , thickness_(thickness)
  {
    ensure_output_directory(dir + "/vtu");
    particles_ = std::make_unique<DEM::PvdCollection>(dir + "/particles.pvd");
    bonds_     = std::make_unique<DEM::PvdCollection>(dir + "/bonds.pvd");
    cracks_    = std::make_unique<DEM::PvdCollection>(dir + "/cracks.pvd");
    contacts_  = std::make_unique<DEM::PvdCollection>(dir + "/contacts.pvd");
  }

  template <int dim>
  std::string
  VtuFrames<dim>::frame_name(const std::string &kind, const std::uint64_t step, const std::string &label)
  {
    if (!label.empty())
      return "vtu/" + kind + "_" + label + ".vtu";
    char name[64];
    std::snprintf(name, sizeof(name), "%08llu", static_cast<unsigned long long>(step));
    return "vtu/" + kind + "_" + name + ".vtu";
  }

  template <int dim>
  void
  VtuFrames<dim>::add_existing(const double time, const std::uint64_t step, const std::string &label)
  {
    particles_->set(time, frame_name("particles", step, label));
    bonds_->set(time, frame_name("bonds", step, label));
    cracks_->set(time, frame_name("cracks", step, label));
    contacts_->set(time, frame_name("contacts", step, label));
  }

  template <int dim>
  FrameData<dim>
  VtuFrames<dim>::capture(const DEM::BondedAssembly<dim> &a, const std::vector<int> &crack_types)
  {
    return {a.time(), a.step_number(), a.particles, a.bonds, a.particle_stress(), a.contact_forces(), crack_types};
  }

  template <int dim>
  void
  VtuFrames<dim>::write(const DEM::BondedAssembly<dim> &a, const std::vector<int> &crack_types)
  {
    write(capture(a, crack_types));
  }

  template <int dim>
  void
  VtuFrames<dim>::write(const FrameData<dim> &f, const std::string &label)
  {
    DEM::VtuField field;
    field.name         = "stress";
    field.n_components = 9;
    std::vector<double> values;
    values.reserve(9 * f.stress.size());
    for (const auto &s : f.stress)
      for (unsigned int i = 0; i < 3; ++i)
        for (unsigned int j = 0; j < 3; ++j)
          values.push_back(i < dim && j < dim ? s[i][j] : 0.);
    field.values = std::move(values);
    DEM::write_particles_vtu<dim>(dir_ + "/" + frame_name("particles", f.step, label), f.particles, {field});
    DEM::write_bonds_vtu<dim>(dir_ + "/" + frame_name("bonds", f.step, label), f.particles, f.bonds, materials_,
                              thickness_);
    DEM::write_cracks_vtu<dim>(dir_ + "/" + frame_name("cracks", f.step, label), f.particles, f.bonds, materials_,
                               f.crack_types);
    DEM::write_contacts_vtu<dim>(dir_ + "/" + frame_name("contacts", f.step, label), f.particles, f.contacts);
    add_existing(f.time, f.step, label);
  }

  // ----------------------------------------------------------------- ETA
  double
  EtaEstimate::update(const double wall_time, const double displacement, const double load, const double peak,
                      const double stop_load)
  {
    double eta = -1.;
    if (displacement > 0. && wall_time > 0. && limit_ > displacement)
      eta = wall_time * (limit_ - displacement) / displacement;
    // after the peak: extrapolate the fall of the load to the stop load
    if (last_wall_ >= 0. && load < peak && load > stop_load && wall_time > last_wall_)
      {
        const double rate = (last_load_ - load) / (wall_time - last_wall_);
        if (rate > 0.)
          {
            const double t_drop = (load - stop_load) / rate;
            eta                 = eta < 0. ? t_drop : std::min(eta, t_drop);
          }
      }
    last_wall_ = wall_time;
    last_load_ = load;
    return eta;
  }

  std::string
  EtaEstimate::format(const double seconds)
  {
    if (seconds < 0. || !std::isfinite(seconds))
      return "ETA unknown";
    const long         s = std::lround(seconds);
    std::ostringstream o;
    o << "ETA <= ";
    if (s >= 3600)
      o << s / 3600 << " h " << (s % 3600) / 60 << " min";
    else if (s >= 60)
      o << s / 60 << " min " << s % 60 << " s";
    else
      o << s << " s";
    return o.str();
  }

  double
  StepForecast::total_steps(const double step, const double load, const double peak, const double peak_step,
                            bool failed, const double stop_load, const double displacement,
                            const double previous_step, const double previous_load) const
  {
    double total = -1.;
    // past the maximum: the failure was declared, or the load has fallen 10 % below the maximum
    // (a disk whose crack never spans, or one whose halves keep some load)
    failed = failed || (step > peak_step && load <= 0.9 * peak);
    if (!failed && peak > 0. && peak_step > 0.)
      {
        const double rate    = peak / peak_step; // load per step on the way to the maximum so far
        const double target  = std::max(expected_, 1.05 * peak);
        const double to_peak = std::max(0., (target - load) / rate);
        total                = (step + to_peak) * (1. + post_);
      }
    else if (failed)
      {
        const double fall =
          previous_step >= 0. && step > previous_step ? (previous_load - load) / (step - previous_step) : 0.;
        total             = step + (fall > 0. ? std::max(0., load - stop_load) / fall : post_ * peak_step);
      }
    if (total >= 0. && displacement > 0. && step > 0.)
      total = std::min(total, step * limit_ / displacement);
    return total >= 0. ? std::max(total, step) : total;
  }

  std::string
  StepForecast::format(const double total_steps, const double step, const double seconds_per_step) const
  {
    const double remaining_steps = total_steps < 0. ? -1. : std::min(total_steps, max_steps_) - step;
    const double seconds = remaining_steps * seconds_per_step;
    if (remaining_steps < 0. || !std::isfinite(seconds))
      return "ETA unknown";
    const long         s = std::lround(seconds);
    std::ostringstream o;
    o << "ETA ~ ";
    if (s >= 3600)
      o << s / 3600 << " h " << (s % 3600) / 60 << " min";
    else if (s >= 60)
      o << s / 60 << " min " << s % 60 << " s";
    else
      o << s << " s";
    return o.str();
  }

  std::string
  checkpoint_file(const std::string &dir)
  {
    return dir + "/checkpoint.h5";
  }

  template <int dim>
  std::map<std::string, std::vector<double>>
  load_checkpoint(DEM::BondedAssembly<dim> &assembly, const std::string &file, const std::string &key)
  {
    AssertThrow(std::filesystem::exists(file),
                dealii::ExcMessage("--resume: there is no checkpoint '" + file +
                                   "'; a run writes one every Output/Checkpoint interval steps, when it is "
                                   "interrupted and when it reaches Loading/Maximum steps."));
    auto x = assembly.load_state(file);
    AssertThrow(x.count(key),
                dealii::ExcMessage("The checkpoint '" + file + "' holds no '" + key +
                                   "': it was written by another scene, or by a Carneiro older than the "
                                   "checkpoints whose fields are saved by name (issue 13); it cannot be "
                                   "continued: run the scene again."));
    return x;
  }

  std::string
  interruption_message(const std::uint64_t step, const std::string &dir)
  {
    return "interrupted at step " + std::to_string(step) + "; checkpoint written to " + checkpoint_file(dir) +
           "; continue with --resume " + dir;
  }

  std::vector<double>
  flatten(const TimeSeries &series)
  {
    std::vector<double> flat;
    for (std::size_t r = 0; r < series.n_rows(); ++r)
      flat.insert(flat.end(), series.row(r).begin(), series.row(r).end());
    return flat;
  }

  void
  append_rows(TimeSeries &series, const std::vector<double> &flat)
  {
    const std::size_t n_columns = series.n_columns();
    AssertThrow(n_columns > 0 && flat.size() % n_columns == 0,
                dealii::ExcMessage("A checkpointed time series of " + std::to_string(flat.size()) +
                                   " values does not fit " + std::to_string(n_columns) + " columns."));
    for (std::size_t k = 0; k < flat.size(); k += n_columns)
      series.add_row(std::vector<double>(flat.begin() + k, flat.begin() + k + n_columns));
  }

  template std::map<std::string, std::vector<double>>
  load_checkpoint<2>(DEM::BondedAssembly<2> &, const std::string &, const std::string &);
  template std::map<std::string, std::vector<double>>
  load_checkpoint<3>(DEM::BondedAssembly<3> &, const std::string &, const std::string &);

  template class VtuFrames<2>;
  template class VtuFrames<3>;
} // namespace Scenes
