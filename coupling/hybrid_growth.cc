/**
 * @file hybrid_growth.cc
 * HybridDisk, the growing DEM region (issue 14): the growth check, the
 * activation of dormant particles from the far field, the rebuild of the
 * far field and the constraints on the grown region, the momentum
 * correction, and the checkpoint of the growth.
 */
#include <coupling/automatic_region.h>
#include <coupling/hybrid_disk.h>
#include <coupling/hybrid_setup.h>

#include <dem/bond_law.h>
#include <dem/state_arrays.h>

#include <deal.II/base/exceptions.h>
#include <deal.II/base/symmetric_tensor.h>
#include <deal.II/grid/tria.h>
#include <deal.II/grid/tria_accessor.h>
#include <deal.II/grid/tria_iterator.h>

#include <Eigen/Dense>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

namespace Coupling
{
  void
  GrowthParameters::validate() const
  {
    auto fail = [](const std::string &entry, const double value, const std::string &range) {
      std::ostringstream s;
      s << "DEM region/" << entry << " = " << value << " is outside " << range << ".";
      AssertThrow(false, dealii::ExcMessage(s.str()));
    };
    if (!(trigger_distance > 0. && trigger_distance <= 50.))
      fail("Growth trigger distance", trigger_distance, "(0, 50] mean particle diameters");
    if (!(radius >= trigger_distance + 1. && radius <= 100.))
      {
        std::ostringstream s;
        s << "DEM region/Growth radius = " << radius
          << " mean particle diameters: it must be at least Growth trigger distance + 1 = " << trigger_distance + 1.
          << " (a grown edge nearer to the event than the trigger distance would grow again at once) and at most "
             "100; raise it, or lower the trigger distance.";
        AssertThrow(false, dealii::ExcMessage(s.str()));
      }
    if (!(threshold > 0. && threshold <= 10.))
      fail("Growth threshold", threshold, "(0, 10]");
    if (check_interval < 1)
      fail("Growth check interval", check_interval, "[1, 1e9] steps");
    if (relaxation_steps > 100000)
      fail("Growth relaxation steps", relaxation_steps, "[0, 100000]");
  }

  namespace
  {
    /** Angular parts of a momentum vector: 1 in 2D, 3 in 3D. */
    template <int dim>
    constexpr int
    n_rotations()
    {
      return dim == 2 ? 1 : 3;
    }

    /** m x × v in the components of an angular momentum. */
    template <int dim>
    void
    add_moment(std::vector<double> &L, const double m, const DEM::Vector<dim> &x, const DEM::Vector<dim> &v)
    {
      if constexpr (dim == 2)
        L[2] += m * (x[0] * v[1] - x[1] * v[0]);
      else
        {
          L[3] += m * (x[1] * v[2] - x[2] * v[1]);
          L[4] += m * (x[2] * v[0] - x[0] * v[2]);
          L[5] += m * (x[0] * v[1] - x[1] * v[0]);
        }
    }

    /** Doubles per bond in the checkpoint of the whole packing. */
    template <int dim>
    constexpr std::size_t
    bond_record_size()
    {
      return 2 + 2 + dim + n_rotations<dim>() + 1;
    }
  } // namespace

  template <int dim>
  std::vector<double>
  HybridDisk<dim>::momentum() const
  {
    constexpr int       nr = n_rotations<dim>();
    std::vector<double> out(dim + nr, 0.);
    const auto         &P = dem_.particles;
    for (std::size_t i = 0; i < P.size(); ++i)
      {
        for (int d = 0; d < dim; ++d)
          out[d] += P.mass[i] * P.velocity[i][d];
        add_moment<dim>(out, P.mass[i], P.position[i], P.velocity[i]);
        if constexpr (dim == 2)
          out[2] += P.inertia[i] * P.angular_velocity[i];
        else
          for (int d = 0; d < 3; ++d)
            out[3 + d] += P.inertia[i] * P.angular_velocity[i][d];
      }
    // the far field: lumped nodal masses at the nodes' reference positions (the
    // same before and after a growth event: the displacements are small against them)
    const auto dofs = fe_->dofs_in_region([](const dealii::Point<dim> &) { return true; });
    std::vector<dealii::types::global_dof_index> index(dofs.size());
    for (std::size_t k = 0; k < dofs.size(); ++k)
      index[k] = dofs[k].dof;
    std::vector<double> v(dofs.size());
    fe_->read_velocities(index, v);
    const std::vector<double> mass = fe_->lumped_mass();
    for (std::size_t k = 0; k < dofs.size(); ++k)
      {
        const double m = mass[dofs[k].dof];
        if (m <= 0.)
          continue;
        DEM::Vector<dim> x, w;
        for (int d = 0; d < dim; ++d)
          x[d] = dofs[k].point[d];
        w[dofs[k].component] = v[k];
        out[dofs[k].component] += m * v[k];
        add_moment<dim>(out, m, x, w);
      }
    return out;
  }

  template <int dim>
  void
  HybridDisk<dim>::record_reference()
  {
    const auto &P = dem_.particles;
    reference_.assign((dim + 2) * P.size(), 0.);
    double *q = reference_.data();
    for (std::size_t i = 0; i < P.size(); ++i)
      {
        for (int d = 0; d < dim; ++d)
          *q++ = P.position[i][d];
        q += 2;
      }
    for (std::size_t w = 0; w < whole_.active.size(); ++w)
      if (whole_.active[w] >= 0)
        {
          double *r = reference_.data() + (dim + 2) * static_cast<std::size_t>(whole_.active[w]) + dim;
          r[0]      = whole_.mass[w];
          r[1]      = whole_.inertia[w];
        }
  }

  template <int dim>
  void
  HybridDisk<dim>::find_growth_probe()
  {
    growth_probe_.clear();
    if (!prm_.growth.enabled)
      return;
    const double reach = region_.overlap_width + prm_.growth.trigger_distance * mean_diameter_;
    for (const auto &cell : fe_->triangulation().active_cell_iterators())
      {
        const dealii::Point<dim> c = cell->center();
        const double             d = region_.distance(c);
        if (d > 0. && d <= reach)
          growth_probe_.push_back(c);
      }
  }

  template <int dim>
  bool
  HybridDisk<dim>::check_growth()
  {
    if (!prm_.growth.enabled)
      return false;
    const auto  &events = dem_.events();
    const double g = prm_.growth.trigger_distance * mean_diameter_, r = prm_.growth.radius * mean_diameter_;
    std::vector<std::array<double, 3>> discs;
    // a point already held by a disc of this check (with the trigger distance to spare)
    auto covered = [&](const double x, const double y) {
      for (const auto &c : discs)
        if (std::hypot(x - c[0], y - c[1]) <= c[2] - g)
          return true;
      return false;
    };
    if (growth_events_seen_ > events.size()) // the clock was reset
      growth_events_seen_ = 0;
    for (; growth_events_seen_ < events.size(); ++growth_events_seen_)
      {
        const auto  &e = events[growth_events_seen_];
        const double x = e.position[0], y = e.position[1];
        if (covered(x, y) || region_.map->contains_disc(x, y, g))
          continue;
        discs.push_back(std::array<double, 3>{{x, y, r}});
      }
    const std::size_t bond_triggers = discs.size();
    if (dem_.step_number() % prm_.growth.check_interval == 0)
      {
        const double T0 = automatic_.tensile_strength, C0 = prm_.automatic.strength_ratio * T0;
        for (const auto &c : growth_probe_)
          {
            if (covered(c[0], c[1]))
              continue;
            const auto                        s = fe_->stress(c);
            dealii::SymmetricTensor<2, 2>     plane;
            plane[0][0] = s[0][0];
            plane[1][1] = s[1][1];
            plane[0][1] = s[0][1];
            if (criterion_index(plane, T0, C0) >= prm_.growth.threshold)
              discs.push_back(std::array<double, 3>{{c[0], c[1], r}});
          }
      }
    if (discs.empty())
      return false;
    grow(discs, bond_triggers);
    return true;
  }

  template <int dim>
  void
  HybridDisk<dim>::grow(const std::vector<std::array<double, 3>> &discs, const std::size_t bond_triggers)
  {
    AssertThrow(prm_.growth.enabled && !whole_.id.empty(),
                dealii::ExcMessage("HybridDisk::grow(): the region grows only with DEM region/Growth = true."));
    if (discs.empty())
      return;
    const auto t0 = std::chrono::steady_clock::now();
    auto      &a  = dem_;
    auto      &P  = a.particles;
    GrowthEvent ev;
    ev.step          = a.step_number();
    ev.time          = a.time();
    ev.discs         = discs.size();
    ev.bond_triggers = bond_triggers;
    const std::vector<double> p0         = momentum();
    const double              E0         = zone_->total_energy() + zone_->dissipated_energy();
    const double              fe_energy0 = fe_->kinetic_energy() + fe_->strain_energy();
    // the forces added to the particles from outside the DEM in this step (FE platens: their
    // contact forces), which the next half kick needs and the rebuild's force evaluation does
    // not give: the step's total minus the DEM's own forces of the current state
    const std::size_t                     n_before = P.size();
    std::vector<DEM::Vector<dim>>         external_force = P.force;
    std::vector<DEM::AngularVector<dim>>  external_torque = P.torque;
    a.initialize_keeping_history();
    for (std::size_t i = 0; i < n_before; ++i)
      {
        external_force[i] -= P.force[i];
        external_torque[i] -= P.torque[i];
      }

    // 1. the grown region (the base map united with every disc so far: as a resumed run builds it)
    growth_discs_.insert(growth_discs_.end(), discs.begin(), discs.end());
    DemRegion grown = region_;
    grown.map       = std::make_shared<const RegionMap>(*automatic_.map, growth_discs_);

    // 2. the dormant particles it takes, from the far field; the masses unweighted first
    const std::size_t n_old = P.size();
    a.set_bridging_weights({});
    for (std::size_t w = 0; w < whole_.id.size(); ++w)
      if (whole_.active[w] >= 0)
        {
          P.mass[whole_.active[w]]    = whole_.mass[w];
          P.inertia[whole_.active[w]] = whole_.inertia[w];
        }
    std::vector<std::int64_t>            slot(whole_.id.size(), -1); // newcomer number
    std::vector<dealii::Tensor<2, dim>>  gradient;
    for (std::size_t w = 0; w < whole_.id.size(); ++w)
      {
        if (whole_.active[w] >= 0 || !(grown.alpha(dealii::Point<dim>(whole_.position[w])) > 0.))
          continue;
        const auto       s = fe_->sample(dealii::Point<dim>(whole_.position[w]));
        DEM::Vector<dim> x = whole_.position[w], v;
        for (int d = 0; d < dim; ++d)
          {
            x[d] += s.displacement[d];
            v[d] = s.velocity[d];
          }
        const auto        &L = s.velocity_gradient; // spin: half the curl of the velocity
        DEM::AngularVector<dim> spin{};
        if constexpr (dim == 2)
          spin = 0.5 * (L[1][0] - L[0][1]);
        else
          {
            spin[0] = 0.5 * (L[2][1] - L[1][2]);
            spin[1] = 0.5 * (L[0][2] - L[2][0]);
            spin[2] = 0.5 * (L[1][0] - L[0][1]);
          }
        slot[w]          = static_cast<std::int64_t>(gradient.size());
        whole_.active[w] = static_cast<std::int64_t>(P.size());
        gradient.push_back(s.displacement_gradient);
        P.position.push_back(x);
        P.velocity.push_back(v);
        P.angular_velocity.push_back(spin);
        P.force.push_back(DEM::Vector<dim>());
        P.torque.push_back(DEM::AngularVector<dim>{});
        P.radius.push_back(whole_.radius[w]);
        P.mass.push_back(whole_.mass[w]);
        P.inertia.push_back(whole_.inertia[w]);
        P.material.push_back(whole_.material[w]);
        P.id.push_back(whole_.id[w]);
        P.fixed.push_back(whole_.fixed[w]);
      }
    ev.activated = P.size() - n_old;

    // 3. their bonds: the state of the start plus the local FE strain (opening and shear displacement)
    const std::size_t nb_old = a.bonds.size();
    for (const auto &wb : whole_.bonds)
      {
        const std::int64_t ia = whole_.active[wb.a], ib = whole_.active[wb.b];
        if (ia < 0 || ib < 0 || (ia < static_cast<std::int64_t>(n_old) && ib < static_cast<std::int64_t>(n_old)))
          continue;
        DEM::Bond<dim> bd = wb;
        std::size_t    wa = wb.a, wz = wb.b; // whole indices of the ends a and b
        if (ia > ib)
          std::swap(wa, wz);
        bd.a = static_cast<std::uint32_t>(std::min(ia, ib));
        bd.b = static_cast<std::uint32_t>(std::max(ia, ib));
        if (ia > ib)
          {
            // the state was of the bond seen from its other end: B's force on B is A's force on A
            bd.state.shear_force = -bd.state.shear_force;
            bd.state.moment      = -bd.state.moment;
          }
        if (bd.state.status != DEM::BondStatus::broken)
          {
            const DEM::Vector<dim> X  = whole_.position[wz] - whole_.position[wa];
            const DEM::Vector<dim> n  = X / X.norm();
            const DEM::Vector<dim> du = (P.position[bd.b] - whole_.position[wz]) - (P.position[bd.a] - whole_.position[wa]);
            dealii::Tensor<2, dim> G;
            double                 count = 0.;
            for (const std::size_t w : {wa, wz})
              if (slot[w] >= 0)
                {
                  G += gradient[slot[w]];
                  count += 1.;
                }
            G /= count;
            DEM::Vector<dim> e; // the strain's stretch of the bond vector
            for (int i = 0; i < dim; ++i)
              for (int j = 0; j < dim; ++j)
                e[i] += 0.5 * (G[i][j] + G[j][i]) * X[j];
            const DEM::Vector<dim> shear = e - (e * n) * n;
            const auto g = DEM::bond_geometry<dim>(a.materials()[P.material[bd.a]].bond, P.radius[bd.a],
                                                   P.radius[bd.b], a.settings().thickness);
            bd.state.opening += du * n;
            bd.state.max_opening = std::max(bd.state.max_opening, bd.state.opening);
            bd.state.shear_force -= g.k_shear * shear;
          }
        a.bonds.push_back(bd);
      }
    ev.new_bonds = a.bonds.size() - nb_old;

    // 3b. the particles that joined the DEM-only region relax from the affine strain (a random
    // packing's relaxed state is softer than the affine one), everything else held
    if (prm_.growth.relaxation_steps > 0 && ev.activated > 0)
      {
        a.initialize_keeping_history(); // the activated particles in the contact search
        std::vector<std::uint8_t> free(P.size(), 0);
        for (std::size_t i = 0; i < P.size(); ++i)
          {
            const dealii::Point<dim> x(P.position[i]);
            if (grown.alpha(x) >= 1. && (i >= n_old || region_.alpha(x) < 1.))
              {
                free[i] = 1;
                ++ev.relaxed;
              }
          }
        ev.relaxation_release = a.relax(free, prm_.growth.relaxation_steps, 0.9);
      }

    // 4. the far field and the constraints on the grown region, the far field's state taken over
    DEM::StateArrays fe_state, watch;
    fe_->save_state(fe_state, "fe.");
    auto &offset = fe_state["fe.damping_offset"]; // constraint forces of the replaced zone
    std::fill(offset.begin(), offset.end(), 0.);
    zone_->save_state(watch, "z.");
    const DEM::StateArrays damage = {{"z.damage", watch["z.damage"]}};
    const auto             t      = zone_->timings();
    for (int k = 0; k < 3; ++k)
      timings_before_[k] += t[k];
    HybridSetupRecord record;
    record.measured               = measured_;
    record.n_particles_all        = n_all_;
    record.calibration_particles  = n_calibration_;
    record.mean_particle_diameter = mean_diameter_;
    record.growth_discs           = growth_discs_;
    record.base_map               = automatic_.map;
    record.automatic              = automatic_;
    record.mid_run                = true;
    auto far = make_hybrid_far_field<dim>(prm_, a, diameter_, thickness_, porosity_, local_damping_,
                                          hybrid_disk_mesh(), {}, nullptr, &record);
    zone_                 = std::move(far.zone); // the old zone refers to the old far field: first
    fe_                   = std::move(far.solid);
    region_               = far.region;
    n_kept_               = P.size();
    overlap_cells_across_ = far.overlap_cells_across;
    resolution_warning_   = far.resolution_warning;
    fe_->load_state_reweighted(fe_state, "fe.");
    zone_->load_state(damage, "z.");
    zone_->reset_references();
    zone_->set_stop_on_damage(false); // a growing region: watch_growing_region() stops
    ev.region_energy = fe_energy0 - (fe_->kinetic_energy() + fe_->strain_energy());

    // 5. the momentum: a rigid motion of the activated particles restores it
    const std::vector<double> p1 = momentum();
    double                    scale = 0.; // sum of m |v|, for the record
    for (std::size_t i = 0; i < P.size(); ++i)
      scale += P.mass[i] * P.velocity[i].norm();
    double dp = 0.;
    for (int d = 0; d < dim; ++d)
      dp += (p1[d] - p0[d]) * (p1[d] - p0[d]);
    ev.momentum_change = scale > 0. ? std::sqrt(dp) / scale : 0.;
    if (ev.activated > 0)
      {
        constexpr int   nr = n_rotations<dim>(), nu = dim + nr;
        Eigen::MatrixXd A  = Eigen::MatrixXd::Zero(nu, nu);
        Eigen::VectorXd rhs(nu);
        for (int k = 0; k < nu; ++k)
          rhs[k] = p0[k] - p1[k];
        // the momentum of the unit motions (translations, then rotations about the origin)
        for (int u = 0; u < nu; ++u)
          {
            std::vector<double> col(nu, 0.);
            for (std::size_t i = n_old; i < P.size(); ++i)
              {
                DEM::Vector<dim>        v;
                DEM::AngularVector<dim> w{};
                if (u < dim)
                  v[u] = 1.;
                else if constexpr (dim == 2)
                  {
                    w    = 1.;
                    v[0] = -P.position[i][1];
                    v[1] = P.position[i][0];
                  }
                else
                  {
                    w[u - dim] = 1.;
                    v          = DEM::cross(w, P.position[i]);
                  }
                for (int d = 0; d < dim; ++d)
                  col[d] += P.mass[i] * v[d];
                add_moment<dim>(col, P.mass[i], P.position[i], v);
                if constexpr (dim == 2)
                  col[2] += P.inertia[i] * w;
                else
                  for (int d = 0; d < 3; ++d)
                    col[3 + d] += P.inertia[i] * w[d];
              }
            for (int k = 0; k < nu; ++k)
              A(k, u) = col[k];
          }
        const Eigen::VectorXd c = A.fullPivLu().solve(rhs);
        double kinetic_before = 0., kinetic_after = 0.;
        for (std::size_t i = n_old; i < P.size(); ++i)
          {
            kinetic_before += 0.5 * P.mass[i] * P.velocity[i].norm_square();
            DEM::Vector<dim>        v;
            DEM::AngularVector<dim> w{};
            for (int d = 0; d < dim; ++d)
              v[d] = c[d];
            if constexpr (dim == 2)
              {
                w = c[2];
                v[0] -= c[2] * P.position[i][1];
                v[1] += c[2] * P.position[i][0];
                kinetic_before += 0.5 * P.inertia[i] * P.angular_velocity[i] * P.angular_velocity[i];
              }
            else
              {
                for (int d = 0; d < 3; ++d)
                  w[d] = c[3 + d];
                v += DEM::cross(w, P.position[i]);
                kinetic_before += 0.5 * P.inertia[i] * P.angular_velocity[i].norm_square();
              }
            P.velocity[i] += v;
            P.angular_velocity[i] += w;
            kinetic_after += 0.5 * P.mass[i] * P.velocity[i].norm_square();
            if constexpr (dim == 2)
              kinetic_after += 0.5 * P.inertia[i] * P.angular_velocity[i] * P.angular_velocity[i];
            else
              kinetic_after += 0.5 * P.inertia[i] * P.angular_velocity[i].norm_square();
          }
        ev.corrected_kinetic_change = kinetic_after - kinetic_before;
      }
    a.initialize_keeping_history(); // the dashpots see the corrected velocities
    for (std::size_t i = 0; i < n_before; ++i)
      {
        P.force[i] += external_force[i];
        P.torque[i] += external_torque[i];
      }

    // 6. the energy change goes into the balance's start
    const double E1  = zone_->total_energy() + zone_->dissipated_energy();
    ev.energy_change = E1 - E0;
    initial_energy_ += E1 - E0;
    record_reference();
    find_growth_probe();
    ev.active_after = P.size();
    ev.seconds      = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    growth_.push_back(ev);
  }

  template <int dim>
  void
  HybridDisk<dim>::save_growth(DEM::StateArrays &state) const
  {
    if (!prm_.growth.enabled)
      return;
    auto &discs = state["hybrid_growth_discs"];
    discs.clear();
    for (const auto &c : growth_discs_)
      discs.insert(discs.end(), c.begin(), c.end());
    auto &events = state["hybrid_growth_events"];
    events.clear();
    for (const auto &e : growth_)
      events.insert(events.end(),
                    {static_cast<double>(e.step), e.time, static_cast<double>(e.discs),
                     static_cast<double>(e.bond_triggers), static_cast<double>(e.activated),
                     static_cast<double>(e.new_bonds), static_cast<double>(e.active_after), e.energy_change,
                     e.region_energy, e.momentum_change, e.corrected_kinetic_change, e.seconds,
                     static_cast<double>(e.relaxed), e.relaxation_release});
    state["hybrid_growth_seen"] = {static_cast<double>(growth_events_seen_), timings_before_[0], timings_before_[1],
                                   timings_before_[2]};
    state["hybrid_growth_absorbed"].assign(absorbed_.begin(), absorbed_.end());
    const std::size_t n = whole_.id.size();
    auto             &x = state["hybrid_whole_position"];
    auto             &s = state["hybrid_whole_scalars"];
    x.clear();
    s.clear();
    for (std::size_t i = 0; i < n; ++i)
      {
        DEM::append<dim>(x, whole_.position[i]);
        s.insert(s.end(), {whole_.radius[i], whole_.mass[i], whole_.inertia[i], static_cast<double>(whole_.material[i]),
                           static_cast<double>(whole_.id[i]), static_cast<double>(whole_.fixed[i]),
                           static_cast<double>(whole_.active[i])});
      }
    auto &b = state["hybrid_whole_bonds"];
    b.clear();
    for (const auto &bd : whole_.bonds)
      {
        b.insert(b.end(), {static_cast<double>(bd.a), static_cast<double>(bd.b), bd.state.opening,
                           bd.state.max_opening});
        DEM::append<dim>(b, bd.state.shear_force);
        if constexpr (dim == 2)
          DEM::append(b, bd.state.moment);
        else
          DEM::append<3>(b, bd.state.moment);
        b.push_back(static_cast<double>(static_cast<int>(bd.state.status)));
      }
  }

  template <int dim>
  void
  HybridDisk<dim>::load_growth(const DEM::StateArrays &state)
  {
    if (!prm_.growth.enabled)
      return;
    const auto &discs = DEM::state_array(state, "hybrid_growth_discs");
    growth_discs_.clear();
    for (std::size_t k = 0; k + 2 < discs.size(); k += 3)
      growth_discs_.push_back(std::array<double, 3>{{discs[k], discs[k + 1], discs[k + 2]}});
    const auto &events = DEM::state_array(state, "hybrid_growth_events");
    growth_.clear();
    constexpr std::size_t record = 14;
    AssertThrow(events.size() % record == 0,
                dealii::ExcMessage("The checkpoint's array 'hybrid_growth_events' is damaged."));
    for (std::size_t k = 0; k + record - 1 < events.size(); k += record)
      {
        GrowthEvent e;
        e.step                     = static_cast<std::uint64_t>(events[k]);
        e.time                     = events[k + 1];
        e.discs                    = static_cast<std::size_t>(events[k + 2]);
        e.bond_triggers            = static_cast<std::size_t>(events[k + 3]);
        e.activated                = static_cast<std::size_t>(events[k + 4]);
        e.new_bonds                = static_cast<std::size_t>(events[k + 5]);
        e.active_after             = static_cast<std::size_t>(events[k + 6]);
        e.energy_change            = events[k + 7];
        e.region_energy            = events[k + 8];
        e.momentum_change          = events[k + 9];
        e.corrected_kinetic_change = events[k + 10];
        e.seconds                  = events[k + 11];
        e.relaxed                  = static_cast<std::size_t>(events[k + 12]);
        e.relaxation_release       = events[k + 13];
        growth_.push_back(e);
      }
    const auto &seen    = DEM::state_array(state, "hybrid_growth_seen", 4);
    growth_events_seen_ = static_cast<std::size_t>(seen[0]);
    for (int k = 0; k < 3; ++k)
      timings_before_[k] = seen[1 + k];
    const auto &absorbed = DEM::state_array(state, "hybrid_growth_absorbed");
    absorbed_.assign(absorbed.begin(), absorbed.end());
    const auto       &s = DEM::state_array(state, "hybrid_whole_scalars");
    const std::size_t n = s.size() / 7;
    const auto       &x = DEM::state_array(state, "hybrid_whole_position", dim * n);
    whole_              = WholePacking();
    const double *q     = x.data();
    for (std::size_t i = 0; i < n; ++i)
      {
        DEM::Vector<dim> p;
        DEM::take<dim>(q, p);
        whole_.position.push_back(p);
        const double *r = s.data() + 7 * i;
        whole_.radius.push_back(r[0]);
        whole_.mass.push_back(r[1]);
        whole_.inertia.push_back(r[2]);
        whole_.material.push_back(static_cast<std::uint32_t>(r[3]));
        whole_.id.push_back(static_cast<std::uint64_t>(r[4]));
        whole_.fixed.push_back(static_cast<std::uint8_t>(r[5]));
        whole_.active.push_back(static_cast<std::int64_t>(r[6]));
      }
    const auto &b = DEM::state_array(state, "hybrid_whole_bonds");
    AssertThrow(b.size() % bond_record_size<dim>() == 0,
                dealii::ExcMessage("The checkpoint's array 'hybrid_whole_bonds' is damaged."));
    for (const double *p = b.data(); p < b.data() + b.size();)
      {
        DEM::Bond<dim> bd;
        bd.a                  = static_cast<std::uint32_t>(*p++);
        bd.b                  = static_cast<std::uint32_t>(*p++);
        bd.state.opening      = *p++;
        bd.state.max_opening  = *p++;
        DEM::take<dim>(p, bd.state.shear_force);
        if constexpr (dim == 2)
          DEM::take(p, bd.state.moment);
        else
          DEM::take<3>(p, bd.state.moment);
        bd.state.status = static_cast<DEM::BondStatus>(static_cast<int>(*p++));
        whole_.bonds.push_back(bd);
      }
  }

#define COUPLING_HYBRID_GROWTH_INSTANTIATE(dim)                                                                   \
  template std::vector<double> HybridDisk<dim>::momentum() const;                                                 \
  template void                HybridDisk<dim>::record_reference();                                               \
  template void                HybridDisk<dim>::find_growth_probe();                                              \
  template bool                HybridDisk<dim>::check_growth();                                                   \
  template void HybridDisk<dim>::grow(const std::vector<std::array<double, 3>> &, const std::size_t);             \
  template void HybridDisk<dim>::save_growth(DEM::StateArrays &) const;                                           \
  template void HybridDisk<dim>::load_growth(const DEM::StateArrays &);

  COUPLING_HYBRID_GROWTH_INSTANTIATE(2)
  COUPLING_HYBRID_GROWTH_INSTANTIATE(3)
#undef COUPLING_HYBRID_GROWTH_INSTANTIATE
} // namespace Coupling
