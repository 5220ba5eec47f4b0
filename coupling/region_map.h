/**
 * @file region_map.h
 * A DEM region of any shape in the disk's plane, given as a set of grid
 * nodes: the distance to it is precomputed on the grid (exact Euclidean
 * distance transform of the node set, Felzenszwalb & Huttenlocher 2012) and
 * interpolated bilinearly in between, so that DemRegion::distance() costs the
 * same for every shape. Used by DEM region/Shape = automatic, whose region is
 * wherever a stress criterion fires (coupling/automatic_region.h).
 *
 * Accuracy: the distance to the node set differs from the distance to the
 * region it samples by at most h/sqrt(2) (h the node spacing), and the
 * bilinear interpolation of a 1-Lipschitz function adds at most h/sqrt(2)
 * more; a test holds the map of a disk against the exact distance.
 */
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <vector>

namespace Coupling
{
  class RegionMap
  {
  public:
    /**
     * The nodes (x0 + i h, y0 + j h), i, j < n, of the square [-L, L]^2 with
     * L = @p half_extent, n = ceil(2L/h) + 1, and the distance from every node
     * to the nearest node where @p inside(x, y) is true, minus @p margin
     * (m, >= 0; clipped at 0): the region is the node set grown by the margin.
     * @throws dealii::ExceptionBase if h <= 0, the grid would have more than
     *         2048 nodes per side, or no node is inside.
     */
    RegionMap(const double half_extent, const double spacing, const double margin,
              const std::function<bool(double, double)> &inside);

    /**
     * The region of @p base (its nodes at distance 0, the margin included)
     * united with the discs (x, y, r) of @p discs, on the same grid, with no
     * further margin: the grown DEM region of a hybrid disk (coupling/hybrid_disk.h).
     * The union is exact on the nodes: a node is inside if it was or if it
     * lies in a disc, so growing by the same discs in any order, or in
     * several steps, gives the same map bit for bit.
     */
    RegionMap(const RegionMap &base, const std::vector<std::array<double, 3>> &discs);

    /** True if every node within @p radius of (x, y) is inside the region
     *  (the disc, as the grid samples it, lies in the region). */
    bool
    contains_disc(const double x, const double y, const double radius) const;

    /** Distance (m) from (x, y) to the region, 0 inside; points outside the
     *  square are measured from its nearest edge point plus the gap. */
    double
    distance(const double x, const double y) const;

    /** Node spacing h, m. */
    double
    spacing() const
    {
      return h_;
    }
    /** Nodes per side. */
    unsigned int
    n_nodes() const
    {
      return n_;
    }
    /** Fraction of the nodes inside the circle of radius @p radius whose
     *  distance is 0 (the area fraction of the region in that disk). */
    double
    area_fraction(const double radius) const;
    /** Fraction of the nodes inside the circle of radius @p radius with
     *  distance < @p width (the region and an overlap of that width). */
    double
    area_fraction_within(const double radius, const double width) const;

  private:
    /** d_ from the node set f (0 inside, +inf outside), minus @p margin. */
    void
    transform(const std::vector<double> &f, const double margin);

    double              x0_ = 0., h_ = 1.;
    unsigned int        n_  = 0;
    std::vector<double> d_; ///< node distances, row-major d_[j n + i]
  };

  /** Squared Euclidean distance transform in one dimension (Felzenszwalb &
   *  Huttenlocher): out[q] = min_p (f[p] + (q − p)^2), f[p] = +inf where no
   *  feature; O(n) with the scratch vectors @p v, @p z. */
  void
  distance_transform_1d(const double *f, double *out, const unsigned int n, const unsigned int stride,
                        std::vector<unsigned int> &v, std::vector<double> &z);
} // namespace Coupling
