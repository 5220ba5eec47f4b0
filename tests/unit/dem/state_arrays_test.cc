// Fields and columns checkpointed by name (dem/state_arrays.h): what a scene's
// checkpoint holds must come back into the same fields whatever the order of the
// list, and a checkpoint that lacks a field (one written by an older Carneiro,
// by position) must be refused naming the field, never read into another one.
#include <dem/state_arrays.h>

#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

namespace
{
  struct State
  {
    double        peak      = 0.;
    std::uint64_t peak_step = 0;
    std::int64_t  span_step = -1;
    bool          failed    = false;
    std::size_t   broken    = 0;
  };

  struct Row
  {
    std::uint64_t step = 0;
    double        load = 0.;
    std::size_t   broken = 0;
  };

  template <typename S, typename F>
  void
  fields(S &s, F &&f)
  {
    f("peak", s.peak);
    f("peak_step", s.peak_step);
    f("span_step", s.span_step);
    f("failed", s.failed);
    f("broken", s.broken);
  }

  // the same fields listed in another order (as after someone inserted one in the middle)
  template <typename S, typename F>
  void
  fields_reordered(S &s, F &&f)
  {
    f("broken", s.broken);
    f("failed", s.failed);
    f("peak", s.peak);
    f("span_step", s.span_step);
    f("peak_step", s.peak_step);
  }

  template <typename R, typename F>
  void
  row_fields(R &r, F &&f)
  {
    f("step", r.step);
    f("load", r.load);
    f("broken", r.broken);
  }

  std::string
  refusal(const DEM::StateArrays &x)
  {
    State s;
    try
      {
        DEM::load_fields(x, "scene.", [&](auto &&f) { fields(s, f); });
      }
    catch (const std::exception &e)
      {
        return e.what();
      }
    return "";
  }
} // namespace

TEST(StateArrays, FieldsComeBackByNameInAnyOrder)
{
  // values a double holds exactly, including a step above 2^32 and a negative step
  const State      a{12345.678901234567, 5000000000ull, -1, true, 77};
  DEM::StateArrays x;
  DEM::save_fields(x, "scene.", [&](auto &&f) { fields(a, f); });
  EXPECT_EQ(x.size(), 5u);
  EXPECT_EQ(x.at("scene.peak").size(), 1u);

  State b;
  DEM::load_fields(x, "scene.", [&](auto &&f) { fields_reordered(b, f); });
  EXPECT_EQ(b.peak, a.peak); // bit-identical, not near
  EXPECT_EQ(b.peak_step, a.peak_step);
  EXPECT_EQ(b.span_step, a.span_step);
  EXPECT_EQ(b.failed, a.failed);
  EXPECT_EQ(b.broken, a.broken);
}

TEST(StateArrays, MissingFieldIsRefusedNamingIt)
{
  const State      a{1., 2, 3, false, 4};
  DEM::StateArrays x;
  DEM::save_fields(x, "scene.", [&](auto &&f) { fields(a, f); });
  EXPECT_EQ(refusal(x), "");
  x.erase("scene.span_step");
  const std::string what = refusal(x);
  EXPECT_NE(what.find("'scene.span_step'"), std::string::npos) << what;
  EXPECT_NE(what.find("rerun the scene"), std::string::npos) << what;

  // an old checkpoint: the state by position in one array
  const DEM::StateArrays old{{"scene", {1., 2., 3., 0., 4.}}};
  EXPECT_NE(refusal(old).find("'scene.peak'"), std::string::npos);
}

TEST(StateArrays, ColumnsRoundTripAndRefuseAShortColumn)
{
  std::vector<Row> rows{{10, 1.5, 0}, {20, 2.25, 3}, {30, -0.125, 9}};
  DEM::StateArrays x;
  DEM::save_columns(x, "records.", rows, [](auto &r, auto &&f) { row_fields(r, f); });
  EXPECT_EQ(x.at("records.rows"), std::vector<double>{3.});
  EXPECT_EQ(x.at("records.load"), (std::vector<double>{1.5, 2.25, -0.125}));

  std::vector<Row> back;
  DEM::load_columns(x, "records.", back, [](auto &r, auto &&f) { row_fields(r, f); });
  ASSERT_EQ(back.size(), rows.size());
  for (std::size_t k = 0; k < rows.size(); ++k)
    {
      EXPECT_EQ(back[k].step, rows[k].step);
      EXPECT_EQ(back[k].load, rows[k].load);
      EXPECT_EQ(back[k].broken, rows[k].broken);
    }

  // no rows: the columns exist and read back empty
  DEM::StateArrays empty;
  DEM::save_columns(empty, "records.", std::vector<Row>{}, [](auto &r, auto &&f) { row_fields(r, f); });
  EXPECT_EQ(empty.count("records.step"), 1u);
  DEM::load_columns(empty, "records.", back, [](auto &r, auto &&f) { row_fields(r, f); });
  EXPECT_TRUE(back.empty());

  // a column with a row missing is refused, naming it and its length
  x["records.broken"].pop_back();
  try
    {
      DEM::load_columns(x, "records.", back, [](auto &r, auto &&f) { row_fields(r, f); });
      FAIL() << "a short column was read";
    }
  catch (const std::exception &e)
    {
      const std::string what = e.what();
      EXPECT_NE(what.find("'records.broken' has 2 values, 3 are expected"), std::string::npos) << what;
    }
}
