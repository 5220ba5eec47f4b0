#include <coupling/region_map.h>

#include <deal.II/base/exceptions.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace Coupling
{
  void
  distance_transform_1d(const double *f, double *out, const unsigned int n, const unsigned int stride,
                        std::vector<unsigned int> &v, std::vector<double> &z)
  {
    constexpr double inf = std::numeric_limits<double>::infinity();
    v.resize(n);
    z.resize(n + 1);
    // the lower envelope of the parabolas (q - p)^2 + f[p] of the finite f[p]
    int k = -1;
    for (unsigned int q = 0; q < n; ++q)
      {
        const double fq = f[q * stride];
        if (!(fq < inf))
          continue;
        double s = -inf;
        while (k >= 0)
          {
            const unsigned int p = v[k];
            s = ((fq + double(q) * q) - (f[p * stride] + double(p) * p)) / (2. * (double(q) - p));
            if (s > z[k])
              break;
            --k;
          }
        ++k;
        v[k]     = q;
        z[k]     = k == 0 ? -inf : s;
        z[k + 1] = inf;
      }
    if (k < 0)
      {
        for (unsigned int q = 0; q < n; ++q)
          out[q * stride] = inf;
        return;
      }
    int j = 0;
    for (unsigned int q = 0; q < n; ++q)
      {
        while (z[j + 1] < q)
          ++j;
        const double dq = double(q) - v[j];
        out[q * stride] = dq * dq + f[v[j] * stride];
      }
  }

  RegionMap::RegionMap(const double half_extent, const double spacing, const double margin,
                       const std::function<bool(double, double)> &inside)
  {
    AssertThrow(spacing > 0. && half_extent > 0. && margin >= 0.,
                dealii::ExcMessage("RegionMap: spacing " + std::to_string(spacing) + " m, half extent " +
                                   std::to_string(half_extent) + " m and margin " + std::to_string(margin) +
                                   " m must be > 0, > 0 and >= 0."));
    const double nodes = std::ceil(2. * half_extent / spacing) + 1.;
    AssertThrow(nodes <= 2048.,
                dealii::ExcMessage("RegionMap: " + std::to_string(nodes) + " nodes per side (spacing " +
                                   std::to_string(spacing) + " m over " + std::to_string(2. * half_extent) +
                                   " m) is more than 2048; use a coarser spacing."));
    n_  = static_cast<unsigned int>(nodes);
    h_  = spacing;
    x0_ = -0.5 * (n_ - 1) * h_; // centred: the grid is symmetric about both axes
    constexpr double inf = std::numeric_limits<double>::infinity();
    const std::size_t nn = std::size_t(n_) * n_;
    std::vector<double> f(nn);
    bool                any = false;
    for (unsigned int j = 0; j < n_; ++j)
      for (unsigned int i = 0; i < n_; ++i)
        {
          const bool in         = inside(x0_ + i * h_, x0_ + j * h_);
          f[std::size_t(j) * n_ + i] = in ? 0. : inf;
          any                   = any || in;
        }
    AssertThrow(any, dealii::ExcMessage("RegionMap: no grid node lies in the region (spacing " +
                                        std::to_string(spacing) + " m); the region is empty or finer than the grid."));
    transform(f, margin);
  }

  RegionMap::RegionMap(const RegionMap &base, const std::vector<std::array<double, 3>> &discs)
    : x0_(base.x0_)
    , h_(base.h_)
    , n_(base.n_)
  {
    constexpr double  inf = std::numeric_limits<double>::infinity();
    const std::size_t nn  = std::size_t(n_) * n_;
    std::vector<double> f(nn);
    for (std::size_t k = 0; k < nn; ++k)
      f[k] = base.d_[k] == 0. ? 0. : inf;
    for (const auto &c : discs)
      {
        // the nodes of the disc's bounding box
        const int i0 = std::max(0, static_cast<int>(std::floor((c[0] - c[2] - x0_) / h_))),
                  i1 = std::min(static_cast<int>(n_) - 1, static_cast<int>(std::ceil((c[0] + c[2] - x0_) / h_))),
                  j0 = std::max(0, static_cast<int>(std::floor((c[1] - c[2] - x0_) / h_))),
                  j1 = std::min(static_cast<int>(n_) - 1, static_cast<int>(std::ceil((c[1] + c[2] - x0_) / h_)));
        for (int j = j0; j <= j1; ++j)
          for (int i = i0; i <= i1; ++i)
            {
              const double x = x0_ + i * h_ - c[0], y = x0_ + j * h_ - c[1];
              if (x * x + y * y <= c[2] * c[2])
                f[std::size_t(j) * n_ + i] = 0.;
            }
      }
    transform(f, 0.);
  }

  bool
  RegionMap::contains_disc(const double x, const double y, const double radius) const
  {
    const int i0 = static_cast<int>(std::floor((x - radius - x0_) / h_)),
              i1 = static_cast<int>(std::ceil((x + radius - x0_) / h_)),
              j0 = static_cast<int>(std::floor((y - radius - x0_) / h_)),
              j1 = static_cast<int>(std::ceil((y + radius - x0_) / h_));
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i)
        {
          const double u = x0_ + i * h_ - x, w = x0_ + j * h_ - y;
          if (u * u + w * w > radius * radius)
            continue;
          if (i < 0 || j < 0 || i >= static_cast<int>(n_) || j >= static_cast<int>(n_))
            return false; // off the grid: outside
          if (d_[std::size_t(j) * n_ + i] > 0.)
            return false;
        }
    return true;
  }

  void
  RegionMap::transform(const std::vector<double> &f, const double margin)
  {
    const std::size_t nn = std::size_t(n_) * n_;
    // separable: columns, then rows, in node units squared
    std::vector<unsigned int> v;
    std::vector<double>       z, column(n_), out(n_);
    std::vector<double>       g(nn);
    for (unsigned int i = 0; i < n_; ++i)
      {
        for (unsigned int j = 0; j < n_; ++j)
          column[j] = f[std::size_t(j) * n_ + i];
        distance_transform_1d(column.data(), out.data(), n_, 1, v, z);
        for (unsigned int j = 0; j < n_; ++j)
          g[std::size_t(j) * n_ + i] = out[j];
      }
    d_.resize(nn);
    for (unsigned int j = 0; j < n_; ++j)
      {
        distance_transform_1d(g.data() + std::size_t(j) * n_, out.data(), n_, 1, v, z);
        for (unsigned int i = 0; i < n_; ++i)
          d_[std::size_t(j) * n_ + i] = std::max(h_ * std::sqrt(out[i]) - margin, 0.);
      }
  }

  double
  RegionMap::distance(const double x, const double y) const
  {
    const double xmax = x0_ + (n_ - 1) * h_;
    const double cx = std::clamp(x, x0_, xmax), cy = std::clamp(y, x0_, xmax);
    const double gap = std::hypot(x - cx, y - cy);
    const double u = (cx - x0_) / h_, w = (cy - x0_) / h_;
    const unsigned int i = std::min(static_cast<unsigned int>(u), n_ - 2),
                       j = std::min(static_cast<unsigned int>(w), n_ - 2);
    const double s = u - i, t = w - j;
    const double *row = d_.data() + std::size_t(j) * n_ + i;
    const double  d   = (1. - t) * ((1. - s) * row[0] + s * row[1]) + t * ((1. - s) * row[n_] + s * row[n_ + 1]);
    return d + gap;
  }

  double
  RegionMap::area_fraction_within(const double radius, const double width) const
  {
    std::size_t in_disk = 0, in_region = 0;
    for (unsigned int j = 0; j < n_; ++j)
      for (unsigned int i = 0; i < n_; ++i)
        {
          const double x = x0_ + i * h_, y = x0_ + j * h_;
          if (x * x + y * y > radius * radius)
            continue;
          ++in_disk;
          const double d = d_[std::size_t(j) * n_ + i];
          if (width > 0. ? d < width : d == 0.)
            ++in_region;
        }
    return in_disk > 0 ? double(in_region) / in_disk : 0.;
  }

  double
  RegionMap::area_fraction(const double radius) const
  {
    return area_fraction_within(radius, 0.);
  }
} // namespace Coupling
