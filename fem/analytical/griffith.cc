#include <fem/analytical/griffith.h>

#include <algorithm>
#include <cmath>

namespace FEM::Analytical
{
  double
  griffith_equivalent_stress(const double s1, const double s2)
  {
    const double major = std::max(s1, s2), minor = std::min(s1, s2);
    if (3. * major + minor >= 0.)
      return major;
    // Here major + minor < 0 (3 major + minor < 0 with minor <= major), so the
    // quotient is positive.
    return -(major - minor) * (major - minor) / (8. * (major + minor));
  }


  double
  griffith_equivalent_stress(const dealii::SymmetricTensor<2, 2> &stress)
  {
    const double mean   = 0.5 * (stress[0][0] + stress[1][1]);
    const double half   = 0.5 * (stress[0][0] - stress[1][1]);
    const double radius = std::hypot(half, stress[0][1]); // Mohr's circle
    return griffith_equivalent_stress(mean + radius, mean - radius);
  }
} // namespace FEM::Analytical
