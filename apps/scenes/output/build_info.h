/**
 * @file build_info.h
 * Provenance of this build: the commit it was built from, the build type and
 * the compiler. `carneiro --version` prints it and every summary.json carries
 * it (with the thread count of the run), so a result can be traced to the code
 * that made it.
 */
#pragma once

#include <string>

namespace Scenes
{
  struct BuildInfo
  {
    std::string version;    ///< project version (CMake project())
    std::string commit;     ///< short git hash, "-modified" with local changes, "unknown" outside git
    std::string build_type; ///< CMAKE_BUILD_TYPE: Release or Debug
    std::string compiler;   ///< compiler id and version
  };

  /** The provenance of this build (fixed at build time). */
  const BuildInfo &
  build_info();

  /** Threads the particle loops use in this process (OpenMP). */
  int
  thread_count();
} // namespace Scenes
