/**
 * @file assembly_measures.cc
 * BondedAssembly measurements of the current state: bond counts,
 * coordination and touching contacts, and the average and per-particle
 * (Love–Weber) stresses (PHYSICS.md §4.1, §4.2) from the pair forces rebuilt
 * from the contact and bond states (for_each_pair_force()).
 * May call the stiffness and tension functions of contact_law.h and bond_law.h
 * and the helpers of assembly_internal.h.
 */
#include <dem/assembly.h>
#include <dem/assembly_internal.h>
#include <dem/bond_law.h>

#include <cmath>
#include <limits>

namespace DEM
{
  using namespace internal::assembly;

  template <int dim>
  BondCounts
  BondedAssembly<dim>::bond_counts() const
  {
    BondCounts c;
    for (const auto &b : bonds)
      {
        if (b.state.status == BondStatus::intact)
          ++c.intact;
        else if (b.state.status == BondStatus::softening)
          ++c.softening;
        else
          ++c.broken;
      }
    return c;
  }

  template <int dim>
  std::vector<unsigned int>
  BondedAssembly<dim>::coordination() const
  {
    std::vector<unsigned int> z(particles.size(), 0);
    for (const auto &pr : neighbors_.pairs())
      {
        const double d = (particles.position[pr.second] - particles.position[pr.first]).norm();
        if (d < particles.radius[pr.first] + particles.radius[pr.second])
          {
            ++z[pr.first];
            ++z[pr.second];
          }
      }
    for (const auto &c : wall_candidates_)
      {
        double      gap;
        Vector<dim> nrm;
        if (walls[c.wall].gap_and_normal(particles.position[c.particle], particles.radius[c.particle], gap, nrm) &&
            gap < 0.)
          ++z[c.particle];
      }
    return z;
  }

  template <int dim>
  double
  BondedAssembly<dim>::mean_coordination() const
  {
    const auto z = coordination();
    double     s = 0.;
    for (const auto zi : z)
      s += zi;
    return z.empty() ? 0. : s / z.size();
  }

  template <int dim>
  std::size_t
  BondedAssembly<dim>::n_contacts() const
  {
    std::size_t n = 0;
    for (const auto &pr : neighbors_.pairs())
      if ((particles.position[pr.second] - particles.position[pr.first]).norm() <
          particles.radius[pr.first] + particles.radius[pr.second])
        ++n;
    return n;
  }

  template <int dim>
  template <typename F>
  void
  BondedAssembly<dim>::for_each_pair_force(F &&f) const
  {
    // forces rebuilt from the states (the per-pair buffers exist only with
    // several threads): contact -F_n n + F_s with F_n = K_n g (dashpots left
    // out), bond -T n + F_s_bar; all as force on b.
    const double t = settings_.thickness;
    const auto & P = particles;
    for (std::size_t k = 0; k < neighbors_.pairs().size(); ++k)
      {
        const auto        a = neighbors_.pairs()[k].first, b = neighbors_.pairs()[k].second;
        const Vector<dim> L = P.position[b] - P.position[a];
        const double      d = L.norm(), gap = force_gap(k, d - P.radius[a] - P.radius[b]);
        if (gap >= 0.)
          continue;
        const auto s = contact_stiffness<dim>(materials_[P.material[a]].contact, P.radius[a], P.radius[b], t);
        f(a, b, pair_weight(a, b) * ((-(s.normal * gap) / d) * L + contact_state_[k].shear_force));
      }
    for (std::size_t k = 0; k < bonds.size(); ++k)
      if (bonds[k].state.status != BondStatus::broken)
        {
          const Vector<dim> L = P.position[bonds[k].b] - P.position[bonds[k].a];
          const auto &      m = materials_[P.material[bonds[k].a]].bond;
          const double      T =
            bond_tension<dim>(m, bond_geometry<dim>(m, P.radius[bonds[k].a], P.radius[bonds[k].b], t), bonds[k].state);
          f(bonds[k].a, bonds[k].b,
            pair_weight(bonds[k].a, bonds[k].b) * ((-T / L.norm()) * L + bonds[k].state.shear_force));
        }
  }

  template <int dim>
  std::vector<ContactForce<dim>>
  BondedAssembly<dim>::contact_forces() const
  {
    std::vector<ContactForce<dim>> out;
    const auto &                   P = particles;
    for (std::size_t k = 0; k < neighbors_.pairs().size(); ++k)
      {
        const auto   a = neighbors_.pairs()[k].first, b = neighbors_.pairs()[k].second;
        const double d = (P.position[b] - P.position[a]).norm();
        const double gap = force_gap(k, d - P.radius[a] - P.radius[b]);
        if (gap >= 0.)
          continue;
        const auto s =
          contact_stiffness<dim>(materials_[P.material[a]].contact, P.radius[a], P.radius[b], settings_.thickness);
        out.push_back({a, b, -s.normal * gap, contact_state_[k].shear_force});
      }
    return out;
  }

  template <int dim>
  std::vector<WallContactPoint<dim>>
  BondedAssembly<dim>::wall_contacts() const
  {
    std::vector<WallContactPoint<dim>> out;
    const double                       inf = std::numeric_limits<double>::infinity();
    for (const auto &c : wall_candidates_)
      {
        double      gap;
        Vector<dim> nrm;
        const auto  i = c.particle;
        if (!walls[c.wall].gap_and_normal(particles.position[i], particles.radius[i], gap, nrm) || gap >= 0.)
          continue;
        const auto s = contact_stiffness<dim>(materials_[particles.material[i]].contact, particles.radius[i], inf,
                                              settings_.thickness);
        out.push_back({c.wall, i, particles.position[i] + (particles.radius[i] + 0.5 * gap) * nrm, -s.normal * gap});
      }
    return out;
  }

  template <int dim>
  std::vector<dealii::Tensor<2, dim>>
  BondedAssembly<dim>::average_stresses(const std::vector<Vector<dim>> &centers, const double radius) const
  {
    std::vector<dealii::Tensor<2, dim>> s(centers.size());
    const double                        r2 = radius * radius;
    auto add = [&](const std::uint32_t a, const std::uint32_t b, const Vector<dim> &f) {
      const Vector<dim> L  = particles.position[b] - particles.position[a];
      const double      d  = L.norm();
      const double      g  = d - particles.radius[a] - particles.radius[b];
      const Vector<dim> xc = particles.position[a] + (particles.radius[a] + 0.5 * g) / d * L;
      for (std::size_t k = 0; k < centers.size(); ++k)
        if ((xc - centers[k]).norm_square() <= r2)
          s[k] -= dealii::outer_product(f, L);
    };
    for_each_pair_force(add);
    const double volume =
      dim == 2 ? M_PI * radius * radius * settings_.thickness : 4. / 3. * M_PI * radius * radius * radius;
    for (auto &t : s)
      t = 0.5 * (t + dealii::transpose(t)) / volume;
    return s;
  }

  template <int dim>
  dealii::Tensor<2, dim>
  BondedAssembly<dim>::average_stress(const Vector<dim> &center, const double radius) const
  {
    return average_stresses({center}, radius)[0];
  }

  template <int dim>
  std::vector<dealii::Tensor<2, dim>>
  BondedAssembly<dim>::particle_stress() const
  {
    const std::size_t                   n = particles.size();
    std::vector<dealii::Tensor<2, dim>> s(n);
    auto add = [&](const std::uint32_t a, const std::uint32_t b, const Vector<dim> &f) {
      const Vector<dim> L  = particles.position[b] - particles.position[a];
      const double      d  = L.norm();
      const double      g  = d - particles.radius[a] - particles.radius[b];
      const Vector<dim> nn = L / d;
      // (x_c - x_p) (x) f(c -> p)
      s[a] += dealii::outer_product((particles.radius[a] + 0.5 * g) * nn, -f);
      s[b] += dealii::outer_product(-(particles.radius[b] + 0.5 * g) * nn, f);
    };
    for_each_pair_force(add);
    for_each_touching_wall_contact(
      walls, particles, wall_candidates_,
      [&](const std::size_t c, const std::uint32_t i, const double gap, const Vector<dim> &nrm) {
        const auto &m = materials_[particles.material[i]];
        const auto  st = contact_stiffness<dim>(m.contact, particles.radius[i],
                                               std::numeric_limits<double>::infinity(), settings_.thickness);
        const Vector<dim> f_on_p = -pair_weight(i, i) * (-(st.normal * gap) * nrm + wall_state_[c].shear_force);
        s[i] += dealii::outer_product((particles.radius[i] + 0.5 * gap) * nrm, f_on_p);
      });
    for (std::size_t i = 0; i < n; ++i)
      {
        const double r = particles.radius[i];
        const double volume = dim == 2 ? M_PI * r * r * settings_.thickness : 4. / 3. * M_PI * r * r * r;
        s[i]                = 0.5 * (s[i] + dealii::transpose(s[i])) / volume;
      }
    return s;
  }

  // explicit instantiations of the members defined here, one by one: a unit
  // with `template class` refers only weakly to the members it does not define,
  // and the link of the LTO archive would then leave out the unit that defines them
  template BondCounts BondedAssembly<2>::bond_counts() const;
  template BondCounts BondedAssembly<3>::bond_counts() const;
  template std::vector<unsigned int> BondedAssembly<2>::coordination() const;
  template std::vector<unsigned int> BondedAssembly<3>::coordination() const;
  template double BondedAssembly<2>::mean_coordination() const;
  template double BondedAssembly<3>::mean_coordination() const;
  template std::size_t BondedAssembly<2>::n_contacts() const;
  template std::size_t BondedAssembly<3>::n_contacts() const;
  template dealii::Tensor<2, 2> BondedAssembly<2>::average_stress(const Vector<2> &, const double) const;
  template dealii::Tensor<2, 3> BondedAssembly<3>::average_stress(const Vector<3> &, const double) const;
  template std::vector<ContactForce<2>> BondedAssembly<2>::contact_forces() const;
  template std::vector<WallContactPoint<2>> BondedAssembly<2>::wall_contacts() const;
  template std::vector<WallContactPoint<3>> BondedAssembly<3>::wall_contacts() const;
  template std::vector<dealii::Tensor<2, 2>>
  BondedAssembly<2>::average_stresses(const std::vector<Vector<2>> &, const double) const;
  template std::vector<dealii::Tensor<2, 3>>
  BondedAssembly<3>::average_stresses(const std::vector<Vector<3>> &, const double) const;
  template std::vector<ContactForce<3>> BondedAssembly<3>::contact_forces() const;
  template std::vector<dealii::Tensor<2, 2>> BondedAssembly<2>::particle_stress() const;
  template std::vector<dealii::Tensor<2, 3>> BondedAssembly<3>::particle_stress() const;
} // namespace DEM
