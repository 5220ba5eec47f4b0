/**
 * @file assembly_energy.cc
 * The energy budget (PHYSICS.md: balance check): EnergyBudget::balance_error(),
 * BondedAssembly::energy() (kinetic energy and the elastic energy stored in
 * contacts, wall contacts and bonds, on top of the dissipation and work the
 * step accumulates) and reset_energy_accounting().
 * May call the stored-energy functions of contact_law.h and bond_law.h and the
 * helpers of assembly_internal.h.
 */
#include <dem/assembly.h>
#include <dem/assembly_internal.h>
#include <dem/bond_law.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace DEM
{
  using namespace internal::assembly;

  double
  EnergyBudget::balance_error() const
  {
    const double lhs   = initial + boundary_work;
    const double rhs   = kinetic + stored_contacts + stored_bonds + total_dissipated();
    const double scale = std::max({std::abs(lhs), std::abs(rhs), std::numeric_limits<double>::min()});
    return std::abs(lhs - rhs) / scale;
  }

  template <int dim>
  EnergyBudget
  BondedAssembly<dim>::energy() const
  {
    EnergyBudget e = energy_;
    e.kinetic = e.stored_contacts = e.stored_bonds = 0.;
    const double t = settings_.thickness;
    for (std::size_t i = 0; i < particles.size(); ++i)
      e.kinetic += 0.5 * particles.mass[i] * particles.velocity[i].norm_square() +
                   0.5 * particles.inertia[i] * sq(particles.angular_velocity[i]);
    for (std::size_t k = 0; k < neighbors_.pairs().size(); ++k)
      {
        const auto   a = neighbors_.pairs()[k].first, b = neighbors_.pairs()[k].second;
        const double gap = force_gap(k, (particles.position[b] - particles.position[a]).norm() -
                                            particles.radius[a] - particles.radius[b]);
        if (gap >= 0.)
          continue;
        const auto &m = materials_[particles.material[a]];
        const auto  s = contact_stiffness<dim>(m.contact, particles.radius[a], particles.radius[b], t);
        e.stored_contacts += pair_weight(a, b) * stored_energy<dim>(s, s.normal * gap, contact_state_[k]);
      }
    for_each_touching_wall_contact(
      walls, particles, wall_candidates_,
      [&](const std::size_t c, const std::uint32_t i, const double gap, const Vector<dim> &) {
        const auto &m = materials_[particles.material[i]];
        const auto  s = contact_stiffness<dim>(m.contact, particles.radius[i], std::numeric_limits<double>::infinity(), t);
        e.stored_contacts += pair_weight(i, i) * stored_energy<dim>(s, s.normal * gap, wall_state_[c]);
      });
    for (std::size_t k = 0; k < bonds.size(); ++k)
      {
        const auto &bd = bonds[k];
        if (bd.state.status == BondStatus::broken)
          continue;
        const auto &m = materials_[particles.material[bd.a]];
        const auto  g = bond_geometry<dim>(m.bond, particles.radius[bd.a], particles.radius[bd.b], t);
        if constexpr (dim == 3)
          {
            // the twist (moment along the bond axis) has its own stiffness
            // k_bar_s J: split the moment about the axis it was updated with
            const Vector<dim> nrm = bond_normal_.size() == bonds.size() ?
                                      bond_normal_[k] :
                                      (particles.position[bd.b] - particles.position[bd.a]) /
                                        (particles.position[bd.b] - particles.position[bd.a]).norm();
            e.stored_bonds += pair_weight(bd.a, bd.b) * stored_energy<dim>(m.bond, g, bd.state, nrm);
          }
        else
          e.stored_bonds += pair_weight(bd.a, bd.b) * stored_energy<dim>(m.bond, g, bd.state);
      }
    return e;
  }

  template <int dim>
  void
  BondedAssembly<dim>::reset_energy_accounting()
  {
    energy_         = EnergyBudget();
    const auto e    = energy();
    energy_.initial = e.kinetic + e.stored_contacts + e.stored_bonds;
  }

  // explicit instantiations of the members defined here, one by one: a unit
  // with `template class` refers only weakly to the members it does not define,
  // and the link of the LTO archive would then leave out the unit that defines them
  template EnergyBudget BondedAssembly<2>::energy() const;
  template EnergyBudget BondedAssembly<3>::energy() const;
  template void BondedAssembly<2>::reset_energy_accounting();
  template void BondedAssembly<3>::reset_energy_accounting();
} // namespace DEM
