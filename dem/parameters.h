/**
 * @file parameters.h
 * .prm entries of the DEM engine (deal.II ParameterHandler).  Kept apart from
 * the hot-loop files: ParameterHandler is expensive to compile.
 *
 * Subsections (each declared and parsed by one function here):
 *   Material  — density, point contact, parallel bond with softening
 *   DEM       — damping, time step, Verlet skin
 *   Packing   — genesis parameters (shape and size come from the scene)
 */
#pragma once

#include <dem/assembly.h>
#include <dem/material.h>
#include <dem/packing.h>

namespace dealii
{
  class ParameterHandler;
}

namespace DEM
{
  void
  declare_material_parameters(dealii::ParameterHandler &prm);
  /** Parse the "Material" subsection; relations between entries are checked
   *  here and violations throw with the entry, its value and the fix. */
  Material
  parse_material_parameters(dealii::ParameterHandler &prm);

  void
  declare_dem_parameters(dealii::ParameterHandler &prm);
  /** Parse the "DEM" subsection; @p thickness (2D) comes from the scene. */
  template <int dim>
  typename BondedAssembly<dim>::Settings
  parse_dem_settings(dealii::ParameterHandler &prm, const double thickness);
  /** "DEM/Time step" (0 = automatic). */
  double
  parse_time_step(dealii::ParameterHandler &prm);

  void
  declare_packing_parameters(dealii::ParameterHandler &prm);
  /** Parse "Packing" (size, shape and thickness are set by the caller). */
  PackingParameters
  parse_packing_parameters(dealii::ParameterHandler &prm);
  /** The essential text of an exception message: deal.II's framing (file, line, condition)
   *  removed, the innermost "Additional information" kept (it names the entry, value and fix). */
  std::string
  readable_message(const std::string &what);
} // namespace DEM
