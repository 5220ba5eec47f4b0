#include <deal.II/base/exceptions.h>

#include <dem/particle_output.h>

#include <algorithm>
#include <cmath>

namespace DEM
{
  using dealii::ExcMessage;

  namespace
  {
    /** A position or force as three coordinates (2D: z = 0). */
    template <int dim>
    void
    append_3d(const Vector<dim> &v, std::vector<double> &out)
    {
      for (unsigned int d = 0; d < 3; ++d)
        out.push_back(d < dim ? v[d] : 0.);
    }

    /** A 2D rotation about z as the vector (0, 0, w). */
    void
    append_angular_3d(const double w, std::vector<double> &out)
    {
      out.insert(out.end(), {0., 0., w});
    }
    void
    append_angular_3d(const Vector<3> &w, std::vector<double> &out)
    {
      append_3d<3>(w, out);
    }

    template <int dim>
    void
    check_bond_indices(const std::string &       filename,
                       const ParticleStore<dim> &particles,
                       const BondStore<dim> &    bonds,
                       const std::size_t         i)
    {
      AssertThrow(bonds[i].a < particles.size() && bonds[i].b < particles.size(),
                  ExcMessage("Output file '" + filename + "': bond " + std::to_string(i) + " joins particles " +
                             std::to_string(bonds[i].a) + " and " + std::to_string(bonds[i].b) + ", but there are " +
                             std::to_string(particles.size()) +
                             " particles; renumber the bonds when removing particles."));
    }

    /**
     * Two unit vectors that with the unit vector @p n form an orthonormal
     * basis.  Crossing with the coordinate axis least aligned with n keeps the
     * cross product far from zero.
     */
    void
    perpendicular_basis(const Vector<3> &n, Vector<3> &e1, Vector<3> &e2)
    {
      unsigned int least = 0;
      for (unsigned int d = 1; d < 3; ++d)
        if (std::abs(n[d]) < std::abs(n[least]))
          least = d;
      Vector<3> axis;
      axis[least] = 1.;
      e1          = cross(n, axis);
      e1 /= e1.norm();
      e2 = cross(n, e1);
    }

    /** Add the crack surface of one broken bond to @p grid. */
    void
    add_crack_cell(const Vector<2> &centre, const Vector<2> &normal, const double radius, VtuGrid &grid)
    {
      // In the plane the crack is the segment through the centre along the tangent.
      Vector<2> tangent;
      tangent[0]            = -normal[1];
      tangent[1]            = normal[0];
      const Vector<2> start = centre - radius * tangent;
      const Vector<2> end   = centre + radius * tangent;
      const auto      i0    = grid.add_point(start[0], start[1], 0.);
      const auto      i1    = grid.add_point(end[0], end[1], 0.);
      grid.add_cell(VtkCellType::line, {i0, i1});
    }

    void
    add_crack_cell(const Vector<3> &centre, const Vector<3> &normal, const double radius, VtuGrid &grid)
    {
      Vector<3> e1, e2;
      perpendicular_basis(normal, e1, e2);
      std::vector<std::int64_t> corners;
      for (unsigned int k = 0; k < crack_polygon_sides; ++k)
        {
          const double    angle = 2. * M_PI * k / crack_polygon_sides;
          const Vector<3> x     = centre + radius * (std::cos(angle) * e1 + std::sin(angle) * e2);
          corners.push_back(grid.add_point(x[0], x[1], x[2]));
        }
      grid.add_cell(VtkCellType::polygon, corners);
    }
  } // namespace

  template <int dim>
  void
  write_particles_vtu(const std::string &          filename,
                      const ParticleStore<dim> &   particles,
                      const std::vector<VtuField> &extra_point_fields)
  {
    const std::size_t n = particles.size();
    AssertThrow(particles.velocity.size() == n && particles.angular_velocity.size() == n &&
                  particles.force.size() == n && particles.radius.size() == n && particles.id.size() == n &&
                  particles.material.size() == n && particles.fixed.size() == n,
                ExcMessage("Output file '" + filename + "': the particle arrays have different lengths (" +
                           std::to_string(n) + " positions); add particles only through ParticleStore::add()."));

    VtuGrid             grid;
    std::vector<double> velocity, angular_velocity, force;
    std::vector<std::int64_t> id, material, fixed;
    grid.points.reserve(3 * n);
    for (std::size_t i = 0; i < n; ++i)
      {
        append_3d<dim>(particles.position[i], grid.points);
        grid.add_cell(VtkCellType::vertex, {static_cast<std::int64_t>(i)});
        append_3d<dim>(particles.velocity[i], velocity);
        append_angular_3d(particles.angular_velocity[i], angular_velocity);
        append_3d<dim>(particles.force[i], force);
        id.push_back(static_cast<std::int64_t>(particles.id[i]));
        material.push_back(particles.material[i]);
        fixed.push_back(particles.fixed[i]);
      }

    std::vector<double> diameter(particles.radius);
    for (double &d : diameter)
      d *= 2.;
    grid.point_data = {{"radius", 1, particles.radius},
                       {"diameter", 1, std::move(diameter)},
                       {"velocity", 3, std::move(velocity)},
                       {"angular_velocity", 3, std::move(angular_velocity)},
                       {"force", 3, std::move(force)},
                       {"id", 1, std::move(id)},
                       {"material", 1, std::move(material)},
                       {"fixed", 1, std::move(fixed)}};
    grid.point_data.insert(grid.point_data.end(), extra_point_fields.begin(), extra_point_fields.end());
    write_vtu(filename, grid);
  }



  template <int dim>
  void
  write_bonds_vtu(const std::string &          filename,
                  const ParticleStore<dim> &   particles,
                  const BondStore<dim> &       bonds,
                  const std::vector<Material> &materials,
                  const double                 thickness)
  {
    VtuGrid grid;
    grid.points.reserve(3 * particles.size());
    for (std::size_t i = 0; i < particles.size(); ++i)
      append_3d<dim>(particles.position[i], grid.points);

    std::vector<std::int64_t> status, index, id_a, id_b;
    std::vector<double>       opening, max_opening, tension, shear, moment, damage;
    for (std::size_t i = 0; i < bonds.size(); ++i)
      {
        const Bond<dim> &bond = bonds[i];
        if (bond.state.status == BondStatus::broken)
          continue;
        check_bond_indices(filename, particles, bonds, i);
        const std::uint32_t material = particles.material[bond.a];
        AssertThrow(material < materials.size(),
                    ExcMessage("Output file '" + filename + "': particle " + std::to_string(bond.a) +
                               " has material " + std::to_string(material) + ", but the table has " +
                               std::to_string(materials.size()) + " materials; pass the simulation's material table."));
        const BondMaterial &m = materials[material].bond;
        const BondGeometry  g = bond_geometry<dim>(m, particles.radius[bond.a], particles.radius[bond.b], thickness);
        grid.add_cell(VtkCellType::line, {bond.a, bond.b});
        status.push_back(static_cast<std::int64_t>(bond.state.status));
        opening.push_back(bond.state.opening);
        max_opening.push_back(bond.state.max_opening);
        tension.push_back(bond_tension<dim>(m, g, bond.state));
        append_3d<dim>(bond.state.shear_force, shear);
        append_angular_3d(bond.state.moment, moment);
        const double w = bond.state.max_opening;
        damage.push_back(w > 0. ? std::clamp(1. - envelope_tension(m, g, w) / (g.k_normal * w), 0., 1.) : 0.);
        id_a.push_back(static_cast<std::int64_t>(particles.id[bond.a]));
        id_b.push_back(static_cast<std::int64_t>(particles.id[bond.b]));
        index.push_back(static_cast<std::int64_t>(i));
      }

    grid.cell_data = {{"status", 1, std::move(status)},       {"opening", 1, std::move(opening)},
                      {"max_opening", 1, std::move(max_opening)}, {"tension", 1, std::move(tension)},
                      {"shear_force", 3, std::move(shear)},   {"moment", 3, std::move(moment)},
                      {"damage", 1, std::move(damage)},       {"id_a", 1, std::move(id_a)},
                      {"id_b", 1, std::move(id_b)},           {"bond", 1, std::move(index)}};
    write_vtu(filename, grid);
  }



  template <int dim>
  void
  write_contacts_vtu(const std::string &                   filename,
                     const ParticleStore<dim> &            particles,
                     const std::vector<ContactForce<dim>> &contacts)
  {
    VtuGrid grid;
    grid.points.reserve(3 * particles.size());
    for (std::size_t i = 0; i < particles.size(); ++i)
      append_3d<dim>(particles.position[i], grid.points);
    std::vector<double> normal, shear, magnitude;
    for (const ContactForce<dim> &c : contacts)
      {
        AssertThrow(c.a < particles.size() && c.b < particles.size(),
                    ExcMessage("Output file '" + filename + "': a contact refers to particle " +
                               std::to_string(std::max(c.a, c.b)) + ", but there are " +
                               std::to_string(particles.size()) + " particles."));
        grid.add_cell(VtkCellType::line, {c.a, c.b});
        normal.push_back(c.normal);
        append_3d<dim>(c.shear, shear);
        magnitude.push_back(std::sqrt(c.normal * c.normal + c.shear.norm_square()));
      }
    grid.cell_data = {{"normal_force", 1, std::move(normal)},
                      {"shear_force", 3, std::move(shear)},
                      {"force", 1, std::move(magnitude)}};
    write_vtu(filename, grid);
  }



  template <int dim>
  void
  write_cracks_vtu(const std::string &          filename,
                   const ParticleStore<dim> &   particles,
                   const BondStore<dim> &       bonds,
                   const std::vector<Material> &materials,
                   const std::vector<int> &     crack_types)
  {
    AssertThrow(crack_types.empty() || crack_types.size() == bonds.size(),
                ExcMessage("Output file '" + filename + "': " + std::to_string(crack_types.size()) +
                           " crack types for " + std::to_string(bonds.size()) +
                           " bonds; pass one type per bond or none."));

    VtuGrid                   grid;
    std::vector<std::int64_t> type, index;
    std::vector<double>       normals;
    for (std::size_t i = 0; i < bonds.size(); ++i)
      {
        const Bond<dim> &bond = bonds[i];
        if (bond.state.status != BondStatus::broken)
          continue;
        check_bond_indices(filename, particles, bonds, i);
        const std::uint32_t material = particles.material[bond.a];
        AssertThrow(material < materials.size(),
                    ExcMessage("Output file '" + filename + "': particle " + std::to_string(bond.a) +
                               " has material " + std::to_string(material) + ", but the table has " +
                               std::to_string(materials.size()) + " materials; pass the simulation's material table."));

        const Vector<dim> branch   = particles.position[bond.b] - particles.position[bond.a];
        const double      distance = branch.norm();
        AssertThrow(distance > 0.,
                    ExcMessage("Output file '" + filename + "': the particles " + std::to_string(bond.a) + " and " +
                               std::to_string(bond.b) + " of broken bond " + std::to_string(i) +
                               " are at the same place, so the crack has no orientation; the simulation is unstable "
                               "(reduce the time step)."));
        const double      r_a    = particles.radius[bond.a];
        const double      r_b    = particles.radius[bond.b];
        const Vector<dim> normal = branch / distance;
        const double      gap    = distance - r_a - r_b; // < 0 if the particles overlap
        const Vector<dim> centre = particles.position[bond.a] + (r_a + 0.5 * gap) * normal;
        // R_bar of bond_law.h, computed here so that output needs no bond-law code.
        const double bond_radius = materials[material].bond.radius_multiplier * std::min(r_a, r_b);

        add_crack_cell(centre, normal, bond_radius, grid);
        type.push_back(crack_types.empty() ? -1 : crack_types[i]);
        index.push_back(static_cast<std::int64_t>(i));
        append_3d<dim>(normal, normals);
      }

    grid.cell_data = {{"type", 1, std::move(type)}, {"bond", 1, std::move(index)}, {"normal", 3, std::move(normals)}};
    write_vtu(filename, grid);
  }

  template void
  write_particles_vtu<2>(const std::string &, const ParticleStore<2> &, const std::vector<VtuField> &);
  template void
  write_particles_vtu<3>(const std::string &, const ParticleStore<3> &, const std::vector<VtuField> &);
  template void
  write_bonds_vtu<2>(const std::string &, const ParticleStore<2> &, const BondStore<2> &,
                     const std::vector<Material> &, const double);
  template void
  write_bonds_vtu<3>(const std::string &, const ParticleStore<3> &, const BondStore<3> &,
                     const std::vector<Material> &, const double);
  template void
  write_contacts_vtu<2>(const std::string &, const ParticleStore<2> &, const std::vector<ContactForce<2>> &);
  template void
  write_contacts_vtu<3>(const std::string &, const ParticleStore<3> &, const std::vector<ContactForce<3>> &);
  template void
  write_cracks_vtu<2>(const std::string &,
                      const ParticleStore<2> &,
                      const BondStore<2> &,
                      const std::vector<Material> &,
                      const std::vector<int> &);
  template void
  write_cracks_vtu<3>(const std::string &,
                      const ParticleStore<3> &,
                      const BondStore<3> &,
                      const std::vector<Material> &,
                      const std::vector<int> &);
} // namespace DEM
