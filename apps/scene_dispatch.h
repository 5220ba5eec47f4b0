/**
 * @file scene_dispatch.h
 * The scenes other than `brazilian` for the carneiro program: parse one from
 * the ParameterHandler (bad input throws before anything is written), then
 * run it and print what it found.
 */
#pragma once

#include <functional>
#include <memory>
#include <string>

namespace dealii
{
  class ParameterHandler;
}

namespace Apps
{
  /** A parsed scene, ready to run. */
  class Scene
  {
  public:
    virtual ~Scene() = default;
    /** Output/Directory. */
    const std::string &
    output_directory() const
    {
      return directory;
    }
    /** Run, print the results and make the plots; returns the exit code (0).
     *  @p interrupted is polled by long runs (SIGINT/SIGTERM); @p resume_from
     *  is a checkpoint to continue from (empty: start afresh; only when
     *  resumable()). */
    virtual int
    run(const std::function<bool()> &interrupted, const std::string &resume_from) = 0;
    /** True if the scene writes checkpoints and run() can continue from one. */
    virtual bool
    resumable() const
    {
      return false;
    }

  protected:
    std::string directory; ///< set by the derived class after parsing
  };

  /** Parse the scene @p name (the Scene entry, not "brazilian") from @p prm. */
  std::unique_ptr<Scene>
  make_scene(dealii::ParameterHandler &prm, const std::string &name);

  /** Run apps/plot_results.py on @p dir (PNG figures into dir/plots/); a failure is reported, not fatal. */
  void
  make_plots(const std::string &dir);
} // namespace Apps
