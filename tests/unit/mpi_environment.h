/**
 * @file mpi_environment.h
 * One MPI initialisation (deal.II's MPI_InitFinalize, one rank without
 * mpirun) for a test binary whose tests build FEM::ElasticSolid objects.
 * Include it in one test file of the binary.
 */
#pragma once

#include <deal.II/base/mpi.h>

#include <gtest/gtest.h>

#include <memory>

namespace TestSupport
{
  class MpiOnce : public ::testing::Environment
  {
  public:
    void
    SetUp() override
    {
      int started = 0;
      MPI_Initialized(&started);
      if (started)
        return;
      static int   n_args   = 1;
      static char  program[] = "tests";
      static char *arg_list[] = {program, nullptr};
      static char **args      = arg_list;
      session_ = std::make_unique<dealii::Utilities::MPI::MPI_InitFinalize>(n_args, args, 1);
    }
    void
    TearDown() override
    {
      session_.reset();
    }

  private:
    std::unique_ptr<dealii::Utilities::MPI::MPI_InitFinalize> session_;
  };
} // namespace TestSupport
