/**
 * @file assembly_internal.h
 * Internal helpers shared by the BondedAssembly units (assembly_*.cc), not
 * part of the public API: the fixed chunking of the parallel loops, PFC local
 * damping of a force component, squares, finiteness tests, the spin of a
 * pair about its normal, and the loop over the touching particle–wall
 * contacts of the measurements.  All inline: the force loop and the kick call
 * them per contact, bond or particle.  Includes only dem/ headers.
 */
#pragma once

#include <dem/particles.h>
#include <dem/types.h>
#include <dem/walls.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace DEM
{
  namespace internal
  {
    namespace assembly
    {
      /** Work is cut into chunks of fixed size, independent of the thread count;
       *  partial sums per chunk are added in chunk order (deterministic). */
      inline constexpr std::size_t chunk_size = 1024;

      inline std::size_t
      n_chunks(const std::size_t n)
      {
        return (n + chunk_size - 1) / chunk_size;
      }

      /** Route of a pair or bond in the partitioned force loop
       *  (BondedAssembly::build_partition()): 0, or the buffer slot with the
       *  flags of its shared particles (they gather instead of being scattered onto). */
      inline constexpr std::uint32_t route_shared_a  = 1u << 31;
      inline constexpr std::uint32_t route_shared_b  = 1u << 30;
      inline constexpr std::uint32_t route_slot_mask = route_shared_b - 1;

      inline double
      damped(const double f, const double v, const double alpha)
      {
        // PFC local damping: F_d = -alpha |F| sign(v), per component; the sign is
        // formed without branches (velocity signs are unpredictable)
        const double sign = static_cast<double>((v > 0.) - (v < 0.));
        return f - alpha * std::abs(f) * sign;
      }
      template <int d>
      inline Vector<d>
      damped(const Vector<d> &f, const Vector<d> &v, const double alpha)
      {
        Vector<d> r;
        for (unsigned int c = 0; c < d; ++c)
          r[c] = damped(f[c], v[c], alpha);
        return r;
      }

      inline double
      sq(const double a)
      {
        return a * a;
      }
      inline double
      sq(const Vector<3> &a)
      {
        return a * a;
      }
      inline double
      sq(const Vector<2> &a)
      {
        return a * a;
      }

      inline bool
      finite(const double a)
      {
        return std::isfinite(a);
      }
      template <int d>
      inline bool
      finite(const Vector<d> &a)
      {
        for (unsigned int c = 0; c < d; ++c)
          if (!std::isfinite(a[c]))
            return false;
        return true;
      }

      inline double
      spin_about(const double, const double, const Vector<2> &, const double)
      {
        return 0.;
      }
      inline double
      spin_about(const Vector<3> &wa, const Vector<3> &wb, const Vector<3> &n, const double dt)
      {
        return 0.5 * ((wa + wb) * n) * dt;
      }

      /** Call f(c, i, gap, normal) for every candidate c (particle i against
       *  wall walls[candidates[c].wall]) whose gap is not >= 0 (touching). */
      template <int dim, typename Candidates, typename F>
      inline void
      for_each_touching_wall_contact(const std::vector<Wall<dim>> &walls, const ParticleStore<dim> &particles,
                                     const Candidates &candidates, F &&f)
      {
        for (std::size_t c = 0; c < candidates.size(); ++c)
          {
            const auto  i = candidates[c].particle;
            double      gap;
            Vector<dim> nrm;
            if (!walls[candidates[c].wall].gap_and_normal(particles.position[i], particles.radius[i], gap, nrm) ||
                gap >= 0.)
              continue;
            f(c, i, gap, nrm);
          }
      }
    } // namespace assembly
  } // namespace internal
} // namespace DEM
