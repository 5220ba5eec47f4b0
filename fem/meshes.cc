#include <deal.II/base/exceptions.h>
#include <deal.II/base/mpi.h>

#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/manifold_lib.h>
#include <deal.II/grid/tria.h>

#include <fem/meshes.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace FEM
{
  using namespace dealii;

  namespace
  {
    constexpr types::manifold_id curved_manifold   = 0;
    constexpr types::manifold_id interior_manifold = 1;

    /** Relative tolerance for "on the rim" and "on a plane". */
    constexpr double geometry_tolerance = 1e-8;

    template <int dim>
    double
    planar_radius(const Point<dim> &p)
    {
      return std::hypot(p[0], p[1]);
    }

    /** Angle from the +y axis towards +x (top arc) or from -y towards +x
     *  (bottom arc), rad. */
    template <int dim>
    double
    arc_angle(const Point<dim> &p, const bool top)
    {
      return top ? std::atan2(p[0], p[1]) : std::atan2(p[0], -p[1]);
    }

    template <int dim, typename FaceIterator>
    bool
    on_rim(const FaceIterator &face, const double radius)
    {
      for (const unsigned int v : face->vertex_indices())
        if (std::abs(planar_radius(face->vertex(v)) - radius) > geometry_tolerance * radius)
          return false;
      return true;
    }

    /** Curved-manifold on the rim, transfinite interpolation inside (the
     *  pattern of GridGenerator::cylinder). */
    template <int dim>
    void
    attach_disk_manifolds(Triangulation<dim> &tria, const double radius)
    {
      tria.set_all_manifold_ids(interior_manifold);
      for (const auto &cell : tria.active_cell_iterators())
        for (const unsigned int f : cell->face_indices())
          if (cell->face(f)->at_boundary() && on_rim<dim>(cell->face(f), radius))
            cell->face(f)->set_all_manifold_ids(curved_manifold);
      if constexpr (dim == 2)
        tria.set_manifold(curved_manifold, SphericalManifold<2>(Point<2>()));
      else
        tria.set_manifold(curved_manifold, CylindricalManifold<3>(2));
      TransfiniteInterpolationManifold<dim> interior;
      interior.initialize(tria);
      tria.set_manifold(interior_manifold, interior);
    }
  } // namespace


  template <int dim>
  void
  make_disk(Triangulation<dim, dim> &tria, const DiskMeshParameters &prm)
  {
    static_assert(dim == 2 || dim == 3, "make_disk: dim must be 2 or 3");
    AssertThrow(tria.n_cells() == 0, ExcMessage("make_disk: the triangulation must be empty."));
    AssertThrow(prm.radius > 0.,
                ExcMessage("FEM/Disk radius = " + std::to_string(prm.radius) + " m must be > 0."));
    AssertThrow(dim == 2 || prm.thickness > 0.,
                ExcMessage("FEM/Disk thickness = " + std::to_string(prm.thickness) + " m must be > 0."));
    AssertThrow(prm.half_angle > 0. && prm.half_angle <= M_PI / 4.,
                ExcMessage("FEM/Arc half-angle = " + std::to_string(prm.half_angle) +
                           " rad is outside (0, pi/4]."));
    AssertThrow(prm.min_elements_per_arc >= 1,
                ExcMessage("FEM/Elements per arc must be at least 1."));
    AssertThrow(dim == 2 || prm.n_slices >= 1, ExcMessage("FEM/Slices through the thickness must be >= 1."));
    AssertThrow(dim == 2 || !prm.quarter, ExcMessage("make_disk: the quarter disk is available in 2D only."));
    const double R = prm.radius;

    if constexpr (dim == 2)
      {
        if (prm.quarter)
          GridGenerator::quarter_hyper_ball(tria, Point<2>(), R);
        else
          GridGenerator::hyper_ball(tria, Point<2>(), R);
      }
    else
      {
        Triangulation<2> flat;
        if (prm.in_plane_refinement)
          {
            // refine the disk in its plane, then extrude its active cells
            // (extrude_triangulation takes a coarse mesh: flatten first)
            Triangulation<2> planar;
            GridGenerator::hyper_ball(planar, Point<2>(), R);
            attach_disk_manifolds<2>(planar, R);
            planar.refine_global(prm.n_global_refinements);
            GridGenerator::flatten_triangulation(planar, flat);
          }
        else
          GridGenerator::hyper_ball(flat, Point<2>(), R);
        // n_slices + 1 layers of vertices give n_slices layers of cells
        if (prm.z_min == 0.)
          GridGenerator::extrude_triangulation(flat, prm.n_slices + 1, prm.thickness, tria);
        else
          {
            std::vector<double> slices(prm.n_slices + 1);
            for (unsigned int k = 0; k <= prm.n_slices; ++k)
              slices[k] = prm.z_min + prm.thickness * k / prm.n_slices;
            GridGenerator::extrude_triangulation(flat, slices, tria);
          }
      }
    attach_disk_manifolds<dim>(tria, R);
    if (dim == 2 || !prm.in_plane_refinement)
      tria.refine_global(prm.n_global_refinements);

    // Refine the cells whose rim faces intersect an arc until each such face
    // spans at most 2 alpha / min_elements_per_arc.
    const double alpha    = prm.half_angle;
    const double max_span = 2. * alpha / prm.min_elements_per_arc * (1. + 1e-9);
    const bool   arcs[2]  = {true, !prm.quarter}; // top, bottom
    constexpr unsigned int max_iterations = 30;
    for (unsigned int iteration = 0; iteration < max_iterations; ++iteration)
      {
        bool any = false;
        for (const auto &cell : tria.active_cell_iterators())
          {
            if (!cell->is_locally_owned() || !cell->at_boundary())
              continue;
            for (const unsigned int f : cell->face_indices())
              {
                const auto face = cell->face(f);
                if (!face->at_boundary() || !on_rim<dim>(face, R))
                  continue;
                for (unsigned int a = 0; a < 2; ++a)
                  {
                    const bool top = (a == 0);
                    if (!arcs[a] || (top ? face->center()[1] <= 0. : face->center()[1] >= 0.))
                      continue;
                    double lo = std::numeric_limits<double>::max(), hi = -lo;
                    for (const unsigned int v : face->vertex_indices())
                      {
                        const double theta = arc_angle(face->vertex(v), top);
                        lo                 = std::min(lo, theta);
                        hi                 = std::max(hi, theta);
                      }
                    if (hi > -alpha && lo < alpha && hi - lo > max_span)
                      {
                        cell->set_refine_flag();
                        any = true;
                      }
                  }
              }
          }
        // a distributed mesh: each rank flags its own cells, all refine together
        if (Utilities::MPI::max(any ? 1 : 0, tria.get_communicator()) == 0)
          break;
        AssertThrow(iteration + 1 < max_iterations,
                    ExcMessage("make_disk: the arc refinement did not terminate."));
        tria.execute_coarsening_and_refinement();
      }

    // Move the rim vertex nearest each arc end onto the circle at the exact
    // angle (all vertices of that generator line in 3D).
    std::vector<bool> moved(tria.n_vertices(), false);
    for (unsigned int a = 0; a < 2; ++a)
      {
        if (!arcs[a])
          continue;
        const bool top = (a == 0);
        for (const double end : {-alpha, alpha})
          {
            if (prm.quarter && end < 0.)
              continue;
            double best = std::numeric_limits<double>::max(), best_theta = 0.;
            for (const auto &cell : tria.active_cell_iterators())
              for (const unsigned int v : cell->vertex_indices())
                {
                  const Point<dim> &p = cell->vertex(v);
                  if (std::abs(planar_radius(p) - R) > geometry_tolerance * R || (top ? p[1] <= 0. : p[1] >= 0.))
                    continue;
                  const double theta = arc_angle(p, top);
                  if (std::abs(theta - end) < best)
                    {
                      best       = std::abs(theta - end);
                      best_theta = theta;
                    }
                }
            // a distributed mesh: the nearest vertex over all ranks, moved by the ranks that see it
            if (Utilities::MPI::min(best, tria.get_communicator()) < best)
              continue;
            for (const auto &cell : tria.active_cell_iterators())
              for (const unsigned int v : cell->vertex_indices())
                {
                  Point<dim> &p = cell->vertex(v);
                  if (moved[cell->vertex_index(v)] || std::abs(planar_radius(p) - R) > geometry_tolerance * R ||
                      (top ? p[1] <= 0. : p[1] >= 0.) || std::abs(arc_angle(p, top) - best_theta) > 1e-10)
                    continue;
                  p[0] = R * std::sin(end);
                  p[1] = (top ? 1. : -1.) * R * std::cos(end);
                  moved[cell->vertex_index(v)] = true;
                }
          }
      }

    // Boundary ids by geometry
    for (const auto &cell : tria.active_cell_iterators())
      for (const unsigned int f : cell->face_indices())
        {
          const auto face = cell->face(f);
          if (!face->at_boundary())
            continue;
          const Point<dim> c = face->center();
          if (on_rim<dim>(face, R))
            {
              types::boundary_id id = DiskBoundary::rim;
              if (c[1] > 0. && std::abs(arc_angle(c, true)) < alpha)
                id = DiskBoundary::top_arc;
              else if (!prm.quarter && c[1] < 0. && std::abs(arc_angle(c, false)) < alpha)
                id = DiskBoundary::bottom_arc;
              face->set_boundary_id(id);
              continue;
            }
          bool at_x0 = true, at_y0 = true, at_flat = true;
          for (const unsigned int v : face->vertex_indices())
            {
              const Point<dim> &p = face->vertex(v);
              at_x0               = at_x0 && std::abs(p[0]) < geometry_tolerance * R;
              at_y0               = at_y0 && std::abs(p[1]) < geometry_tolerance * R;
              if (dim == 3)
                at_flat = at_flat && (std::abs(p[dim - 1] - prm.z_min) < geometry_tolerance * R ||
                                      std::abs(p[dim - 1] - prm.z_min - prm.thickness) < geometry_tolerance * R);
            }
          if (dim == 3 && at_flat)
            face->set_boundary_id(DiskBoundary::flat_faces);
          else if (at_x0)
            face->set_boundary_id(DiskBoundary::symmetry_x);
          else if (at_y0)
            face->set_boundary_id(DiskBoundary::symmetry_y);
        }
  }


  template <int dim>
  void
  make_box(Triangulation<dim, dim> &        tria,
           const Point<dim> &               lower,
           const Point<dim> &               upper,
           const std::vector<unsigned int> &subdivisions,
           const unsigned int               n_refinements)
  {
    AssertThrow(subdivisions.size() == dim,
                ExcMessage("make_box: " + std::to_string(subdivisions.size()) + " subdivisions given, expected " +
                           std::to_string(dim) + "."));
    GridGenerator::subdivided_hyper_rectangle(tria, subdivisions, lower, upper, /*colorize*/ true);
    tria.refine_global(n_refinements);
  }

  template void
  make_disk<2>(Triangulation<2, 2> &, const DiskMeshParameters &);
  template void
  make_disk<3>(Triangulation<3, 3> &, const DiskMeshParameters &);
  template void
  make_box<2>(Triangulation<2, 2> &, const Point<2> &, const Point<2> &, const std::vector<unsigned int> &,
              const unsigned int);
  template void
  make_box<3>(Triangulation<3, 3> &, const Point<3> &, const Point<3> &, const std::vector<unsigned int> &,
              const unsigned int);
} // namespace FEM
