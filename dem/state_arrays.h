/**
 * @file state_arrays.h
 * Named arrays of doubles: the form in which a scene and its coupled parts
 * (FE platens and their contacts, the hybrid disk's far field and bridging
 * zone) put their state into a checkpoint (the /extra group of
 * DEM::BondedAssembly::save_state()); helpers to flatten vectors into them
 * and read them back, and to save and restore a struct's fields and a table's
 * columns by name (save_fields(), save_columns()).
 *
 * Run-time plumbing shared by every layer (coupling/, apps/scenes/), so it
 * sits in the lowest one; it uses deal.II's base module only.
 */
#pragma once

#include <deal.II/base/exceptions.h>
#include <deal.II/base/tensor.h>

#include <cstddef>
#include <map>
#include <string>
#include <type_traits>
#include <vector>

namespace DEM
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

  /**
   * Fields checkpointed by name.  @p fields(f) calls f(name, member) once for
   * every field (a number, a bool or an integer that a double holds exactly),
   * on a const or non-const object: one list serves both directions, so there
   * is no order to keep in step.  save_fields() writes each as the array
   * prefix + name of one value; load_fields() reads each back and refuses
   * (state_array(): the key and the fix) a checkpoint that lacks one, e.g. one
   * written by an older Carneiro, instead of reading another field in its place.
   */
  template <typename Fields>
  void
  save_fields(StateArrays &state, const std::string &prefix, Fields &&fields)
  {
    fields([&](const auto &name, const auto &value) { state[prefix + name] = {static_cast<double>(value)}; });
  }
  /** @copydoc save_fields */
  template <typename Fields>
  void
  load_fields(const StateArrays &state, const std::string &prefix, Fields &&fields)
  {
    fields([&](const auto &name, auto &value) {
      using T = std::decay_t<decltype(value)>;
      value   = static_cast<T>(state_array(state, prefix + name, 1)[0]);
    });
  }

  /**
   * Rows (e.g. the time series' records) checkpointed as named columns:
   * @p fields(row, f) calls f(name, member) for every field of a row.
   * save_columns() writes prefix + "rows" (their number) and one array
   * prefix + name per field; load_columns() refuses a checkpoint that lacks a
   * column or whose column has another length.
   */
  template <typename Row, typename Fields>
  void
  save_columns(StateArrays &state, const std::string &prefix, const std::vector<Row> &rows, Fields &&fields)
  {
    state[prefix + "rows"] = {static_cast<double>(rows.size())};
    Row empty{};
    fields(empty, [&](const auto &name, const auto &) { state[prefix + name].reserve(rows.size()); });
    for (const Row &r : rows)
      fields(r, [&](const auto &name, const auto &value) { state[prefix + name].push_back(static_cast<double>(value)); });
  }
  /** @copydoc save_columns */
  template <typename Row, typename Fields>
  void
  load_columns(const StateArrays &state, const std::string &prefix, std::vector<Row> &rows, Fields &&fields)
  {
    const auto n = static_cast<std::size_t>(state_array(state, prefix + "rows", 1)[0]);
    rows.assign(n, Row{});
    Row probe{};
    fields(probe, [&](const auto &name, auto &) { state_array(state, prefix + name, n); }); // all present first
    for (std::size_t k = 0; k < n; ++k)
      fields(rows[k], [&](const auto &name, auto &value) {
        using T = std::decay_t<decltype(value)>;
        value   = static_cast<T>(state.find(prefix + name)->second[k]);
      });
  }
} // namespace DEM
