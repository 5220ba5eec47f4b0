/**
 * @file bond_law_inline.h
 * Definitions of the bond law's per-step functions (bond_geometry(),
 * rotate_bond_history(), evaluate_bond(), envelope_tension()), included at the
 * end of bond_law.h.  They are defined in the header and forced inline because
 * the force loop calls them once per bond per step: out of line (in bond_law.cc,
 * which link-time optimisation left out of line too) the calls and the stores and
 * reloads of their Tensor arguments took a fifth of the bonded 3D step (issue 16,
 * BENCHMARKS.md).  The arithmetic is unchanged, so the results are bit for bit.
 * Not to be included on its own.
 */
#pragma once

#include <deal.II/base/exceptions.h>

#include <dem/bond_law.h>
#include <dem/contact_law.h>

#include <algorithm>
#include <cmath>

namespace DEM
{
  /** Helpers of the bond law (PHYSICS.md §1.4–1.5, §2): not part of the interface. */
  namespace bond_law_internal
  {
    /** |M_b| and M_t of a bond moment about the unit normal n. */
    struct MomentParts
    {
      double bending = 0.; ///< |M_b|, N m
      double twist   = 0.; ///< M_t = M.n, N m (0 in 2D)
    };

    /** 2D: the scalar moment is a bending moment, there is no twist. */
    inline MomentParts
    split_moment(const double moment, const Vector<2> &)
    {
      return {std::abs(moment), 0.};
    }

    inline MomentParts
    split_moment(const Vector<3> &moment, const Vector<3> &n)
    {
      const double twist = moment * n;
      return {(moment - twist * n).norm(), twist};
    }

    /** PHYSICS.md §1.4: M_b -= k_bar_n I dθ_b (and M_t -= k_bar_s J dθ_t in 3D). */
    inline void
    increment_moment(const BondGeometry &geometry, const Vector<2> &, const double d_theta, double &moment)
    {
      moment -= geometry.k_bending * d_theta;
    }

    inline void
    increment_moment(const BondGeometry &geometry, const Vector<3> &n, const Vector<3> &d_theta,
                     Vector<3> &moment)
    {
      // M_b + M_t n with M_b -= k_b (dθ - dθ_t n), M_t -= k_t dθ_t, written as one
      // increment: no split and recombination of M, so a zero rotation leaves M as it is
      const double d_twist = d_theta * n;
      moment -= geometry.k_bending * (d_theta - d_twist * n) + (geometry.k_twist * d_twist) * n;
    }

    /** x^2/(2k), 0 for a missing spring (k = 0, e.g. twist in 2D). */
    inline double
    spring_energy(const double x, const double k)
    {
      return k > 0. ? 0.5 * x * x / k : 0.;
    }

    /** Normal tension T at opening u with largest opening umax (PHYSICS.md §2.5). */
    inline double
    normal_tension(const BondMaterial &material, const BondGeometry &geometry, const double u,
                   const double umax)
    {
      if (!(umax > geometry.opening_at_onset))
        return geometry.k_normal * u;
      const double t_env = envelope_tension(material, geometry, umax);
      if (material.unloading == UnloadingRule::secant)
        return u > 0. ? t_env * (u / umax) : geometry.k_normal * u; // closed crack: undamaged k_l
      // k_l (u - u_p) with u_p = umax - T_env(umax)/k_l, written so that u = umax gives T_env exactly
      return geometry.k_normal * (u - umax) + t_env;
    }

    /** Recoverable normal energy at tension T and opening u: the secant rule
     *  unloads along T = s u (s = k_l in compression), the elastic rule along k_l. */
    inline double
    normal_energy(const BondMaterial &material, const BondGeometry &geometry, const double u, const double tension)
    {
      return material.unloading == UnloadingRule::secant ? 0.5 * tension * u :
                                                           spring_energy(tension, geometry.k_normal);
    }

    /**
     * Energy dissipated by damage once the largest opening has reached w < u_f:
     * work along the envelope up to w minus the energy recovered by unloading
     * from there.  Exact for any sequence of increments, because unloading and
     * reloading below the envelope are reversible under both rules.
     *  secant:  int_0^w T_env - T_env(w) w/2          = (T_max w - T_env(w) u_c)/2
     *  elastic: int_0^w T_env - T_env(w)^2/(2 k_l)    = (T_max + T_env(w)) [(T_max - T_env(w))/k_l + w - u_c]/2
     * Both equal W_b = T_max u_f/2 at w = u_f and are 0 for w <= u_c.
     */
    inline double
    damage_energy(const BondMaterial &material, const BondGeometry &geometry, const double w)
    {
      if (!(w > geometry.opening_at_onset))
        return 0.;
      const double t_max = geometry.max_tension;
      const double t_env = envelope_tension(material, geometry, w);
      if (material.unloading == UnloadingRule::secant)
        return 0.5 * (t_max * w - t_env * geometry.opening_at_onset);
      return 0.5 * (t_max + t_env) *
             ((t_max - t_env) / geometry.k_normal + w - geometry.opening_at_onset);
    }

    /**
     * Factor on the bending moment (and its energy) of a bond whose largest
     * opening is @p umax: 1 unless BendingSoftening::scaled and the bond
     * softens, then the normal secant ratio 1 - D = T_env(umax)/(k_l umax).
     * The elastic moment M is accumulated as before and the bond transmits
     * (1 - D) M, storing (1 - D) M^2/(2 k_b); a rise of D at fixed M dissipates
     * (D_new - D_old) M^2/(2 k_b).
     */
    inline double
    bending_scale(const BondMaterial &material, const BondGeometry &geometry, const double umax)
    {
      if ((material.bending_softening == BendingSoftening::elastic &&
           material.softening_onset == SofteningOnset::normal) ||
          !(umax > geometry.opening_at_onset))
        return 1.;
      return envelope_tension(material, geometry, umax) / (geometry.k_normal * umax);
    }

    inline double
    shear_and_moment_energy(const BondGeometry &geometry, const double shear_force_sq, const MomentParts &parts,
                            const double bending_factor = 1.)
    {
      return (geometry.k_shear > 0. ? 0.5 * shear_force_sq / geometry.k_shear : 0.) +
             bending_factor * spring_energy(parts.bending, geometry.k_bending) +
             spring_energy(parts.twist, geometry.k_twist);
    }

    /** The transmitted moment: the bending part of @p moment times @p factor. */
    inline double
    scale_bending(const double moment, const Vector<2> &, const double factor)
    {
      return factor * moment;
    }

    inline Vector<3>
    scale_bending(const Vector<3> &moment, const Vector<3> &n, const double factor)
    {
      const double twist = moment * n;
      return factor * (moment - twist * n) + twist * n;
    }

    template <int dim>
    inline double
    bond_energy(const BondMaterial &material, const BondGeometry &geometry, const BondState<dim> &state,
                const MomentParts &parts)
    {
      if (state.status == BondStatus::broken)
        return 0.;
      const double tension = normal_tension(material, geometry, state.opening, state.max_opening);
      return normal_energy(material, geometry, state.opening, tension) +
             shear_and_moment_energy(geometry, state.shear_force.norm_square(), parts,
                                     bending_scale(material, geometry, state.max_opening));
    }

    /** What an unbroken bond transmits: tension-positive T pulls B back toward A; the bending
     *  part of the moment times @p bending_factor; @p damage dissipated this step. */
    template <int dim>
    inline void
    transmit(const double tension, const Vector<dim> &normal, const BondState<dim> &state, const double bending_factor,
             const double damage, BondResponse<dim> &response)
    {
      response.tension    = tension;
      response.force      = -tension * normal + state.shear_force;
      response.moment     = bending_factor < 1. ? scale_bending(state.moment, normal, bending_factor) : state.moment;
      response.dissipated = damage;
    }

    /** Remove the bond: from now on it carries nothing. */
    template <int dim>
    inline void
    break_bond(const BondEventType type, const double dissipated, BondState<dim> &state,
               BondResponse<dim> &response)
    {
      state.status        = BondStatus::broken;
      state.shear_force   = Vector<dim>();
      state.moment        = angular_zero<dim>();
      response.broke      = true;
      response.break_type = type;
      response.dissipated = dissipated;
    }
    /** The shear check (PHYSICS.md §1.5), also while softening; no twist term in 2D (J = 0):
     *  breaks the bond, dissipating @p damage and what it stores, and returns true if it fails. */
    template <int dim>
    inline bool
    shear_break(const BondMaterial &material, const BondGeometry &geometry, const MomentParts &parts,
                const double damage, BondState<dim> &state, BondResponse<dim> &response)
    {
      const double twist_stress =
        geometry.polar > 0. ? material.moment_factor * std::abs(parts.twist) * geometry.radius / geometry.polar : 0.;
      if (state.shear_force.norm() / geometry.area + twist_stress < material.shear_strength)
        return false;
      break_bond(BondEventType::break_shear, damage + bond_energy(material, geometry, state, parts), state, response);
      return true;
    }

    /**
     * SofteningOnset::peripheral (PHYSICS.md §2.4): the largest peripheral stretch
     * s = u + beta_m R_bar |M_b|/k_b (k_b = k_bar_n I, so k_bar_n s is the peripheral stress of
     * the elastic bond) is stored as max_opening and drives one secant damage
     * D = 1 - T_env(s_max)/(k_l s_max) of the normal force and the bending moment, which are
     * accumulated elastically and transmitted times 1 - D (normal_tension() with umax = s_max,
     * bending_scale()).  A rise of D at the new configuration dissipates (D_new - D_old) times
     * the undamaged energy Y = k_l u+^2/2 + |M_b|^2/(2 k_b), which for pure opening has the rate of
     * the closed form of damage_energy() (both d/dw = (T_max + beta k_l u_c)/2); s_max >= u_f breaks
     * the bond, releasing what it stored.
     */
    template <int dim>
    inline BondResponse<dim>
    evaluate_peripheral(const BondMaterial &material, const BondGeometry &geometry,
                        const BondKinematics<dim> &kinematics, BondState<dim> &state)
    {
      BondResponse<dim> response;
      const double      old_scale = bending_scale(material, geometry, state.max_opening);
      state.opening += kinematics.normal_increment;
      state.shear_force -= geometry.k_shear * kinematics.shear_increment;
      increment_moment(geometry, kinematics.normal, kinematics.rotation_increment, state.moment);
      const MomentParts parts   = split_moment(state.moment, kinematics.normal);
      const double      stretch = state.opening + material.moment_factor * geometry.radius * parts.bending /
                                                   geometry.k_bending;
      if (stretch > state.max_opening)
        {
          state.max_opening = stretch;
          if (state.status == BondStatus::intact && stretch > geometry.opening_at_onset)
            {
              state.status        = BondStatus::softening;
              response.soft_onset = true;
            }
        }
      const double u_plus    = std::max(0., state.opening);
      const double undamaged = 0.5 * geometry.k_normal * u_plus * u_plus + spring_energy(parts.bending, geometry.k_bending);
      if (state.max_opening >= geometry.opening_at_break)
        {
          const double rest = 0.5 * std::min(0., state.opening) * std::min(0., state.opening) * geometry.k_normal;
          break_bond(BondEventType::break_tensile,
                     old_scale * undamaged + rest +
                       shear_and_moment_energy(geometry, state.shear_force.norm_square(), {0., parts.twist}),
                     state, response);
          return response;
        }
      const double scale  = bending_scale(material, geometry, state.max_opening);
      const double damage = std::max(0., old_scale - scale) * undamaged;
      if (shear_break(material, geometry, parts, damage, state, response))
        return response;
      transmit(normal_tension(material, geometry, state.opening, state.max_opening), kinematics.normal, state, scale,
               damage, response);
      return response;
    }
  } // namespace bond_law_internal

  template <int dim>
  DEM_ALWAYS_INLINE BondGeometry
  bond_geometry(const BondMaterial &material, const double radius_a, const double radius_b, const double thickness)
  {
    Assert(radius_a > 0. && radius_b > 0. && std::isfinite(radius_a) && std::isfinite(radius_b),
           dealii::ExcMessage("A bond needs two particles of finite, positive radius."));
    Assert(material.softening >= BondMaterial::min_softening,
           dealii::ExcMessage("Bond softening coefficient below BondMaterial::min_softening."));

    BondGeometry g;
    const double r = material.radius_multiplier * std::min(radius_a, radius_b);
    g.radius       = r;
    if constexpr (dim == 2)
      {
        // rectangular section 2 R_bar x t
        g.area    = 2. * r * thickness;
        g.inertia = 2. / 3. * r * r * r * thickness;
        g.polar   = 0.;
      }
    else
      {
        (void)thickness;
        g.area    = M_PI * r * r;
        g.inertia = 0.25 * M_PI * r * r * r * r;
        g.polar   = 0.5 * M_PI * r * r * r * r;
      }
    const double kn_bar = material.modulus / (radius_a + radius_b); // Pa/m
    const double ks_bar = kn_bar / material.stiffness_ratio;
    g.k_normal          = kn_bar * g.area;
    g.k_shear           = ks_bar * g.area;
    g.k_bending         = kn_bar * g.inertia;
    g.k_twist           = ks_bar * g.polar;
    g.opening_at_onset  = material.tensile_strength / kn_bar;
    // 1/beta = 0 for the brittle bond (beta = +inf): u_f = u_c
    g.opening_at_break = g.opening_at_onset * (1. + 1. / material.softening);
    g.max_tension      = material.tensile_strength * g.area;
    return g;
  }


  template <int dim>
  DEM_ALWAYS_INLINE void
  rotate_bond_history(BondState<dim> &   state,
                      const Vector<dim> &old_normal,
                      const Vector<dim> &normal,
                      const double       spin_angle)
  {
    if constexpr (dim == 3)
      if (spin_angle == 0. && old_normal == normal)
        return; // nothing turned: the identity, bit for bit (the split below is not)
    state.shear_force = rotate_into_plane<dim>(state.shear_force, normal, spin_angle);
    if constexpr (dim == 3)
      {
        const double twist = state.moment * old_normal;
        state.moment       = rotate_into_plane<3>(state.moment - twist * old_normal, normal, spin_angle) + twist * normal;
      }
    else
      (void)old_normal;
  }

  inline double
  envelope_tension(const BondMaterial &material, const BondGeometry &geometry, const double opening)
  {
    if (opening <= geometry.opening_at_onset)
      return geometry.k_normal * opening;
    // T_max [1 - beta (w - u_c)/u_c] with T_max/u_c = k_l; beta = inf gives -inf -> 0
    return std::max(0., geometry.max_tension -
                          material.softening * geometry.k_normal * (opening - geometry.opening_at_onset));
  }

  template <int dim>
  DEM_ALWAYS_INLINE BondResponse<dim>
  evaluate_bond(const BondMaterial &        material,
                const BondGeometry &        geometry,
                const BondKinematics<dim> & kinematics,
                BondState<dim> &            state)
  {
    using namespace bond_law_internal;
    BondResponse<dim> response;
    if (state.status == BondStatus::broken)
      return response;
    if (material.softening_onset == SofteningOnset::peripheral && !material.brittle())
      return evaluate_peripheral(material, geometry, kinematics, state);

    // --- normal part (PHYSICS.md §2.5), normal opening alone drives softening
    const double old_max_opening = state.max_opening;
    const double old_bending     = bending_scale(material, geometry, old_max_opening);
    state.opening += kinematics.normal_increment;
    if (state.opening > state.max_opening)
      {
        state.max_opening = state.opening;
        if (state.status == BondStatus::intact && state.max_opening > geometry.opening_at_onset)
          {
            state.status = BondStatus::softening;
            // a brittle bond has no softening branch: it breaks right below
            response.soft_onset = !material.brittle();
          }
      }
    const double old_damage = damage_energy(material, geometry, old_max_opening);

    if (state.max_opening >= geometry.opening_at_break)
      {
        // Envelope down to zero: everything the normal part ever received is
        // dissipated (W_b in total); the shear and moment energy is released.
        const double released = shear_and_moment_energy(geometry, state.shear_force.norm_square(),
                                                         split_moment(state.moment, kinematics.normal), old_bending);
        const double w_b      = 0.5 * geometry.max_tension * geometry.opening_at_break;
        break_bond(BondEventType::break_tensile, std::max(0., w_b - old_damage) + released, state, response);
        return response;
      }

    const double tension = normal_tension(material, geometry, state.opening, state.max_opening);
    double damage =
      state.max_opening > old_max_opening ?
        std::max(0., damage_energy(material, geometry, state.max_opening) - old_damage) :
        0.;

    // --- shear and moments (PHYSICS.md §1.4), elastic until the bond breaks
    state.shear_force -= geometry.k_shear * kinematics.shear_increment;
    increment_moment(geometry, kinematics.normal, kinematics.rotation_increment, state.moment);
    const MomentParts parts   = split_moment(state.moment, kinematics.normal);
    const double      bending = bending_scale(material, geometry, state.max_opening);
    if (bending < old_bending)
      damage += (old_bending - bending) * spring_energy(parts.bending, geometry.k_bending);

    // --- brittle tensile check with the peripheral stress (PHYSICS.md §1.5)
    if (material.brittle() &&
        tension / geometry.area + material.moment_factor * parts.bending * geometry.radius / geometry.inertia >=
          material.tensile_strength)
      {
        break_bond(BondEventType::break_tensile, damage + bond_energy(material, geometry, state, parts), state,
                   response);
        return response;
      }

    // --- shear check, also while softening; no twist term in 2D (J = 0)
    if (shear_break(material, geometry, parts, damage, state, response))
      return response;

    transmit(tension, kinematics.normal, state, bending, damage, response);
    return response;
  }
} // namespace DEM
