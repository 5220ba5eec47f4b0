/**
 * @file types.h
 * Small vector types shared by the whole DEM engine.
 *
 * Positions and forces are deal.II tensors (`dealii::Tensor<1,dim>`), so they
 * cross into the FE code unconverted.  Rotations differ between 2D and 3D:
 * in 2D a disk spins about the out-of-plane axis and every angular quantity
 * (angular velocity, torque, bond moment) is a scalar; in 3D it is a vector.
 * `AngularVector<dim>` names that type so rotation code is written once.
 */
#pragma once

#include <deal.II/base/tensor.h>

#include <cmath>
#include <cstdint>

/** Inline, and inlined even where the compiler's size heuristics would make a
 *  call: for the per-pair and per-bond functions of the force loop (issue 16). */
#if defined(__GNUC__)
#  define DEM_ALWAYS_INLINE inline __attribute__((always_inline))
#else
#  define DEM_ALWAYS_INLINE inline
#endif

namespace DEM
{
  template <int dim>
  using Vector = dealii::Tensor<1, dim, double>;

  namespace internal
  {
    template <int dim>
    struct AngularTraits;
    template <>
    struct AngularTraits<2>
    {
      using type = double;
    };
    template <>
    struct AngularTraits<3>
    {
      using type = dealii::Tensor<1, 3, double>;
    };
  } // namespace internal

  /** Angular quantity: a scalar (z component) in 2D, a 3-vector in 3D. */
  template <int dim>
  using AngularVector = typename internal::AngularTraits<dim>::type;

  /** p - q, component by component.  The same arithmetic as deal.II's operator-, which copies
   *  p into a temporary on the stack and GCC then reloads it with loads that straddle the
   *  copy's stores (a failed store-to-load forwarding: 7 % of the bond loop, issue 16). */
  template <int dim>
  DEM_ALWAYS_INLINE Vector<dim>
  difference(const Vector<dim> &p, const Vector<dim> &q)
  {
    Vector<dim> r;
    for (unsigned int i = 0; i < dim; ++i)
      r[i] = p[i] - q[i];
    return r;
  }

  /** @name Cross products that hide the 2D/3D difference. */
  //@{
  /** z component of a x b for in-plane vectors. */
  inline double
  cross(const Vector<2> &a, const Vector<2> &b)
  {
    return a[0] * b[1] - a[1] * b[0];
  }
  inline Vector<3>
  cross(const Vector<3> &a, const Vector<3> &b)
  {
    Vector<3> c;
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
    return c;
  }
  /** omega x r with omega along z. */
  inline Vector<2>
  cross(const double w, const Vector<2> &r)
  {
    Vector<2> c;
    c[0] = -w * r[1];
    c[1] = w * r[0];
    return c;
  }
  //@}

  /** Scalar product of two angular quantities. */
  inline double
  angular_dot(const double a, const double b)
  {
    return a * b;
  }
  inline double
  angular_dot(const Vector<3> &a, const Vector<3> &b)
  {
    return a * b;
  }
  /** Euclidean norm of an angular quantity. */
  inline double
  angular_norm(const double a)
  {
    return std::abs(a);
  }
  inline double
  angular_norm(const Vector<3> &a)
  {
    return a.norm();
  }
  /** Zero of the angular type (Tensor's default constructor already zeroes). */
  template <int dim>
  inline AngularVector<dim>
  angular_zero()
  {
    return AngularVector<dim>();
  }

  /** Bond status. */
  enum class BondStatus : std::uint8_t
  {
    intact    = 0, ///< elastic, never reached the tensile strength
    softening = 1, ///< on or below the softening envelope (damaged)
    broken    = 2  ///< removed; carries nothing
  };

  /** Kinds of bond events written to the event log. */
  enum class BondEventType : std::uint8_t
  {
    soft_onset    = 0,
    break_tensile = 1,
    break_shear   = 2
  };

  inline const char *
  to_string(const BondEventType t)
  {
    switch (t)
      {
        case BondEventType::soft_onset:
          return "soft_onset";
        case BondEventType::break_tensile:
          return "break_tensile";
        case BondEventType::break_shear:
          return "break_shear";
      }
    return "unknown";
  }
} // namespace DEM
