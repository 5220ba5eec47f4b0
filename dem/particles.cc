#include <dem/particles.h>

#include <cmath>

namespace DEM
{
  template <int dim>
  double
  particle_mass(const double r, const double density, const double thickness)
  {
    if constexpr (dim == 2)
      return density * M_PI * r * r * thickness;
    else
      return density * 4. / 3. * M_PI * r * r * r;
  }

  template <int dim>
  double
  particle_inertia(const double m, const double r)
  {
    if constexpr (dim == 2)
      return 0.5 * m * r * r;
    else
      return 0.4 * m * r * r;
  }

  template <int dim>
  void
  ParticleStore<dim>::reserve(const std::size_t n)
  {
    position.reserve(n);
    velocity.reserve(n);
    angular_velocity.reserve(n);
    force.reserve(n);
    torque.reserve(n);
    radius.reserve(n);
    mass.reserve(n);
    inertia.reserve(n);
    material.reserve(n);
    id.reserve(n);
    fixed.reserve(n);
  }

  template <int dim>
  void
  ParticleStore<dim>::add(const Vector<dim> &x, const double r, const double density, const double thickness,
                          const std::uint32_t material_id)
  {
    const double m = particle_mass<dim>(r, density, thickness);
    id.push_back(position.size() == 0 ? 0 : id.back() + 1);
    position.push_back(x);
    velocity.emplace_back();
    angular_velocity.push_back(angular_zero<dim>());
    force.emplace_back();
    torque.push_back(angular_zero<dim>());
    radius.push_back(r);
    mass.push_back(m);
    inertia.push_back(particle_inertia<dim>(m, r));
    material.push_back(material_id);
    fixed.push_back(0);
  }

  template <int dim>
  void
  ParticleStore<dim>::update_mass(const double density, const double thickness)
  {
    for (std::size_t i = 0; i < size(); ++i)
      {
        mass[i]    = particle_mass<dim>(radius[i], density, thickness);
        inertia[i] = particle_inertia<dim>(mass[i], radius[i]);
      }
  }

  template <int dim>
  void
  ParticleStore<dim>::clear()
  {
    *this = ParticleStore<dim>();
  }

  template struct ParticleStore<2>;
  template struct ParticleStore<3>;
  template double particle_mass<2>(double, double, double);
  template double particle_mass<3>(double, double, double);
  template double particle_inertia<2>(double, double);
  template double particle_inertia<3>(double, double);
} // namespace DEM
