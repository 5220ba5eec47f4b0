/**
 * @file meshes.h
 * Meshes for the elastic solid: boxes (manufactured solutions, bars) and the
 * Brazilian disk with its loaded arcs refined. The functions fill an empty
 * triangulation (e.g. FEM::ElasticSolid::triangulation()).
 */
#pragma once

#include <deal.II/base/point.h>
#include <deal.II/base/types.h>

#include <vector>

namespace dealii
{
  template <int dim, int spacedim>
  class Triangulation;
}

namespace FEM
{
  /** Boundary ids set by make_disk(). */
  namespace DiskBoundary
  {
    constexpr dealii::types::boundary_id rim         = 0; ///< unloaded part of the curved surface
    constexpr dealii::types::boundary_id top_arc     = 1; ///< |theta| <= alpha around +y
    constexpr dealii::types::boundary_id bottom_arc  = 2; ///< |theta - pi| <= alpha around -y
    constexpr dealii::types::boundary_id symmetry_x  = 3; ///< plane x = 0 of a quarter disk (u_x = 0)
    constexpr dealii::types::boundary_id symmetry_y  = 4; ///< plane y = 0 of a quarter disk (u_y = 0)
    constexpr dealii::types::boundary_id flat_faces  = 5; ///< z = 0 and z = t of a 3D cylinder
  } // namespace DiskBoundary

  /** Geometry and refinement of a Brazilian disk mesh. */
  struct DiskMeshParameters
  {
    double       radius               = 0.025; ///< R, m, > 0
    double       thickness            = 0.025; ///< t, m, > 0 (3D cylinder length along z, from z = 0)
    double       half_angle           = 0.1745329251994330; ///< loaded half-arc alpha, rad, in (0, pi/4]
    unsigned int n_global_refinements = 3;     ///< uniform refinements of the coarse disk
    unsigned int min_elements_per_arc = 10;    ///< boundary faces across each arc 2 alpha, >= 1
    unsigned int n_slices             = 2;     ///< 3D: coarse cells through the thickness, >= 1
    bool         quarter              = false; ///< 2D: only x >= 0, y >= 0 (symmetry planes ids 3, 4)
    /** 3D: the cylinder spans z_min <= z <= z_min + thickness (e.g. -t/2 for
     *  a specimen centred at z = 0, as the DEM packings are), m. */
    double z_min = 0.;
    /** 3D: refine the 2D disk n_global_refinements times and extrude that
     *  (n_slices cell layers of t/n_slices through the thickness), instead of
     *  refining the extruded cylinder, which halves the layers' thickness too.
     *  For thin cylinders (a far field a few particle layers thick). */
    bool in_plane_refinement = false;
  };

  /**
   * Disk of radius R centred at the origin, load axis y: GridGenerator::hyper_ball
   * (quarter_hyper_ball for a quarter) in 2D, its extrusion along z in 3D, with the
   * spherical (2D) or cylindrical (3D, axis z) manifold on the curved surface and
   * transfinite interpolation inside, so refinement follows the circle. After
   * @p n_global_refinements uniform refinements, cells touching the arcs are
   * refined until at least @p min_elements_per_arc faces lie across each arc;
   * then the rim vertex nearest each arc end is moved onto the circle at the
   * exact angle, so the arcs are unions of faces. Boundary ids: DiskBoundary.
   * Refine no further after this call (boundary ids and arc ends are set on
   * the active faces).
   * @throws dealii::ExceptionBase for bad parameters or a non-empty triangulation.
   */
  template <int dim>
  void
  make_disk(dealii::Triangulation<dim, dim> &triangulation, const DiskMeshParameters &parameters);

  /**
   * Box [lower, upper] with @p subdivisions cells per direction (size dim),
   * then @p n_refinements uniform refinements. Boundary ids 2k (x_k = lower_k)
   * and 2k + 1 (x_k = upper_k).
   */
  template <int dim>
  void
  make_box(dealii::Triangulation<dim, dim> & triangulation,
           const dealii::Point<dim> &        lower,
           const dealii::Point<dim> &        upper,
           const std::vector<unsigned int> & subdivisions,
           const unsigned int                n_refinements = 0);
} // namespace FEM
