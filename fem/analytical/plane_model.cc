#include <deal.II/base/exceptions.h>

#include <fem/analytical/plane_model.h>

#include <cmath>
#include <sstream>

namespace FEM::Analytical
{
  InPlaneElasticity
  in_plane_elasticity(const double     youngs_modulus,
                      const double     poisson_ratio,
                      const PlaneModel model)
  {
    {
      std::ostringstream message;
      message << "Young's modulus is " << youngs_modulus << " Pa; it must be positive and finite.";
      AssertThrow(std::isfinite(youngs_modulus) && youngs_modulus > 0.,
                  dealii::ExcMessage(message.str()));
    }
    {
      std::ostringstream message;
      message << "Poisson's ratio is " << poisson_ratio
              << "; it must lie in (-1, 0.5) for an isotropic elastic solid.";
      AssertThrow(poisson_ratio > -1. && poisson_ratio < 0.5, dealii::ExcMessage(message.str()));
    }

    if (model == PlaneModel::plane_stress)
      return {youngs_modulus, poisson_ratio};
    // Plane strain: eliminate sigma_zz = nu (sigma_xx + sigma_yy) from Hooke's law.
    return {youngs_modulus / (1. - poisson_ratio * poisson_ratio),
            poisson_ratio / (1. - poisson_ratio)};
  }
} // namespace FEM::Analytical
