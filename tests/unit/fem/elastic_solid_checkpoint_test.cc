// Checkpoints of FEM::ElasticSolid's explicit dynamics (save_state() /
// load_state()): a bar driven at one end, locally damped, with a point force
// at the other end and damping force offsets on half of its DoFs (as a
// bridging zone sets them), saved after 150 steps and loaded into a solid
// rebuilt from the same parameters, continues bit for bit like the
// uninterrupted run (displacement and velocity at points, the energy balance,
// the time). A rebuilt solid whose mesh or density differs is refused, naming
// what differs; saving inside a step is refused.
#include <deal.II/base/exceptions.h>

#include <fem/elastic_solid.h>
#include <fem/meshes.h>

#include <gtest/gtest.h>

#include <functional>
#include <map>
#include <string>
#include <vector>

using namespace FEM;
using dealii::Point;
using dealii::Tensor;

namespace
{
  using State = std::map<std::string, std::vector<double>>;

  ElasticSolidParameters
  parameters()
  {
    ElasticSolidParameters prm;
    prm.youngs_modulus   = 70e9;
    prm.poisson_ratio    = 0.25;
    prm.density          = 2700.;
    prm.plane_model      = Analytical::PlaneModel::plane_stress;
    prm.thickness        = 0.01;
    prm.local_damping    = 0.3;
    prm.time_step_safety = 0.9;
    return prm;
  }

  /** A 1 m x 0.02 m bar (@p n_cells along it), the end x = 0 pulled at 0.1 m/s after a smooth start. */
  void
  build(ElasticSolid<2> &solid, const unsigned int n_cells = 60)
  {
    make_box<2>(solid.triangulation(), Point<2>(), Point<2>(1., 0.02), {n_cells, 2});
    solid.drive_boundary(0, Tensor<1, 2>({-0.1, 0.}), 2e-4);
    solid.setup();
    solid.initialize_dynamics();
  }

  /** One step with a point force at the free end, as a coupling adds it. */
  void
  step(ElasticSolid<2> &solid, const double dt)
  {
    solid.begin_step(dt);
    solid.add_point_force(Point<2>(1., 0.01), Tensor<1, 2>({-50., 20.}));
    solid.end_step();
  }

  std::string
  message_of(const std::function<void()> &f)
  {
    try
      {
        f();
      }
    catch (const dealii::ExceptionBase &e)
      {
        return e.what();
      }
    return "";
  }
} // namespace

TEST(ElasticSolidCheckpoint, ResumedRunContinuesBitForBit)
{
  ElasticSolid<2> full(parameters()), first(parameters());
  build(full);
  build(first);
  // damping force offsets on the DoFs with x > 0.5 m (a bridging zone's constraint forces)
  const auto                                   region = full.dofs_in_region([](const Point<2> &x) { return x[0] > 0.5; });
  std::vector<dealii::types::global_dof_index> dofs;
  std::vector<double>                          offsets;
  for (const auto &d : region)
    {
      dofs.push_back(d.dof);
      offsets.push_back(d.component == 0 ? 30. : -10.);
    }
  ASSERT_FALSE(dofs.empty());
  full.set_damping_force_offsets(dofs, offsets);
  first.set_damping_force_offsets(dofs, offsets);
  const double dt = full.stable_time_step();
  for (unsigned int k = 0; k < 150; ++k)
    {
      step(full, dt);
      step(first, dt);
    }
  State state;
  first.save_state(state, "bar.");
  EXPECT_EQ(state.at("bar.solution").size(), full.n_dofs());

  ElasticSolid<2> resumed(parameters()); // rebuilt: no offsets set here, they come from the checkpoint
  build(resumed);
  resumed.load_state(state, "bar.");
  EXPECT_EQ(resumed.time(), full.time());
  for (unsigned int k = 0; k < 150; ++k)
    {
      step(full, dt);
      step(resumed, dt);
    }
  for (const double x : {0.1, 0.5, 0.75, 1.})
    {
      const Point<2> p(x, 0.01);
      EXPECT_EQ(full.displacement(p), resumed.displacement(p)) << "x = " << x;
      EXPECT_EQ(full.velocity(p), resumed.velocity(p)) << "x = " << x;
    }
  const auto &a = full.energy_balance(), &b = resumed.energy_balance();
  EXPECT_GT(a.damping_work, 0.);
  EXPECT_GT(a.external_work, 0.);
  EXPECT_EQ(a.kinetic, b.kinetic);
  EXPECT_EQ(a.strain, b.strain);
  EXPECT_EQ(a.external_work, b.external_work);
  EXPECT_EQ(a.damping_work, b.damping_work);
  EXPECT_EQ(full.driven_reaction(0), resumed.driven_reaction(0));
}

TEST(ElasticSolidCheckpoint, OtherSolidIsRefused)
{
  ElasticSolid<2> solid(parameters());
  build(solid);
  const double dt = solid.stable_time_step();
  for (unsigned int k = 0; k < 10; ++k)
    step(solid, dt);
  State state;
  solid.save_state(state, "bar.");

  ElasticSolid<2> coarser(parameters());
  build(coarser, 50);
  const std::string mesh = message_of([&] { coarser.load_state(state, "bar."); });
  EXPECT_NE(mesh.find("degrees of freedom"), std::string::npos) << mesh;
  EXPECT_NE(mesh.find("parameters of the run"), std::string::npos) << mesh;

  auto heavier_parameters    = parameters();
  heavier_parameters.density = 2.5 * parameters().density;
  ElasticSolid<2> heavier(heavier_parameters);
  build(heavier);
  const std::string mass = message_of([&] { heavier.load_state(state, "bar."); });
  EXPECT_NE(mass.find("total mass"), std::string::npos) << mass;

  const std::string missing = message_of([&] { solid.load_state(state, "platen."); });
  EXPECT_NE(missing.find("platen.header"), std::string::npos) << missing;

  solid.begin_step(dt);
  const std::string inside = message_of([&] { solid.save_state(state, "bar."); });
  EXPECT_NE(inside.find("between steps"), std::string::npos) << inside;
  solid.end_step();
}
