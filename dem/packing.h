/**
 * @file packing.h
 * Specimen genesis (PHYSICS.md §3.6): a dense random packing of particles with
 * radii uniform in [R_min, R_max] inside a vessel of rigid frictionless walls —
 * a circle (2D disk), a cylinder with end planes (3D disk/cylinder) or a box
 * (rectangle/prism) — at a target porosity under a small isotropic stress,
 * with floaters (particles with fewer than 3 contacts) reduced below a
 * threshold, then bonded.
 *
 * Steps: radii are drawn until the solid volume reaches (1 - n) V; particles
 * are placed by random sequential addition at a reduced radius (no overlap);
 * the radii are grown back in stages with frictionless relaxation in between;
 * a uniform radius servo then brings the mean stress to the target; floaters
 * are grown slightly and relaxed again; finally bonds are installed at every
 * pair closer than the gap tolerance and the vessel is removed.
 */
#pragma once

#include <dem/assembly.h>
#include <dem/bonds.h>
#include <dem/material.h>
#include <dem/particles.h>

#include <cstdint>
#include <limits>
#include <string>

namespace DEM
{
  struct PackingParameters
  {
    enum class Shape
    {
      disk, ///< 2D: circle of diameter D; 3D: cylinder of diameter D, height = thickness, axis z
      box   ///< 2D: rectangle; 3D: rectangular prism; lower corner at the origin
    };
    Shape  shape        = Shape::disk;
    double diameter     = 0.05;  ///< disk/cylinder diameter D, m
    double thickness    = 0.025; ///< 2D: out-of-plane thickness t; 3D disk: cylinder height, m
    double box_size[3]  = {0.05, 0.1, 0.05}; ///< box edge lengths, m
    double min_radius   = 0.5e-3; ///< R_min, m
    double radius_ratio = 1.66;   ///< R_max/R_min, >= 1
    /** Target porosity n (solid volume of the particles, overlaps ignored): it
     *  sets the number of particles.  The final porosity is where the packing
     *  jams under the isotropic stress, so a target far from the jamming
     *  porosity of the vessel (about 0.16 for 2D disks, 0.36-0.42 for spheres
     *  depending on wall effects) is not reached; the report gives the value. */
    double porosity     = 0.16;
    double isotropic_stress   = 0.1e6; ///< target mean compressive stress before bonding, Pa (>= 0)
    unsigned int min_contacts = 3;     ///< floater threshold n_f
    double max_floater_fraction = 0.05;  ///< accepted fraction of floaters
    double bond_gap_tolerance   = 0.05;  ///< bond pairs with gap < tol * min(R_a, R_b)
    std::uint64_t seed = 1;
  };

  /** Local damping coefficient of the genesis relaxations at least (PFC's
   *  usual 0.7, PHYSICS.md §3.4). */
  constexpr double genesis_local_damping = 0.7;

  /** Largest fraction of the bonds that may break while the locked-in
   *  stress relaxes after bonding (vessel removed); more stops the genesis
   *  with a message (the isotropic stress exceeds what the bonds hold). */
  constexpr double max_genesis_broken_fraction = 0.05;

  /** Memory of a bonded particle in a running assembly (particle arrays,
   *  about two bonds, contacts and neighbour lists), bytes: measured on 2D
   *  packings of 4.6e3 and 1.9e4 particles (about 0.7 kB), rounded up; 3D
   *  particles have about twice the bonds and contacts. */
  template <int dim>
  constexpr double bytes_per_particle = dim == 2 ? 1e3 : 2e3;

  /** Number of particles that generate_packing() draws for @p p: the solid
   *  volume (1 - n) V over the mean particle volume of radii uniform in
   *  [R_min, R_max]. */
  template <int dim>
  double
  estimated_particles(const PackingParameters &p);

  /**
   * Overlaps and locked-in stress of a packing read from a file (Packing/Source
   * = hdf5 or text), and what the genesis's locked-in-stress check found on
   * it: the bonded packing relaxed, on a copy, as the genesis relaxes after
   * bonding (local damping >= genesis_local_damping, at most 5000 steps), and
   * the bonds that broke counted.  Overlaps are delta/min(R_a, R_b), delta =
   * R_a + R_b - d > 0, over the overlapping pairs; the median of an even count
   * is the mean of the two middle values, the 95th percentile the nearest rank
   * (the ceil(0.95 n)-th smallest).  NaN where undefined (no overlaps, no
   * bonds).
   */
  struct ImportedOverlapStatistics
  {
    bool        checked             = false; ///< filled (a packing read from a file)
    std::size_t n_overlapping_pairs = 0;
    double      median_overlap      = std::numeric_limits<double>::quiet_NaN(); ///< over the smaller radius
    double      p95_overlap         = std::numeric_limits<double>::quiet_NaN(); ///< over the smaller radius
    double      max_overlap         = std::numeric_limits<double>::quiet_NaN(); ///< over the smaller radius
    /** Mean compressive stress -tr(sigma)/dim of the contact and bond forces at
     *  the start (after the reference overlaps of Imported overlaps = stress
     *  free), in a central sphere of 0.4 times the smallest extent of the
     *  particle centres' bounding box, Pa. */
    double        mean_stress      = std::numeric_limits<double>::quiet_NaN();
    std::size_t   n_bonds          = 0; ///< bonds of the packing
    std::size_t   n_broken         = 0; ///< bonds the check's relaxation broke
    double        broken_fraction  = std::numeric_limits<double>::quiet_NaN(); ///< n_broken / n_bonds
    std::uint64_t relaxation_steps = 0; ///< steps the check's relaxation took
  };

  /**
   * The overlap statistics of @p assembly (initialized, bonded) and its
   * locked-in-stress check (ImportedOverlapStatistics).  The relaxation runs
   * on a copy: @p assembly is not changed.
   */
  template <int dim>
  ImportedOverlapStatistics
  check_imported_packing(const BondedAssembly<dim> &assembly);

  /** What the genesis achieved. */
  struct PackingReport
  {
    std::size_t  n_particles = 0, n_bonds = 0;
    double       porosity = 0.;          ///< final porosity (overlaps ignored, as in PFC)
    double       mean_stress = 0.;       ///< mean compressive stress before bonding, Pa
    double       mean_coordination = 0.; ///< contacts per particle before bonding
    double       floater_fraction = 0.;
    double       volume = 0.;            ///< vessel volume, m^3
    std::uint64_t steps = 0;             ///< relaxation steps used
    ImportedOverlapStatistics imported;  ///< packings read from a file: overlaps and the check
  };

  /**
   * Generate a bonded packing into @p assembly (its particles, bonds and walls
   * are replaced; the walls are removed at the end).  The assembly's first
   * material is used; friction is switched off during genesis and restored.
   * The genesis relaxes with local damping max(the assembly's,
   * genesis_local_damping); the assembly's own coefficient is restored at the
   * end, with all velocities zero.
   */
  template <int dim>
  PackingReport
  generate_packing(const PackingParameters &parameters, BondedAssembly<dim> &assembly);

  /** Volume of the vessel (2D: area times thickness), m^3. */
  template <int dim>
  double
  vessel_volume(const PackingParameters &parameters);
} // namespace DEM
