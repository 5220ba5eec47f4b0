#include <coupling/hybrid_disk.h>
#include <coupling/hybrid_setup.h>

#include <nlohmann/json.hpp>

#include <dem/vtu_writer.h>
#include <fem/meshes.h>

#include <deal.II/base/exceptions.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <sstream>

namespace Coupling
{
  template <int dim>
  void
  keep_particles(DEM::BondedAssembly<dim> &a, const std::vector<std::uint8_t> &keep)
  {
    auto &            P = a.particles;
    const std::size_t n = P.size();
    AssertThrow(keep.size() == n, dealii::ExcMessage("keep_particles: one flag per particle is needed."));
    std::vector<std::uint32_t> index(n, ~std::uint32_t(0));
    std::size_t                m = 0;
    for (std::size_t i = 0; i < n; ++i)
      if (keep[i])
        {
          index[i]              = static_cast<std::uint32_t>(m);
          P.position[m]         = P.position[i];
          P.velocity[m]         = P.velocity[i];
          P.angular_velocity[m] = P.angular_velocity[i];
          P.force[m]            = P.force[i];
          P.torque[m]           = P.torque[i];
          P.radius[m]           = P.radius[i];
          P.mass[m]             = P.mass[i];
          P.inertia[m]          = P.inertia[i];
          P.material[m]         = P.material[i];
          P.id[m]               = P.id[i];
          P.fixed[m]            = P.fixed[i];
          ++m;
        }
    P.position.resize(m);
    P.velocity.resize(m);
    P.angular_velocity.resize(m);
    P.force.resize(m);
    P.torque.resize(m);
    P.radius.resize(m);
    P.mass.resize(m);
    P.inertia.resize(m);
    P.material.resize(m);
    P.id.resize(m);
    P.fixed.resize(m);
    std::size_t k = 0;
    for (std::size_t b = 0; b < a.bonds.size(); ++b)
      {
        const auto &bd = a.bonds[b];
        if (index[bd.a] == ~std::uint32_t(0) || index[bd.b] == ~std::uint32_t(0))
          continue;
        a.bonds[k]   = bd;
        a.bonds[k].a = index[bd.a];
        a.bonds[k].b = index[bd.b];
        ++k;
      }
    a.bonds.resize(k);
    a.initialize();
  }

  template <int dim>
  HybridDisk<dim>::HybridDisk(const HybridParameters &parameters, DEM::BondedAssembly<dim> &a,
                              const double diameter, const double thickness, const double porosity,
                              const double local_damping, const DEM::BondedAssembly<dim> *calibration_specimen)
    : dem_(a)
    , prm_(parameters)
  {
    build(diameter, thickness, porosity, local_damping, nullptr, calibration_specimen);
  }

  template <int dim>
  HybridDisk<dim>::HybridDisk(const HybridParameters &parameters, DEM::BondedAssembly<dim> &a,
                              const double diameter, const double thickness, const double porosity,
                              const double local_damping, const DEM::StateArrays &checkpoint)
    : dem_(a)
    , prm_(parameters)
  {
    build(diameter, thickness, porosity, local_damping, &checkpoint);
  }

  namespace
  {
    /** Doubles per particle of HybridDisk::reference_: position, mass, inertia. */
    template <int dim>
    constexpr std::size_t
    reference_size()
    {
      return dim + 2;
    }

    std::vector<double>
    flatten(const ElasticConstants &c)
    {
      std::vector<double> v = {c.youngs_modulus, c.poisson_ratio};
      for (const auto &row : c.stiffness)
        v.insert(v.end(), row.begin(), row.end());
      v.insert(v.end(), {c.c11, c.c12, c.shear_modulus, c.normal_anisotropy, c.shear_mismatch,
                         c.tension_compression_ratio, c.measurement_radius, static_cast<double>(c.n_free),
                         static_cast<double>(c.n_prescribed), static_cast<double>(c.steps)});
      return v;
    }

    constexpr std::size_t elastic_constants_size = 2 + 36 + 10;

    ElasticConstants
    unflatten(const std::vector<double> &v)
    {
      ElasticConstants c;
      const double *   q = v.data();
      c.youngs_modulus   = *q++;
      c.poisson_ratio    = *q++;
      for (auto &row : c.stiffness)
        for (auto &x : row)
          x = *q++;
      c.c11                       = *q++;
      c.c12                       = *q++;
      c.shear_modulus             = *q++;
      c.normal_anisotropy         = *q++;
      c.shear_mismatch            = *q++;
      c.tension_compression_ratio = *q++;
      c.measurement_radius        = *q++;
      c.n_free                    = static_cast<std::size_t>(*q++);
      c.n_prescribed              = static_cast<std::size_t>(*q++);
      c.steps                     = static_cast<std::uint64_t>(*q++);
      return c;
    }
  } // namespace

  template <int dim>
  void
  HybridDisk<dim>::build(const double diameter, const double thickness, const double porosity,
                         const double local_damping, const DEM::StateArrays *checkpoint,
                         const DEM::BondedAssembly<dim> *calibration_specimen)
  {
    auto &a = dem_;
    AssertThrow(prm_.enabled(), dealii::ExcMessage("HybridDisk: DEM region/Shape = whole disk needs no far field."));
    prm_.region.disk_diameter = diameter;
    AssertThrow(prm_.region.shape == DemRegion::Shape::band || prm_.region.shape == DemRegion::Shape::automatic,
                dealii::ExcMessage("DEM region/Shape = disk leaves the platen contacts in the FE far field, but the "
                                   "platens act on particles only; use Shape = automatic (the region where the "
                                   "elastic stresses approach the strength, with crushed zones under the platens) or "
                                   "band (a band along the loaded diameter joined to crushed zones)."));
    // calibration -> cut -> far-field mesh weighted by 1 - alpha -> bridging zone (coupling/hybrid_setup.h)
    const FEM::DiskMeshParameters mesh = hybrid_disk_mesh();
    diameter_           = diameter;
    thickness_          = thickness;
    porosity_           = porosity;
    local_damping_      = local_damping;
    stop_on_damage_now_ = prm_.stop_on_damage;
    if (prm_.growth.enabled)
      {
        AssertThrow(prm_.region.shape == DemRegion::Shape::automatic,
                    dealii::ExcMessage("DEM region/Growth = true grows the automatic region; set DEM region/Shape = "
                                       "automatic (a band or a disk does not grow), or Growth = false."));
        prm_.growth.validate();
      }
    const auto        t0 = std::chrono::steady_clock::now();
    auto &            P  = a.particles;
    HybridSetupRecord record;
    std::vector<std::uint64_t> all_ids; // the whole disk's ids, unweighted masses and inertias
    std::vector<double>        all_mass, all_inertia;
    if (checkpoint)
      {
        // the configuration the far field and the multipliers were built on
        reference_ = DEM::state_array(*checkpoint, "hybrid_reference", reference_size<dim>() * P.size());
        const double *q = reference_.data();
        for (std::size_t i = 0; i < P.size(); ++i)
          {
            DEM::take<dim>(q, P.position[i]);
            P.mass[i]    = *q++;
            P.inertia[i] = *q++;
          }
        const auto &setup             = DEM::state_array(*checkpoint, "hybrid_setup", 6);
        record.n_particles_all        = static_cast<std::size_t>(setup[0]);
        record.mean_particle_diameter = setup[1];
        record.calibration_particles  = static_cast<std::size_t>(setup[5]);
        record.measured = unflatten(DEM::state_array(*checkpoint, "hybrid_measured", elastic_constants_size));
        load_growth(*checkpoint);
        record.growth_discs = growth_discs_;
      }
    else
      {
        all_ids     = P.id;
        all_mass    = P.mass;
        all_inertia = P.inertia;
        if (prm_.growth.enabled) // the whole packing: the dormant particles come from it
          {
            whole_.position = P.position;
            whole_.radius   = P.radius;
            whole_.mass     = P.mass;
            whole_.inertia  = P.inertia;
            whole_.material = P.material;
            whole_.id       = P.id;
            whole_.fixed    = P.fixed;
            whole_.bonds.assign(a.bonds.begin(), a.bonds.end());
            whole_.active.assign(P.size(), -1);
          }
      }
    auto far = make_hybrid_far_field<dim>(prm_, a, diameter, thickness, porosity, local_damping, mesh, {},
                                          calibration_specimen, checkpoint ? &record : nullptr);
    setup_seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    mean_diameter_ = far.mean_particle_diameter;
    if (!checkpoint)
      {
        // the kept particles are a subsequence of the whole disk (keep_particles keeps the order)
        reference_.clear();
        reference_.reserve(reference_size<dim>() * P.size());
        std::size_t j = 0;
        for (std::size_t i = 0; i < P.size(); ++i)
          {
            while (j < all_ids.size() && all_ids[j] != P.id[i])
              ++j;
            AssertThrow(j < all_ids.size(), dealii::ExcInternalError());
            DEM::append<dim>(reference_, P.position[i]);
            reference_.push_back(all_mass[j]);
            reference_.push_back(all_inertia[j]);
            if (prm_.growth.enabled)
              whole_.active[j] = static_cast<std::int64_t>(i);
          }
      }
    measured_ = far.measured;
    region_   = far.region;
    automatic_ = far.automatic;
    n_kept_   = P.size();
    E_        = far.youngs_modulus;
    nu_       = far.poisson_ratio;
    warning_  = far.warning;
    overlap_cells_across_ = far.overlap_cells_across;
    resolution_warning_   = far.resolution_warning;
    n_all_    = far.n_particles_all;
    n_calibration_ = far.calibration_particles;
    fe_       = std::move(far.solid);
    zone_     = std::move(far.zone);
    reset_energy_accounting();
    find_growth_probe();
  }

  template <int dim>
  void
  HybridDisk<dim>::reset_energy_accounting()
  {
    initial_energy_    = zone_->total_energy() + zone_->dissipated_energy();
    initial_wall_work_ = dem_.energy().boundary_work;
  }

  template <int dim>
  HybridDisk<dim>::~HybridDisk() = default;

  template <int dim>
  void
  HybridDisk<dim>::save_state(DEM::StateArrays &state) const
  {
    state["hybrid_setup"]     = {static_cast<double>(n_all_), mean_diameter_,           initial_energy_,
                             initial_wall_work_,           static_cast<double>(n_frames_),
                             static_cast<double>(n_calibration_)};
    state["hybrid_measured"]  = flatten(measured_);
    state["hybrid_reference"] = reference_;
    fe_->save_state(state, "far_field.");
    zone_->save_state(state, "bridging.");
    save_growth(state);
  }

  template <int dim>
  void
  HybridDisk<dim>::load_state(const DEM::StateArrays &checkpoint)
  {
    const auto &setup  = DEM::state_array(checkpoint, "hybrid_setup", 6);
    initial_energy_    = setup[2];
    initial_wall_work_ = setup[3];
    n_frames_          = static_cast<unsigned int>(setup[4]);
    fe_->load_state(checkpoint, "far_field.");
    zone_->load_state(checkpoint, "bridging.");
  }

  template <int dim>
  void
  HybridDisk<dim>::relax_damage_watch()
  {
    stop_on_damage_now_ = false;
    zone_->set_stop_on_damage(false);
  }

  template <int dim>
  void
  HybridDisk<dim>::watch_growing_region()
  {
    const auto &d = zone_->damage_events();
    for (std::size_t k = absorbed_.size(); k < d.size(); ++k)
      {
        // both particles of the bond DEM-only now: the disc of a mean diameter around its contact point
        const bool in = region_.map->contains_disc(d[k].position[0], d[k].position[1], mean_diameter_);
        absorbed_.push_back(in ? 1 : 0);
        if (!in && stop_on_damage_now_)
          {
            std::ostringstream s;
            s << "Bridging zone: a bond " << (d[k].broke ? "broke" : "started softening") << " inside the overlap at ("
              << d[k].position << ") m, t = " << d[k].time
              << " s, and the growing DEM region did not take it in; the elastic FE far field cannot follow damage "
                 "there, so the results would be wrong. "
              << region_.advice(d[k].position);
            AssertThrow(false, dealii::ExcMessage(s.str()));
          }
      }
  }

  template <int dim>
  std::size_t
  HybridDisk<dim>::n_absorbed_overlap_events() const
  {
    return static_cast<std::size_t>(std::count(absorbed_.begin(), absorbed_.end(), std::uint8_t(1)));
  }

  template <int dim>
  void
  HybridDisk<dim>::arm_damage_watch()
  {
    stop_on_damage_now_ = prm_.stop_on_damage;
    zone_->set_stop_on_damage(prm_.stop_on_damage && !prm_.growth.enabled);
  }

  template <int dim>
  std::string
  HybridDisk<dim>::overlap_damage_message(const std::size_t first) const
  {
    std::vector<typename BridgingZone<dim>::DamageEvent> d;
    for (std::size_t k = 0; k < zone_->damage_events().size(); ++k)
      if (k >= absorbed_.size() || !absorbed_[k])
        d.push_back(zone_->damage_events()[k]);
    if (first >= d.size())
      return "";
    std::ostringstream s;
    s << d.size() - first << " bond events inside the overlap, the first at (" << d[first].position
      << ") m, t = " << d[first].time << " s; " << region_.advice(d[first].position);
    return s.str();
  }

  template <int dim>
  std::vector<double>
  HybridDisk<dim>::overlap_damage_times() const
  {
    std::vector<double> t;
    const auto         &d = zone_->damage_events();
    for (std::size_t k = 0; k < d.size(); ++k)
      if (k >= absorbed_.size() || !absorbed_[k])
        t.push_back(d[k].time);
    return t;
  }

  template <int dim>
  void
  HybridDisk<dim>::add_existing_frames(const std::string &directory, const std::vector<double> &times)
  {
    if (!pvd_)
      pvd_ = std::make_unique<DEM::PvdCollection>(directory + "/far_field.pvd");
    for (std::size_t k = 0; k < times.size(); ++k)
      {
        char counter[16]; // the record name of FEM::ElasticSolid::write_vtu() (deal.II: 4-digit counter)
        std::snprintf(counter, sizeof(counter), "%04u", static_cast<unsigned int>(k));
        pvd_->add(times[k], std::string("vtu/far_field_") + counter + ".pvtu");
      }
  }

  template <int dim>
  void
  HybridDisk<dim>::step(const std::function<void(double)> &forces)
  {
    zone_->step(forces);
    if (prm_.growth.enabled)
      {
        check_growth();
        watch_growing_region();
      }
  }

  template <int dim>
  double
  HybridDisk<dim>::balance_error(const double platen_work, const double platen_energy) const
  {
    const double lhs   = initial_energy_ + dem_.energy().boundary_work - initial_wall_work_ + platen_work;
    const double rhs   = zone_->total_energy() + zone_->dissipated_energy() + platen_energy;
    const double scale = std::max({std::abs(lhs), std::abs(rhs), 1e-300});
    return std::abs(lhs - rhs) / scale;
  }

  template <int dim>
  void
  HybridDisk<dim>::write_vtu(const std::string &directory, const double time)
  {
    if (!pvd_)
      pvd_ = std::make_unique<DEM::PvdCollection>(directory + "/far_field.pvd");
    const std::string record = fe_->write_vtu(directory + "/vtu", "far_field", n_frames_++);
    pvd_->add(time, record.substr(directory.size() + 1));
  }

  template <int dim>
  std::size_t
  HybridDisk<dim>::n_dofs() const
  {
    return fe_->n_dofs();
  }

  template <int dim>
  std::size_t
  HybridDisk<dim>::n_overlap_particles() const
  {
    return zone_->n_overlap_particles();
  }

  template <int dim>
  nlohmann::ordered_json
  HybridDisk<dim>::summary() const
  {
    nlohmann::ordered_json s = nlohmann::ordered_json::object();
    s["hybrid"] = true;
    s["hybrid_particles_of_the_whole_disk"] = n_all_;
    s["hybrid_kept_particles"] = n_kept_;
    s["hybrid_kept_fraction"] = n_all_ > 0 ? double(n_kept_) / double(n_all_) : 0.;
    s["hybrid_overlap_particles"] = zone_->n_overlap_particles();
    if (region_.shape == DemRegion::Shape::automatic)
      {
        s["hybrid_region"] = "automatic";
        s["hybrid_region_area_fraction"] = automatic_.area_fraction;
        s["hybrid_region_area_fraction_with_overlap"] = automatic_.area_fraction_with_overlap;
        s["automatic_trial_load_N"] = automatic_.trial_load;
        s["automatic_tensile_strength_Pa"] = automatic_.tensile_strength;
        s["automatic_tensile_strength_estimated"] = automatic_.strength_estimated;
        s["automatic_contact_half_width_m"] = automatic_.contact_half_width;
        s["automatic_contact_half_angle_deg"] = automatic_.half_angle * 180. / M_PI;
        s["automatic_crushed_zone_radius_m"] = automatic_.crushed_zone_radius;
        s["automatic_threshold"] = prm_.automatic.threshold;
        s["automatic_strength_ratio"] = prm_.automatic.strength_ratio;
      }
    s["hybrid_multipliers"] = zone_->n_multipliers();
    s["hybrid_redundant_multipliers_dropped"] = zone_->n_redundant_multipliers();
    s["hybrid_overlap_damage_events"] = zone_->damage_events().size() - n_absorbed_overlap_events();
    s["far_field_youngs_modulus_Pa"] = E_;
    s["far_field_poisson_ratio"] = nu_;
    s["measured_youngs_modulus_Pa"] = measured_.youngs_modulus;
    s["measured_poisson_ratio"] = measured_.poisson_ratio;
    s["measured_tension_compression_ratio"] = measured_.tension_compression_ratio;
    s["calibration_particles"] = n_calibration_;
    s["far_field_warning"] = warning_;
    s["overlap_fe_cells_across"] = overlap_cells_across_;
    s["overlap_resolution_warning"] = resolution_warning_;
    s["hybrid_setup_wall_time_s"] = setup_seconds_;
    s["hybrid_growth"] = prm_.growth.enabled;
    if (prm_.growth.enabled)
      {
        s["hybrid_growth_events"] = growth_.size();
        s["hybrid_overlap_events_absorbed_by_growth"] = n_absorbed_overlap_events();
        s["hybrid_active_particles"] = dem_.particles.size();
        s["hybrid_active_fraction"] = n_all_ > 0 ? double(dem_.particles.size()) / double(n_all_) : 0.;
        double worst_energy = 0., worst_momentum = 0., seconds = 0.;
        std::size_t activated = 0;
        nlohmann::ordered_json log = nlohmann::ordered_json::array();
        for (const auto &e : growth_)
          {
            const double ratio = e.region_energy > 0. ? std::abs(e.energy_change) / e.region_energy : 0.;
            worst_energy       = std::max(worst_energy, ratio);
            worst_momentum     = std::max(worst_momentum, e.momentum_change);
            seconds += e.seconds;
            activated += e.activated;
            log.push_back({{"step", e.step}, {"time_s", e.time}, {"discs", e.discs},
                           {"bond_triggers", e.bond_triggers}, {"activated", e.activated},
                           {"new_bonds", e.new_bonds}, {"active_after", e.active_after},
                           {"energy_change_J", e.energy_change}, {"region_energy_J", e.region_energy},
                           {"momentum_change_before_correction", e.momentum_change},
                           {"correction_kinetic_change_J", e.corrected_kinetic_change},
                           {"relaxed", e.relaxed}, {"relaxation_release_J", e.relaxation_release}});
          }
        s["hybrid_growth_activated_particles"] = activated;
        s["hybrid_growth_max_energy_change_over_region_energy"] = worst_energy;
        s["hybrid_growth_max_momentum_change_before_correction"] = worst_momentum;
        s["hybrid_growth_wall_time_s"] = seconds;
        s["hybrid_growth_region_area_fraction"] = region_.map->area_fraction(0.5 * diameter_);
        s["hybrid_growth_log"] = log;
      }
    return s;
  }

  template <int dim>
  void
  HybridDisk<dim>::write_region_csv(const std::string &file) const
  {
    std::ofstream out(file);
    AssertThrow(out, dealii::ExcMessage("Hybrid disk: cannot write '" + file + "'."));
    out << "id,x,y,radius,alpha\n";
    out.precision(9);
    const auto  &P = dem_.particles;
    const double *q = reference_.data();
    for (std::size_t i = 0; i < P.size(); ++i, q += reference_size<dim>())
      {
        dealii::Point<dim> x;
        for (int d = 0; d < dim; ++d)
          x[d] = q[d];
        out << P.id[i] << ',' << x[0] << ',' << x[1] << ',' << P.radius[i] << ',' << region_.alpha(x) << '\n';
      }
  }

  template <int dim>
  std::array<double, 3>
  HybridDisk<dim>::timings() const
  {
    auto t = zone_->timings();
    for (int k = 0; k < 3; ++k)
      t[k] += timings_before_[k];
    return t;
  }

  template class HybridDisk<2>;
  template class HybridDisk<3>;
  template void
  keep_particles<2>(DEM::BondedAssembly<2> &, const std::vector<std::uint8_t> &);
  template void
  keep_particles<3>(DEM::BondedAssembly<3> &, const std::vector<std::uint8_t> &);
} // namespace Coupling
