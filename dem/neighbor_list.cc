#include <deal.II/base/exceptions.h>

#include <dem/neighbor_list.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace DEM
{
  namespace
  {
    /** A cell must be a little wider than the cut-off 2 R_max + skin: binning
     *  rounds (x - x_min) / h, and two particles closer than the cut-off must
     *  never land two cells apart.  The relative rounding error of the cell
     *  coordinate is ~1e-16 times the number of cells along an axis, so this
     *  margin holds up to ~1e7 cells per axis (the grid has at most 4 N). */
    constexpr double cell_size_margin = 1e-8;

    /** At most this many cells per particle: a spread or sparse packing gets
     *  larger cells instead of a grid whose size is not O(N). */
    constexpr double max_cells_per_particle = 4.;
  } // namespace

  template <int dim>
  NeighborList<dim>::NeighborList(const double skin)
    : skin_(skin)
  {
    AssertThrow(skin >= 0. && std::isfinite(skin),
                dealii::ExcMessage("The Verlet skin is " + std::to_string(skin) +
                                   " m; it must be finite and non-negative."));
  }



  template <int dim>
  void
  NeighborList<dim>::set_skin(const double skin)
  {
    AssertThrow(skin >= 0. && std::isfinite(skin),
                dealii::ExcMessage("The Verlet skin is " + std::to_string(skin) +
                                   " m; it must be finite and non-negative."));
    skin_          = skin;
    needs_rebuild_ = true;
  }



  template <int dim>
  bool
  NeighborList<dim>::update(const std::vector<Vector<dim>> &position, const std::vector<double> &radius)
  {
    if (needs_rebuild_ || position.size() != reference_position_.size())
      {
        rebuild(position, radius);
        return true;
      }

    // No pair can have come into contact unseen while every particle has moved
    // at most skin/2: their gap shrank by at most the skin.
    const double max_displacement_square = 0.25 * skin_ * skin_;
    for (std::size_t i = 0; i < position.size(); ++i)
      if ((position[i] - reference_position_[i]).norm_square() > max_displacement_square)
        {
          rebuild(position, radius);
          return true;
        }
    return false;
  }



  template <int dim>
  void
  NeighborList<dim>::rebuild(const std::vector<Vector<dim>> &position, const std::vector<double> &radius)
  {
    AssertDimension(position.size(), radius.size());
    AssertThrow(position.size() < std::numeric_limits<std::uint32_t>::max(),
                dealii::ExcMessage("The neighbour list indexes particles with 32-bit integers; " +
                                   std::to_string(position.size()) + " particles are too many."));

    ++n_builds_;
    needs_rebuild_ = false;
    previous_pairs_.swap(pairs_);
    pairs_.clear();
    reference_position_.assign(position.begin(), position.end());

    const auto n_particles = static_cast<std::uint32_t>(position.size());
    if (n_particles == 0)
      {
        cell_start_.clear();
        return;
      }

    // Bounding box and largest radius.
    Vector<dim> lower = position[0], upper = position[0];
    double      max_radius = 0.;
    for (std::uint32_t i = 0; i < n_particles; ++i)
      {
        Assert(std::isfinite(position[i].norm_square()), dealii::ExcMessage("non-finite particle position"));
        Assert(radius[i] >= 0., dealii::ExcMessage("negative particle radius"));
        for (unsigned int d = 0; d < dim; ++d)
          {
            lower[d] = std::min(lower[d], position[i][d]);
            upper[d] = std::max(upper[d], position[i][d]);
          }
        max_radius = std::max(max_radius, radius[i]);
      }

    const double cut_off = 2. * max_radius + skin_;
    if (!(cut_off > 0.))
      {
        // Point particles without skin: the strict inequality admits no pair.
        cell_start_.clear();
        return;
      }

    // Grid: n_cells[d] = ceil(extent / h) (at least 1); the axes beyond dim
    // have one cell so that one triple loop serves 2D and 3D.  Enlarge h until
    // the grid has O(N) cells.
    double                  cell_size = cut_off * (1. + cell_size_margin);
    const double            max_cells = max_cells_per_particle * n_particles;
    std::array<double, dim> n_cells_real;
    // A few particles far from the rest (fragments or floaters thrown off after
    // failure) must not blow the grid up: if the bounding box needs too many
    // cells, the grid covers the 1st-99th percentile box (plus a cell) and the
    // outliers are clamped into the edge cells.  Clamping never increases the
    // distance between two points along an axis, so every pair closer than the
    // cut-off still lands in the same or adjacent cells: the result is exact.
    {
      double n_total = 1.;
      for (unsigned int d = 0; d < dim; ++d)
        n_total *= std::max(1., std::ceil((upper[d] - lower[d]) / cell_size));
      if (n_total > max_cells && n_particles >= 100)
        {
          coordinate_buffer_.resize(n_particles);
          for (unsigned int d = 0; d < dim; ++d)
            {
              for (std::uint32_t i = 0; i < n_particles; ++i)
                coordinate_buffer_[i] = position[i][d];
              const std::size_t lo_k = n_particles / 100, hi_k = n_particles - 1 - n_particles / 100;
              std::nth_element(coordinate_buffer_.begin(), coordinate_buffer_.begin() + lo_k, coordinate_buffer_.end());
              const double q_lo = coordinate_buffer_[lo_k];
              std::nth_element(coordinate_buffer_.begin(), coordinate_buffer_.begin() + hi_k, coordinate_buffer_.end());
              const double q_hi = coordinate_buffer_[hi_k];
              lower[d]          = std::max(lower[d], q_lo - cell_size);
              upper[d]          = std::min(upper[d], q_hi + cell_size);
            }
        }
    }
    for (;;)
      {
        double n_total = 1.;
        for (unsigned int d = 0; d < dim; ++d)
          {
            n_cells_real[d] = std::max(1., std::ceil((upper[d] - lower[d]) / cell_size));
            n_total *= n_cells_real[d];
          }
        if (n_total <= max_cells)
          break;
        // The ratio alone may fall short because of the ceil(); grow by at least 1%.
        cell_size *= std::max(std::pow(n_total / max_cells, 1. / dim), 1.01);
      }
    std::array<std::uint32_t, 3> n_cells = {{1, 1, 1}};
    for (unsigned int d = 0; d < dim; ++d)
      n_cells[d] = static_cast<std::uint32_t>(n_cells_real[d]);
    const std::uint32_t n_total_cells     = n_cells[0] * n_cells[1] * n_cells[2];
    const double        inverse_cell_size = 1. / cell_size;

    // Counting sort into cells (CSR): count, prefix-sum to the cell ends, then
    // fill back to front, which leaves cell_start_ at the cell starts (and each
    // cell's particles in increasing index order).
    particle_cell_.resize(n_particles);
    cell_start_.assign(n_total_cells + 1, 0);
    for (std::uint32_t i = 0; i < n_particles; ++i)
      {
        std::uint32_t cell = 0, stride = 1;
        for (unsigned int d = 0; d < dim; ++d)
          {
            // clamp into the grid (outliers, see above); the top face goes to the last cell
            const double        s = std::floor((position[i][d] - lower[d]) * inverse_cell_size);
            const std::uint32_t c =
              s <= 0. ? 0u : static_cast<std::uint32_t>(std::min(s, static_cast<double>(n_cells[d] - 1)));
            cell += c * stride;
            stride *= n_cells[d];
          }
        particle_cell_[i] = cell;
        ++cell_start_[cell];
      }
    for (std::uint32_t c = 1; c <= n_total_cells; ++c)
      cell_start_[c] += cell_start_[c - 1]; // now the end of each cell
    cell_particles_.resize(n_particles);
    cell_position_.resize(n_particles);
    cell_radius_.resize(n_particles);
    for (std::uint32_t i = n_particles; i-- > 0;)
      {
        const std::uint32_t k = --cell_start_[particle_cell_[i]]; // ends up at the start
        cell_particles_[k]    = i;
        cell_position_[k]     = position[i];
        cell_radius_[k]       = radius[i];
        particle_cell_[i]     = k; // from here on: the slot of i in cell order
      }

    // Scan the cells in order, which keeps the neighbouring cells' data in
    // cache.  Along axis 0 the (up to) three cells next to a cell are adjacent
    // in the CSR arrays, so the 3^dim neighbourhood is 3^(dim-1) contiguous
    // spans.  Each particle's partners j > i are stored, sorted, in slot order.
    constexpr unsigned int max_spans = (dim == 2 ? 3 : 9);
    std::array<std::pair<std::uint32_t, std::uint32_t>, max_spans> spans;
    slot_partner_start_.resize(n_particles + 1);
    std::size_t                  n_pairs = 0;
    std::array<std::uint32_t, 3> c;
    for (c[2] = 0; c[2] < n_cells[2]; ++c[2])
      for (c[1] = 0; c[1] < n_cells[1]; ++c[1])
        for (c[0] = 0; c[0] < n_cells[0]; ++c[0])
          {
            const std::uint32_t cell  = (c[2] * n_cells[1] + c[1]) * n_cells[0] + c[0];
            const std::uint32_t begin = cell_start_[cell], end = cell_start_[cell + 1];
            if (begin == end)
              continue;

            std::array<std::uint32_t, 3> first, last;
            for (unsigned int d = 0; d < 3; ++d)
              {
                first[d] = (c[d] > 0 ? c[d] - 1 : 0);
                last[d]  = std::min(c[d] + 1, n_cells[d] - 1);
              }
            unsigned int n_spans    = 0;
            std::size_t  n_in_spans = 0;
            for (std::uint32_t c2 = first[2]; c2 <= last[2]; ++c2)
              for (std::uint32_t c1 = first[1]; c1 <= last[1]; ++c1)
                {
                  const std::uint32_t row = (c2 * n_cells[1] + c1) * n_cells[0];
                  const std::uint32_t a = cell_start_[row + first[0]], b = cell_start_[row + last[0] + 1];
                  if (a < b)
                    {
                      spans[n_spans++] = {a, b};
                      n_in_spans += b - a;
                    }
                }

            for (std::uint32_t k = begin; k < end; ++k)
              {
                slot_partner_start_[k] = n_pairs;
                // Every candidate is written and only the accepted ones are
                // kept (branch-free), so make room for all of them.
                if (slot_partners_.size() < n_pairs + n_in_spans)
                  slot_partners_.resize(std::max(n_pairs + n_in_spans, 2 * slot_partners_.size()));
                std::uint32_t *const partners = slot_partners_.data() + n_pairs;
                std::size_t          n_found  = 0;

                const std::uint32_t i   = cell_particles_[k];
                const Vector<dim>   x_i = cell_position_[k];
                const double        r_i = cell_radius_[k];
                for (unsigned int s = 0; s < n_spans; ++s)
                  for (std::uint32_t m = spans[s].first; m < spans[s].second; ++m)
                    {
                      const std::uint32_t j     = cell_particles_[m];
                      const double        reach = r_i + cell_radius_[m] + skin_;
                      partners[n_found]         = j;
                      n_found += (j > i) & ((x_i - cell_position_[m]).norm_square() < reach * reach);
                    }
                std::sort(partners, partners + n_found);
                n_pairs += n_found;
              }
          }
    slot_partner_start_[n_particles] = n_pairs;

    // Emit in particle order: each i's run is already sorted by j, so the
    // list comes out sorted by (i, j) without a global sort.
    pairs_.reserve(n_pairs);
    for (std::uint32_t i = 0; i < n_particles; ++i)
      {
        const std::uint32_t k = particle_cell_[i];
        for (std::size_t m = slot_partner_start_[k]; m < slot_partner_start_[k + 1]; ++m)
          pairs_.emplace_back(i, slot_partners_[m]);
      }
  }



  template <int dim>
  std::size_t
  NeighborList<dim>::memory_consumption() const
  {
    return sizeof(*this) + (pairs_.capacity() + previous_pairs_.capacity()) * sizeof(ParticlePair) +
           (reference_position_.capacity() + cell_position_.capacity()) * sizeof(Vector<dim>) +
           (cell_start_.capacity() + cell_particles_.capacity() + particle_cell_.capacity() +
            slot_partners_.capacity()) *
             sizeof(std::uint32_t) +
           slot_partner_start_.capacity() * sizeof(std::size_t) + cell_radius_.capacity() * sizeof(double);
  }



  template class NeighborList<2>;
  template class NeighborList<3>;
} // namespace DEM
