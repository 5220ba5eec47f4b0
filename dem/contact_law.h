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

  /** Stiffness of a particle-particle contact (radii in m, thickness t in m,
   *  ignored in 3D).  Pass radius_b = +infinity for a particle-wall contact. */
  template <int dim>
  ContactStiffness
  contact_stiffness(const ContactMaterial &material,
                    const double           radius_a,
                    const double           radius_b,
                    const double           thickness);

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
  Vector<dim>
  rotate_into_plane(const Vector<dim> &v, const Vector<dim> &normal, const double spin_angle);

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
  PointContactResponse<dim>
  evaluate_point_contact(const ContactStiffness &stiffness,
                         const double            friction,
                         const double            gap,
                         const Vector<dim> &     normal,
                         const Vector<dim> &     shear_increment,
                         PointContactState<dim> &state);

  /** Elastic energy stored in a contact, J: F_n^2/(2K_n) + |F_s|^2/(2K_s). */
  template <int dim>
  double
  stored_energy(const ContactStiffness &stiffness, const double normal_force, const PointContactState<dim> &state);
} // namespace DEM
