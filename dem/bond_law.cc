#include <dem/bond_law.h>

namespace DEM
{
  // the helpers (bond_law_inline.h) serve the energy queries below too
  using namespace bond_law_internal;

  template <int dim>
  double
  bond_tension(const BondMaterial &material, const BondGeometry &geometry, const BondState<dim> &state)
  {
    return state.status == BondStatus::broken ? 0. :
                                                normal_tension(material, geometry, state.opening, state.max_opening);
  }


  template <int dim>
  double
  stored_energy(const BondMaterial &material, const BondGeometry &geometry, const BondState<dim> &state)
  {
    // without the normal the whole moment counts as bending (exact in 2D)
    return bond_energy(material, geometry, state, MomentParts{angular_norm(state.moment), 0.});
  }


  template <int dim>
  double
  stored_energy(const BondMaterial &   material,
                const BondGeometry &   geometry,
                const BondState<dim> & state,
                const Vector<dim> &    normal)
  {
    return bond_energy(material, geometry, state, split_moment(state.moment, normal));
  }


  template double
  bond_tension<2>(const BondMaterial &, const BondGeometry &, const BondState<2> &);
  template double
  bond_tension<3>(const BondMaterial &, const BondGeometry &, const BondState<3> &);
  template double
  stored_energy<2>(const BondMaterial &, const BondGeometry &, const BondState<2> &);
  template double
  stored_energy<3>(const BondMaterial &, const BondGeometry &, const BondState<3> &);
  template double
  stored_energy<2>(const BondMaterial &, const BondGeometry &, const BondState<2> &, const Vector<2> &);
  template double
  stored_energy<3>(const BondMaterial &, const BondGeometry &, const BondState<3> &, const Vector<3> &);
} // namespace DEM
