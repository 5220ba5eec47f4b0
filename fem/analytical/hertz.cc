#include <deal.II/base/exceptions.h>

#include <fem/analytical/hertz.h>

#include <cmath>
#include <sstream>
#include <string>

namespace FEM::Analytical
{
  namespace
  {
    void
    check_positive(const double value, const std::string &what, const std::string &unit)
    {
      std::ostringstream message;
      message.precision(10);
      message << "Hertz line contact: " << what << " is " << value << " " << unit
              << "; it must be positive and finite.";
      AssertThrow(std::isfinite(value) && value > 0., dealii::ExcMessage(message.str()));
    }
  } // namespace


  double
  line_contact_compliance(const double     youngs_modulus,
                          const double     poisson_ratio,
                          const PlaneModel model)
  {
    // Validates E and nu; in plane stress only E enters.
    const InPlaneElasticity elastic =
        in_plane_elasticity(youngs_modulus, poisson_ratio, PlaneModel::plane_stress);
    if (model == PlaneModel::plane_stress)
      return 1. / elastic.youngs_modulus;
    return (1. - poisson_ratio * poisson_ratio) / youngs_modulus;
  }


  HertzLineContact
  hertz_line_contact(const double load_per_thickness,
                     const double radius,
                     const double compliance_sum)
  {
    check_positive(load_per_thickness, "load per thickness q", "N/m");
    check_positive(radius, "radius R", "m");
    check_positive(compliance_sum, "compliance sum k1 + k2", "1/Pa");

    const double b = std::sqrt(4. * load_per_thickness * radius * compliance_sum / M_PI);
    {
      std::ostringstream message;
      message.precision(10);
      message << "Hertz line contact: half-width b = " << b << " m exceeds the radius " << radius
              << " m; the load per thickness " << load_per_thickness
              << " N/m is far outside the small-contact range of Hertz theory.";
      AssertThrow(b <= radius, dealii::ExcMessage(message.str()));
    }
    return {b, 2. * load_per_thickness / (M_PI * b), std::asin(b / radius)};
  }
} // namespace FEM::Analytical
