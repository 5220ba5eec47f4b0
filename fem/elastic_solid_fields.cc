/**
 * @file elastic_solid_fields.cc
 * ElasticSolid, part 3 of 3: the fields at points (displacement, velocity,
 * stress, point forces, shape-function rows and DoFs of the bridging zone,
 * on one and several ranks), the contact surface of the FE platens, the VTU
 * output and the L2 error against an exact solution.
 *
 * Reads the state set up and solved by the other two units through the
 * Implementation's members; calls no function of theirs. The only unit with
 * the point location (grid_tools.h) and DataOut, the two heaviest deal.II
 * headers after FEValues.
 */
#include <deal.II/base/quadrature_lib.h>

#include <deal.II/dofs/dof_tools.h>

#include <deal.II/fe/fe_values.h>

#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/grid_tools_cache.h>

#include <deal.II/numerics/data_out.h>

#include <fem/elastic_solid_internal.h>

#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>

namespace FEM
{
  template <int dim>
  SymmetricTensor<2, dim>
  ElasticSolid<dim>::Implementation::stress_from_gradient(const Tensor<2, dim> &grad_u) const
  {
    const SymmetricTensor<2, dim> eps = symmetrize(grad_u);
    return lambda * trace(eps) * unit_symmetric_tensor<dim>() + 2. * mu * eps;
  }

  template <int dim>
  bool
  ElasticSolid<dim>::Implementation::first_cell_around(
    const Point<dim> &                                                        point,
    std::pair<typename Triangulation<dim>::active_cell_iterator, Point<dim>> &first) const
  {
    try
      {
        first = GridTools::find_active_cell_around_point(*cache, point);
        return first.first.state() == IteratorState::valid;
      }
    catch (...)
      {
        return false;
      }
  }

  template <int dim>
  std::vector<std::pair<typename DoFHandler<dim>::active_cell_iterator, Point<dim>>>
  ElasticSolid<dim>::Implementation::cells_around(const Point<dim> &point) const
  {
    AssertThrow(is_set_up, ExcMessage("ElasticSolid: call setup() before evaluating fields."));
    std::pair<typename Triangulation<dim>::active_cell_iterator, Point<dim>> first;
    const bool found = first_cell_around(point, first);
    std::ostringstream where;
    where << point;
    AssertThrow(found, ExcMessage("ElasticSolid: the point (" + where.str() +
                                  ") m is outside the finite-element mesh."));
    const auto all = GridTools::find_all_active_cells_around_point(mapping, tria, point, 1e-10, first);
    std::vector<std::pair<typename DoFHandler<dim>::active_cell_iterator, Point<dim>>> result;
    for (const auto &c : all)
      result.emplace_back(
        typename DoFHandler<dim>::active_cell_iterator(&tria, c.first->level(), c.first->index(), &dof_handler),
        c.second);
    if (result.empty())
      result.emplace_back(typename DoFHandler<dim>::active_cell_iterator(&tria, first.first->level(),
                                                                         first.first->index(), &dof_handler),
                          first.second);
    return result;
  }

  template <int dim>
  Tensor<1, dim>
  ElasticSolid<dim>::Implementation::evaluate_field(const Vector<double> &field, const Point<dim> &point) const
  {
    if (n_ranks > 1)
      {
        // the mean over the cells around the point, wherever they are owned
        double                               n_total = 0.;
        const auto                           cells   = owned_cells_around(point, n_total);
        std::vector<types::global_dof_index> dofs(fe.n_dofs_per_cell());
        double                               sum[dim] = {};
        for (const auto &[cell, reference] : cells)
          {
            cell->get_dof_indices(dofs);
            for (unsigned int i = 0; i < fe.n_dofs_per_cell(); ++i)
              sum[fe.system_to_component_index(i).first] += field[dofs[i]] * fe.shape_value(i, reference);
          }
        FEM::sum_over_ranks(sum, dim, communicator);
        Tensor<1, dim> value;
        for (unsigned int d = 0; d < dim; ++d)
          value[d] = sum[d] / n_total;
        return value;
      }
    const auto cells = cells_around(point);
    // a continuous field: the first cell suffices
    const auto &[cell, reference] = cells.front();
    std::vector<types::global_dof_index> dofs(fe.n_dofs_per_cell());
    cell->get_dof_indices(dofs);
    Tensor<1, dim> value;
    for (unsigned int i = 0; i < fe.n_dofs_per_cell(); ++i)
      {
        const unsigned int c = fe.system_to_component_index(i).first;
        value[c] += field[dofs[i]] * fe.shape_value(i, reference);
      }
    return value;
  }

  template <int dim>
  std::vector<std::pair<typename DoFHandler<dim>::active_cell_iterator, Point<dim>>>
  ElasticSolid<dim>::Implementation::owned_cells_around(const Point<dim> &point, double &n_total) const
  {
    AssertThrow(is_set_up, ExcMessage("ElasticSolid: call setup() before evaluating fields."));
    std::vector<std::pair<typename DoFHandler<dim>::active_cell_iterator, Point<dim>>> result;
    // a point in an artificial cell of this rank is not found here: its owner has it
    std::pair<typename Triangulation<dim>::active_cell_iterator, Point<dim>> first;
    const bool found = first_cell_around(point, first);
    if (found)
      {
        auto all = GridTools::find_all_active_cells_around_point(mapping, tria, point, 1e-10, first);
        if (all.empty())
          all.push_back(first);
        for (const auto &c : all)
          if (c.first->is_locally_owned())
            result.emplace_back(typename DoFHandler<dim>::active_cell_iterator(&tria, c.first->level(),
                                                                               c.first->index(), &dof_handler),
                                c.second);
      }
    n_total = Utilities::MPI::sum(static_cast<double>(result.size()), communicator);
    std::ostringstream where;
    where << point;
    AssertThrow(n_total > 0., ExcMessage("ElasticSolid: the point (" + where.str() +
                                         ") m is outside the finite-element mesh."));
    return result;
  }

  template <int dim>
  Tensor<1, dim>
  ElasticSolid<dim>::displacement(const Point<dim> &point) const
  {
    return impl->evaluate_field(impl->solution, point);
  }

  template <int dim>
  Tensor<1, dim>
  ElasticSolid<dim>::velocity(const Point<dim> &point) const
  {
    return impl->evaluate_field(impl->velocity, point);
  }

  template <int dim>
  SymmetricTensor<2, dim>
  ElasticSolid<dim>::stress(const Point<dim> &point) const
  {
    const Implementation &m       = *impl;
    double                n_total = 0.;
    // one rank: every cell around the point; more: this rank's, summed below
    const auto cells = m.n_ranks == 1 ? m.cells_around(point) : m.owned_cells_around(point, n_total);
    std::vector<types::global_dof_index> dofs(m.fe.n_dofs_per_cell());
    SymmetricTensor<2, dim>              sum;
    for (const auto &[cell, reference] : cells)
      {
        cell->get_dof_indices(dofs);
        // gradient on the real cell: FEValues at the single reference point
        FEValues<dim>      fe_values(m.mapping, m.fe, Quadrature<dim>(reference), update_gradients);
        fe_values.reinit(cell);
        Tensor<2, dim> grad;
        for (unsigned int i = 0; i < m.fe.n_dofs_per_cell(); ++i)
          {
            const unsigned int c = m.fe.system_to_component_index(i).first;
            grad[c] += m.solution[dofs[i]] * fe_values.shape_grad_component(i, 0, c);
          }
        sum += m.stress_from_gradient(grad);
      }
    if (m.n_ranks > 1)
      {
        constexpr unsigned int n = SymmetricTensor<2, dim>::n_independent_components;
        double                 raw[n];
        for (unsigned int k = 0; k < n; ++k)
          raw[k] = sum.access_raw_entry(k);
        sum_over_ranks(raw, n, m.communicator);
        for (unsigned int k = 0; k < n; ++k)
          sum.access_raw_entry(k) = raw[k];
        return sum / n_total;
      }
    return sum / static_cast<double>(cells.size());
  }

  template <int dim>
  typename ElasticSolid<dim>::FieldSample
  ElasticSolid<dim>::sample(const Point<dim> &point) const
  {
    const Implementation &m = *impl;
    AssertThrow(m.n_ranks == 1, ExcMessage("ElasticSolid::sample(): one MPI rank only."));
    const auto cells = m.cells_around(point);
    std::vector<types::global_dof_index> dofs(m.fe.n_dofs_per_cell());
    FieldSample                          out;
    for (const auto &[cell, reference] : cells)
      {
        cell->get_dof_indices(dofs);
        FEValues<dim> fe_values(m.mapping, m.fe, Quadrature<dim>(reference), update_values | update_gradients);
        fe_values.reinit(cell);
        for (unsigned int i = 0; i < m.fe.n_dofs_per_cell(); ++i)
          {
            const unsigned int c  = m.fe.system_to_component_index(i).first;
            const double       N  = fe_values.shape_value_component(i, 0, c);
            const auto         dN = fe_values.shape_grad_component(i, 0, c);
            out.displacement[c] += m.solution[dofs[i]] * N;
            out.velocity[c] += m.velocity[dofs[i]] * N;
            for (unsigned int j = 0; j < dim; ++j)
              {
                out.displacement_gradient[c][j] += m.solution[dofs[i]] * dN[j];
                out.velocity_gradient[c][j] += m.velocity[dofs[i]] * dN[j];
              }
          }
      }
    const double k = 1. / static_cast<double>(cells.size());
    out.displacement *= k;
    out.velocity *= k;
    out.displacement_gradient *= k;
    out.velocity_gradient *= k;
    return out;
  }

  template <int dim>
  void
  ElasticSolid<dim>::add_point_force(const Point<dim> &point, const Tensor<1, dim> &force)
  {
    Implementation &m = *impl;
    if (m.n_ranks > 1)
      {
        // collective: the lowest rank owning a cell around the point adds the
        // force to its part, summed over the ranks with the tractions
        double     n_total = 0.;
        const auto cells   = m.owned_cells_around(point, n_total);
        const auto adder   = Utilities::MPI::min(cells.empty() ? m.n_ranks : m.this_rank, m.communicator);
        if (adder != m.this_rank)
          return;
        const auto &[cell, reference] = cells.front();
        std::vector<types::global_dof_index> dofs(m.fe.n_dofs_per_cell());
        cell->get_dof_indices(dofs);
        for (unsigned int i = 0; i < m.fe.n_dofs_per_cell(); ++i)
          m.owned_point_forces[dofs[i]] += force[m.fe.system_to_component_index(i).first] * m.fe.shape_value(i, reference);
        return;
      }
    const auto cells = m.cells_around(point);
    const auto &[cell, reference] = cells.front();
    std::vector<types::global_dof_index> dofs(m.fe.n_dofs_per_cell());
    cell->get_dof_indices(dofs);
    for (unsigned int i = 0; i < m.fe.n_dofs_per_cell(); ++i)
      {
        const unsigned int c = m.fe.system_to_component_index(i).first;
        m.point_forces[dofs[i]] += force[c] * m.fe.shape_value(i, reference);
      }
  }

  template <int dim>
  std::vector<std::vector<typename ElasticSolid<dim>::ShapeValue>>
  ElasticSolid<dim>::shape_function_rows(const std::vector<Point<dim>> &points) const
  {
    const Implementation &m = *impl;
    AssertThrow(m.n_ranks == 1, ExcMessage(one_rank_only("shape_function_rows()", m.n_ranks)));
    std::vector<std::vector<ShapeValue>> rows(points.size());
    std::vector<types::global_dof_index> dofs(m.fe.n_dofs_per_cell());
    for (std::size_t p = 0; p < points.size(); ++p)
      {
        const auto  cells             = m.cells_around(points[p]);
        const auto &[cell, reference] = cells.front();
        cell->get_dof_indices(dofs);
        for (unsigned int i = 0; i < m.fe.n_dofs_per_cell(); ++i)
          {
            const double value = m.fe.shape_value(i, reference);
            if (std::abs(value) < 1e-14)
              continue; // the point lies on a face or vertex of the cell
            std::ostringstream where;
            where << points[p];
            AssertThrow(!m.hanging_constraints.is_constrained(dofs[i]),
                        ExcMessage("ElasticSolid::shape_function_rows(): the point (" + where.str() +
                                   ") m lies in a cell with hanging nodes; refine the FE mesh uniformly "
                                   "in the bridging zone."));
            rows[p].push_back({dofs[i], m.fe.system_to_component_index(i).first, value});
          }
      }
    return rows;
  }

  template <int dim>
  std::vector<typename ElasticSolid<dim>::SupportDof>
  ElasticSolid<dim>::dofs_in_region(const std::function<bool(const Point<dim> &)> &inside) const
  {
    const Implementation &m = *impl;
    AssertThrow(m.is_set_up, ExcMessage("ElasticSolid::dofs_in_region(): call setup() first."));
    AssertThrow(m.n_ranks == 1, ExcMessage(one_rank_only("dofs_in_region()", m.n_ranks)));
    std::map<types::global_dof_index, Point<dim>> support;
    DoFTools::map_dofs_to_support_points(m.mapping, m.dof_handler, support);
    std::vector<SupportDof> result;
    for (const auto &[dof, point] : support)
      if (inside(point))
        result.push_back({dof, m.dof_component[dof], point});
    return result;
  }

  template <int dim>
  double
  ElasticSolid<dim>::displacement_l2_error(const BodyForceFunction &exact) const
  {
    const Implementation &m = *impl;
    const QGauss<dim>     quadrature(m.fe.degree + 2);
    FEValues<dim>         fe_values(m.mapping, m.fe, quadrature,
                            update_values | update_quadrature_points | update_JxW_values);
    const FEValuesExtractors::Vector u(0);
    std::vector<Tensor<1, dim>>      values(quadrature.size());
    double                           sum = 0.;
    for (const auto &cell : m.dof_handler.active_cell_iterators())
      {
        if (!cell->is_locally_owned())
          continue;
        fe_values.reinit(cell);
        fe_values[u].get_function_values(m.solution, values);
        for (unsigned int q = 0; q < quadrature.size(); ++q)
          sum += (values[q] - exact(fe_values.quadrature_point(q))).norm_square() * fe_values.JxW(q);
      }
    sum_over_ranks(&sum, 1, m.communicator);
    return std::sqrt(sum);
  }

  template <int dim>
  std::string
  ElasticSolid<dim>::write_vtu(const std::string &directory, const std::string &name, const unsigned int counter) const
  {
    const Implementation &m = *impl;
    AssertThrow(m.is_set_up, ExcMessage("ElasticSolid::write_vtu(): call setup() first."));
    constexpr unsigned int n_stress = dim * (dim + 1) / 2;
    std::vector<Vector<double>> stress(n_stress, Vector<double>(m.tria.n_active_cells()));
    const QGauss<dim>           quadrature(m.fe.degree + 1);
    FEValues<dim>               fe_values(m.mapping, m.fe, quadrature, update_gradients | update_JxW_values);
    const FEValuesExtractors::Vector u(0);
    std::vector<Tensor<2, dim>>      gradients(quadrature.size());
    for (const auto &cell : m.dof_handler.active_cell_iterators())
      {
        if (!cell->is_locally_owned())
          continue;
        fe_values.reinit(cell);
        fe_values[u].get_function_gradients(m.solution, gradients);
        SymmetricTensor<2, dim> mean;
        double                  volume = 0.;
        for (unsigned int q = 0; q < quadrature.size(); ++q)
          {
            mean += m.stress_from_gradient(gradients[q]) * fe_values.JxW(q);
            volume += fe_values.JxW(q);
          }
        mean /= volume;
        for (unsigned int k = 0; k < n_stress; ++k)
          stress[k][cell->active_cell_index()] = mean.access_raw_entry(k);
      }
    DataOut<dim> data_out;
    data_out.attach_dof_handler(m.dof_handler);
    const std::vector<DataComponentInterpretation::DataComponentInterpretation> vector_kind(
      dim, DataComponentInterpretation::component_is_part_of_vector);
    data_out.add_data_vector(m.solution, std::vector<std::string>(dim, "displacement"),
                             DataOut<dim>::type_dof_data, vector_kind);
    data_out.add_data_vector(m.velocity, std::vector<std::string>(dim, "velocity"),
                             DataOut<dim>::type_dof_data, vector_kind);
    const char *axis = "xyz";
    for (unsigned int k = 0; k < n_stress; ++k)
      {
        const TableIndices<2> ij = SymmetricTensor<2, dim>::unrolled_to_component_indices(k);
        data_out.add_data_vector(stress[k], std::string("stress_") + axis[ij[0]] + axis[ij[1]],
                                 DataOut<dim>::type_cell_data);
      }
    data_out.build_patches(m.mapping, m.fe.degree, DataOut<dim>::curved_inner_cells);
    const std::string record =
      data_out.write_vtu_with_pvtu_record(directory + "/", name, counter, m.communicator, 4);
    return directory + "/" + record;
  }

  // --- Contact interface (FE platens) -----------------------------------------

  namespace
  {
    /** 1D Lagrange basis of degree p (1 or 2) on equidistant nodes of [0, 1], and derivatives. */
    void
    lagrange_1d(const unsigned int p, const double x, double *v, double *d)
    {
      if (p == 1)
        {
          v[0] = 1. - x;
          v[1] = x;
          d[0] = -1.;
          d[1] = 1.;
        }
      else
        {
          v[0] = (1. - x) * (1. - 2. * x);
          v[1] = 4. * x * (1. - x);
          v[2] = x * (2. * x - 1.);
          d[0] = 4. * x - 3.;
          d[1] = 4. - 8. * x;
          d[2] = 4. * x - 1.;
        }
    }
  } // namespace

  template <int dim>
  void
  ElasticSolid<dim>::face_shape_values(const unsigned int    degree,
                                       const Point<dim - 1> &xi,
                                       double *              values,
                                       Tensor<1, dim - 1> *  gradients)
  {
    Assert(degree == 1 || degree == 2, ExcMessage("face_shape_values: degree 1 or 2"));
    const unsigned int n1 = degree + 1;
    double             v0[3], d0[3];
    lagrange_1d(degree, xi[0], v0, d0);
    if constexpr (dim == 2)
      {
        for (unsigned int i = 0; i < n1; ++i)
          {
            values[i] = v0[i];
            if (gradients)
              gradients[i][0] = d0[i];
          }
      }
    else
      {
        double v1[3], d1[3];
        lagrange_1d(degree, xi[1], v1, d1);
        for (unsigned int j = 0; j < n1; ++j)
          for (unsigned int i = 0; i < n1; ++i)
            {
              values[j * n1 + i] = v0[i] * v1[j];
              if (gradients)
                {
                  gradients[j * n1 + i][0] = d0[i] * v1[j];
                  gradients[j * n1 + i][1] = v0[i] * d1[j];
                }
            }
      }
  }

  template <int dim>
  typename ElasticSolid<dim>::ContactSurface
  ElasticSolid<dim>::contact_surface(const types::boundary_id boundary) const
  {
    const Implementation &m = *impl;
    AssertThrow(m.is_set_up, ExcMessage("ElasticSolid::contact_surface(): call setup() first."));
    ContactSurface surface;
    surface.boundary        = boundary;
    surface.degree          = m.prm.degree;
    const unsigned int n1   = m.prm.degree + 1;
    surface.nodes_per_facet = (dim == 2 ? n1 : n1 * n1);

    std::map<types::global_dof_index, Point<dim>> support;
    DoFTools::map_dofs_to_support_points(m.mapping, m.dof_handler, support);
    const auto &base_points = m.fe.base_element(0).get_unit_face_support_points();
    // surface node of each first-component DoF, created on first sight
    std::map<types::global_dof_index, unsigned int> node_of_dof;
    std::vector<types::global_dof_index>            face_dofs(m.fe.n_dofs_per_face());
    std::vector<unsigned int>                       local(surface.nodes_per_facet);
    std::vector<std::array<types::global_dof_index, dim>> by_node(surface.nodes_per_facet);
    for (const auto &cell : m.dof_handler.active_cell_iterators())
      {
        if (!cell->is_locally_owned() || !cell->at_boundary())
          continue;
        for (const unsigned int f : cell->face_indices())
          {
            const auto face = cell->face(f);
            if (!face->at_boundary() || face->boundary_id() != boundary)
              continue;
            face->get_dof_indices(face_dofs);
            for (unsigned int i = 0; i < face_dofs.size(); ++i)
              {
                const auto         ci = m.fe.face_system_to_component_index(i);
                const Point<dim - 1> &p  = base_points[ci.second];
                unsigned int       lex = 0, stride = 1;
                for (unsigned int d = 0; d + 1 < dim; ++d, stride *= n1)
                  lex += static_cast<unsigned int>(std::lround(p[d] * (n1 - 1))) * stride;
                by_node[lex][ci.first] = face_dofs[i];
              }
            for (unsigned int k = 0; k < surface.nodes_per_facet; ++k)
              {
                const auto it = node_of_dof.find(by_node[k][0]);
                if (it != node_of_dof.end())
                  {
                    local[k] = it->second;
                    continue;
                  }
                const unsigned int node = surface.reference_position.size();
                node_of_dof.emplace(by_node[k][0], node);
                surface.reference_position.push_back(support.at(by_node[k][0]));
                surface.node_dofs.push_back(by_node[k]);
                local[k] = node;
              }
            // the corners in lexicographic order are the face's vertices (deal.II
            // numbers the vertices of a line and of a quad lexicographically)
            for (unsigned int v = 0; v < face->n_vertices(); ++v)
              {
                const unsigned int corner = (dim == 2 ? v * (n1 - 1) : (v % 2) * (n1 - 1) + (v / 2) * (n1 - 1) * n1);
                AssertThrow(surface.reference_position[local[corner]].distance(face->vertex(v)) <=
                              1e-9 * face->diameter(),
                            ExcMessage("ElasticSolid::contact_surface(): internal error ordering the face nodes."));
              }
            surface.facet_nodes.insert(surface.facet_nodes.end(), local.begin(), local.end());
          }
      }
    if (m.n_ranks > 1)
      {
        // every rank gets the facets of all ranks (the state vectors are
        // replicated, so every rank can evaluate every facet): per facet and
        // node its dim DoFs and its position, merged in rank order
        std::vector<double> mine;
        for (const unsigned int node : surface.facet_nodes)
          {
            for (unsigned int d = 0; d < dim; ++d)
              mine.push_back(static_cast<double>(surface.node_dofs[node][d]));
            for (unsigned int d = 0; d < dim; ++d)
              mine.push_back(surface.reference_position[node][d]);
          }
        surface.facet_nodes.clear();
        surface.reference_position.clear();
        surface.node_dofs.clear();
        node_of_dof.clear();
        for (const auto &theirs : Utilities::MPI::all_gather(m.communicator, mine))
          for (std::size_t k = 0; k < theirs.size(); k += 2 * dim)
            {
              std::array<types::global_dof_index, dim> node_dofs;
              Point<dim>                               x;
              for (unsigned int d = 0; d < dim; ++d)
                {
                  node_dofs[d] = static_cast<types::global_dof_index>(theirs[k + d]);
                  x[d]         = theirs[k + dim + d];
                }
              const auto it = node_of_dof.find(node_dofs[0]);
              if (it != node_of_dof.end())
                {
                  surface.facet_nodes.push_back(it->second);
                  continue;
                }
              const unsigned int node = surface.reference_position.size();
              node_of_dof.emplace(node_dofs[0], node);
              surface.reference_position.push_back(x);
              surface.node_dofs.push_back(node_dofs);
              surface.facet_nodes.push_back(node);
            }
      }
    AssertThrow(surface.n_facets() > 0,
                ExcMessage("ElasticSolid::contact_surface(): no boundary face has the boundary id " +
                           std::to_string(boundary) + "; check the mesh's boundary ids (physical groups)."));
    return surface;
  }

  template <int dim>
  void
  ElasticSolid<dim>::surface_state(const ContactSurface &       surface,
                                   std::vector<Point<dim>> &    positions,
                                   std::vector<Tensor<1, dim>> &velocities) const
  {
    const Implementation &m = *impl;
    const unsigned int    n = surface.n_nodes();
    positions.resize(n);
    velocities.resize(n);
    for (unsigned int k = 0; k < n; ++k)
      {
        Point<dim> x = surface.reference_position[k];
        for (unsigned int d = 0; d < dim; ++d)
          {
            x[d] += m.solution[surface.node_dofs[k][d]];
            velocities[k][d] = m.velocity[surface.node_dofs[k][d]];
          }
        positions[k] = x;
      }
  }

  template <int dim>
  void
  ElasticSolid<dim>::add_facet_force(const ContactSurface &surface,
                                     const unsigned int    facet,
                                     const Point<dim - 1> &xi,
                                     const Tensor<1, dim> &force)
  {
    Implementation &m = *impl;
    Assert(facet < surface.n_facets(), ExcIndexRange(facet, 0, surface.n_facets()));
    double N[9];
    face_shape_values(surface.degree, xi, N);
    const unsigned int *nodes = &surface.facet_nodes[facet * surface.nodes_per_facet];
    for (unsigned int k = 0; k < surface.nodes_per_facet; ++k)
      for (unsigned int d = 0; d < dim; ++d)
        m.point_forces[surface.node_dofs[nodes[k]][d]] += N[k] * force[d];
  }

  template <int dim>
  std::vector<double>
  ElasticSolid<dim>::surface_node_mass(const ContactSurface &surface) const
  {
    const Implementation &m = *impl;
    AssertThrow(m.lumped_mass.size() == m.solution.size(),
                ExcMessage("ElasticSolid::surface_node_mass(): call initialize_dynamics() first."));
    std::vector<double> mass(surface.n_nodes());
    for (unsigned int k = 0; k < surface.n_nodes(); ++k)
      {
        const auto i = surface.node_dofs[k][0];
        mass[k]      = m.constraints.is_constrained(i) ? std::numeric_limits<double>::infinity() : m.lumped_mass[i];
      }
    return mass;
  }

  // Explicit instantiation of the members defined in this file (the class
  // itself is instantiated in elastic_solid.cc).
#define FEM_ELASTIC_SOLID_INSTANTIATE(dim)                                                                          \
  template SymmetricTensor<2, dim> ElasticSolid<dim>::Implementation::stress_from_gradient(const Tensor<2, dim> &) \
    const;                                                                                                          \
  template bool ElasticSolid<dim>::Implementation::first_cell_around(                                               \
    const Point<dim> &, std::pair<typename Triangulation<dim>::active_cell_iterator, Point<dim>> &) const;          \
  template std::vector<std::pair<typename DoFHandler<dim>::active_cell_iterator, Point<dim>>>                       \
  ElasticSolid<dim>::Implementation::cells_around(const Point<dim> &) const;                                        \
  template Tensor<1, dim> ElasticSolid<dim>::Implementation::evaluate_field(const Vector<double> &,                 \
                                                                            const Point<dim> &) const;              \
  template std::vector<std::pair<typename DoFHandler<dim>::active_cell_iterator, Point<dim>>>                       \
  ElasticSolid<dim>::Implementation::owned_cells_around(const Point<dim> &, double &) const;                        \
  template Tensor<1, dim>          ElasticSolid<dim>::displacement(const Point<dim> &) const;                       \
  template Tensor<1, dim>          ElasticSolid<dim>::velocity(const Point<dim> &) const;                           \
  template SymmetricTensor<2, dim> ElasticSolid<dim>::stress(const Point<dim> &) const;                             \
  template typename ElasticSolid<dim>::FieldSample ElasticSolid<dim>::sample(const Point<dim> &) const;            \
  template void ElasticSolid<dim>::add_point_force(const Point<dim> &, const Tensor<1, dim> &);                     \
  template std::vector<std::vector<typename ElasticSolid<dim>::ShapeValue>>                                         \
  ElasticSolid<dim>::shape_function_rows(const std::vector<Point<dim>> &) const;                                    \
  template std::vector<typename ElasticSolid<dim>::SupportDof> ElasticSolid<dim>::dofs_in_region(                   \
    const std::function<bool(const Point<dim> &)> &) const;                                                         \
  template double ElasticSolid<dim>::displacement_l2_error(const BodyForceFunction &) const;                        \
  template std::string ElasticSolid<dim>::write_vtu(const std::string &, const std::string &, const unsigned int)   \
    const;                                                                                                          \
  template void ElasticSolid<dim>::face_shape_values(const unsigned int, const Point<dim - 1> &, double *,          \
                                                     Tensor<1, dim - 1> *);                                         \
  template typename ElasticSolid<dim>::ContactSurface ElasticSolid<dim>::contact_surface(const types::boundary_id)  \
    const;                                                                                                          \
  template void ElasticSolid<dim>::surface_state(const ContactSurface &, std::vector<Point<dim>> &,                 \
                                                 std::vector<Tensor<1, dim>> &) const;                              \
  template void ElasticSolid<dim>::add_facet_force(const ContactSurface &, const unsigned int,                      \
                                                   const Point<dim - 1> &, const Tensor<1, dim> &);                 \
  template std::vector<double> ElasticSolid<dim>::surface_node_mass(const ContactSurface &) const;

  FEM_ELASTIC_SOLID_INSTANTIATE(2)
  FEM_ELASTIC_SOLID_INSTANTIATE(3)
#undef FEM_ELASTIC_SOLID_INSTANTIATE
} // namespace FEM
