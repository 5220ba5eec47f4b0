/**
 * @file hybrid_setup.h
 * The recipe that turns a whole bonded disk into a hybrid one (DESIGN.md §4),
 * shared by the hybrid Brazilian disk (coupling/hybrid_disk.h) and the hybrid
 * elastic verification (apps/scenes/elastic_verification_scene.h):
 *
 *  1. measure E and nu on the whole packing (coupling/elastic_calibration.h),
 *     or take the given ones with a warning when they differ by > 5 %;
 *  2. keep the particles with alpha > 0 (DemRegion) and the bonds between them;
 *  3. mesh the whole disk (FEM::make_disk; 2D: plane stress with the disk
 *     thickness; 3D: 3D elasticity on the cylinder |z| <= t/2 of the packing,
 *     refined in its plane and extruded, layers about as thick as the rim
 *     cells are wide) and weight it by 1 − alpha;
 *  4. let the caller add its FE boundary conditions, set the FE up, start its
 *     dynamics and factorise the bridging zone's multiplier system.
 */
#pragma once

#include <coupling/bridging_zone.h>
#include <coupling/dem_region.h>
#include <coupling/elastic_calibration.h>
#include <coupling/hybrid_disk.h>

#include <dem/assembly.h>
#include <fem/elastic_solid.h>
#include <fem/meshes.h>

#include <cmath>
#include <functional>
#include <memory>
#include <string>

namespace Coupling
{
  /** The far-field disk mesh of a hybrid Brazilian disk (radius, thickness
   *  and refinements are set by make_hybrid_far_field()): the arcs are not
   *  loaded, so no local refinement and no hanging nodes. */
  inline FEM::DiskMeshParameters
  hybrid_disk_mesh()
  {
    FEM::DiskMeshParameters mesh;
    mesh.half_angle           = M_PI / 4.;
    mesh.min_elements_per_arc = 1;
    return mesh;
  }

  /** What make_hybrid_far_field() built. */
  template <int dim>
  struct HybridFarField
  {
    ElasticConstants measured;               ///< measured on the packing (or its central sub-disk)
    std::size_t      calibration_particles = 0; ///< particles of the calibration specimen
    double           youngs_modulus = 0.;    ///< E used by the far field, Pa
    double           poisson_ratio  = 0.;    ///< nu used by the far field
    std::string      warning;                ///< empty, or: given constants differ from the measured ones
    std::string      resolution_warning;     ///< empty, or: the overlap has fewer than 3 FE cells across
    double           overlap_cells_across = 0.; ///< overlap width over the coarsest FE cell reaching into it
    std::size_t      n_particles_all = 0;    ///< particles of the whole disk before the cut
    double           mean_particle_diameter = 0.; ///< of the whole disk, m
    DemRegion        region;                 ///< the region used (shape automatic: with its map)
    AutomaticRegion  automatic;              ///< shape automatic: how the region was made
    std::unique_ptr<FEM::ElasticSolid<dim>> solid; ///< the far field (dynamics initialised)
    std::unique_ptr<BridgingZone<dim>>      zone;  ///< initialised: ready to step()
  };

  /** What a resumed run takes from its checkpoint instead of measuring it
   *  again on a whole disk it no longer has (make_hybrid_far_field()). */
  struct HybridSetupRecord
  {
    ElasticConstants measured;                 ///< as measured by the run
    std::size_t      n_particles_all = 0;      ///< particles of the whole disk
    std::size_t      calibration_particles = 0; ///< particles of the calibration specimen
    double           mean_particle_diameter = 0.; ///< of the whole disk, m
    /** Discs (x, y, r) the DEM region grew by (HybridDisk::grow()), m. */
    std::vector<std::array<double, 3>> growth_discs;
    /** The automatic region's map before growth (nullptr: built again). */
    std::shared_ptr<const RegionMap> base_map;
    /** The automatic region's record (with base_map). */
    AutomaticRegion automatic;
    /** Built in the middle of a run (growth): the DEM keeps its contact
     *  history (BridgingZone::Settings::keep_dem_history). */
    bool mid_run = false;
  };

  /**
   * Cut @p assembly (a whole disk, walls placed, initialised) down to the DEM
   * region of @p parameters plus its overlap, and build the weighted FE far
   * field and the bridging zone (steps 1–4 above).
   * @param[in] parameters DEM region (its disk_diameter is set to @p diameter
   *            here), constraint, constants, calibration strain, damage watch
   * @param[in] mesh the disk mesh (radius and thickness are set here from
   *            @p diameter and @p thickness; refinements from @p parameters)
   * @param[in] porosity of the packing: the far field's density is rho (1 − n)
   * @param[in] local_damping PFC local damping of the far field
   * @param[in] boundary_conditions called with the FE solid after the mesh is
   *            built and before setup() (tractions, prescribed displacements);
   *            may be empty
   * @param[in] calibration_specimen the whole disk whose constants are
   *            measured (nullptr: @p assembly itself, before the cut); e.g. a
   *            copy of it with other engine settings (local damping) than
   *            the stepping @p assembly, or (3D) a thicker cylinder of the
   *            same packing statistics when the disk is only a few particle
   *            layers thick (the calibration needs a free sphere of several
   *            diameters inside its boundary layer; in 3D the layer is one
   *            mean diameter, the 2D default two)
   * @param[in] recorded a resumed run or a grown region (nullptr: a new
   *            one): @p assembly is the cut disk in the configuration the far
   *            field is built on (every particle is kept), and the constants
   *            and sizes of the whole disk are taken from here (no
   *            calibration), the region grown by its discs
   * @throws dealii::ExceptionBase for DEM region entries out of range (named,
   *         DemRegion::check()), a failed calibration, or a singular
   *         multiplier system.
   */
  template <int dim>
  HybridFarField<dim>
  make_hybrid_far_field(const HybridParameters &parameters, DEM::BondedAssembly<dim> &assembly,
                        const double diameter, const double thickness, const double porosity,
                        const double local_damping, FEM::DiskMeshParameters mesh,
                        const std::function<void(FEM::ElasticSolid<dim> &)> &boundary_conditions = {},
                        const DEM::BondedAssembly<dim> *calibration_specimen = nullptr,
                        const HybridSetupRecord *recorded = nullptr);
} // namespace Coupling
