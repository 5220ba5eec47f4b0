/**
 * @file particle_output.h
 * ParaView output of particles, bonds and cracks (.vtu, see vtu_writer.h).
 * 2D data is written in the plane z = 0; 2D angular quantities become (0, 0, w).
 */
#pragma once

#include <dem/bonds.h>
#include <dem/contact_law.h>
#include <dem/material.h>
#include <dem/particles.h>
#include <dem/vtu_writer.h>

#include <string>
#include <vector>

namespace DEM
{
  /**
   * One VTK_VERTEX per particle at its centre.  Point data: radius (m),
   * diameter (m), velocity (m/s), angular_velocity (rad/s), force (N), id, material, fixed,
   * followed by @p extra_point_fields (one tuple per particle each, e.g. a
   * per-particle stress or the number of broken bonds).
   *
   * @tparam dim 2 or 3
   */
  template <int dim>
  void
  write_particles_vtu(const std::string &           filename,
                      const ParticleStore<dim> &    particles,
                      const std::vector<VtuField> &extra_point_fields = {});

  /**
   * Every intact or softening bond as a VTK_LINE between the two particle
   * centres (points: all particle centres).  Cell data: status (0 intact,
   * 1 softening), opening (m), max_opening (m), the bond law's forces on
   * particle b — tension T (N, tension positive, bond_tension()), shear_force
   * (3 components, N) and moment (3 components, N m; 2D: (0, 0, M)) — damage
   * (the secant stiffness lost: 1 − T_env(w_max)/(k_n w_max), 0 while the
   * opening has stayed below the softening onset, → 1 at the break opening),
   * id_a and id_b (particle ids), bond (index into @p bonds).  Forces are the
   * bond's own, not weighted by a bridging weight.
   *
   * @param[in] materials material table indexed by ParticleStore::material (the
   *            bond takes particle a's)
   * @param[in] thickness 2D out-of-plane thickness, m (ignored in 3D)
   */
  template <int dim>
  void
  write_bonds_vtu(const std::string &          filename,
                  const ParticleStore<dim> &   particles,
                  const BondStore<dim> &       bonds,
                  const std::vector<Material> &materials,
                  const double                 thickness);

  /**
   * The contact network (force chains): every touching particle–particle
   * contact as a VTK_LINE between the two centres (points: all particle
   * centres).  Cell data: normal_force (N, compression positive), shear_force
   * (3 components, N), force (magnitude, N).
   */
  template <int dim>
  void
  write_contacts_vtu(const std::string &                   filename,
                     const ParticleStore<dim> &            particles,
                     const std::vector<ContactForce<dim>> &contacts);

  /**
   * Every broken bond as a crack surface through the current contact point
   * x_a + (R_a + g/2) n (g the gap between the surfaces, n the unit normal
   * from a to b), perpendicular to n, of radius
   * R_bar = radius_multiplier * min(R_a, R_b) (bond material of particle a):
   * in 2D a VTK_LINE of length 2 R_bar in the plane, in 3D a 16-sided
   * VTK_POLYGON inscribed in the disc of radius R_bar, its vertices
   * counter-clockwise seen from the tip of n (polygon normal = n).
   * Cell data: type (crack_types[bond], -1 if @p crack_types is empty),
   * bond (index into @p bonds), normal (3 components).
   *
   * @param[in] materials   material table indexed by ParticleStore::material
   * @param[in] crack_types empty, or one entry per bond (e.g. a BondEventType)
   */
  template <int dim>
  void
  write_cracks_vtu(const std::string &          filename,
                   const ParticleStore<dim> &   particles,
                   const BondStore<dim> &       bonds,
                   const std::vector<Material> &materials,
                   const std::vector<int> &     crack_types = {});

  /** Number of sides of the polygon that stands for a 3D crack disc. */
  constexpr unsigned int crack_polygon_sides = 16;
} // namespace DEM
