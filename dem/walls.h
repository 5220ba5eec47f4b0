/**
 * @file walls.h
 * Rigid walls: planes (flat platens, box sides) and cylindrical surfaces
 * (circular vessels, ISRM curved jaws as arcs), moving with a prescribed
 * velocity that is ramped up smoothly from zero.  A wall is body B of every
 * particle–wall contact (PHYSICS.md §1.1): the normal points from the particle
 * centre to the closest wall point and the gap is d - R.
 */
#pragma once

#include <dem/types.h>

#include <string>

namespace DEM
{
  template <int dim>
  struct Wall
  {
    enum class Shape
    {
      plane,   ///< infinite plane through @p point with unit normal @p normal facing the particles
      cylinder ///< circle (2D) or cylinder with axis along z (3D) through @p point, radius @p radius
    };

    std::string name;
    Shape       shape = Shape::plane;
    Vector<dim> point;  ///< a point on the plane, or on the cylinder axis, m
    Vector<dim> normal; ///< plane: unit normal toward the particles
    double      radius = 0.; ///< cylinder radius, m
    /** Cylinder: true if the particles are inside the circle (vessel, concave jaw). */
    bool        inside = true;
    /** Cylinder arcs: only the part within @p arc_half_angle of @p arc_direction
     *  (unit vector from the axis, in the x-y plane) is solid; pi = full circle. */
    Vector<dim> arc_direction;
    double      arc_half_angle = M_PI;
    double      friction       = 0.; ///< Coulomb coefficient at this wall

    /** Prescribed velocity reached after @p ramp_time, m/s. */
    Vector<dim> velocity;
    /** Duration of the smooth start (velocity * s(t/ramp), s = 3x^2 - 2x^3), s. */
    double      ramp_time = 0.;

    /** Measured: total force on the wall from the particles, N. */
    Vector<dim> force;
    /** Measured: moment on the wall about @p point, N m. */
    AngularVector<dim> moment{};
    /** Displacement since the start, m. */
    Vector<dim> displacement;

    /** Velocity at time @p t including the smooth start. */
    Vector<dim>
    velocity_at(const double t) const
    {
      if (ramp_time <= 0. || t >= ramp_time)
        return velocity;
      const double x = t / ramp_time;
      return velocity * (x * x * (3. - 2. * x));
    }

    /**
     * Gap and contact normal (particle -> wall) for a particle at @p x with radius @p r.
     * Returns false if the particle cannot touch this wall (behind a plane's
     * back side, outside an arc's angular range).
     */
    bool
    gap_and_normal(const Vector<dim> &x, const double r, double &gap, Vector<dim> &n) const
    {
      if (shape == Shape::plane)
        {
          const double d = (x - point) * normal;
          if (d < 0.)
            return false;
          gap = d - r;
          n   = -normal;
          return true;
        }
      Vector<dim> radial = x - point;
      if constexpr (dim == 3)
        radial[2] = 0.;
      const double rho = radial.norm();
      if (rho == 0.)
        return false;
      radial /= rho;
      if (arc_half_angle < M_PI && radial * arc_direction < std::cos(arc_half_angle))
        return false;
      if (inside)
        {
          gap = radius - rho - r;
          n   = radial;
        }
      else
        {
          gap = rho - radius - r;
          n   = -radial;
        }
      return true;
    }
  };
} // namespace DEM
