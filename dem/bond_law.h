/**
 * @file bond_law.h
 * Parallel bond with moment transfer and the Ma & Huang (2018)
 * displacement-softening normal law (PHYSICS.md §1.3–1.5 and §2).
 *
 * Normal part (tension-positive T, opening u > 0):
 *   elastic   T = k_l u, k_l = k_bar_n A_bar, for u <= u_c = sigma_c/k_bar_n;
 *   softening envelope T_env(w) = T_max [1 - beta (w - u_c)/u_c] >= 0,
 *             T_max = sigma_c A_bar, slope -beta k_l;
 *   removal   when the largest opening reaches u_f = u_c (1 + 1/beta);
 *   unloading secant toward the origin (default) or with k_l (permanent opening
 *             u_p = u_max - T_env(u_max)/k_l); compression (u < 0, secant rule)
 *             uses the undamaged k_l.
 * Onset and softening variable use the normal opening alone (paper-literal).
 * Brittle setting (beta = +infinity): tensile break when the peripheral stress
 *   sigma = T/A + beta_m |M_b| R/I reaches sigma_c (PFC parallel bond).
 * Shear: F_s += -k_bar_s A dδ_s; moments M_b += -k_bar_n I dθ_b, M_t += -k_bar_s J dθ_t;
 *   brittle shear break when tau = |F_s|/A + beta_m |M_t| R/J reaches tau_c
 *   (checked every step, also while softening).
 * On any break all bond forces and moments are zero from then on.
 *
 * Geometry: R_bar = lambda min(R_A,R_B); 2D (section 2R_bar x t): A = 2 R_bar t,
 * I = 2/3 R_bar^3 t, J = 0; 3D: A = pi R_bar^2, I = pi R_bar^4/4, J = pi R_bar^4/2;
 * k_bar_n = E_bar/(R_A+R_B), k_bar_s = k_bar_n/kappa_bar.
 */
#pragma once

#include <dem/material.h>
#include <dem/types.h>

namespace DEM
{
  /** Per-bond constants derived from the material and the two radii. */
  struct BondGeometry
  {
    double radius  = 0.; ///< R_bar, m
    double area    = 0.; ///< A_bar, m^2
    double inertia = 0.; ///< I_bar, m^4
    double polar   = 0.; ///< J_bar, m^4 (0 in 2D)
    double k_normal  = 0.; ///< k_l = k_bar_n A, N/m
    double k_shear   = 0.; ///< k_bar_s A, N/m
    double k_bending = 0.; ///< k_bar_n I, N m/rad
    double k_twist   = 0.; ///< k_bar_s J, N m/rad (0 in 2D)
    double opening_at_onset = 0.; ///< u_c, m
    double opening_at_break = 0.; ///< u_f = u_c (1 + 1/beta), m (= u_c when brittle)
    double max_tension      = 0.; ///< T_max = sigma_c A, N
  };

  template <int dim>
  inline BondGeometry
  bond_geometry(const BondMaterial &material, const double radius_a, const double radius_b, const double thickness);

  /** State of one bond (what a checkpoint must keep). */
  template <int dim>
  struct BondState
  {
    double             opening     = 0.; ///< u since bonding, m (> 0 opens)
    double             max_opening = 0.; ///< largest u reached, m (>= 0)
    Vector<dim>        shear_force;      ///< F_bar_s on B, N
    AngularVector<dim> moment{};         ///< M_bar on B: bending (+ twist along n in 3D), N m
    BondStatus         status = BondStatus::intact;
  };

  /** Relative motion of the two bonded bodies in one step. */
  template <int dim>
  struct BondKinematics
  {
    Vector<dim>        normal;             ///< unit normal A -> B (current)
    double             normal_increment = 0.; ///< Δδ_n, m, > 0 opening
    Vector<dim>        shear_increment;    ///< Δδ_s, m, in the contact plane
    AngularVector<dim> rotation_increment{}; ///< (ω_B - ω_A) Δt, rad
  };

  /** Result of one bond update. */
  template <int dim>
  struct BondResponse
  {
    Vector<dim>        force;     ///< bond force on B, N (A gets the negative)
    AngularVector<dim> moment{};  ///< bond moment on B, N m (A gets the negative), lever-arm torques excluded
    double             tension = 0.; ///< T, tension positive, N
    bool               soft_onset = false;  ///< softening started this step (never for a brittle bond)
    bool               broke      = false;  ///< the bond broke this step
    BondEventType      break_type = BondEventType::break_tensile;
    /** Energy dissipated by damage this step (softening, unloading along the
     *  secant, release at a break), J; >= 0. */
    double             dissipated = 0.;
  };

  /**
   * Update one bond.  The stored shear force and moment must already be rotated
   * into the current contact plane (rotate_bond_history()).
   * A broken bond returns a zero response and stays broken.
   */
  template <int dim>
  inline BondResponse<dim>
  evaluate_bond(const BondMaterial &        material,
                const BondGeometry &        geometry,
                const BondKinematics<dim> & kinematics,
                BondState<dim> &            state);

  /**
   * Carry a bond's stored shear force and moment from the contact plane of its
   * last update (unit normal @p old_normal) into the current one (@p normal),
   * before evaluate_bond().  The shear force and, in 3D, the bending part
   * M_b = M - (M.n_old) n_old are turned into the new plane keeping their
   * lengths (rotate_into_plane() in contact_law.h), then about the new normal
   * by @p spin_angle (rad: the mean spin of the two bodies about n times dt);
   * the twist M_t = M.n_old is kept and put along the new normal.  The stored
   * energy depends on |F_s|, |M_b| and M_t only, so turning the history
   * stores or releases nothing: a rigid rotation of the pair leaves the bond
   * energy unchanged.  (Splitting M about the new normal instead trades
   * bending for twist at first order in the tilt, and the energy changes since
   * k_bar_n I differs from k_bar_s J.)  2D: the scalar moment needs no
   * turning and @p old_normal is not used.  3D: an unchanged normal and no
   * spin leave the state untouched, bit for bit.
   */
  template <int dim>
  inline void
  rotate_bond_history(BondState<dim> &   state,
                      const Vector<dim> &old_normal,
                      const Vector<dim> &normal,
                      const double       spin_angle);

  /** Tension T (tension positive, N) that the bond in @p state transmits: what
   *  evaluate_bond() returned for it (0 once broken). */
  template <int dim>
  double
  bond_tension(const BondMaterial &material, const BondGeometry &geometry, const BondState<dim> &state);

  /** Envelope tension T_env(w) >= 0 at opening w >= 0 (PHYSICS.md §2.5), N. */
  inline double
  envelope_tension(const BondMaterial &material, const BondGeometry &geometry, const double opening);

  /** Recoverable elastic energy stored in a bond, J (normal, shear, bending, twist):
   *    E = E_n + |F_s|^2/(2 k_s) + (1 - D) |M_b|^2/(2 k_b) + M_t^2/(2 k_t),
   *  with the BondGeometry stiffnesses k_s = k_bar_s A, k_b = k_bar_n I,
   *  k_t = k_bar_s J (J = 0 in 2D), and the normal part E_n = T^2/(2 k_n)
   *  (k_n = k_bar_n A; elastic unloading rule, and any bond not softening) or
   *  E_n = T u/2 (secant rule: the bond unloads along T = s u); 1 - D is the
   *  bending factor (1 unless BendingSoftening::scaled and the bond softens).
   *  The bending/twist split is about the axis the moment was last updated
   *  with (rotate_bond_history()), which is why the 3D overload takes it.
   *  3D: the state keeps no normal, so the moment cannot be split into bending and
   *  twist here and all of it is counted as bending (exact without twist); the
   *  overload below, given the current unit normal A -> B, is exact. */
  template <int dim>
  double
  stored_energy(const BondMaterial &material, const BondGeometry &geometry, const BondState<dim> &state);

  /** As above, with the moment split into bending and twist about @p normal. */
  template <int dim>
  double
  stored_energy(const BondMaterial &   material,
                const BondGeometry &   geometry,
                const BondState<dim> & state,
                const Vector<dim> &    normal);
} // namespace DEM

// the per-step functions are defined inline (the force loop calls them once per bond per step)
#include <dem/bond_law_inline.h>
