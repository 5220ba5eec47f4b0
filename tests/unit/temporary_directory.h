/**
 * @file temporary_directory.h
 * A uniquely named directory under the system's temporary directory for
 * tests that write files; removed with everything in it on destruction.
 */
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <random>
#include <string>

namespace Testing
{
  class TemporaryDirectory
  {
  public:
    /** Name: carneiro_<suite>_<test>_<random>, so parallel test runs do not collide. */
    TemporaryDirectory()
    {
      std::string name = "carneiro";
      if (const auto *info = ::testing::UnitTest::GetInstance()->current_test_info())
        name += std::string("_") + info->test_suite_name() + "_" + info->name();
      for (char &c : name)
        if (c == '/')
          c = '_'; // typed and parameterised tests have '/' in their names
      std::random_device random;
      name += "_" + std::to_string(random());
      directory = std::filesystem::temp_directory_path() / name;
      std::filesystem::create_directories(directory);
    }
    TemporaryDirectory(const TemporaryDirectory &) = delete;
    TemporaryDirectory &
    operator=(const TemporaryDirectory &) = delete;
    ~TemporaryDirectory()
    {
      std::error_code ignored;
      std::filesystem::remove_all(directory, ignored);
    }

    /** Full path of @p name inside the directory. */
    std::string
    file(const std::string &name) const
    {
      return (directory / name).string();
    }

    const std::filesystem::path &
    path() const
    {
      return directory;
    }

  private:
    std::filesystem::path directory;
  };
} // namespace Testing
