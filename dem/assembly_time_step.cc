/**
 * @file assembly_time_step.cc
 * BondedAssembly time step control: the critical step from the bond, contact
 * and wall stiffnesses and the contact dashpots (PHYSICS.md §3.2), the stable
 * (safety factor, coupling cap) and prescribed steps, and the periodic
 * stability check that throws with a diagnostic.
 * May call the stiffness functions of contact_law.h and bond_law.h and the
 * helpers of assembly_internal.h.
 */
#include <dem/assembly.h>
#include <dem/assembly_internal.h>
#include <dem/bond_law.h>

#include <deal.II/base/exceptions.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>

namespace DEM
{
  using namespace internal::assembly;

  template <int dim>
  double
  BondedAssembly<dim>::critical_time_step() const
  {
    const std::size_t n = particles.size();
    const double      t = settings_.thickness;
    std::vector<double> k_tran(n, 0.), k_rot(n, 0.);
    // contact dashpots (Material/Contact/... viscous damping): their summed
    // coefficients per particle, for the damped bound below
    bool dashpots = false;
    for (const auto &m : materials_)
      dashpots = dashpots || m.contact.normal_damping > 0. || m.contact.shear_damping > 0.;
    std::vector<double> c_tran(dashpots ? n : 0, 0.);
    for (std::size_t k = 0; k < neighbors_.pairs().size(); ++k)
      {
        const auto   a = neighbors_.pairs()[k].first, b = neighbors_.pairs()[k].second;
        const auto  &m = materials_[particles.material[a]];
        const auto   s = contact_stiffness<dim>(m.contact, particles.radius[a], particles.radius[b], t);
        const double wp = pair_weight(a, b);
        const double kt = wp * std::max(s.normal, s.shear);
        k_tran[a] += kt;
        k_tran[b] += kt;
        k_rot[a] += wp * s.shear * sq(particles.radius[a]);
        k_rot[b] += wp * s.shear * sq(particles.radius[b]);
        if (dashpots)
          {
            // the force loop's dashpot: 2 beta sqrt(m_ab k) with the reduced mass m_ab
            const double mc = particles.mass[a] * particles.mass[b] / (particles.mass[a] + particles.mass[b]);
            const double c  = 2. * std::max(m.contact.normal_damping * std::sqrt(mc * wp * s.normal),
                                           m.contact.shear_damping * std::sqrt(mc * wp * s.shear));
            c_tran[a] += c;
            c_tran[b] += c;
          }
      }
    for (const auto &bd : bonds)
      {
        if (bd.state.status == BondStatus::broken)
          continue;
        const auto &m = materials_[particles.material[bd.a]];
        const auto  g = bond_geometry<dim>(m.bond, particles.radius[bd.a], particles.radius[bd.b], t);
        const double wp = pair_weight(bd.a, bd.b);
        const double kt = wp * std::max(g.k_normal, g.k_shear);
        k_tran[bd.a] += kt;
        k_tran[bd.b] += kt;
        k_rot[bd.a] += wp * (g.k_shear * sq(particles.radius[bd.a]) + g.k_bending + g.k_twist);
        k_rot[bd.b] += wp * (g.k_shear * sq(particles.radius[bd.b]) + g.k_bending + g.k_twist);
      }
    for (const auto &c : wall_candidates_)
      {
        const auto &m = materials_[particles.material[c.particle]];
        const auto  s = contact_stiffness<dim>(m.contact, particles.radius[c.particle],
                                               std::numeric_limits<double>::infinity(), t);
        const double wp = pair_weight(c.particle, c.particle);
        k_tran[c.particle] += wp * std::max(s.normal, s.shear);
        k_rot[c.particle] += wp * s.shear * sq(particles.radius[c.particle]);
      }
    double dt = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < n; ++i)
      {
        double ktr = k_tran[i], kro = k_rot[i];
        if (ktr == 0.)
          {
            // a free particle: assume one contact with an equal particle, so the
            // step is already safe when it first touches something
            const auto &m = materials_[particles.material[i]];
            const auto  s = contact_stiffness<dim>(m.contact, particles.radius[i], particles.radius[i], t);
            const double wp = pair_weight(i, i);
            ktr           = wp * std::max(s.normal, s.shear);
            kro           = wp * s.shear * sq(particles.radius[i]);
          }
        // viscous damping shrinks the stable step of the central difference
        // scheme from 2/omega to 2/omega (sqrt(1 + zeta^2) - zeta) (Belytschko,
        // Liu & Moran 2000, 6.2): zeta = c/(2 sqrt(m k)) of the particle; with
        // Normal viscous damping = 1 the undamped step blew the genesis up
        const double zeta   = dashpots ? c_tran[i] / (2. * std::sqrt(particles.mass[i] * ktr)) : 0.;
        const double factor = zeta > 0. ? std::sqrt(1. + zeta * zeta) - zeta : 1.;
        dt = std::min(dt, factor * std::sqrt(particles.mass[i] / ktr));
        if (kro > 0.)
          dt = std::min(dt, factor * std::sqrt(particles.inertia[i] / kro));
      }
    return dt;
  }

  template <int dim>
  double
  BondedAssembly<dim>::stable_time_step() const
  {
    const double dt = settings_.time_step_safety * critical_time_step();
    return time_step_limit_ > 0. ? std::min(dt, time_step_limit_) : dt;
  }

  template <int dim>
  void
  BondedAssembly<dim>::set_time_step(const double dt)
  {
    AssertThrow(dt >= 0. && std::isfinite(dt),
                dealii::ExcMessage("DEM/Time step = " + std::to_string(dt) + " s: must be >= 0 (0 = automatic)."));
    if (dt == 0.)
      {
        automatic_dt_ = true;
        dt_           = stable_time_step();
        return;
      }
    // the particles' own limit, without the safety factor and without a
    // coupling's cap: the coupled side checks its own critical step
    // (FEM::ElasticSolid::begin_step())
    const double critical = critical_time_step();
    if (dt > critical)
      {
        std::ostringstream s;
        s << "DEM/Time step = " << dt << " s exceeds the stable time step " << critical
          << " s (min sqrt(m/k) over the particles for the current bonds and contacts); "
             "set a smaller value or 0 for the automatic step.";
        AssertThrow(false, dealii::ExcMessage(s.str()));
      }
    automatic_dt_ = false;
    dt_           = dt;
  }

  template <int dim>
  void
  BondedAssembly<dim>::set_time_step_limit(const double limit)
  {
    AssertThrow(limit >= 0. && !std::isnan(limit),
                dealii::ExcMessage("time step limit = " + std::to_string(limit) + " s: must be >= 0 (0: none)."));
    time_step_limit_ = limit;
    if (automatic_dt_ && particles.size() > 0)
      dt_ = stable_time_step();
  }

  template <int dim>
  void
  BondedAssembly<dim>::check_stability()
  {
    double      max_v2 = 0.;
    double      min_r  = std::numeric_limits<double>::infinity();
    std::size_t worst  = 0;
    for (std::size_t i = 0; i < particles.size(); ++i)
      {
        if (!finite(particles.position[i]) || !finite(particles.velocity[i]))
          {
            std::ostringstream s;
            s << "The DEM run became unstable at step " << step_ << " (t = " << time_ << " s): particle "
              << particles.id[i] << " has a non-finite position or velocity. Time step " << dt_
              << " s; lower 'DEM/Time step safety factor' (now " << settings_.time_step_safety
              << ") or the prescribed time step.";
            AssertThrow(false, dealii::ExcMessage(s.str()));
          }
        const double v2 = particles.velocity[i].norm_square();
        if (v2 > max_v2)
          {
            max_v2 = v2;
            worst  = i;
          }
        min_r = std::min(min_r, particles.radius[i]);
      }
    if (particles.size() > 0 && std::sqrt(max_v2) * dt_ > 0.05 * particles.radius[worst])
      {
        std::ostringstream s;
        s << "The DEM run became unstable at step " << step_ << " (t = " << time_ << " s): particle "
          << particles.id[worst] << " moved " << std::sqrt(max_v2) * dt_ / particles.radius[worst]
          << " of its radius in one step (limit 0.05). Time step " << dt_ << " s vs stable "
          << critical_time_step() << " s; ";
        // a particle with nothing around it is not unstable: a force that nothing holds drives it
        // (an external load on an unbonded particle), and a smaller step would not help
        bool held = false;
        for (const auto &bd : bonds)
          held = held || (bd.state.status != BondStatus::broken && (bd.a == worst || bd.b == worst));
        for (const auto &pr : neighbors_.pairs())
          held = held || pr.first == worst || pr.second == worst;
        for (const auto &c : wall_candidates_)
          held = held || c.particle == worst;
        if (held)
          s << "lower 'DEM/Time step safety factor' or the prescribed time step, or slow the loading.";
        else
          s << "it has no intact bond and no neighbour or wall within the Verlet skin (it is at "
            << particles.position[worst] << " m, at " << std::sqrt(max_v2)
            << " m/s): it flies free, driven by a force that nothing holds (a load on an unbonded particle), and a "
               "smaller time step would not help.";
        AssertThrow(false, dealii::ExcMessage(s.str()));
      }
    if (automatic_dt_)
      dt_ = stable_time_step();
    else
      {
        const double stable = critical_time_step();
        if (dt_ > stable)
          {
            std::ostringstream s;
            s << "DEM/Time step = " << dt_ << " s exceeds the stable step " << stable << " s at step " << step_
              << " (new contacts stiffened the assembly); set a smaller value or 0 for the automatic step.";
            AssertThrow(false, dealii::ExcMessage(s.str()));
          }
      }
  }

  // explicit instantiations of the members defined here, one by one: a unit
  // with `template class` refers only weakly to the members it does not define,
  // and the link of the LTO archive would then leave out the unit that defines them
  template double BondedAssembly<2>::critical_time_step() const;
  template double BondedAssembly<3>::critical_time_step() const;
  template double BondedAssembly<2>::stable_time_step() const;
  template double BondedAssembly<3>::stable_time_step() const;
  template void BondedAssembly<2>::set_time_step(const double);
  template void BondedAssembly<3>::set_time_step(const double);
  template void BondedAssembly<2>::set_time_step_limit(const double);
  template void BondedAssembly<3>::set_time_step_limit(const double);
  template void BondedAssembly<2>::check_stability();
  template void BondedAssembly<3>::check_stability();
} // namespace DEM
