#include <dem/mpi_ranks.h>

#include <deal.II/base/exceptions.h>

#include <mpi.h>

#include <cstdint>
#include <cstring>

namespace DEM
{
  namespace
  {
    bool
    mpi_running()
    {
      int started = 0, finished = 0;
      MPI_Initialized(&started);
      MPI_Finalized(&finished);
      return started && !finished;
    }

    /** Fold the bit pattern of @p x into @p h (FNV-1a over its 8 bytes). */
    void
    fold(std::uint64_t &h, const double x)
    {
      std::uint64_t bits;
      std::memcpy(&bits, &x, sizeof(bits));
      for (int b = 0; b < 8; ++b)
        {
          h ^= (bits >> (8 * b)) & 0xffu;
          h *= 1099511628211ull;
        }
    }
  } // namespace

  unsigned int
  n_mpi_ranks()
  {
    if (!mpi_running())
      return 1;
    int n = 1;
    MPI_Comm_size(MPI_COMM_WORLD, &n);
    return static_cast<unsigned int>(n);
  }

  bool
  is_output_rank()
  {
    if (!mpi_running())
      return true;
    int rank = 0;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    return rank == 0;
  }

  bool
  on_any_rank(const bool flag)
  {
    if (n_mpi_ranks() == 1)
      return flag;
    int local = flag ? 1 : 0, any = 0;
    MPI_Allreduce(&local, &any, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    return any != 0;
  }

  void
  synchronize_ranks()
  {
    if (n_mpi_ranks() > 1)
      MPI_Barrier(MPI_COMM_WORLD);
  }

  void
  require_one_rank(const std::string &what)
  {
    const unsigned int n = n_mpi_ranks();
    AssertThrow(n == 1, dealii::ExcMessage(what + " runs on one MPI rank; this run has " + std::to_string(n) +
                                           " ranks. Only the FE parts are distributed (Scene = brazilian with "
                                           "Platens/Type = FE flat, FE jaw or mesh; Scene = elastic verification "
                                           "with Model = FE): start this scene without mpirun."));
  }

  template <int dim>
  void
  check_replicated_particles(const BondedAssembly<dim> &assembly)
  {
    if (n_mpi_ranks() == 1)
      return;
    std::uint64_t h = 14695981039346656037ull;
    const auto &  P = assembly.particles;
    for (std::size_t i = 0; i < P.size(); ++i)
      for (int d = 0; d < dim; ++d)
        {
          fold(h, P.position[i][d]);
          fold(h, P.velocity[i][d]);
        }
    // equal on all ranks iff min == max
    unsigned long long v[2] = {h, ~h};
    MPI_Allreduce(MPI_IN_PLACE, v, 2, MPI_UNSIGNED_LONG_LONG, MPI_MIN, MPI_COMM_WORLD);
    AssertThrow(v[0] == ~v[1],
                dealii::ExcMessage("The replicated particle state differs between the MPI ranks at step " +
                                   std::to_string(assembly.step_number()) +
                                   ": the particle loops are not deterministic with several threads. Run "
                                   "under mpirun with --threads 1 (or OMP_NUM_THREADS=1)."));
  }

  template void
  check_replicated_particles<2>(const BondedAssembly<2> &);
  template void
  check_replicated_particles<3>(const BondedAssembly<3> &);
} // namespace DEM
