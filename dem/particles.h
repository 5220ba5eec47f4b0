/**
 * @file particles.h
 * Particles as a struct of arrays, indexed 0..size()-1 (indices, not pointers).
 * 2D: disks of thickness t (mass rho pi R^2 t, inertia m R^2/2 about z);
 * 3D: spheres (mass rho 4/3 pi R^3, inertia 2/5 m R^2).
 */
#pragma once

#include <dem/types.h>

#include <cstdint>
#include <vector>

namespace DEM
{
  template <int dim>
  struct ParticleStore
  {
    std::vector<Vector<dim>>        position;          ///< m
    std::vector<Vector<dim>>        velocity;          ///< m/s
    std::vector<AngularVector<dim>> angular_velocity;  ///< rad/s
    std::vector<Vector<dim>>        force;             ///< N (current step)
    std::vector<AngularVector<dim>> torque;            ///< N m (current step)
    std::vector<double>             radius;            ///< m
    std::vector<double>             mass;              ///< kg
    std::vector<double>             inertia;           ///< kg m^2
    std::vector<std::uint32_t>      material;          ///< index into the material table
    std::vector<std::uint64_t>      id;                ///< global id, stable across I/O
    /** 1 if the particle's velocity is prescribed (grips), 0 if free. */
    std::vector<std::uint8_t>       fixed;

    std::size_t
    size() const
    {
      return position.size();
    }

    void
    reserve(const std::size_t n);

    /** Append a particle at rest; mass and inertia from @p density and, in 2D, @p thickness. */
    void
    add(const Vector<dim> &x, const double r, const double density, const double thickness,
        const std::uint32_t material_id = 0);

    /** Recompute mass and inertia (after radii changed), for one density for all. */
    void
    update_mass(const double density, const double thickness);

    /** Remove all particles. */
    void
    clear();

    /** Bytes held per particle by the arrays above. */
    static constexpr std::size_t
    bytes_per_particle()
    {
      return 4 * sizeof(Vector<dim>) + 2 * sizeof(AngularVector<dim>) + 3 * sizeof(double) +
             sizeof(std::uint32_t) + sizeof(std::uint64_t) + sizeof(std::uint8_t);
    }
  };

  /** Mass of a particle of radius r (2D: disk of thickness t). */
  template <int dim>
  double
  particle_mass(const double r, const double density, const double thickness);

  /** Moment of inertia of a particle of mass m and radius r. */
  template <int dim>
  double
  particle_inertia(const double m, const double r);
} // namespace DEM
