#include <dem/contact_law.h>

#include <algorithm>
#include <cmath>

namespace DEM
{
  template <int dim>
  const char *
  contact_stiffness_convention()
  {
    if constexpr (dim == 2)
      return "2D linear contact: K_n = 2 min(R_A,R_B) t E_c/(R_A+R_B) (PFC 5 deformability form), "
             "wall: K_n = 2 t E_c; K_s = K_n/kappa";
    else
      return "3D linear contact: K_n = 4 R_A R_B/(R_A+R_B) E_c (Ma & Huang 2018 eq. 2), "
             "wall: K_n = 4 R_A E_c; K_s = K_n/kappa";
  }


  template <int dim>
  double
  stored_energy(const ContactStiffness &stiffness, const double normal_force, const PointContactState<dim> &state)
  {
    const double normal = stiffness.normal > 0. ? 0.5 * normal_force * normal_force / stiffness.normal : 0.;
    const double shear =
      stiffness.shear > 0. ? 0.5 * state.shear_force.norm_square() / stiffness.shear : 0.;
    return normal + shear;
  }


  template const char *
  contact_stiffness_convention<2>();
  template const char *
  contact_stiffness_convention<3>();
  template double
  stored_energy<2>(const ContactStiffness &, const double, const PointContactState<2> &);
  template double
  stored_energy<3>(const ContactStiffness &, const double, const PointContactState<3> &);
} // namespace DEM
