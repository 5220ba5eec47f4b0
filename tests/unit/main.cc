#include <deal.II/base/exceptions.h>

#include <gtest/gtest.h>

int
main(int argc, char **argv)
{
  // Exceptions from Assert/AssertThrow must reach EXPECT_THROW instead of aborting.
  dealii::deal_II_exceptions::disable_abort_on_exception();
  dealii::deal_II_exceptions::suppress_stacktrace_in_exceptions();
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
