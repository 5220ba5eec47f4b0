/**
 * @file neighbor_list.h
 * O(N) neighbour search: a uniform cell list plus a Verlet skin.
 *
 * The list holds every pair (i < j) whose surfaces are closer than the skin,
 * |x_i - x_j| < R_i + R_j + skin, sorted by (i, j).  It is rebuilt only when
 * some particle has moved more than half the skin since the last build (then
 * no pair can have come into contact unseen).  The sorted order is what lets
 * callers carry per-pair history (shear force) across rebuilds in O(N) with
 * transfer_history().
 */
#pragma once

#include <dem/types.h>

#include <cstdint>
#include <utility>
#include <vector>

namespace DEM
{
  using ParticlePair = std::pair<std::uint32_t, std::uint32_t>;

  template <int dim>
  class NeighborList
  {
  public:
    /** @param skin Verlet skin, m (> 0). */
    explicit NeighborList(const double skin = 0.);

    void
    set_skin(const double skin);
    double
    skin() const
    {
      return skin_;
    }

    /** Rebuild if needed (first call, particle count changed, or some particle
     *  moved more than skin/2 since the last build); returns true if rebuilt. */
    bool
    update(const std::vector<Vector<dim>> &position, const std::vector<double> &radius);

    /** Rebuild unconditionally. */
    void
    rebuild(const std::vector<Vector<dim>> &position, const std::vector<double> &radius);

    /** Candidate pairs, i < j, sorted lexicographically. */
    const std::vector<ParticlePair> &
    pairs() const
    {
      return pairs_;
    }

    /** Pairs of the build before the last one (for transfer_history()). */
    const std::vector<ParticlePair> &
    previous_pairs() const
    {
      return previous_pairs_;
    }

    /** Positions at the last build (the reference of the skin/2 criterion). */
    const std::vector<Vector<dim>> &
    reference_positions() const
    {
      return reference_position_;
    }

    /** Continue from a saved list (checkpoints): the pairs and the positions
     *  of their build; the next update() decides on a rebuild as it would have. */
    void
    restore(const std::vector<ParticlePair> &pairs, const std::vector<Vector<dim>> &reference_positions)
    {
      pairs_              = pairs;
      reference_position_ = reference_positions;
      previous_pairs_.clear();
      needs_rebuild_ = false;
    }

    /** Free the previous pair list once its history has been carried over. */
    void
    release_previous_pairs()
    {
      std::vector<ParticlePair>().swap(previous_pairs_);
    }

    std::size_t
    n_builds() const
    {
      return n_builds_;
    }

    /** Bytes currently held (pairs, cells, reference positions). */
    std::size_t
    memory_consumption() const;

  private:
    double                    skin_;
    std::vector<ParticlePair> pairs_, previous_pairs_;
    std::vector<Vector<dim>>  reference_position_;
    std::vector<std::uint32_t> cell_start_, cell_particles_, particle_cell_;
    std::size_t               n_builds_ = 0;
    std::vector<double>       coordinate_buffer_; ///< percentile search for the grid box

    /** True until the first build and after set_skin(): the next update() rebuilds. */
    bool needs_rebuild_ = true;
    /** Positions and radii in cell order (aligned with cell_particles_), so
     *  the scan of a cell reads contiguous memory.  particle_cell_[i] is the
     *  cell of i during the counting sort, then its slot in cell order. */
    std::vector<Vector<dim>> cell_position_;
    std::vector<double>      cell_radius_;
    /** Partners j > i of the particle in each slot, sorted, slot after slot;
     *  slot k's run starts at slot_partner_start_[k].  The cells are scanned
     *  in order (for locality), the pairs emitted in particle order from these. */
    std::vector<std::uint32_t> slot_partners_;
    std::vector<std::size_t>   slot_partner_start_;
  };

  /**
   * Carry per-pair data across a rebuild: @p old_data is aligned with
   * @p old_pairs, the result with @p new_pairs; pairs absent before get T{}.
   * Both lists must be sorted; O(old + new).
   */
  template <typename T>
  std::vector<T>
  transfer_history(const std::vector<ParticlePair> &old_pairs,
                   const std::vector<T> &           old_data,
                   const std::vector<ParticlePair> &new_pairs)
  {
    std::vector<T> result(new_pairs.size());
    std::size_t    k = 0;
    for (std::size_t n = 0; n < new_pairs.size(); ++n)
      {
        while (k < old_pairs.size() && old_pairs[k] < new_pairs[n])
          ++k;
        if (k < old_pairs.size() && old_pairs[k] == new_pairs[n])
          result[n] = old_data[k];
      }
    return result;
  }
} // namespace DEM
