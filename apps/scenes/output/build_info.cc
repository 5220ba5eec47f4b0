#include <apps/scenes/output/build_info.h>

#include <carneiro_commit.h> // generated at build time (cmake/build_info.cmake)
#include <omp.h>

namespace Scenes
{
  const BuildInfo &
  build_info()
  {
    static const BuildInfo info{CARNEIRO_VERSION, CARNEIRO_COMMIT, CARNEIRO_BUILD_TYPE, CARNEIRO_COMPILER};
    return info;
  }

  int
  thread_count()
  {
    return omp_get_max_threads();
  }
} // namespace Scenes
