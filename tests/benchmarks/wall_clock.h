/** @file wall_clock.h Wall-clock seconds for the benchmarks. */
#pragma once

#include <chrono>

namespace Benchmarks
{
  /** Seconds since an arbitrary epoch (steady clock). */
  inline double
  now()
  {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
  }
} // namespace Benchmarks
