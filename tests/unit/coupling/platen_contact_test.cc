// Particle–FE-facet contact (coupling/platen_contact.h) on built-in platen
// meshes (fem/platen_meshes.h): force law, platen deflection against the FE
// static compliance, momentum balance, friction and its history across facets,
// and the contact facets of ElasticSolid.
#include <deal.II/grid/tria.h>

#include <coupling/platen_contact.h>
#include <dem/assembly.h>
#include <fem/elastic_solid.h>
#include <fem/platen_meshes.h>

#include <gtest/gtest.h>

#include "../mpi_environment.h"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <memory>
#include <random>

using namespace Coupling;

namespace
{
  [[maybe_unused]] ::testing::Environment *const mpi_once = ::testing::AddGlobalTestEnvironment(new TestSupport::MpiOnce);

  constexpr double thickness = 0.01; // 2D out-of-plane, m

  DEM::Material
  rock()
  {
    DEM::Material m;
    m.density                  = 2650.;
    m.contact.contact_modulus  = 50e9;
    m.contact.stiffness_ratio  = 2.5;
    m.contact.friction         = 0.5;
    return m;
  }

  template <int dim>
  typename DEM::BondedAssembly<dim>::Settings
  dem_settings()
  {
    typename DEM::BondedAssembly<dim>::Settings s;
    s.thickness     = thickness;
    s.local_damping = 0.;
    return s;
  }

  /** A platen block in the local frame (contact face y = 0 facing -y), back face fixed. */
  template <int dim>
  void
  build_platen(FEM::ElasticSolid<dim> &solid, const double h, const unsigned int degree_unused = 1)
  {
    (void)degree_unused;
    FEM::PlatenMeshParameters p;
    p.width           = 0.01;
    p.height          = 0.004;
    p.thickness       = 0.004;
    p.contact_size    = h;
    p.max_size        = 4. * h;
    p.fine_half_width = 0.003;
    FEM::make_platen<dim>(solid.triangulation(), p);
    solid.drive_boundary(FEM::PlatenBoundary::back, dealii::Tensor<1, dim>(), 0.);
    solid.setup();
    solid.initialize_dynamics();
  }

  FEM::ElasticSolidParameters
  platen_material(const unsigned int degree)
  {
    FEM::ElasticSolidParameters p;
    p.youngs_modulus = 30e9;
    p.poisson_ratio  = 0.25;
    p.density        = 2650.;
    p.degree         = degree;
    p.plane_model    = FEM::Analytical::PlaneModel::plane_stress;
    p.thickness      = thickness;
    p.local_damping  = 0.7;
    return p;
  }

  dealii::Tensor<1, 2>
  down2()
  {
    dealii::Tensor<1, 2> t;
    t[1] = -1.;
    return t;
  }
} // namespace

// The facets of a Q1 and a Q2 block: node count, lexicographic order (the
// interpolated facet midpoint lies on the face y = 0), partition of unity.
TEST(PlatenContact, ContactSurfaceOfABlock)
{
  for (const unsigned int degree : {1u, 2u})
    {
      FEM::ElasticSolid<2> solid(platen_material(degree));
      build_platen(solid, 0.5e-3);
      const auto s = solid.contact_surface(FEM::PlatenBoundary::contact);
      EXPECT_EQ(s.nodes_per_facet, degree + 1);
      // 6 mm at 0.5 mm plus graded cells to +-5 mm
      EXPECT_GE(s.n_facets(), 12u);
      EXPECT_EQ(s.n_nodes(), degree * s.n_facets() + 1);
      double length = 0.;
      for (unsigned int f = 0; f < s.n_facets(); ++f)
        {
          const auto &a = s.reference_position[s.facet_nodes[f * s.nodes_per_facet]];
          const auto &b = s.reference_position[s.facet_nodes[f * s.nodes_per_facet + degree]];
          EXPECT_NEAR(a[1], 0., 1e-15);
          length += a.distance(b);
          if (degree == 2)
            {
              const auto &m = s.reference_position[s.facet_nodes[f * s.nodes_per_facet + 1]];
              EXPECT_NEAR(m.distance(0.5 * (a + b)), 0., 1e-15) << "node order is not lexicographic";
            }
        }
      EXPECT_NEAR(length, 0.01, 1e-15);
      double N[3];
      FEM::ElasticSolid<2>::face_shape_values(degree, dealii::Point<1>(0.3), N);
      EXPECT_NEAR(N[0] + N[1] + (degree == 2 ? N[2] : 0.), 1., 1e-15);
    }
  FEM::ElasticSolid<3> solid3(platen_material(2));
  build_platen(solid3, 1e-3);
  const auto s3 = solid3.contact_surface(FEM::PlatenBoundary::contact);
  EXPECT_EQ(s3.nodes_per_facet, 9u);
  double N[9];
  FEM::ElasticSolid<3>::face_shape_values(2, dealii::Point<2>(0.3, 0.8), N);
  double sum = 0.;
  for (const double v : N)
    sum += v;
  EXPECT_NEAR(sum, 1., 1e-15);
  EXPECT_THROW(solid3.contact_surface(7), dealii::ExceptionBase);
}

// A fixed particle pressed into the platen by an initial overlap delta0:
// (1) the first force is K_n delta0 with K_n = 2 t E_c (2D ball-facet rule);
// (2) after the damped platen has settled, F = K_n (delta0 - u_c) where u_c is
// the platen's deflection under the contact, and u_c equals C F with C the
// static compliance of the FE block at that point, computed independently by a
// static solve with a unit point force (ElasticSolid::add_point_force, which
// finds the cell by a point search). Combined: F = K_n delta0 / (1 + K_n C).
TEST(PlatenContact, SingleParticleForceAndPlatenDeflection)
{
  const double r = 0.5e-3, delta0 = 1e-6;
  const double x0 = 0.2e-3; // not on a node
  FEM::ElasticSolid<2> solid(platen_material(1));
  build_platen(solid, 0.5e-3);

  DEM::BondedAssembly<2> dem(dem_settings<2>(), {rock()});
  dem.particles.add(DEM::Vector<2>({x0, -r + delta0}), r, rock().density, thickness);
  dem.particles.fixed[0] = 1;
  dem.initialize();

  PlatenContact<2> contact(solid, FEM::PlatenBoundary::contact, 0., thickness, down2(), 0.2 * r);
  const double     k_n = 2. * thickness * rock().contact.contact_modulus;
  const double     dt  = 0.5 * solid.critical_time_step();

  solid.begin_step(dt);
  contact.add_forces(dem, dt);
  ASSERT_EQ(contact.contacts().size(), 1u);
  EXPECT_NEAR(-contact.contacts()[0].normal_force, k_n * delta0, 1e-9 * k_n * delta0);
  EXPECT_NEAR(dem.particles.force[0][1], -k_n * delta0, 1e-9 * k_n * delta0);
  solid.end_step();
  for (unsigned int step = 0; step < 6000; ++step)
    {
      std::fill(dem.particles.force.begin(), dem.particles.force.end(), DEM::Vector<2>());
      solid.begin_step(dt);
      contact.add_forces(dem, dt);
      solid.end_step();
    }
  const double F   = -contact.contacts()[0].normal_force;
  const double u_c = solid.displacement(dealii::Point<2>(x0, 0.))[1];
  EXPECT_NEAR(F, k_n * (delta0 - u_c), 1e-3 * F);

  // static compliance at the contact point (independent path: point search)
  FEM::ElasticSolid<2> reference(platen_material(1));
  build_platen(reference, 0.5e-3);
  dealii::Tensor<1, 2> unit;
  unit[1] = 1.;
  reference.add_point_force(dealii::Point<2>(x0, 0.), unit);
  reference.solve_static();
  const double C = reference.displacement(dealii::Point<2>(x0, 0.))[1];
  ASSERT_GT(C, 0.);
  EXPECT_NEAR(u_c, C * F, 2e-3 * u_c);
  EXPECT_NEAR(F, k_n * delta0 / (1. + k_n * C), 2e-3 * F);
  // the platen's deflection is a sizeable part of the overlap (not a trivial check)
  EXPECT_GT(u_c, 0.05 * delta0);
  std::cout << "  measured: K_n C = " << k_n * C << ", F / (K_n delta0) = " << F / (k_n * delta0)
            << ", u_c / (C F) - 1 = " << u_c / (C * F) - 1. << std::endl;
}

// Momentum balance: many particles with random positions (overlapping) and
// velocities on Q1 and Q2 facets in 2D and 3D; the forces on the particles plus
// the nodal forces on the platen sum to zero. The nodal forces are measured
// independently by a static solve with the back face fixed: the support
// reaction balances them, sum f_nodes = -R_back.
template <int dim>
void
check_momentum(const unsigned int degree)
{
  FEM::ElasticSolid<dim> solid(platen_material(degree));
  build_platen(solid, 1e-3);
  DEM::BondedAssembly<dim> dem(dem_settings<dim>(), {rock()});
  std::mt19937             rng(7);
  std::uniform_real_distribution<double> u(-1., 1.);
  const double                           r = 0.3e-3;
  for (unsigned int i = 0; i < 40; ++i)
    {
      DEM::Vector<dim> x;
      x[0] = 4e-3 * u(rng);
      x[1] = -r + 0.2 * r * (u(rng) + 0.5);
      if constexpr (dim == 3)
        x[2] = 1.5e-3 * u(rng);
      dem.particles.add(x, r * (1. + 0.2 * u(rng)), rock().density, thickness);
    }
  dem.initialize();
  for (std::size_t i = 0; i < dem.particles.size(); ++i)
    for (unsigned int d = 0; d < dim; ++d)
      dem.particles.velocity[i][d] = 0.1 * u(rng);
  std::fill(dem.particles.force.begin(), dem.particles.force.end(), DEM::Vector<dim>());
  dealii::Tensor<1, dim> down;
  down[1] = -1.;
  PlatenContact<dim> contact(solid, FEM::PlatenBoundary::contact, 0.5, thickness, down, 0.1 * r);
  contact.add_forces(dem, 1e-8);
  ASSERT_GT(contact.contacts().size(), 10u);
  dealii::Tensor<1, dim> on_particles;
  for (const auto &f : dem.particles.force)
    on_particles += f;
  solid.solve_static();
  const auto reaction = solid.driven_reaction(FEM::PlatenBoundary::back);
  const auto residual = on_particles - reaction; // particles + nodes = on_particles + (-reaction)
  EXPECT_LT(residual.norm(), 1e-8 * on_particles.norm()) << "dim " << dim << " degree " << degree;
  std::cout << "  measured (" << dim << "D Q" << degree << ", " << contact.contacts().size()
            << " contacts): |sum F_particles + sum F_nodes| / |sum F_particles| = "
            << residual.norm() / on_particles.norm() << std::endl;
  EXPECT_LT((on_particles + contact.force_on_platen()).norm(), 1e-12 * on_particles.norm());
}

TEST(PlatenContact, MomentumBalance2DQ1)
{
  check_momentum<2>(1);
}
TEST(PlatenContact, MomentumBalance2DQ2)
{
  check_momentum<2>(2);
}
TEST(PlatenContact, MomentumBalance3DQ1)
{
  check_momentum<3>(1);
}

// Friction: a particle with a fixed overlap moved along the face. While it
// sticks, |F_s| = K_s s for the total slide s, also after it has passed onto
// the next facet (the history is carried over); once K_s s > mu |F_n| it
// slides with |F_s| = mu |F_n|, and the slip work is mu |F_n| times the slip.
TEST(PlatenContact, FrictionAndHistoryAcrossFacets)
{
  const double r = 0.5e-3, delta = 2e-6, mu = 0.4;
  FEM::ElasticSolid<2> solid(platen_material(1));
  build_platen(solid, 0.5e-3);
  DEM::BondedAssembly<2> dem(dem_settings<2>(), {rock()});
  const double           x_start = 0.4995e-3; // 0.5 um before the node at 0.5 mm
  dem.particles.add(DEM::Vector<2>({x_start, -r + delta}), r, rock().density, thickness);
  dem.initialize();
  PlatenContact<2> contact(solid, FEM::PlatenBoundary::contact, mu, thickness, down2(), 0.2 * r);
  const double     k_n = 2. * thickness * rock().contact.contact_modulus, k_s = k_n / 2.5;
  const double     F_n = k_n * delta;
  const double     dt = 1e-8, v = 0.2; // slide per step 2e-9 m
  const double     s_stick = mu * F_n / k_s;
  unsigned int     first_facet = 0;
  double           s = 0.;
  bool             crossed = false, crossed_sticking = false;
  for (unsigned int step = 0; step < 2000; ++step)
    {
      dem.particles.velocity[0][0] = v;
      dem.particles.position[0][0] += v * dt;
      s += v * dt;
      dem.particles.force[0] = DEM::Vector<2>();
      contact.add_forces(dem, dt);
      ASSERT_EQ(contact.contacts().size(), 1u);
      const auto &c = contact.contacts()[0];
      if (step == 0)
        first_facet = c.facet;
      crossed = crossed || c.facet != first_facet;
      crossed_sticking = crossed_sticking || (c.facet != first_facet && s < 0.99 * s_stick);
      EXPECT_NEAR(-c.normal_force, F_n, 1e-9 * F_n);
      // the particle moves +x relative to the platen: friction on it points -x
      if (s < 0.99 * s_stick)
        {
          EXPECT_NEAR(dem.particles.force[0][0], -k_s * s, 1e-9 * k_s * s) << "step " << step;
        }
      else if (s > 1.01 * s_stick)
        {
          EXPECT_NEAR(dem.particles.force[0][0], -mu * F_n, 1e-9 * F_n) << "step " << step;
        }
    }
  // the stick phase (s_stick = 2.5 mu delta = 2 um) extends past the node at 0.5 mm
  EXPECT_TRUE(crossed_sticking);
  const double slip = s - s_stick;
  EXPECT_NEAR(contact.friction_dissipation(), mu * F_n * slip, 2e-3 * mu * F_n * slip);
}

// The gmsh platens of meshes/ (2D and 3D, flat and jaw): read with their
// physical groups as boundary ids, contact facets found, the contact face's
// point on the axis at y = 0 (the local frame) and, for the jaws, every contact
// vertex on the arc of radius R_j = 1.5 R = 37.5 mm about (0, -R_j).
template <int dim>
void
check_gmsh_platen(const std::string &name, const bool jaw)
{
  FEM::ElasticSolid<dim> solid(platen_material(1));
  const std::string      file = std::string(CARNEIRO_SOURCE_DIR) + "/meshes/" + name + ".msh";
  FEM::read_platen_mesh<dim>(solid.triangulation(), file, "Platens/FE/Mesh file", 1, 2);
  solid.drive_boundary(2, dealii::Tensor<1, dim>(), 0.);
  solid.setup();
  const auto s = solid.contact_surface(1);
  ASSERT_GT(s.n_facets(), 10u) << name;
  const double Rj = 1.5 * 0.025;
  double       y_axis = 1e300, worst_arc = 0.;
  for (const auto &x : s.reference_position)
    {
      if (std::abs(x[0]) < 1e-9)
        y_axis = std::min(y_axis, x[1]);
      EXPECT_LE(x[1], 1e-12) << name << ": the contact face rises above its point on the axis";
      if (jaw)
        worst_arc = std::max(worst_arc, std::abs(std::hypot(x[0], x[1] + Rj) - Rj));
    }
  EXPECT_NEAR(y_axis, 0., 1e-12) << name;
  EXPECT_LT(worst_arc, 1e-9) << name;
}

TEST(PlatenContact, GmshPlatenMeshes)
{
  check_gmsh_platen<2>("flat_platen_2d", false);
  check_gmsh_platen<2>("jaw_platen_2d", true);
  check_gmsh_platen<3>("flat_platen_3d", false);
  check_gmsh_platen<3>("jaw_platen_3d", true);
}

// A missing mesh file and a mesh without the named boundary id stop with a
// message naming the entry and the file (and the ids the mesh has).
TEST(PlatenContact, BadMeshFileNamesEntryAndFile)
{
  FEM::ElasticSolid<2> solid(platen_material(1));
  try
    {
      FEM::read_platen_mesh<2>(solid.triangulation(), "/no/such/platen.msh", "Platens/FE/Mesh file", 1, 2);
      FAIL() << "no exception";
    }
  catch (const dealii::ExceptionBase &e)
    {
      const std::string what = e.what();
      EXPECT_NE(what.find("Platens/FE/Mesh file"), std::string::npos) << what;
      EXPECT_NE(what.find("/no/such/platen.msh"), std::string::npos) << what;
    }
  FEM::ElasticSolid<2> other(platen_material(1));
  const std::string    file = std::string(CARNEIRO_SOURCE_DIR) + "/meshes/flat_platen_2d.msh";
  try
    {
      FEM::read_platen_mesh<2>(other.triangulation(), file, "Platens/FE/Mesh file", 7, 2);
      FAIL() << "no exception";
    }
  catch (const dealii::ExceptionBase &e)
    {
      const std::string what = e.what();
      EXPECT_NE(what.find("contact id 7"), std::string::npos) << what;
      EXPECT_NE(what.find("Contact boundary id"), std::string::npos) << what;
    }
}


// ---------------------------------------------------------------------------
// Particles on an FE platen under mpirun (fem/elastic_solid.h "MPI"): the DEM
// is replicated and every rank evaluates every contact facet, so a coupled run
// on MPI_COMM_WORLD must follow the same run on MPI_COMM_SELF (serial) up to
// the order of the sums over the ranks. On one rank both paths are serial
// (equal numbers); ctest also runs these tests under `mpirun -np 2`
// (coupling_tests_np2).
namespace
{
  /** A platen, particles overlapping its face, and their contact, on @p communicator. */
  template <int dim>
  struct Coupled
  {
    explicit Coupled(const MPI_Comm communicator)
    {
      FEM::ElasticSolidParameters p;
      p.youngs_modulus = 30e9;
      p.poisson_ratio  = 0.25;
      p.density        = 2650.;
      p.plane_model    = FEM::Analytical::PlaneModel::plane_stress;
      p.thickness      = thickness;
      solid            = std::make_unique<FEM::ElasticSolid<dim>>(p, communicator);
      FEM::PlatenMeshParameters m;
      m.width           = 0.01;
      m.height          = 0.004;
      m.thickness       = 0.004;
      m.contact_size    = 0.5e-3;
      m.max_size        = 2e-3;
      m.fine_half_width = 0.003;
      FEM::make_platen<dim>(solid->triangulation(), m);
      dealii::Tensor<1, dim> up;
      up[1] = -0.02; // m/s: the back face pushes the platen onto the particles (below it)
      solid->drive_boundary(FEM::PlatenBoundary::back, up, 1e-6);
      solid->setup();
      solid->initialize_dynamics();

      typename DEM::BondedAssembly<dim>::Settings s;
      s.thickness     = thickness;
      s.local_damping = 0.;
      dem             = std::make_unique<DEM::BondedAssembly<dim>>(s, std::vector<DEM::Material>{rock()});
      // a row (2D) or a grid (3D) of particles 0.7 mm apart, r <= 0.33 mm, each
      // overlapping the face by up to 0.1 r and moving at random
      std::mt19937                           rng(11);
      std::uniform_real_distribution<double> u(-1., 1.);
      const double                           r = 0.3e-3;
      for (unsigned int i = 0; i < 12; ++i)
        for (unsigned int j = 0; j < (dim == 2 ? 1 : 4); ++j)
          {
            DEM::Vector<dim> x;
            x[0] = -3.85e-3 + 0.7e-3 * i;
            x[1] = -r + 0.05 * r * (u(rng) + 1.);
            if constexpr (dim == 3)
              x[2] = -1.05e-3 + 0.7e-3 * j;
            dem->particles.add(x, r * (1. + 0.1 * u(rng)), rock().density, thickness);
          }
      dem->initialize();
      for (std::size_t i = 0; i < dem->particles.size(); ++i)
        for (unsigned int d = 0; d < dim; ++d)
          dem->particles.velocity[i][d] = 0.05 * u(rng);
      dealii::Tensor<1, dim> down;
      down[1] = -1.;
      contact = std::make_unique<Coupling::PlatenContact<dim>>(*solid, FEM::PlatenBoundary::contact, 0.5, thickness,
                                                                down, 0.1 * r);
    }

    /** One coupled step as in coupling/fe_platens.cc. */
    void
    step()
    {
      dem->begin_step();
      const double dt = dem->time_step();
      solid->begin_step(dt);
      contact->add_forces(*dem, dt);
      solid->end_step();
      dem->end_step();
    }

    std::unique_ptr<FEM::ElasticSolid<dim>>         solid;
    std::unique_ptr<DEM::BondedAssembly<dim>>       dem;
    std::unique_ptr<Coupling::PlatenContact<dim>>   contact;
  };

  template <int dim>
  void
  coupled_run_matches_the_serial_one()
  {
    Coupled<dim> distributed(MPI_COMM_WORLD), serial(MPI_COMM_SELF);
    // the coupled step of coupling/fe_platens.cc: the DEM's, capped by the FE and contact bounds
    double limit = std::numeric_limits<double>::infinity();
    for (auto *c : {&distributed, &serial})
      {
        const double f_s = 0.8; // DEM::BondedAssembly's default safety factor
        limit = std::min({limit, f_s * c->solid->critical_time_step(),
                          c->contact->critical_time_step(*c->dem, c->dem->stable_time_step(), f_s)});
      }
    for (auto *c : {&distributed, &serial})
      c->dem->set_time_step_limit(limit);
    ASSERT_EQ(distributed.contact->surface().n_facets(), serial.contact->surface().n_facets());
    std::size_t max_contacts = 0;
    double      df = 0., f = 0.; // contact force on the particles, per step
    for (unsigned int k = 0; k < 400; ++k)
      {
        distributed.step();
        serial.step();
        ASSERT_EQ(distributed.contact->contacts().size(), serial.contact->contacts().size()) << "step " << k;
        max_contacts = std::max(max_contacts, serial.contact->contacts().size());
        df = std::max(df, (distributed.contact->force_on_particles() - serial.contact->force_on_particles()).norm());
        f  = std::max(f, serial.contact->force_on_particles().norm());
      }
    EXPECT_GT(max_contacts, 5u);
    // particles: positions relative to their motion, velocities
    const auto &P = distributed.dem->particles, &Q = serial.dem->particles;
    double      dx = 0., dv = 0., v = 0.;
    for (std::size_t i = 0; i < Q.size(); ++i)
      {
        dx = std::max(dx, (P.position[i] - Q.position[i]).norm());
        dv = std::max(dv, (P.velocity[i] - Q.velocity[i]).norm());
        v  = std::max(v, Q.velocity[i].norm());
      }
    ASSERT_GT(v, 0.);
    ASSERT_GT(f, 0.);
    const double travel = v * distributed.dem->time();
    EXPECT_LT(dx, 1e-9 * travel);
    EXPECT_LT(dv, 1e-9 * v);
    EXPECT_LT(df, 1e-9 * f);
    // the platen: support reaction and energies
    const auto ra = distributed.solid->driven_reaction(FEM::PlatenBoundary::back),
               rb = serial.solid->driven_reaction(FEM::PlatenBoundary::back);
    EXPECT_LT((ra - rb).norm(), 1e-9 * rb.norm());
    EXPECT_NEAR(distributed.contact->work_on_platen(), serial.contact->work_on_platen(),
                1e-9 * std::abs(serial.contact->work_on_platen()));
    EXPECT_NEAR(distributed.solid->energy_balance().strain, serial.solid->energy_balance().strain,
                1e-9 * serial.solid->energy_balance().strain);
  }
} // namespace

TEST(PlatenContactRanks, CoupledRunMatchesTheSerialOne2D)
{
  coupled_run_matches_the_serial_one<2>();
}

TEST(PlatenContactRanks, CoupledRunMatchesTheSerialOne3D)
{
  coupled_run_matches_the_serial_one<3>();
}
