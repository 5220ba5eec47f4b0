/**
 * @file plane_model.h
 * The two 2D idealisations of a disk of finite thickness and the in-plane
 * elastic constants they imply (PHYSICS.md §5.4, §5.7).
 */
#pragma once

namespace FEM::Analytical
{
  /**
   * 2D idealisation of the specimen. The stress field of a disk loaded by
   * prescribed tractions is the same for both (PHYSICS.md §5.4); strains and
   * displacements differ.
   */
  enum class PlaneModel
  {
    plane_stress, ///< thin disk, sigma_zz = 0
    plane_strain  ///< long cylinder, eps_zz = 0
  };

  /**
   * In-plane Young's modulus and Poisson's ratio (E', nu') such that
   * eps_xx = (sigma_xx - nu' sigma_yy) / E' (and likewise for eps_yy).
   */
  struct InPlaneElasticity
  {
    double youngs_modulus; ///< E', Pa
    double poisson_ratio;  ///< nu', -
  };

  /**
   * (E', nu') for the chosen idealisation: plane stress keeps (E, nu), plane
   * strain uses E' = E/(1 - nu^2), nu' = nu/(1 - nu).
   *
   * @param[in] youngs_modulus E, Pa, > 0
   * @param[in] poisson_ratio nu, -, in (-1, 0.5)
   * @param[in] model plane stress or plane strain
   * @throws dealii::ExceptionBase if E or nu is out of range.
   */
  InPlaneElasticity
  in_plane_elasticity(const double     youngs_modulus,
                      const double     poisson_ratio,
                      const PlaneModel model);
} // namespace FEM::Analytical
