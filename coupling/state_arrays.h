/**
 * @file state_arrays.h
 * Named arrays of doubles: the form in which the coupled parts of a scene
 * (FE platens and their contacts, the hybrid disk's far field and bridging
 * zone) put their state into a checkpoint (the /extra group of
 * DEM::BondedAssembly::save_state(), coupling/scene_output.h), and helpers to
 * flatten vectors into them and read them back.
 */
#pragma once

#include <deal.II/base/exceptions.h>
#include <deal.II/base/tensor.h>

#include <cstddef>
#include <map>
#include <string>
#include <vector>

namespace Coupling
{
  /** Named arrays of a checkpoint (DEM::BondedAssembly::save_state()'s @p extra). */
  using StateArrays = std::map<std::string, std::vector<double>>;

  /**
   * The array @p key of @p state.
   * @param[in] expected_size its required size (default: any)
   * @throws dealii::ExceptionBase naming the key if it is missing or has
   *         another size (a checkpoint of another scene, version or run).
   */
  inline const std::vector<double> &
  state_array(const StateArrays &state, const std::string &key, const std::size_t expected_size = std::size_t(-1))
  {
    const auto it = state.find(key);
    AssertThrow(it != state.end(),
                dealii::ExcMessage("The checkpoint holds no array '" + key +
                                   "': it was written by another scene or version; rerun the scene from the start."));
    AssertThrow(expected_size == std::size_t(-1) || it->second.size() == expected_size,
                dealii::ExcMessage("The checkpoint's array '" + key + "' has " + std::to_string(it->second.size()) +
                                   " values, " + std::to_string(expected_size) +
                                   " are expected: the parameters differ from those of the run that wrote it; "
                                   "resume with its parameters.prm or rerun the scene from the start."));
    return it->second;
  }

  /** Append the components of @p v to @p out. */
  template <int d>
  inline void
  append(std::vector<double> &out, const dealii::Tensor<1, d> &v)
  {
    for (int k = 0; k < d; ++k)
      out.push_back(v[k]);
  }
  /** Append @p x (a 2D angular quantity) to @p out. */
  inline void
  append(std::vector<double> &out, const double x)
  {
    out.push_back(x);
  }
  /** Read the components of @p v from @p in and advance it. */
  template <int d>
  inline void
  take(const double *&in, dealii::Tensor<1, d> &v)
  {
    for (int k = 0; k < d; ++k)
      v[k] = *in++;
  }
  /** Read @p x from @p in and advance it. */
  inline void
  take(const double *&in, double &x)
  {
    x = *in++;
  }
} // namespace Coupling
