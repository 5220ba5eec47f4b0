/**
 * @file contact_law.h
 * Linear point contact with Coulomb friction and no tension (PHYSICS.md §1.2).
 *
 * Sign convention (PHYSICS.md §0): tension-positive normal force; the normal
 * n points from body A to body B; every force returned is the force *on B*,
 * body A receives its negative.
 *
 * Stiffness convention (reported in every output file, see
 * contact_stiffness_convention()):
 *  - 3D: K_n = 4 R_A R_B/(R_A+R_B) E_c (Ma & Huang 2018 eq. 2, PFC 4 style);
 *  - 2D: K_n = 2 min(R_A,R_B) t E_c/(R_A+R_B) (PFC 5 deformability form,
 *    size independent), t = out-of-plane thickness.
 *  K_s = K_n/kappa.  A rigid wall is radius_b = +infinity: 3D 4 R_A E_c (the
 *  limit R_B -> infinity); 2D 2 t E_c (PFC 5 ball-facet rule r = L = R_A, not
 *  the limit of the 2D formula, which would be 0).
 */
#pragma once

#include <dem/material.h>
#include <dem/types.h>

#include <algorithm>
#include <cmath>

namespace DEM
{
  /** Normal and shear stiffness of one contact, N/m. */
  struct ContactStiffness
  {
    double normal = 0.;
    double shear  = 0.;
  };

  /** One-line description of the stiffness rule used in dimension dim. */
  template <int dim>
  const char *
  contact_stiffness_convention();

  namespace internal
  {
    /** 3D spin about the unit normal (Rodrigues); v is already normal to n,
     *  so the (n.v) n (1 - cos) term vanishes.  2D: in-plane vectors have no
     *  spin about the out-of-plane axis to follow (PHYSICS.md §1.1). */
    inline Vector<2>
    spin_about_normal(const Vector<2> &v, const Vector<2> &, const double)
    {
      return v;
    }

    DEM_ALWAYS_INLINE Vector<3>
    spin_about_normal(const Vector<3> &v, const Vector<3> &n, const double angle)
    {
      if (angle == 0.)
        return v;
      // The spin per step is tiny (~1e-6 rad): Taylor series exact to rounding
      // for |angle| < 1e-3 (next terms angle^4/24, angle^5/120), saving sincos
      // in the hot loop.
      const double a2 = angle * angle;
      const double c  = std::abs(angle) < 1e-3 ? 1. - 0.5 * a2 : std::cos(angle);
      const double s  = std::abs(angle) < 1e-3 ? angle * (1. - a2 / 6.) : std::sin(angle);
      return c * v + s * cross(n, v);
    }
  } // namespace internal

  /** Stiffness of a particle-particle contact (radii in m, thickness t in m,
   *  ignored in 3D).  Pass radius_b = +infinity for a particle-wall contact. */
  template <int dim>
  inline ContactStiffness
  contact_stiffness(const ContactMaterial &material,
                    const double           radius_a,
                    const double           radius_b,
                    const double           thickness)
  {
    ContactStiffness k;
    if constexpr (dim == 3)
      {
        (void)thickness;
        // 4 R_A R_B/(R_A+R_B) = 4 R_A/(1 + R_A/R_B): finite (-> 4 R_A) for a wall, R_B = inf.
        k.normal = 4. * material.contact_modulus * radius_a / (1. + radius_a / radius_b);
      }
    else
      {
        // PFC 5 deformability form A E/L with A = 2 r t.  Ball-facet: r = L = R_A
        // (this is not the R_B -> inf limit of the particle formula, which is 0).
        const double r = std::min(radius_a, radius_b);
        const double L = std::isinf(radius_b) ? radius_a : radius_a + radius_b;
        k.normal       = 2. * r * thickness * material.contact_modulus / L;
      }
    k.shear = k.normal / material.stiffness_ratio;
    return k;
  }

  /** History of one point contact: the shear force on B, in the contact plane. */
  template <int dim>
  struct PointContactState
  {
    Vector<dim> shear_force;
  };

  /** One touching particle–particle contact (BondedAssembly::contact_forces()). */
  template <int dim>
  struct ContactForce
  {
    std::uint32_t a = 0, b = 0; ///< particle indices
    double        normal = 0.;  ///< normal force, compression positive, N
    Vector<dim>   shear;        ///< shear force on b, N
  };

  /** One touching particle–wall contact (BondedAssembly::wall_contacts()). */
  template <int dim>
  struct WallContactPoint
  {
    std::uint32_t wall = 0, particle = 0; ///< indices
    Vector<dim>   point;                  ///< contact point, m
    double        normal = 0.;            ///< normal force, compression positive, N
  };

  /** What one contact does in one step. */
  template <int dim>
  struct PointContactResponse
  {
    Vector<dim> force;            ///< total force on B, N
    double      normal_force = 0; ///< F_n, tension positive (so <= 0), N
    bool        sliding      = false;
    double      slip_work    = 0; ///< energy dissipated by friction this step, J (>= 0)
  };

  /** sin^2 of a tilt below which a vector counts as in the plane: |v.n| < 1e-14 |v|,
   *  a hundred roundings (one projection leaves ~1e-16; a step's real tilt is >~ 1e-10). */
  inline constexpr double in_plane_tilt2 = 1e-28;

  /**
   * Rotate a stored in-plane vector (shear force or moment) of a contact into the
   * plane normal to @p normal: remove the normal component and rescale to the old
   * magnitude; in 3D then rotate about the normal by @p spin_angle (rad; the mean
   * spin of the two bodies about n times dt).  In 2D @p spin_angle is ignored.
   * A vector already in the plane to rounding (|v.n| < 1e-14 |v|) is only spun,
   * not projected again: a force evaluation repeated in the same configuration
   * (a saved and reloaded packing, a resumed run) leaves the history bit for bit.
   */
  template <int dim>
  DEM_ALWAYS_INLINE Vector<dim>
  rotate_into_plane(const Vector<dim> &v, const Vector<dim> &normal, const double spin_angle)
  {
    const double old_norm2 = v.norm_square();
    if (old_norm2 == 0.)
      return v; // no history: nothing to rotate (most candidate pairs)
    const double vn        = v * normal;
    const double tilt2     = vn * vn / old_norm2; // sin^2 of the plane's rotation
    if (tilt2 < in_plane_tilt2)
      // in the plane to rounding (e.g. evaluated twice in the same
      // configuration): projecting again would only stir the last bits, and
      // a state saved and reloaded would not give the same forces bit for bit
      return internal::spin_about_normal(v, normal, spin_angle);
    Vector<dim>  p         = v - vn * normal;
    if (tilt2 < 1e-6)
      // the plane turns by a tiny angle per step: 1/sqrt(1 - x) to O(x^3)
      // (relative error < 1e-18), no sqrt or division in the hot loop
      p *= 1. + tilt2 * (0.5 + 0.375 * tilt2);
    else
      {
        const double new_norm2 = p.norm_square();
        // A vector (almost) along the new normal has no meaningful in-plane
        // direction: drop it rather than blow rounding noise up to |v|.
        if (!(new_norm2 > 1e-24 * old_norm2))
          return Vector<dim>();
        p *= std::sqrt(old_norm2 / new_norm2);
      }
    return internal::spin_about_normal(p, normal, spin_angle);
  }


  /**
   * Update one point contact and return its force on B.
   * @param[in] stiffness from contact_stiffness()
   * @param[in] friction mu
   * @param[in] gap g_c = d - (R_A + R_B), m (negative = overlap); for gap >= 0
   *            the force is zero and the state is reset
   * @param[in] normal unit normal from A to B
   * @param[in] shear_increment relative shear displacement of B w.r.t. A this step
   *            (in the contact plane), m
   * @param[in,out] state shear history, assumed already rotated into the current plane
   */
  template <int dim>
  DEM_ALWAYS_INLINE PointContactResponse<dim>
  evaluate_point_contact(const ContactStiffness &stiffness,
                         const double            friction,
                         const double            gap,
                         const Vector<dim> &     normal,
                         const Vector<dim> &     shear_increment,
                         PointContactState<dim> &state)
  {
    PointContactResponse<dim> response;
    if (!(gap < 0.))
      {
        // No tension: an open contact carries nothing and forgets its history.
        state.shear_force = Vector<dim>();
        return response;
      }

    const double      normal_force = stiffness.normal * gap; // tension positive, < 0
    const double      limit        = -friction * normal_force; // Coulomb limit, >= 0
    const Vector<dim> trial        = state.shear_force - stiffness.shear * shear_increment;
    const double      trial_norm2  = trial.norm_square();

    // compare squares: the square roots are needed only when sliding
    if (trial_norm2 > limit * limit)
      {
        const double old_norm   = state.shear_force.norm();
        const double trial_norm = std::sqrt(trial_norm2);
        // Sliding: return to the Coulomb cone.  trial_norm > limit >= 0, so the
        // division is safe.
        state.shear_force = (limit / trial_norm) * trial;
        response.sliding  = true;
        // Slip displacement times the mean friction force during the slip.  The
        // force at the end of the slip is the current limit; at its start it is
        // the current limit too if the contact was below it (exact for a constant
        // normal force), or the old force if the limit dropped below it this step
        // (the state keeps no old normal force), never more than the trial force.
        const double slip  = (trial_norm - limit) / stiffness.shear;
        const double start = std::min(std::max(old_norm, limit), trial_norm);
        response.slip_work = slip * 0.5 * (start + limit);
      }
    else
      state.shear_force = trial;

    response.normal_force = normal_force;
    response.force        = -normal_force * normal + state.shear_force;
    return response;
  }


  /** Elastic energy stored in a contact, J: F_n^2/(2K_n) + |F_s|^2/(2K_s). */
  template <int dim>
  double
  stored_energy(const ContactStiffness &stiffness, const double normal_force, const PointContactState<dim> &state);
} // namespace DEM
