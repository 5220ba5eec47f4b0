/**
 * @file griffith.h
 * Griffith's 2D failure criterion written as an equivalent tensile stress
 * (Griffith 1924, as used for the Brazilian test by Fairhurst 1964;
 * PHYSICS.md §5.6).
 */
#pragma once

#include <deal.II/base/symmetric_tensor.h>

namespace FEM::Analytical
{
  /**
   * Griffith equivalent stress sigma_G of a 2D stress state with in-plane
   * principal stresses s1 >= s2 (tension positive): failure when
   * sigma_G = T0, the uniaxial tensile strength.
   *
   * - if 3 s1 + s2 >= 0: sigma_G = s1 (tensile branch);
   * - otherwise: sigma_G = -(s1 - s2)^2 / (8 (s1 + s2)), from the parabola
   *   (s1 - s2)^2 + 8 T0 (s1 + s2) = 0 (so the uniaxial compressive strength is 8 T0).
   *
   * @param[in] s1 one principal stress, Pa
   * @param[in] s2 the other principal stress, Pa (the order does not matter)
   * @return sigma_G, Pa
   */
  double
  griffith_equivalent_stress(const double s1, const double s2);

  /**
   * Griffith equivalent stress of a 2D Cartesian stress tensor (its in-plane
   * principal stresses are used).
   * @param[in] stress Pa, tension positive
   * @return sigma_G, Pa
   */
  double
  griffith_equivalent_stress(const dealii::SymmetricTensor<2, 2> &stress);
} // namespace FEM::Analytical
