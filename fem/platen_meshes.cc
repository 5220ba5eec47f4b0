#include <deal.II/base/exceptions.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/utilities.h>

#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_in.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/manifold_lib.h>
#include <deal.II/grid/tria.h>

#include <fem/platen_meshes.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

namespace FEM
{
  using namespace dealii;

  namespace
  {
    std::string
    str(const double x)
    {
      return Utilities::to_string(x);
    }

    /** Cell sizes over [0, length] starting at @p fine, growing by @p growth up to @p coarse,
     *  rescaled to add up to @p length exactly. */
    std::vector<double>
    graded_steps(const double length, const double fine, const double coarse, const double growth)
    {
      std::vector<double> steps;
      double              sum = 0., h = fine;
      while (sum + h < length * (1. - 1e-12))
        {
          steps.push_back(h);
          sum += h;
          h = std::min(coarse, h * growth);
        }
      // the remainder: merge with the last cell if it is small
      const double rest = length - sum;
      if (steps.empty() || rest > 0.5 * steps.back())
        steps.push_back(rest);
      else
        steps.back() += rest;
      double total = 0.;
      for (const double s : steps)
        total += s;
      for (double &s : steps)
        s *= length / total;
      return steps;
    }

    /** Symmetric steps over [-half, half]: fine in |x| <= fine_half, graded outside. */
    std::vector<double>
    symmetric_steps(const double half, const double fine_half, const double fine, const double coarse,
                    const double growth)
    {
      const double        core = std::min(fine_half, half);
      const unsigned int  n    = std::max(1u, static_cast<unsigned int>(std::ceil(core / fine - 1e-9)));
      std::vector<double> side(n, core / n);
      if (half > core * (1. + 1e-12))
        {
          const auto outer = graded_steps(half - core, core / n, coarse, growth);
          // the first outer cell continues the growth from the fine size
          side.insert(side.end(), outer.begin(), outer.end());
        }
      std::vector<double> steps(side.rbegin(), side.rend());
      steps.insert(steps.end(), side.begin(), side.end());
      return steps;
    }
    /** Closest point to @p c on the segment [a, b]. */
    template <int dim>
    Point<dim>
    closest_on_segment(const Point<dim> &c, const Point<dim> &a, const Point<dim> &b)
    {
      const Tensor<1, dim> ab     = b - a;
      const double         lambda = std::clamp(((c - a) * ab) / ab.norm_square(), 0., 1.);
      return a + lambda * ab;
    }

    /** Closest point to @p c on the triangle (a, b, d): the plane projection if inside, else an edge. */
    template <int dim>
    Point<dim>
    closest_on_triangle(const Point<dim> &c, const Point<dim> &a, const Point<dim> &b, const Point<dim> &d)
    {
      const Tensor<1, dim> e0 = b - a, e1 = d - a, w = c - a;
      const double         a00 = e0 * e0, a01 = e0 * e1, a11 = e1 * e1, det = a00 * a11 - a01 * a01;
      const double         s = (a11 * (w * e0) - a01 * (w * e1)) / det, t = (a00 * (w * e1) - a01 * (w * e0)) / det;
      if (s >= 0. && t >= 0. && s + t <= 1.)
        return a + s * e0 + t * e1;
      Point<dim> best = closest_on_segment(c, a, b);
      for (const Point<dim> &q : {closest_on_segment(c, b, d), closest_on_segment(c, d, a)})
        if (c.distance(q) < c.distance(best))
          best = q;
      return best;
    }

    /** Closest point to @p c on a quad (deal.II vertex order) split into two triangles. */
    template <int dim>
    Point<dim>
    closest_on_quad(const Point<dim> &c, const std::vector<Point<dim>> &v)
    {
      const Point<dim> q0 = closest_on_triangle(c, v[0], v[1], v[3]);
      const Point<dim> q1 = closest_on_triangle(c, v[0], v[3], v[2]);
      return c.distance(q0) < c.distance(q1) ? q0 : q1;
    }

    /** Polar (2D) or cylindrical (3D, axis z) manifold through @p centre on the contact faces. */
    template <int dim>
    void
    attach_jaw_manifold(Triangulation<dim, dim> &tria, const Point<dim> &centre)
    {
      constexpr types::manifold_id arc = 1;
      for (const auto &cell : tria.active_cell_iterators())
        for (const unsigned int f : cell->face_indices())
          if (cell->face(f)->at_boundary() && cell->face(f)->boundary_id() == PlatenBoundary::contact)
            cell->face(f)->set_manifold_id(arc);
      if constexpr (dim == 2)
        tria.set_manifold(arc, PolarManifold<dim>(centre));
      else
        {
          Tensor<1, dim> axis;
          axis[2] = 1.;
          tria.set_manifold(arc, CylindricalManifold<dim>(axis, centre));
        }
    }
  } // namespace

  void
  PlatenMeshParameters::validate(const std::string &prefix) const
  {
    auto positive = [&](const double v, const char *name) {
      AssertThrow(v > 0. && std::isfinite(v),
                  ExcMessage(prefix + name + " = " + str(v) + " m is not allowed: it must be > 0."));
    };
    positive(width, "Platen width");
    positive(height, "Platen height");
    positive(thickness, "Thickness");
    positive(contact_size, "Mesh size at contact");
    positive(max_size, "Maximum mesh size");
    AssertThrow(growth > 1. && growth <= 3.,
                ExcMessage(prefix + "Mesh growth ratio = " + str(growth) + " must be in (1, 3]."));
    AssertThrow(contact_size <= 0.5 * std::max(width, height) ,
                ExcMessage(prefix + "Mesh size at contact = " + str(contact_size) + " m is more than half the platen (" +
                           str(std::max(width, height)) + " m); make it smaller."));
    if (shape == Shape::jaw)
      AssertThrow(jaw_radius > 0.5 * width,
                  ExcMessage(prefix + "jaw radius " + str(jaw_radius) + " m is less than half the jaw width " +
                             str(0.5 * width) + " m; the arc would not fit (lower the jaw half angle)."));
  }

  template <int dim>
  void
  make_platen(Triangulation<dim, dim> &tria, const PlatenMeshParameters &p)
  {
    p.validate("Platens/");
    AssertThrow(tria.n_cells() == 0, ExcMessage("make_platen(): the triangulation is not empty."));
    const double coarse = std::max(p.max_size, p.contact_size);
    std::vector<std::vector<double>> steps(dim);
    steps[0] = symmetric_steps(0.5 * p.width, std::max(p.fine_half_width, p.contact_size), p.contact_size, coarse,
                               p.growth);
    steps[1] = graded_steps(p.height, p.contact_size, coarse, p.growth);
    Point<dim> lower, upper;
    lower[0] = -0.5 * p.width;
    upper[0] = 0.5 * p.width;
    lower[1] = 0.;
    upper[1] = p.height;
    if constexpr (dim == 3)
      {
        const unsigned int nz = std::max(1u, static_cast<unsigned int>(std::ceil(p.thickness / coarse - 1e-9)));
        steps[2].assign(nz, p.thickness / nz);
        lower[2] = -0.5 * p.thickness;
        upper[2] = 0.5 * p.thickness;
      }
    GridGenerator::subdivided_hyper_rectangle(tria, steps, lower, upper, /*colorize=*/true);
    // colorize: 2k at x_k = lower_k, 2k + 1 at x_k = upper_k
    for (const auto &cell : tria.active_cell_iterators())
      for (const unsigned int f : cell->face_indices())
        if (cell->face(f)->at_boundary())
          {
            const auto id = cell->face(f)->boundary_id();
            cell->face(f)->set_boundary_id(id == 2 ? PlatenBoundary::contact :
                                           id == 3 ? PlatenBoundary::back :
                                                     PlatenBoundary::free);
          }
    if (p.shape == PlatenMeshParameters::Shape::jaw)
      {
        // each vertex column moves so that y = 0 becomes the arc
        // y_f(x) = sqrt(R_j^2 - x^2) - R_j of the circle centred at (0, -R_j) on the
        // disk's side (the face is concave toward the disk: highest on the axis,
        // wrapping around it), and y = height stays the flat back face
        const double Rj = p.jaw_radius, H = p.height;
        GridTools::transform(
          [Rj, H](const Point<dim> &x) {
            Point<dim>   y  = x;
            const double yf = std::sqrt(Rj * Rj - x[0] * x[0]) - Rj;
            y[1]            = yf + x[1] * (H - yf) / H;
            return y;
          },
          tria);
        // the contact face lies on the circle centred at (0, -R_j): Q2 nodes on the arc
        Point<dim> centre;
        centre[1] = -Rj;
        attach_jaw_manifold(tria, centre);
      }
  }

  template <int dim>
  void
  read_platen_mesh(Triangulation<dim, dim> &tria,
                   const std::string &      filename,
                   const std::string &      entry,
                   const types::boundary_id contact_id,
                   const types::boundary_id back_id)
  {
    AssertThrow(std::filesystem::is_regular_file(filename),
                ExcMessage(entry + " = '" + filename + "': there is no such file; give the path of a gmsh .msh "
                           "file (meshes/README.md shows how to make one)."));
    std::ifstream in(filename);
    AssertThrow(in.good(), ExcMessage(entry + " = '" + filename + "' cannot be opened for reading."));
    try
      {
        GridIn<dim> grid_in;
        grid_in.attach_triangulation(tria);
        grid_in.read_msh(in);
      }
    catch (const std::exception &e)
      {
        std::string what = e.what();
        const auto  pos  = what.find("Additional information:");
        if (pos != std::string::npos)
          what = what.substr(pos + 23, 300);
        AssertThrow(false, ExcMessage(entry + " = '" + filename + "' is not a readable " + std::to_string(dim) +
                                      "D gmsh mesh (" + what + "); regenerate it with gmsh -" +
                                      std::to_string(dim) + " (meshes/README.md)."));
      }
    AssertThrow(tria.n_active_cells() > 0, ExcMessage(entry + " = '" + filename + "' holds no cells."));
    std::set<types::boundary_id> ids;
    for (const auto &face : tria.active_face_iterators())
      if (face->at_boundary())
        ids.insert(face->boundary_id());
    auto list = [&]() {
      std::string s;
      for (const auto id : ids)
        s += (s.empty() ? "" : ", ") + std::to_string(id);
      return s;
    };
    AssertThrow(ids.count(contact_id),
                ExcMessage(entry + " = '" + filename + "' has no boundary (physical group) with the contact id " +
                           std::to_string(contact_id) + "; its boundary ids are " + list() +
                           ". Set Platens/Contact boundary id to one of them."));
    AssertThrow(ids.count(back_id),
                ExcMessage(entry + " = '" + filename + "' has no boundary (physical group) with the back-face id " +
                           std::to_string(back_id) + "; its boundary ids are " + list() +
                           ". Set Platens/Back boundary id to one of them."));
    AssertThrow(contact_id != back_id,
                ExcMessage("Platens/Contact boundary id and Platens/Back boundary id are both " +
                           std::to_string(contact_id) + "; they must name different faces."));
  }

  template <int dim>
  double
  platen_offset(const Triangulation<dim, dim> &tria,
                const types::boundary_id       contact_id,
                const std::vector<Point<dim>> &centres,
                const std::vector<double> &    radii)
  {
    constexpr unsigned int n_samples = 33;
    std::vector<Point<dim>> samples;
    for (const auto &face : tria.active_face_iterators())
      {
        if (!face->at_boundary() || face->boundary_id() != contact_id)
          continue;
        if constexpr (dim == 2)
          for (unsigned int i = 0; i < n_samples; ++i)
            {
              const double s = i / (n_samples - 1.);
              samples.push_back(Point<dim>(face->vertex(0) * (1. - s) + face->vertex(1) * s));
            }
        else
          for (unsigned int j = 0; j < n_samples; ++j)
            for (unsigned int i = 0; i < n_samples; ++i)
              {
                const double s = i / (n_samples - 1.), r = j / (n_samples - 1.);
                samples.push_back(Point<dim>(face->vertex(0) * (1. - s) * (1. - r) + face->vertex(1) * s * (1. - r) +
                                             face->vertex(2) * (1. - s) * r + face->vertex(3) * s * r));
              }
      }
    AssertThrow(!samples.empty(), ExcMessage("platen_offset(): the mesh has no face with boundary id " +
                                             std::to_string(contact_id) + "."));
    // lift s such that |c - (q + s e_y)| >= r for every sample q with the particle below:
    // s >= c_y - q_y + sqrt(r^2 - |c - q|_perp^2)
    double lift = -std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < centres.size(); ++i)
      {
        const double r = radii[i];
        for (const auto &q : samples)
          {
            double perp2 = (centres[i][0] - q[0]) * (centres[i][0] - q[0]);
            if constexpr (dim == 3)
              perp2 += (centres[i][2] - q[2]) * (centres[i][2] - q[2]);
            if (perp2 >= r * r)
              continue;
            lift = std::max(lift, centres[i][1] - q[1] + std::sqrt(r * r - perp2));
          }
      }
    lift = Utilities::MPI::max(lift, tria.get_communicator()); // the same on every rank of a distributed mesh
    AssertThrow(std::isfinite(lift), ExcMessage("platen_offset(): no particle lies under the platen's contact face; "
                                                "the platen is narrower than the specimen's particles."));
    // sampling leaves overlaps up to (spacing/2)^2/(2 r): close them with the exact
    // particle-face distance (segments in 2D, the two triangles of a quad in 3D;
    // two passes: exact for planar faces)
    for (unsigned int pass = 0; pass < 2; ++pass)
      {
        double extra = 0.;
        for (const auto &face : tria.active_face_iterators())
          {
            if (!face->at_boundary() || face->boundary_id() != contact_id)
              continue;
            std::vector<Point<dim>> v(face->n_vertices());
            for (unsigned int k = 0; k < v.size(); ++k)
              {
                v[k] = face->vertex(k);
                v[k][1] += lift;
              }
            for (std::size_t i = 0; i < centres.size(); ++i)
              {
                const Point<dim> q = (dim == 2) ? closest_on_segment(centres[i], v[0], v[1]) :
                                                  closest_on_quad(centres[i], v);
                if (q[1] < centres[i][1])
                  continue; // the face is below this particle
                extra = std::max(extra, radii[i] - centres[i].distance(q));
              }
          }
        lift += Utilities::MPI::max(extra, tria.get_communicator());
      }
    return lift;
  }

  template <int dim>
  void
  place_platen(Triangulation<dim, dim> &tria, const bool top, const double offset, const double jaw_radius)
  {
    GridTools::transform(
      [top, offset](const Point<dim> &x) {
        Point<dim> y = x;
        if (!top)
          {
            y[0] = -x[0];
            y[1] = -x[1];
          }
        y[1] += top ? offset : -offset;
        return y;
      },
      tria);
    if (jaw_radius > 0.)
      {
        // the arc's centre (0, -R_j) of the local frame, moved like the vertices
        Point<dim> centre;
        centre[1] = top ? -jaw_radius + offset : jaw_radius - offset;
        attach_jaw_manifold(tria, centre);
      }
  }

  template void make_platen<2>(Triangulation<2, 2> &, const PlatenMeshParameters &);
  template void make_platen<3>(Triangulation<3, 3> &, const PlatenMeshParameters &);
  template void read_platen_mesh<2>(Triangulation<2, 2> &, const std::string &, const std::string &,
                                    const types::boundary_id, const types::boundary_id);
  template void read_platen_mesh<3>(Triangulation<3, 3> &, const std::string &, const std::string &,
                                    const types::boundary_id, const types::boundary_id);
  template double platen_offset<2>(const Triangulation<2, 2> &, const types::boundary_id,
                                   const std::vector<Point<2>> &, const std::vector<double> &);
  template double platen_offset<3>(const Triangulation<3, 3> &, const types::boundary_id,
                                   const std::vector<Point<3>> &, const std::vector<double> &);
  template void place_platen<2>(Triangulation<2, 2> &, const bool, const double, const double);
  template void place_platen<3>(Triangulation<3, 3> &, const bool, const double, const double);
} // namespace FEM
