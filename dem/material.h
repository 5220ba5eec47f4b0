/**
 * @file material.h
 * Micro-parameters of a bonded-particle material (PHYSICS.md §1–2).
 * Plain data: declaration and parsing of the .prm entries live in
 * dem/parameters.cc so that hot-loop files do not pay for ParameterHandler.
 */
#pragma once

#include <limits>
#include <string>

namespace DEM
{
  /** Linear point contact (PHYSICS.md §1.2). */
  struct ContactMaterial
  {
    double contact_modulus  = 50e9; ///< E_c, Pa
    double stiffness_ratio  = 2.5;  ///< kappa = K_n/K_s, -
    double friction         = 0.5;  ///< mu, -
    double normal_damping   = 0.;   ///< viscous beta_n (critical-damping fraction), -
    double shear_damping    = 0.;   ///< viscous beta_s, -
  };

  /** How a softened bond unloads (PHYSICS.md §2.3). */
  enum class UnloadingRule
  {
    secant, ///< rule 1: straight back to the origin (damage), default
    elastic ///< rule 2: with the loading stiffness, leaves a permanent opening
  };

  /** Bending moment of a softening bond (PHYSICS.md §2.4). */
  enum class BendingSoftening
  {
    elastic, ///< paper-literal: the bending moment stays elastic until the bond breaks (default)
    scaled   ///< the bending stiffness is scaled by the normal secant ratio 1 - D = T_env(u_max)/(k_l u_max)
  };

  /** What starts and drives the softening of a bond (PHYSICS.md §2.4). */
  enum class SofteningOnset
  {
    /** paper-literal (Ma & Huang 2018): the normal opening u alone (default) */
    normal,
    /** the peripheral stretch s = u + beta_m R_bar |M_b|/(k_bar_n I), whose elastic stress k_bar_n s is
     *  the peripheral stress T/A + beta_m |M_b| R_bar/I of the brittle check (PHYSICS.md §1.5): onset at
     *  s = u_c, break at s = u_f, the normal force and the bending moment both scaled by 1 - D(s_max)
     *  (secant unloading only); beta -> infinity is the brittle bond */
    peripheral
  };

  /** Parallel bond with the Ma & Huang (2018) softening normal law (PHYSICS.md §1.3–2). */
  struct BondMaterial
  {
    /** Smallest accepted softening coefficient beta: below it the bond is
     *  practically perfectly plastic in tension and never breaks. */
    static constexpr double min_softening = 1e-3;

    double modulus            = 50e9;  ///< E_bar_c, Pa
    double stiffness_ratio    = 2.5;   ///< kappa_bar = k_bar_n/k_bar_s, -
    double radius_multiplier  = 1.;    ///< lambda_bar, -
    double tensile_strength   = 20e6;  ///< sigma_bar_c, Pa
    double shear_strength     = 100e6; ///< tau_bar_c, Pa
    /** beta = softening stiffness / loading stiffness; +infinity = brittle. */
    double softening          = 0.1;
    double moment_factor      = 1.;    ///< beta_bar_m in the peripheral stresses, -
    UnloadingRule unloading   = UnloadingRule::secant;
    BendingSoftening bending_softening = BendingSoftening::elastic;
    SofteningOnset   softening_onset   = SofteningOnset::normal;

    bool
    brittle() const
    {
      return softening == std::numeric_limits<double>::infinity();
    }
  };

  /** A material: density plus contact and bond micro-parameters. */
  struct Material
  {
    double          density = 2650.; ///< kg/m^3
    ContactMaterial contact;
    BondMaterial    bond;
  };
} // namespace DEM
