// The 3D hybrid cylinder (coupling/hybrid_setup.h with dim = 3): a bonded
// cylinder of spheres (axis z, |z| <= t/2) cut down to the DEM band and the
// crushed zones of DemRegion, a 3D elastic FE far field of the whole cylinder
// (make_disk<3> refined in its plane and extruded, centred on the packing)
// weighted by 1 - alpha, and the bridging zone, for both constraint types.
//
// Specimen: D = 16 mm, t = 4 mm (about four particle layers), R in
// [0.4, 0.66] mm (mean diameter ~1.1 mm), band 4 mm, overlap 3.5 mm, crushed
// zones of 2 mm, far field with two in-plane refinements (rim cells of
// pi R / 8 = 3.1 mm, one cell layer through the thickness).
#include <coupling/dem_region.h>
#include <coupling/hybrid_setup.h>

#include <dem/packing.h>
#include <fem/meshes.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <memory>

using namespace Coupling;

namespace
{
  constexpr double mm        = 1e-3;
  constexpr double diameter  = 16. * mm;
  constexpr double thickness = 4. * mm;
  constexpr double density   = 2650.;

  DEM::Material
  rock()
  {
    DEM::Material m;
    m.density      = density;
    m.bond.modulus = m.contact.contact_modulus = 20e9;
    m.bond.tensile_strength = m.bond.shear_strength = 1e12; // elastic
    m.contact.friction                             = 0.5;
    return m;
  }

  HybridParameters
  band(const BridgingConstraint type)
  {
    HybridParameters h;
    h.region.shape         = DemRegion::Shape::band;
    h.region.ramp          = DemRegion::Ramp::cubic;
    h.region.band_width    = 4. * mm;
    h.region.zone_radius   = 2. * mm;
    h.region.overlap_width = 3.5 * mm;
    h.constraint           = type;
    h.refinements          = 2;
    return h;
  }

  /** The hybrid cylinder: the cut assembly (stable address: the zone keeps a
   *  reference) and the far field with its bridging zone. */
  struct Cylinder
  {
    std::unique_ptr<DEM::BondedAssembly<3>> dem;
    HybridFarField<3>                       far;
    double                                  porosity = 0.;
  };

  /** The whole bonded cylinder (generated once, copied by each test). */
  struct Genesis
  {
    DEM::BondedAssembly<3> dem;
    double                 porosity = 0.;
  };

  const Genesis &
  genesis()
  {
    static const Genesis g = [] {
      DEM::BondedAssembly<3>::Settings s; // genesis with the default local damping
      Genesis                          r{DEM::BondedAssembly<3>(s, std::vector<DEM::Material>{rock()}), 0.};
      DEM::PackingParameters           p;
      p.diameter   = diameter;
      p.thickness  = thickness;
      p.min_radius = 0.4e-3;
      p.porosity   = 0.40;
      p.seed       = 3;
      r.porosity   = DEM::generate_packing<3>(p, r.dem).porosity;
      return r;
    }();
    return g;
  }

  constexpr int relaxation_steps = 2000;

  /** The hybrid cylinder, optionally relaxed with local damping after the cut
   *  (the cut releases part of the genesis prestress), then undamped. */
  Cylinder
  make_cylinder(const BridgingConstraint type, const bool relax)
  {
    Cylinder c;
    c.dem      = std::make_unique<DEM::BondedAssembly<3>>(genesis().dem);
    c.porosity = genesis().porosity;
    // conservation and the null space of the constraints do not depend on the
    // far field's constants: skip the calibration (too thin a cylinder for it
    // anyway; the scene measures on a thicker one, BrazilianScene) and use
    // round values of the order of those measured on such packings
    HybridSetupRecord given;
    given.measured.youngs_modulus = 10e9;
    given.measured.poisson_ratio  = 0.2;
    given.n_particles_all         = c.dem->particles.size();
    for (std::size_t i = 0; i < c.dem->particles.size(); ++i)
      given.mean_particle_diameter += 2. * c.dem->particles.radius[i] / c.dem->particles.size();
    FEM::DiskMeshParameters mesh; // as HybridDisk: no arc refinement, no hanging nodes
    mesh.half_angle           = M_PI / 4.;
    mesh.min_elements_per_arc = 1;
    c.far = make_hybrid_far_field<3>(band(type), *c.dem, diameter, thickness, c.porosity, 0., mesh, {}, nullptr,
                                     &given);
    if (relax)
      for (int k = 0; k < relaxation_steps; ++k)
        c.far.zone->step();
    c.dem->set_local_damping(0.);
    return c;
  }

  /** The initial velocity field of the energy test, m/s. */
  dealii::Tensor<1, 3>
  smooth_field(const dealii::Point<3> &x)
  {
    constexpr double     v0 = 0.01;
    dealii::Tensor<1, 3> r;
    r[0] = v0 * std::sin(2. * M_PI * x[0] / diameter);
    r[1] = 0.3 * v0 * std::cos(M_PI * x[1] / diameter);
    r[2] = 0.2 * v0 * std::sin(M_PI * x[2] / thickness);
    return r;
  }

  /** Every FE DoF with its support point and component. */
  std::vector<FEM::ElasticSolid<3>::SupportDof>
  all_dofs(const FEM::ElasticSolid<3> &fe)
  {
    return fe.dofs_in_region([](const dealii::Point<3> &) { return true; });
  }

  /** Set the velocities of all particles (translation part as angular
   *  velocity @p spin) and FE DoFs from @p v. */
  template <typename Field>
  void
  set_velocities(Cylinder &c, const Field &v, const DEM::Vector<3> &spin)
  {
    auto &P = c.dem->particles;
    for (std::size_t i = 0; i < P.size(); ++i)
      {
        const auto w = v(dealii::Point<3>(P.position[i]));
        for (int d = 0; d < 3; ++d)
          P.velocity[i][d] = w[d];
        P.angular_velocity[i] = spin;
      }
    auto                                         &fe = *c.far.solid;
    std::vector<dealii::types::global_dof_index> index;
    std::vector<double>                          value;
    for (const auto &d : all_dofs(fe))
      index.push_back(d.dof);
    std::vector<double> now(index.size());
    fe.read_velocities(index, now);
    std::size_t k = 0;
    for (const auto &d : all_dofs(fe))
      value.push_back(v(d.point)[d.component] - now[k++]);
    fe.add_to_velocities(index, value);
  }

  /** Total linear momentum of the coupled system (weighted masses), kg m/s. */
  dealii::Tensor<1, 3>
  momentum(const Cylinder &c)
  {
    dealii::Tensor<1, 3> p;
    const auto          &P = c.dem->particles;
    for (std::size_t i = 0; i < P.size(); ++i)
      for (int d = 0; d < 3; ++d)
        p[d] += P.mass[i] * P.velocity[i][d];
    const auto                                  &fe   = *c.far.solid;
    const auto                                   dofs = all_dofs(fe);
    const std::vector<double>                    mass = fe.lumped_mass();
    std::vector<dealii::types::global_dof_index> index;
    for (const auto &d : dofs)
      index.push_back(d.dof);
    std::vector<double> v(index.size());
    fe.read_velocities(index, v);
    for (std::size_t k = 0; k < dofs.size(); ++k)
      p[dofs[k].component] += mass[dofs[k].dof] * v[k];
    return p;
  }
} // namespace

// The 3D region is the extrusion of the 2D one: alpha and the advice do not
// depend on z; the band is the slab |x| <= w/2 and the crushed zones are
// cylinders of axis z around (0, +-D/2).
TEST(HybridCylinder3D, RegionIsTheExtrusionOfThe2DOne)
{
  DemRegion r     = band(BridgingConstraint::weak).region;
  r.disk_diameter = diameter;
  for (const double x : {0., 1.5, 2.5, 3.7, 5., 6.})
    for (const double y : {-8., -6.5, -3., 0., 5., 7.9})
      {
        const dealii::Point<2> p2(x * mm, y * mm);
        for (const double z : {-2., -0.3, 1.9})
          {
            const dealii::Point<3> p3(x * mm, y * mm, z * mm);
            EXPECT_EQ(r.alpha(p3), r.alpha(p2)) << p3;
            EXPECT_EQ(r.has_particles(p3), r.has_particles(p2)) << p3;
            EXPECT_EQ(r.advice(p3), r.advice(p2)) << p3;
          }
      }
  // a crushed-zone cylinder: 3 mm from the top contact line at any z lies in
  // the overlap (2 mm zone + 3.5 mm ramp), 6 mm from it outside
  EXPECT_GT(r.alpha(dealii::Point<3>(3. * mm, 8. * mm, 1.9 * mm)), 0.);
  EXPECT_LT(r.alpha(dealii::Point<3>(3. * mm, 8. * mm, 1.9 * mm)), 1.);
  EXPECT_EQ(r.alpha(dealii::Point<3>(6. * mm, 8. * mm, -1.9 * mm)), 0.);
}

// make_disk<3> with z_min and in-plane refinement: the cylinder |z| <= t/2 of
// the packing with n_slices cell layers whatever the refinement, the mesh
// volume that of the inscribed 4 2^r-gon times t (Q1 cells with straight
// edges, vertices on the rim): the lumped mass sums to rho V.
TEST(HybridCylinder3D, InPlaneRefinedCylinderMesh)
{
  FEM::ElasticSolidParameters fp;
  fp.density = density;
  FEM::ElasticSolid<3>    fe(fp, MPI_COMM_WORLD);
  FEM::DiskMeshParameters m;
  m.radius               = 0.5 * diameter;
  m.thickness            = thickness;
  m.z_min                = -0.5 * thickness;
  m.in_plane_refinement  = true;
  m.n_global_refinements = 2;
  m.n_slices             = 1;
  m.half_angle           = M_PI / 4.;
  m.min_elements_per_arc = 1;
  FEM::make_disk<3>(fe.triangulation(), m);
  fe.setup();
  fe.initialize_dynamics();
  std::map<long, int> levels; // distinct z of the DoF points, in 1e-9 m
  double              mass_x = 0.;
  const auto          mass   = fe.lumped_mass();
  for (const auto &d : all_dofs(fe))
    {
      levels[std::lround(d.point[2] * 1e9)] = 1;
      if (d.component == 0)
        mass_x += mass[d.dof];
    }
  ASSERT_EQ(levels.size(), 2u);
  EXPECT_EQ(levels.begin()->first, std::lround(-0.5 * thickness * 1e9));
  EXPECT_EQ(levels.rbegin()->first, std::lround(0.5 * thickness * 1e9));
  const double R = 0.5 * diameter, n = 16.;
  const double V = 0.5 * n * R * R * std::sin(2. * M_PI / n) * thickness;
  EXPECT_NEAR(mass_x, density * V, 1e-10 * density * V);
}

// Rigid-body and uniform-strain velocities satisfy both constraint types
// exactly (trilinear shape functions reproduce affine fields and sum to one),
// so the projection leaves them unchanged: no constraint force.  From a
// uniform velocity the total momentum of the coupled system (weighted
// particle masses + weighted lumped FE masses) is conserved over 500 steps
// (pair forces and the multiplier corrections are momentum-free).  The
// weighted mass is printed next to rho (1 - n) V: it exceeds it by ~5 %
// because a particle's weight is raised to the largest weight of its bonds
// (DEM::BondedAssembly::set_bridging_weights) and floored in the overlap.
TEST(HybridCylinder3D, AffineVelocitiesAreNotConstrainedAndMomentumIsConserved)
{
  for (const auto type : {BridgingConstraint::weak, BridgingConstraint::strong})
    {
      auto         c  = make_cylinder(type, false); // reference state: G is assembled there
      const double v0 = 0.01; // m/s
      const double w0 = v0 / diameter;
      auto         affine = [&](const dealii::Point<3> &x) {
        dealii::Tensor<1, 3> r;
        r[0] = 0.3 * v0 - w0 * x[1] + 0.2 * w0 * x[0];   // translation, spin about z, strain rate
        r[1] = -0.5 * v0 + w0 * x[0] + 0.1 * w0 * x[2];
        r[2] = 0.7 * v0 + 0.4 * w0 * x[1] - 0.3 * w0 * x[2];
        return r;
      };
      set_velocities(c, affine, DEM::Vector<3>());
      auto &zone = *c.far.zone;
      EXPECT_LT(zone.velocity_mismatch(), 1e-12);
      auto &P = c.dem->particles;
      const auto before = P.velocity;
      zone.project_velocities();
      double worst = 0.;
      for (std::size_t i = 0; i < P.size(); ++i)
        for (int d = 0; d < 3; ++d)
          worst = std::max(worst, std::abs(P.velocity[i][d] - before[i][d]));
      EXPECT_LT(worst, 1e-10 * v0);

      // uniform velocity: momentum conservation
      DEM::Vector<3> u;
      u[0] = 0.3 * v0;
      u[1] = -0.5 * v0;
      u[2] = 0.7 * v0;
      set_velocities(c, [&](const dealii::Point<3> &) {
        dealii::Tensor<1, 3> r;
        for (int d = 0; d < 3; ++d)
          r[d] = u[d];
        return r;
      }, DEM::Vector<3>());
      const auto   p0 = momentum(c);
      double       total_mass = 0.;
      for (std::size_t i = 0; i < P.size(); ++i)
        total_mass += P.mass[i];
      {
        const auto mass = c.far.solid->lumped_mass();
        for (const auto &d : all_dofs(*c.far.solid))
          if (d.component == 0)
            total_mass += mass[d.dof];
      }
      const double cylinder_mass = density * (1. - c.porosity) * M_PI * 0.25 * diameter * diameter * thickness;
      for (int d = 0; d < 3; ++d)
        EXPECT_NEAR(p0[d], total_mass * u[d], 1e-12 * total_mass * v0);
      for (int k = 0; k < 500; ++k)
        zone.step();
      const auto p1 = momentum(c);
      std::printf("%s: %zu particles (%zu in the overlap), %zu multipliers, %zu FE DoFs; "
                  "weighted mass %.4g of %.4g kg; |p1 - p0| / |p0| = %.3g after 500 steps\n",
                  type == BridgingConstraint::weak ? "weak" : "strong", P.size(), zone.n_overlap_particles(),
                  zone.n_multipliers(), static_cast<std::size_t>(c.far.solid->n_dofs()), total_mass, cylinder_mass,
                  (p1 - p0).norm() / p0.norm());
      EXPECT_LT((p1 - p0).norm(), 1e-10 * p0.norm());
      EXPECT_LT(zone.velocity_mismatch(), 1e-10);
    }
}

// Energy: with damping off, the total energy of the coupled 3D system
// (weighted DEM kinetic + stored, weighted FE kinetic + strain, plus what
// friction dissipates; free cylinder: no boundary work) over 1e4 steps at a
// tenth of the stable step from a smooth initial velocity field, for both
// constraint types.  The drift is measured against the kinetic energy put in
// (K0), the energy that moves: E0 is dominated by the genesis prestress,
// which no step changes (issue 12: a bound relative to E0 hid errors several
// times larger).  Bound, from a second method run beside it: the whole
// bonded cylinder alone (no far field; the same relaxation, field and step)
// drifts by the explicit scheme's own error, which the coupling cannot
// remove; the coupled cylinder holds the same particles (weights <= 1) and
// a far field whose smooth-field error is far smaller, so it may drift at
// most twice as much.  Measured: cylinder alone 2.1e-4 K0 (K0/E0 = 0.10),
// coupled 1.4e-4 (weak) and 1.1e-4 (strong) K0 (K0/E0 = 0.18).  Before the 3D bond fixes (twist stored with the
// bending stiffness, twist split about the new bond axis; dem/bond_law.h
// rotate_bond_history) the 3D DEM alone drifted 3.3e-4 of E0 over 4000
// steps.  Cost: about 20 s run alone, a third of it the genesis that the
// suite shares.
TEST(HybridCylinder3D, EnergyIsConservedWithoutDamping)
{
  const int n = 10000, every = 200;
  double    dem_alone = 0.;
  {
    DEM::BondedAssembly<3> a(genesis().dem);
    for (int k = 0; k < relaxation_steps; ++k)
      a.step();
    a.set_local_damping(0.);
    for (std::size_t i = 0; i < a.particles.size(); ++i)
      {
        const auto w = smooth_field(dealii::Point<3>(a.particles.position[i]));
        for (int d = 0; d < 3; ++d)
          a.particles.velocity[i][d] = w[d];
        a.particles.angular_velocity[i] = DEM::Vector<3>();
      }
    a.set_time_step(0.1 * a.stable_time_step());
    a.reset_energy_accounting();
    const auto   e  = a.energy();
    const double k0 = e.kinetic, e0 = e.initial;
    ASSERT_GT(k0, 0.);
    for (int k = 0; k < n; ++k)
      {
        a.step();
        if (k % every == every - 1)
          {
            const auto b = a.energy();
            dem_alone    = std::max(dem_alone, std::abs(b.kinetic + b.stored_contacts + b.stored_bonds +
                                                     b.total_dissipated() - e0) / k0);
          }
      }
    std::printf("whole cylinder alone: K0/E0 = %.3g, max |E - E0| / K0 = %.3g\n", k0 / e0, dem_alone);
    EXPECT_LT(dem_alone, 1e-2); // the scheme's own drift at a tenth of the stable step
  }
  for (const auto type : {BridgingConstraint::weak, BridgingConstraint::strong})
    {
      auto c = make_cylinder(type, true);
      set_velocities(c, smooth_field, DEM::Vector<3>());
      auto &zone = *c.far.zone;
      zone.project_velocities();
      EXPECT_LT(zone.velocity_mismatch(), 1e-12);
      // a tenth of the stable step, as in 2D
      c.dem->set_time_step(0.1 * c.dem->stable_time_step());
      c.dem->reset_energy_accounting();
      const double e0 = zone.total_energy();
      const double k0 = c.dem->energy().kinetic + c.far.solid->kinetic_energy(); // weighted, as in E0
      ASSERT_GT(k0, 0.);
      double max_dev = 0.;
      for (int k = 0; k < n; ++k)
        {
          zone.step();
          if (k % every == every - 1)
            max_dev = std::max(max_dev, std::abs(zone.total_energy() + zone.dissipated_energy() - e0) / k0);
        }
      std::printf("%s: %zu overlap particles, %zu multipliers (%zu dependent dropped), K0/E0 = %.3g, "
                  "max |E - E0| / K0 = %.3g over %d steps (cylinder alone %.3g)\n",
                  type == BridgingConstraint::weak ? "weak" : "strong", zone.n_overlap_particles(),
                  zone.n_multipliers(), zone.n_redundant_multipliers(), k0 / e0, max_dev, n, dem_alone);
      EXPECT_LT(max_dev, 2. * dem_alone);
      EXPECT_LT(zone.velocity_mismatch(), 1e-10);
      EXPECT_LT(zone.displacement_mismatch(), 1e-10);
    }
}
