/**
 * @file mpi_ranks.h
 * The scenes under mpirun (README.md "Running on several MPI ranks"): the FE
 * parts (FEM::ElasticSolid) are distributed over the ranks, the DEM is
 * replicated (every rank runs the same deterministic particle code), and only
 * rank 0 writes the output of the DEM part. These helpers answer "how many
 * ranks", "does this rank write", wait for all ranks, refuse a feature that
 * runs on one rank only, and check that the replicated particles agree.
 *
 * All functions work in a program where MPI is not initialised (one rank).
 */
#pragma once

#include <dem/assembly.h>

#include <string>

namespace DEM
{
  /** Number of ranks of MPI_COMM_WORLD (1 if MPI is not initialised). */
  unsigned int
  n_mpi_ranks();

  /** True on rank 0 (and without MPI): the rank that writes the scene's files. */
  bool
  is_output_rank();

  /** MPI_Barrier on MPI_COMM_WORLD (nothing on one rank), e.g. after rank 0 created a directory. */
  void
  synchronize_ranks();

  /** True if @p flag is true on any rank (one MPI_Allreduce of an int on more
   *  than one rank; @p flag itself on one): e.g. a stop signal that reached the
   *  ranks in different steps, so that all of them stop in the same one. */
  bool
  on_any_rank(const bool flag);

  /**
   * @throws dealii::ExceptionBase naming @p what, the number of ranks and the
   *         fix if the program runs on more than one rank.
   * @param[in] what the feature, e.g. "Scene = uniaxial compression"
   */
  void
  require_one_rank(const std::string &what);

  /**
   * On more than one rank: compare a bitwise checksum of the particle
   * positions and velocities over the ranks (one MPI_Allreduce of two
   * integers, O(particles)). The replicated DEM must stay identical on every
   * rank; it does with deterministic particle loops (one thread).
   * @throws dealii::ExceptionBase naming the step and the fix if they differ.
   */
  template <int dim>
  void
  check_replicated_particles(const BondedAssembly<dim> &assembly);
} // namespace DEM
