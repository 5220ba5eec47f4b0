/**
 * @file platen_meshes.h
 * Meshes of loading platens for the Brazilian test: a flat block (ASTM) and
 * an ISRM curved jaw built with deal.II's GridGenerator (no file needed), and
 * any gmsh .msh read with GridIn. All are graded toward the contact face and
 * carry boundary ids for the contact face and the driven back face.
 *
 * Local frame of a platen (the top platen as built here): the load axis is
 * y, the contact face faces -y and its point on the axis (x = 0) is at y = 0,
 * the back face is the plane y = height. In 3D the platen spans
 * z in [-t/2, t/2] like the DEM cylinder. place_platen() turns this into the
 * top (translation) or bottom (rotation by pi about z, then translation)
 * platen of the scene.
 */
#pragma once

#include <deal.II/base/point.h>
#include <deal.II/base/types.h>

#include <string>
#include <vector>

namespace dealii
{
  template <int dim, int spacedim>
  class Triangulation;
}

namespace FEM
{
  /** Boundary ids of the built-in platen meshes. */
  namespace PlatenBoundary
  {
    constexpr dealii::types::boundary_id free    = 0; ///< sides (traction free)
    constexpr dealii::types::boundary_id contact = 1; ///< face toward the disk
    constexpr dealii::types::boundary_id back    = 2; ///< driven back face
  } // namespace PlatenBoundary

  /** Geometry and grading of a built-in platen mesh (m). */
  struct PlatenMeshParameters
  {
    enum class Shape
    {
      flat, ///< rectangular block (2D) or box (3D)
      jaw   ///< block whose contact face is a circular arc of radius jaw_radius, concave toward the disk
    };
    Shape  shape          = Shape::flat;
    double width          = 0.05;  ///< extent in x, m (jaw: the chord of the arc, 2 R_j sin(half angle))
    double height         = 0.0125; ///< back face to the contact face on the axis, m
    double thickness      = 0.025; ///< 3D: extent in z, m (ignored in 2D)
    double jaw_radius     = 0.0375; ///< R_j, m (jaw only; ISRM: 1.5 R)
    /** Element size at the contact face (in x and y near the load axis), m. */
    double contact_size   = 1e-3;
    /** Element size far from the contact, m (also the size across z in 3D). */
    double max_size       = 5e-3;
    /** Half-width around the axis meshed at contact_size, m. */
    double fine_half_width = 0.01;
    /** Growth ratio of neighbouring elements away from the contact, > 1. */
    double growth         = 1.3;

    /** @throws dealii::ExceptionBase naming the entry @p prefix + name, the value and the fix. */
    void
    validate(const std::string &prefix) const;
  };

  /**
   * Build the platen in the local frame (see the file comment) on an empty
   * triangulation: a subdivided block graded from @p contact_size at the
   * contact face (and near x = 0) to @p max_size, the jaw shape obtained by
   * moving each vertex column onto the arc y = sqrt(R_j^2 - x^2) - R_j, the
   * circle about (0, -R_j) on the disk's side, so that the face is concave
   * toward the disk (a polar manifold, cylindrical in 3D, on the contact face
   * places Q2 nodes on the arc). Boundary ids: PlatenBoundary.
   */
  template <int dim>
  void
  make_platen(dealii::Triangulation<dim, dim> &triangulation, const PlatenMeshParameters &parameters);

  /**
   * Read a gmsh .msh file (physical groups become boundary ids) into an empty
   * triangulation and check that boundary ids @p contact_id and @p back_id
   * exist. The mesh is taken in the local frame of a top platen (contact face
   * toward -y).
   * @param[in] entry the parameter entry that named the file (for messages)
   * @throws dealii::ExceptionBase naming @p entry and the file if it is missing,
   *         unreadable, of the wrong dimension or lacks one of the boundary ids.
   */
  template <int dim>
  void
  read_platen_mesh(dealii::Triangulation<dim, dim> &triangulation,
                   const std::string &              filename,
                   const std::string &              entry,
                   const dealii::types::boundary_id contact_id,
                   const dealii::types::boundary_id back_id);

  /**
   * Move a platen from its local frame into the scene: the top platen
   * (@p top) is shifted by @p offset along y; the bottom one is first rotated
   * by pi about the z axis (x, y -> -x, -y; orientation preserved) and then
   * shifted by -@p offset. Call before setup().
   */
  /**
   * Offset along y for place_platen() that makes the contact face of a platen
   * built in the local frame just touch a set of spheres (disks in 2D) with
   * centres @p centres and radii @p radii given in the same local frame (for
   * the bottom platen pass the centres rotated by pi about z): the largest
   * lift over particles and contact faces for which the particle and the face
   * (sampled at 33 points per edge, 33 x 33 per quad) are at a distance >= r,
   * m. Only particles below the contact face count.
   */
  template <int dim>
  double
  platen_offset(const dealii::Triangulation<dim, dim> &   triangulation,
                const dealii::types::boundary_id          contact_id,
                const std::vector<dealii::Point<dim>> &   centres,
                const std::vector<double> &               radii);

  /** For a built-in jaw pass its @p jaw_radius, so that the arc manifold of
   *  the contact face moves with the platen (0: none). */
  template <int dim>
  void
  place_platen(dealii::Triangulation<dim, dim> &triangulation,
               const bool                       top,
               const double                     offset,
               const double                     jaw_radius = 0.);
} // namespace FEM
