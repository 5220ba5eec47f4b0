/**
 * @file particle_io.h
 * Packings are generated once, saved and reused by every test on the same
 * material.  This file reads and writes them:
 *
 * - HDF5 (save_packing(), load_packing()): the full particle and bond state,
 *   bit-identical on reload, plus a description of the packing (PackingInfo).
 * - Plain text (import_packing_text(), export_packing_text()): one particle per
 *   line, `x y r` in 2D or `x y z r` in 3D, in metres; for packings made by
 *   other programs.
 *
 * Layout of the HDF5 file (all datasets little-endian; N particles, M bonds):
 * @code
 * /                        attributes: format = "carneiro-packing", version (int),
 *                                      dimension (int), shape (string),
 *                                      thickness (m), density (kg/m^3), seed (uint64)
 * /attributes              one double attribute per PackingInfo::attributes entry
 * /particles/position          N x dim   double, m
 * /particles/velocity          N x dim   double, m/s
 * /particles/angular_velocity  N (2D) or N x 3 (3D) double, rad/s
 * /particles/radius            N         double, m
 * /particles/mass              N         double, kg
 * /particles/inertia           N         double, kg m^2
 * /particles/material          N         uint32
 * /particles/id                N         uint64
 * /particles/fixed             N         uint8
 * /bonds/pairs                 M x 2     uint32, particle indices
 * /bonds/opening               M         double, m
 * /bonds/max_opening           M         double, m
 * /bonds/shear_force           M x dim   double, N
 * /bonds/moment                M (2D) or M x 3 (3D) double, N m
 * /bonds/status                M         uint8 (0 intact, 1 softening, 2 broken)
 * @endcode
 * Forces and torques are not stored: they belong to a time step and are
 * recomputed; load_packing() sets them to zero.
 */
#pragma once

#include <dem/bonds.h>
#include <dem/particles.h>

#include <cstdint>
#include <map>
#include <string>

namespace DEM
{
  /** Description of a packing, stored with it. */
  struct PackingInfo
  {
    std::string   shape;              ///< e.g. "disk", "cylinder", "box"
    double        thickness = 1.;     ///< out-of-plane thickness of 2D disks, m
    double        density   = 2650.;  ///< particle density used for the masses, kg/m^3
    std::uint64_t seed      = 0;      ///< random seed of the generator
    /** Further numbers: porosity, mean coordination, dimensions (SI units). */
    std::map<std::string, double> attributes;
  };

  /**
   * Write particles, bonds and @p info to the HDF5 file @p filename
   * (overwritten if it exists; serial, no MPI).
   *
   * @tparam dim 2 or 3
   * @param[in] filename  path of the file to create
   * @param[in] particles the particles (forces and torques are not written)
   * @param[in] bonds     the bonds; indices must be < particles.size()
   * @param[in] info      description of the packing
   */
  template <int dim>
  void
  save_packing(const std::string &       filename,
               const ParticleStore<dim> &particles,
               const BondStore<dim> &    bonds,
               const PackingInfo &       info);

  /**
   * Read a file written by save_packing().  The previous contents of
   * @p particles, @p bonds and @p info are replaced; forces and torques are
   * zero.  Throws dealii::ExcMessage if the file is missing, holds another
   * dimension, lacks a dataset, has inconsistent sizes or an invalid bond.
   *
   * @tparam dim must equal the dimension stored in the file
   */
  template <int dim>
  void
  load_packing(const std::string &filename,
               ParticleStore<dim> &particles,
               BondStore<dim> &    bonds,
               PackingInfo &       info);

  /**
   * Read a text packing: one particle per line, `x y r` (2D) or `x y z r`
   * (3D), metres, separated by blanks; `#` starts a comment; blank lines are
   * skipped.  @p particles is replaced by the particles of the file, at rest,
   * free, material 0, ids 0..N-1, with masses from @p density and (2D)
   * @p thickness.  A malformed number, a wrong column count or a radius <= 0
   * throws with the file name, the line number and the line.
   *
   * @param[in] density   kg/m^3
   * @param[in] thickness m (used in 2D only)
   */
  template <int dim>
  void
  import_packing_text(const std::string & filename,
                      const double        density,
                      const double        thickness,
                      ParticleStore<dim> &particles);

  /**
   * Write @p particles in the format read by import_packing_text(), every
   * number with 17 significant digits so that a re-import is exact.
   */
  template <int dim>
  void
  export_packing_text(const std::string &filename, const ParticleStore<dim> &particles);
} // namespace DEM
