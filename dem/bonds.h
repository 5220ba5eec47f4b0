/**
 * @file bonds.h
 * The bond list: a compact array of (particle a, particle b, state).
 * Geometry (area, stiffnesses) is recomputed from the two radii and the
 * material when needed, so a bond costs 8 bytes of indices plus its state.
 */
#pragma once

#include <dem/bond_law.h>

#include <cstdint>
#include <vector>

namespace DEM
{
  template <int dim>
  struct Bond
  {
    std::uint32_t  a = 0, b = 0; ///< particle indices, a < b
    BondState<dim> state;
  };

  template <int dim>
  using BondStore = std::vector<Bond<dim>>;
} // namespace DEM
