// The bridging zone (coupling/bridging_zone.h): a 2D strip with a DEM core,
// two linear-ramp overlaps and an FE far field on both sides.
//
//   FE only | overlap | DEM only | overlap | FE only
//   0      18        24         36        42       60 mm   (height 10 mm)
//
// The packing has mean particle diameter ~1.07 mm (R in [0.4, 0.66] mm), so
// each overlap is ~5.6 diameters wide and the FE cells (2 mm) hold ~3
// particles each.  The FE constants are those of the packing, measured
// here by a uniaxial-stress test on the same packing (grips at both ends,
// free sides): E = sigma_xx / eps_xx, nu = -eps_yy / eps_xx, plane stress
// with the packing's bulk density.
#include <coupling/bridging_zone.h>
#include <dem/bond_law.h>
#include <dem/packing.h>
#include <fem/meshes.h>

#include <deal.II/base/mpi.h>

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <tuple>

using namespace Coupling;

namespace
{
  constexpr double mm        = 1e-3;
  constexpr double thickness = 0.01;
  constexpr double length = 60. * mm, height = 10. * mm;
  constexpr double dem_lo = 18. * mm, core_lo = 24. * mm, core_hi = 36. * mm, dem_hi = 42. * mm;

  DEM::Material
  material()
  {
    DEM::Material m;
    m.density                 = 2650.;
    m.contact.contact_modulus = 10e9;
    m.contact.friction        = 0.5;
    m.bond.modulus            = 20e9;
    m.bond.tensile_strength   = 1e12; // elastic
    m.bond.shear_strength     = 1e12;
    return m;
  }

  /** A bonded packing of the box [x_lo, x_hi] x [0, h]. */
  DEM::BondedAssembly<2>
  packing(const double damping, const double x_lo = dem_lo, const double x_hi = dem_hi, const double h = height,
          const unsigned int seed = 11)
  {
    DEM::BondedAssembly<2>::Settings s;
    s.thickness     = thickness;
    s.local_damping = damping;
    DEM::BondedAssembly<2> a(s, {material()});
    DEM::PackingParameters p;
    p.shape       = DEM::PackingParameters::Shape::box;
    p.box_size[0] = x_hi - x_lo;
    p.box_size[1] = h;
    p.thickness   = thickness;
    p.min_radius  = 0.4e-3;
    p.porosity    = 0.17;
    p.seed        = seed;
    DEM::generate_packing<2>(p, a);
    for (auto &x : a.particles.position)
      x[0] += x_lo;
    a.initialize();
    return a;
  }

  /** Least-squares displacement gradient of the particles selected by @p pick. */
  template <typename Pick>
  dealii::Tensor<2, 2>
  fit_gradient(const DEM::BondedAssembly<2> &a, const std::vector<DEM::Vector<2>> &X, Pick pick)
  {
    // u = c + H (X - X_mean): normal equations per component
    DEM::Vector<2> mean;
    std::size_t    n = 0;
    for (std::size_t i = 0; i < X.size(); ++i)
      if (pick(X[i]))
        {
          mean += X[i];
          ++n;
        }
    mean /= n;
    dealii::Tensor<2, 2> A, B; // A = sum dX dX^T, B = sum u dX^T
    for (std::size_t i = 0; i < X.size(); ++i)
      if (pick(X[i]))
        {
          const DEM::Vector<2> dX = X[i] - mean;
          const DEM::Vector<2> u  = a.particles.position[i] - X[i];
          A += dealii::outer_product(dX, dX);
          B += dealii::outer_product(u, dX);
        }
    return B * dealii::invert(A);
  }

  struct Constants
  {
    double E, nu, density;
  };

  /** Uniaxial-stress calibration of the packing (see the file comment). */
  Constants
  measure_constants(const unsigned int seed)
  {
    auto         a   = packing(0.7, dem_lo, dem_hi, height, seed);
    const double eps = 1e-5; // the strain of the patch test: contacts with
                             // prestress make the packing slightly nonlinear
    const double                grip = 2. * mm;
    const double                xc   = 0.5 * (dem_lo + dem_hi);
    std::vector<DEM::Vector<2>> X    = a.particles.position;
    DEM::Vector<2>              c;
    c[0] = xc;
    c[1] = 0.5 * height;
    // the packing keeps a self-equilibrated stress from the genesis: use
    // increments
    const auto sigma0 = a.average_stress(c, 3.5 * mm);
    // the bond law is incremental: the grips must move (velocity), not jump
    const int    n_load = 2000, n_relax = 6000;
    const double dt = a.time_step();
    for (std::size_t i = 0; i < X.size(); ++i)
      if (X[i][0] < dem_lo + grip || X[i][0] > dem_hi - grip)
        {
          a.particles.fixed[i]       = 1;
          a.particles.velocity[i][0] = eps * (X[i][0] - xc) / (n_load * dt);
        }
    for (int k = 0; k < n_load; ++k)
      a.step();
    for (std::size_t i = 0; i < X.size(); ++i)
      if (a.particles.fixed[i])
        a.particles.velocity[i] = DEM::Vector<2>();
    for (int k = 0; k < n_relax; ++k)
      a.step();
    const auto H     = fit_gradient(a, X, [&](const DEM::Vector<2> &x) {
      return std::abs(x[0] - xc) < 6. * mm && x[1] > 1.5 * mm && x[1] < height - 1.5 * mm;
    });
    const auto sigma = a.average_stress(c, 3.5 * mm) - sigma0;
    std::printf("calibration: eps_xx = %.4g (grips %.4g), sigma_xx = %.4g Pa, "
                "sigma_yy = %.4g Pa\n",
                H[0][0], eps, sigma[0][0], sigma[1][1]);
    double mass = 0.;
    for (const double m : a.particles.mass)
      mass += m;
    return {sigma[0][0] / H[0][0], -H[1][1] / H[0][0], mass / ((dem_hi - dem_lo) * height * thickness)};
  }

  const Constants &
  constants(const unsigned int seed = 11)
  {
    static std::map<unsigned int, Constants> c;
    auto                                     it = c.find(seed);
    if (it == c.end())
      it = c.emplace(seed, measure_constants(seed)).first;
    return it->second;
  }

  /** alpha: 1 in the core, linear to 0 across each overlap, 0 outside. */
  double
  alpha(const dealii::Point<2> &x)
  {
    if (x[0] <= dem_lo || x[0] >= dem_hi)
      return 0.;
    if (x[0] >= core_lo && x[0] <= core_hi)
      return 1.;
    return x[0] < core_lo ? (x[0] - dem_lo) / (core_lo - dem_lo) : (dem_hi - x[0]) / (dem_hi - core_hi);
  }

  FEM::ElasticSolidParameters
  fe_parameters(const double damping, const unsigned int seed = 11)
  {
    FEM::ElasticSolidParameters p;
    p.youngs_modulus   = constants(seed).E;
    p.poisson_ratio    = constants(seed).nu;
    p.density          = constants(seed).density;
    p.plane_model      = FEM::Analytical::PlaneModel::plane_stress;
    p.thickness        = thickness;
    p.local_damping    = damping;
    p.time_step_safety = 0.5;
    return p;
  }

  /** MPI for the FE part (one rank without mpirun), started on first use and
   *  finalised at exit. */
  bool
  start_mpi()
  {
    int started = 0;
    MPI_Initialized(&started);
    if (!started)
      {
        static int                                      argc   = 1;
        static char                                     name[] = "coupling_tests";
        static char                                    *list[] = {name, nullptr};
        static char                                   **argv   = list;
        static dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
      }
    return true;
  }

  /** The hybrid strip: DEM, FE (2 mm cells) and the bridging zone. */
  struct Strip
  {
    Strip(const BridgingConstraint type, const double damping,
          const std::function<void(FEM::ElasticSolid<2> &)> &boundary_conditions = {}, const unsigned int seed = 11)
        : mpi(start_mpi())
        , dem(packing(damping, dem_lo, dem_hi, height, seed))
        , fe(fe_parameters(damping, seed), MPI_COMM_WORLD)
        , zone({type, true}, dem, fe, alpha)
    {
      FEM::make_box<2>(fe.triangulation(), dealii::Point<2>(0., 0.), dealii::Point<2>(length, height), {30, 5});
      if (boundary_conditions)
        boundary_conditions(fe);
      fe.setup();
      fe.initialize_dynamics();
      reference = dem.particles.position;
      zone.initialize();
    }
    bool                        mpi;
    DEM::BondedAssembly<2>      dem;
    FEM::ElasticSolid<2>        fe;
    BridgingZone<2>             zone;
    std::vector<DEM::Vector<2>> reference;
  };
} // namespace

// The calibration itself: a positive modulus, a Poisson's ratio in (0, 1/3)
// (2D isotropic bonded packings with k_s/k_n <= 1; plane-stress bound) and
// the bulk density of a packing at porosity ~0.17-0.22.  (E is ~2 E_b here
// because the 2D bond area 2 R t with t = 10 mm >> R stiffens the model,
// PHYSICS.md §1 caveat.)
TEST(BridgingZone2D, PackingConstantsArePlausible)
{
  const auto c = constants();
  std::printf("packing: E = %.4g GPa, nu = %.4f, bulk density = %.1f kg/m^3\n", c.E / 1e9, c.nu, c.density);
  EXPECT_GT(c.E, 1e9);
  EXPECT_LT(c.E, 200e9);
  EXPECT_GT(c.nu, 0.);
  EXPECT_LT(c.nu, 1. / 3.);
  EXPECT_NEAR(c.density, 2650. * 0.83, 2650. * 0.05);
}

// Both constraint types keep the two displacement and velocity fields
// compatible (G u = 0, G v = 0 to round-off) and, without damping, the total
// energy of the coupled system (weighted DEM + weighted FE kinetic and
// stored, plus what friction in the prestressed packing dissipates; no
// boundary work: free strip) is conserved over 1e4 steps from a smooth
// initial velocity field.
// The drift is measured against the kinetic energy put in (K0), the energy
// that moves: E0 itself is dominated by the genesis prestress stored in the
// packing, which no step changes, so a drift relative to E0 would hide an
// error ten times its size.  Bound: the DEM packing alone (the same particles
// and velocity field, no far field, the same step) run beside it is the
// second method.  Its drift is the explicit scheme's own (contacts opening
// and closing at a tenth of the stable step), which the coupling cannot
// remove; the coupled strip holds the same particles (weights <= 1) and an FE
// far field whose smooth-field integration error is far smaller, so it may
// drift at most twice as much.  Measured: DEM alone 2.4e-5 K0 (K0/E0 =
// 0.036), coupled 5.1e-6 (weak) and 4.8e-6 (strong) K0 (K0/E0 = 0.15).  A
// coupling whose FE kinetic energy were off by 0.1 % drifts 7.5e-4 K0 here
// and fails (tried); relative to E0 with the former bound of 1e-4 E0 it
// would have been 1.1e-4 E0, at the edge.
TEST(BridgingZone2D, EnergyIsConservedWithoutDamping)
{
  const double v0 = 0.01; // m/s: strain ~ v0/c ~ 5e-6
  auto         v  = [&](const dealii::Point<2> &x) {
    dealii::Tensor<1, 2> r;
    r[0] = v0 * std::sin(2. * M_PI * x[0] / length);
    r[1] = 0.3 * v0 * std::cos(M_PI * x[0] / length);
    return r;
  };
  const int n_steps = 10000, every = 500;
  // the second method: the packing alone
  double dem_alone = 0.;
  {
    auto a = packing(0.);
    for (std::size_t i = 0; i < a.particles.size(); ++i)
      a.particles.velocity[i] = v(dealii::Point<2>(a.particles.position[i]));
    a.set_time_step(0.1 * a.stable_time_step());
    a.reset_energy_accounting();
    const auto   e  = a.energy();
    const double k0 = e.kinetic, e0 = e.initial;
    ASSERT_GT(k0, 0.);
    for (int k = 0; k < n_steps; ++k)
      {
        a.step();
        if (k % every == every - 1)
          {
            const auto b = a.energy();
            dem_alone    = std::max(dem_alone, std::abs(b.kinetic + b.stored_contacts + b.stored_bonds +
                                                     b.total_dissipated() - e0) / k0);
          }
      }
    std::printf("DEM alone: K0 = %.4g J, E0 = %.4g J (K0/E0 = %.3g), max |E - E0| / K0 = %.3g\n", k0, e0, k0 / e0,
                dem_alone);
    // the scheme's own drift at a tenth of the stable step: (omega dt)^2 ~ 1e-2
    // of the fastest modes' share, far below 1 % of what moves
    EXPECT_LT(dem_alone, 1e-2);
  }
  for (const auto type : {BridgingConstraint::weak, BridgingConstraint::strong})
    {
      Strip s(type, 0.);
      const double stored = s.zone.total_energy(); // at rest: the prestress
      for (std::size_t i = 0; i < s.dem.particles.size(); ++i)
        s.dem.particles.velocity[i] = v(dealii::Point<2>(s.dem.particles.position[i]));
      const auto                                   dofs = s.fe.dofs_in_region([](const dealii::Point<2> &) {
        return true;
      });
      std::vector<dealii::types::global_dof_index> index;
      std::vector<double>                          value;
      for (const auto &d : dofs)
        {
          index.push_back(d.dof);
          value.push_back(v(d.point)[d.component]);
        }
      s.fe.add_to_velocities(index, value);
      s.zone.project_velocities();
      EXPECT_LT(s.zone.velocity_mismatch(), 1e-12);
      // a tenth of the stable step: the Verlet fluctuation ~ (omega dt)^2
      // of the DEM alone is 2e-3 at the automatic step (contacts opening
      // and closing), 100 times less here
      s.dem.set_time_step(0.1 * s.dem.stable_time_step());
      s.dem.reset_energy_accounting();
      const double e0 = s.zone.total_energy();
      const double k0 = e0 - stored; // the positions have not moved: kinetic only
      ASSERT_GT(k0, 0.);
      double max_dev = 0.;
      for (int k = 0; k < n_steps; ++k)
        {
          s.zone.step();
          if (k % every == every - 1)
            max_dev = std::max(max_dev, std::abs(s.zone.total_energy() + s.zone.dissipated_energy() - e0) / k0);
        }
      std::printf("%s: %zu overlap particles, %zu multipliers, K0/E0 = %.3g, max |E - E0| / K0 = %.3g over 1e4 "
                  "steps (DEM alone %.3g)\n",
                  type == BridgingConstraint::weak ? "weak" : "strong", s.zone.n_overlap_particles(),
                  s.zone.n_multipliers(), k0 / e0, max_dev, dem_alone);
      EXPECT_LT(max_dev, 2. * dem_alone);
      EXPECT_LT(s.zone.velocity_mismatch(), 1e-10);
      EXPECT_LT(s.zone.displacement_mismatch(), 1e-10);
    }
}

namespace
{
  constexpr double patch_eps = 1e-5;
  const std::vector<double> patch_centres = {21. * mm, 27. * mm, 30. * mm, 33. * mm, 39. * mm};

  struct PatchResult
  {
    double              core_strain = 0.; ///< DEM-core eps_xx / imposed eps
    double              nu_ratio    = 0.; ///< -eps_yy / eps_xx over the packing's nu
    std::vector<double> circle;           ///< weighted DEM + FE stress / (E eps) - 1 per centre
  };

  /** The patch test on packing @p seed with its own calibration. */
  PatchResult
  patch(const BridgingConstraint type, const unsigned int seed)
  {
    const double eps = patch_eps;
    Strip        s(
      type, 0.7,
      [&](FEM::ElasticSolid<2> &fe) {
        auto u = [eps](const dealii::Point<2> &x, const double) {
          dealii::Tensor<1, 2> r;
          r[0] = eps * (x[0] - 0.5 * length);
          return r;
        };
        fe.prescribe_displacement(0, {true, false}, u);
        fe.prescribe_displacement(1, {true, false}, u);
      },
      seed);
    // the packing keeps a self-equilibrated stress from the genesis: use
    // increments
    const double        r = 3. * mm;
    std::vector<double> sigma0;
    for (const double xc : patch_centres)
      {
        DEM::Vector<2> c;
        c[0] = xc;
        c[1] = 0.5 * height;
        sigma0.push_back(s.dem.average_stress(c, r)[0][0]);
      }
    for (int k = 0; k < 12000; ++k) // converged: 30000 steps change the numbers by < 1 %
      s.zone.step();
    const auto H = fit_gradient(s.dem, s.reference, [](const DEM::Vector<2> &x) {
      return x[0] > core_lo && x[0] < core_hi && x[1] > 1.5 * mm && x[1] < height - 1.5 * mm;
    });
    const double sigma = constants(seed).E * eps;
    PatchResult  res;
    res.core_strain = H[0][0] / eps;
    res.nu_ratio    = -H[1][1] / H[0][0] / constants(seed).nu;
    for (std::size_t k = 0; k < patch_centres.size(); ++k)
      {
        DEM::Vector<2> c;
        c[0] = patch_centres[k];
        c[1] = 0.5 * height;
        // in the overlap the DEM stress is alpha-weighted; the FE carries the
        // rest
        const double a  = alpha(dealii::Point<2>(c));
        const double sd = s.dem.average_stress(c, r)[0][0] - sigma0[k];
        const double sf = s.fe.stress(dealii::Point<2>(c))[0][0];
        res.circle.push_back((sd + (1. - a) * sf) / sigma - 1.);
      }
    return res;
  }
} // namespace

// Patch test: u_x = eps x prescribed on the two FE ends, relaxed with local
// damping: the strain in the DEM core and the average stress (increment
// from the genesis prestress) in circles in the core and in the overlaps,
// DEM (alpha-weighted) + (1 - alpha) FE, against the uniform uniaxial
// stress E eps.  Target (the brief): core strain within 2 %, circle stresses
// within 5 %, checked on the mean over 12 packings, each with its own
// calibration.  One packing cannot resolve the target: its core strain
// scatters by 4.4 % (seed-to-seed sd) and a circle's stress by 6-8 %, because
// E and nu are estimates of a 9-particle-high packing whose local stiffness
// varies (the lattice patch test below, whose constants are exact, reaches
// +0.85 %).  So the bounds are the targets themselves, on the seed means,
// whose standard errors are 1.3 % (core) and 1.7-2.2 % (circles): a coupling
// with a systematic error of a few per cent fails.  (Before: bounds of 6 % /
// 8 % fitted to packing seed 11, the best of five.)
// Measured (Release; mean over seeds 1-12, sd):
//   core strain / eps:  weak 0.982 (sd 0.044), strong 0.994 (sd 0.044); weak -
//                       strong -0.012 on every seed (sd 0.003): the weak
//                       constraint is systematically 1.2 % softer;
//   circles x = 21, 27, 30, 33, 39 mm: weak +3.8 +2.0 +1.1 +0.9 +1.5 %,
//                       strong +3.4 +3.1 +2.5 +2.3 +2.0 % (sd 6-8 %);
//   -eps_yy/eps_xx / nu: weak 0.960, strong 0.940 (sd 0.037).
// Cost: about 35 s (24 hybrid relaxations and 12 calibrations).
TEST(BridgingZone2D, PatchTestUniformStrainPassesTheOverlap)
{
  const std::vector<unsigned int> seeds = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12};
  std::vector<double>             core[2];
  for (const auto type : {BridgingConstraint::weak, BridgingConstraint::strong})
    {
      const char              *name = type == BridgingConstraint::weak ? "weak" : "strong";
      std::vector<PatchResult> res;
      for (const unsigned int seed : seeds)
        {
          res.push_back(patch(type, seed));
          const auto &x = res.back();
          std::printf("%s seed %2u: core strain / eps %.4f, nu ratio %.4f, circles", name, seed, x.core_strain,
                      x.nu_ratio);
          for (const double c : x.circle)
            std::printf(" %+.4f", c);
          std::printf("\n");
          core[type == BridgingConstraint::strong].push_back(x.core_strain);
        }
      const double n = res.size();
      double       mean_core = 0., mean_nu = 0.;
      for (const auto &x : res)
        {
          mean_core += x.core_strain / n;
          mean_nu += x.nu_ratio / n;
        }
      double sd_core = 0.;
      for (const auto &x : res)
        sd_core += (x.core_strain - mean_core) * (x.core_strain - mean_core) / (n - 1.);
      sd_core = std::sqrt(sd_core);
      std::printf("%s: mean over %zu packings: core strain / eps %.4f (sd %.4f, standard error %.4f), nu ratio %.4f\n",
                  name, res.size(), mean_core, sd_core, sd_core / std::sqrt(n), mean_nu);
      EXPECT_NEAR(mean_core, 1., 0.02) << name;
      EXPECT_NEAR(mean_nu, 1., 0.1) << name;
      for (std::size_t k = 0; k < patch_centres.size(); ++k)
        {
          double m = 0.;
          for (const auto &x : res)
            m += x.circle[k] / n;
          std::printf("  circle x = %.0f mm (alpha %.2f): mean weighted stress / (E eps) - 1 = %+.4f\n",
                      patch_centres[k] / mm, alpha(dealii::Point<2>(patch_centres[k], 0.5 * height)), m);
          EXPECT_LT(std::abs(m), 0.05) << name << ", circle at x = " << patch_centres[k];
        }
    }
  double d = 0.;
  for (std::size_t k = 0; k < seeds.size(); ++k)
    d += (core[0][k] - core[1][k]) / seeds.size();
  std::printf("weak - strong core strain, mean over the packings: %+.4f\n", d);
}

// Patch test on a triangular lattice of equal disks (r = 0.5 mm, every
// neighbour pair bonded, no contact closed), whose constants are known in
// closed form (PHYSICS.md; ElasticCalibration.TriangularLatticeMatchesClosedForm):
// C11 = sqrt(3)/4 (3 k_n + k_s)/t, C12 = sqrt(3)/4 (k_n - k_s)/t, plane-stress
// nu = C12/C11, E = C11 (1 - nu^2), density rho pi r^2 / (sqrt(3)/2 a^2).  A
// uniform strain is affine in the lattice, with free edges along the rows
// too, so whatever the core strain misses is the coupling's.  The FE strip
// covers the lattice's own cross-section: its 11 rows of height sqrt(3)/2 a.
// Target (the brief): the core strain within 2 % of the imposed one, the
// average stress in circles in the core and in both overlaps within 5 %.
// Measured (weak and strong alike): core strain +0.85 %, nu 0.1740 against
// 0.1765; circle stresses +0.7 % (core), +1.3 % and +4.2 % (overlaps).  The
// random-packing patch test above misses by 4-5 % because its E and nu are
// estimates of a 9-particle-high packing, not because of the coupling.
TEST(BridgingZone2D, LatticePatchTestWithinTwoPercent)
{
  start_mpi();
  const double r = 0.5 * mm, a = 2. * r * (1. + 1e-3), row = std::sqrt(3.) / 2. * a, eps = 1e-5;
  const int    n_rows = 11;
  const double y0 = r - 0.5 * row, y1 = y0 + n_rows * row;
  DEM::BondedAssembly<2>::Settings settings;
  settings.thickness     = thickness;
  settings.local_damping = 0.7;
  DEM::BondedAssembly<2> lattice(settings, {material()});
  for (int j = 0; j < n_rows; ++j)
    for (int i = 0;; ++i)
      {
        DEM::Vector<2> x;
        x[0] = dem_lo + r + a * (i + 0.5 * (j & 1));
        x[1] = r + row * j;
        if (x[0] > dem_hi - r)
          break;
        lattice.particles.add(x, r, material().density, thickness);
      }
  lattice.initialize();
  lattice.install_bonds(0.01);
  const auto   g   = DEM::bond_geometry<2>(material().bond, r, r, thickness);
  const double c11 = std::sqrt(3.) / 4. * (3. * g.k_normal + g.k_shear) / thickness;
  const double c12 = std::sqrt(3.) / 4. * (g.k_normal - g.k_shear) / thickness;
  const double nu = c12 / c11, E = c11 * (1. - nu * nu);
  const double rho = material().density * M_PI * r * r / (row * a);
  std::printf("lattice: %zu particles, %zu bonds, E = %.4g GPa, nu = %.4f, rho = %.1f kg/m^3\n",
              lattice.particles.size(), lattice.bonds.size(), E / 1e9, nu, rho);
  for (const auto type : {BridgingConstraint::weak, BridgingConstraint::strong})
    {
      DEM::BondedAssembly<2>      dem = lattice;
      FEM::ElasticSolidParameters fp  = fe_parameters(0.7);
      fp.youngs_modulus               = E;
      fp.poisson_ratio                = nu;
      fp.density                      = rho;
      FEM::ElasticSolid<2> fe(fp, MPI_COMM_WORLD);
      BridgingZone<2>      zone({type, true}, dem, fe, alpha);
      FEM::make_box<2>(fe.triangulation(), dealii::Point<2>(0., y0), dealii::Point<2>(length, y1), {30, 5});
      auto u = [eps](const dealii::Point<2> &x, const double) {
        dealii::Tensor<1, 2> v;
        v[0] = eps * (x[0] - 0.5 * length);
        return v;
      };
      fe.prescribe_displacement(0, {true, false}, u);
      fe.prescribe_displacement(1, {true, false}, u);
      fe.setup();
      fe.initialize_dynamics();
      const std::vector<DEM::Vector<2>> X = dem.particles.position;
      zone.initialize();
      for (int k = 0; k < 12000; ++k)
        zone.step();
      const auto H = fit_gradient(dem, X, [&](const DEM::Vector<2> &x) {
        return x[0] > core_lo && x[0] < core_hi;
      });
      std::printf("%s: lattice core strain eps_xx = %.5g (imposed %.5g, %+.2f %%), eps_yy/eps_xx = %.4f (nu %.4f)\n",
                  type == BridgingConstraint::weak ? "weak" : "strong", H[0][0], eps, 100. * (H[0][0] / eps - 1.),
                  H[1][1] / H[0][0], nu);
      EXPECT_NEAR(H[0][0], eps, 0.02 * eps);
      EXPECT_NEAR(-H[1][1] / H[0][0], nu, 0.05 * nu);
      // 12000 steps are converged: 12000 more change the strain by < 0.1 %
      for (const double xc : {21. * mm, 27. * mm, 30. * mm, 33. * mm, 39. * mm})
        {
          DEM::Vector<2> c;
          c[0]                 = xc;
          c[1]                 = 0.5 * (y0 + y1);
          const double rc      = 3. * mm;
          const double alpha_c = alpha(dealii::Point<2>(c));
          // the circle's stress over the area of the bonds it counts (a bond
          // per row a / 3 of area): the count of a 3 mm circle fluctuates
          // by ~10 % with its placement on the lattice
          std::size_t n_in = 0;
          for (const auto &b : dem.bonds)
            if ((0.5 * (X[b.a] + X[b.b]) - c).norm_square() <= rc * rc)
              ++n_in;
          const double area_ratio = M_PI * rc * rc / (static_cast<double>(n_in) * row * a / 3.);
          const double sd         = dem.average_stress(c, rc)[0][0] * area_ratio;
          const double sf         = fe.stress(dealii::Point<2>(c))[0][0];
          std::printf("  circle x = %.0f mm: alpha = %.2f, %zu bonds (area ratio %.3f), DEM %.4g Pa, FE %.4g Pa "
                      "(weighted sum %.4g, uniform %.4g)\n",
                      xc / mm, alpha_c, n_in, area_ratio, sd, sf, sd + (1. - alpha_c) * sf, E * eps);
          EXPECT_NEAR(sd + (1. - alpha_c) * sf, E * eps, 0.05 * E * eps) << "circle at x = " << xc;
        }
    }
}

// Wave transmission through the overlap, both ways, on a strip whose DEM side
// is a triangular lattice (6 rows, r = 0.5 mm, d = 1 mm; constants in closed
// form as in the lattice patch test, so the FE side is matched exactly and
// whatever comes back is the coupling's).  FE-only 0-100 mm, linear overlap
// 100-106 mm, DEM-only 106 mm to the lattice's free end at 246 mm; FE cells
// 1.49 x 1.73 mm.  Undamped.  Pulses of width 5, 10, 20 d:
// - FE -> DEM: a right-going cos^2 pulse of longitudinal strain 1e-6 (with its
//   plane-stress lateral contraction) starts in the FE-only part.  By
//   linearity the coupled FE field minus that of an FE-only control strip
//   (the same cells continued to 403 mm, no interface) is, in the FE-only
//   part, exactly what the interface sent back: its energy (kinetic + strain,
//   x < 99 mm) over the pulse energy is the reflected fraction.  (The old
//   measure, all the FE energy once the pulse had passed, also counted the
//   FE's own dispersive wake behind a pulse a few cells wide: up to 8 % at
//   5 d.)
// - DEM -> FE: a velocity pulse in the DEM-only part (half of it runs left
//   into the interface); the control is the lattice alone continued to
//   x = 20 mm, at the same step.  The coupled minus the control particle
//   velocities on x > 107 mm are the reflected field; twice its kinetic energy
//   (a travelling wave carries as much strain as kinetic energy) over the
//   energy of the left-going half is the reflected fraction.
// Both are taken at twice the time the pulse's rear needs, at the bar speed,
// to reach the far edge of the overlap and come back past the measuring edge.
// Negative control: with the FE modulus 4 x the lattice's (impedance ratio 2,
// a sharp step reflects (1/3)^2 = 1/9 of the energy) the same measures must
// see it; the graded 6 mm overlap reflects less, the less so the shorter the
// waves (the FE-side pulse is half as long in the lattice).
// Measured (weak / strong): FE -> DEM 0.0058 / 0.0064 (5 d), 0.0029 / 0.0027
// (10 d), 0.0017 / 0.0017 (20 d); DEM -> FE 0.054 / 0.060, 0.0023 / 0.0022,
// 0.0007 / 0.0007; mismatched (20 d, weak) 0.037 and 0.103.  The brief asks
// < 10 % for weak at 10 d.  The 5 d DEM -> FE value grows with the measuring
// time (0.018 at 1.3 x, 0.054 at 2 x, 0.057 at 2.3 x): the lattice's short
// waves, which 1.5 mm cells cannot carry, are slow and come back late.
// A random packing 5 d high is not a fair medium for this measure: a pulse
// launched inside such a packing alone (no FE) loses its coherence within
// ~20 d (its energy centroid stalls at ~0.6 of the bar speed, 15 % of the
// energy goes into lateral motion; 3.5 bonds per particle), so what comes
// back from it is mostly the packing's own back-scatter: 0.27 at 10 d by the
// FE -> DEM measure, against 0.004 for the lattice in the same strip.
namespace
{
  /** The reflected energy fraction of a pulse of width n_d diameters sent
   *  from the FE side (from_dem false) or from the DEM side into the other. */
  double
  reflected_fraction(const double n_d, const BridgingConstraint type, const double fe_modulus_factor,
                     const bool from_dem)
  {
    const double r = 0.5 * mm, a = 2. * r * (1. + 1e-3), row = std::sqrt(3.) / 2. * a, d = 2. * r;
    const int    n_rows = 6;
    const double ov_lo = 100. * mm, fe_hi = 106. * mm, lattice_end = 246. * mm, cell = fe_hi / 71., cut = 99. * mm;
    const double y0 = r - 0.5 * row, y1 = y0 + n_rows * row;
    double x_end   = 0.;
    auto   lattice = [&](const double x_start) {
      DEM::BondedAssembly<2>::Settings settings;
      settings.thickness     = thickness;
      settings.local_damping = 0.;
      DEM::BondedAssembly<2> l(settings, {material()});
      for (int j = 0; j < n_rows; ++j)
        for (int i = -static_cast<int>((ov_lo - x_start) / a);; ++i)
          {
            DEM::Vector<2> x;
            x[0] = ov_lo + r + a * (i + 0.5 * (j & 1)); // the same sites whatever the start
            x[1] = r + row * j;
            if (x[0] > lattice_end - r)
              break;
            l.particles.add(x, r, material().density, thickness);
            x_end = std::max(x_end, x[0] + r);
          }
      l.initialize();
      l.install_bonds(0.01);
      return l;
    };
    DEM::BondedAssembly<2> dem = lattice(ov_lo);
    const auto   g     = DEM::bond_geometry<2>(material().bond, r, r, thickness);
    const double c11   = std::sqrt(3.) / 4. * (3. * g.k_normal + g.k_shear) / thickness;
    const double c12   = std::sqrt(3.) / 4. * (g.k_normal - g.k_shear) / thickness;
    const double nu    = c12 / c11;
    const double E     = fe_modulus_factor * c11 * (1. - nu * nu);
    const double rho   = material().density * M_PI * r * r / (row * a);
    const double speed = std::sqrt(E / rho); // bar speed of the FE side
    FEM::ElasticSolidParameters fe_p;
    fe_p.youngs_modulus   = E;
    fe_p.poisson_ratio    = nu;
    fe_p.density          = rho;
    fe_p.plane_model      = FEM::Analytical::PlaneModel::plane_stress;
    fe_p.thickness        = thickness;
    fe_p.local_damping    = 0.;
    fe_p.time_step_safety = 0.5;
    auto weight         = [&](const dealii::Point<2> &x) {
      return x[0] <= ov_lo ? 0. : x[0] >= fe_hi ? 1. : (x[0] - ov_lo) / (fe_hi - ov_lo);
    };
    const unsigned int   ny = 3;
    FEM::ElasticSolid<2> fe(fe_p, MPI_COMM_WORLD);
    BridgingZone<2>      zone({type, true}, dem, fe, weight);
    auto box = [&](FEM::ElasticSolid<2> &s, const double length) {
      FEM::make_box<2>(s.triangulation(), dealii::Point<2>(0., y0), dealii::Point<2>(length, y1),
                       {static_cast<unsigned int>(std::lround(length / cell)), ny});
      s.setup();
      s.initialize_dynamics();
    };
    box(fe, fe_hi);
    zone.initialize();
    const double width = n_d * d, dt = dem.time_step();
    if (from_dem)
      {
        // the control: the lattice alone, continued to x = 20 mm (the
        // left-going pulse does not reach that end before the measurement),
        // at the coupled run's step
        DEM::BondedAssembly<2> control = lattice(20. * mm);
        control.set_time_step(dt);
        // u = 0, v_x = V cos^2(pi (x - x_l)/w): half the energy runs left into
        // the interface, half right (it comes back from the free end
        // identically in both runs and cancels in the difference)
        const double x_l = fe_hi + 0.5 * width + 19. * mm, V = 1e-3;
        for (auto *l : {&dem, &control})
          for (std::size_t i = 0; i < l->particles.size(); ++i)
            {
              const double sx = (l->particles.position[i][0] - x_l) / width;
              l->particles.velocity[i][0] = std::abs(sx) < 0.5 ? V * std::pow(std::cos(M_PI * sx), 2) : 0.;
            }
        double e0 = 0.;
        for (std::size_t i = 0; i < dem.particles.size(); ++i)
          e0 += 0.5 * dem.particles.mass[i] * dem.particles.velocity[i].norm_square();
        // DEM-only particles at x > fe_hi + 1 mm, matched by site
        std::map<long, std::size_t> site;
        for (std::size_t i = 0; i < control.particles.size(); ++i)
          site[std::lround(control.particles.position[i][0] / (1e-4 * mm)) * 16 +
               std::lround(control.particles.position[i][1] / row)] = i;
        std::vector<std::pair<std::size_t, std::size_t>> pairs;
        for (std::size_t i = 0; i < dem.particles.size(); ++i)
          if (dem.particles.position[i][0] > fe_hi + 1. * mm)
            pairs.emplace_back(i, site.at(std::lround(dem.particles.position[i][0] / (1e-4 * mm)) * 16 +
                                          std::lround(dem.particles.position[i][1] / row)));
        // twice the time for the reflection of the left-going pulse's rear
        // at ov_lo to be back past fe_hi + 1 mm, as below
        const double t_end = 2. * ((x_l + 0.5 * width - ov_lo) + (fe_hi + 1. * mm - ov_lo)) / speed;
        for (double t = 0.; t < t_end; t += dt)
          {
            zone.step();
            control.step();
          }
        // the scattered field's energy: twice its kinetic energy (a travelling
        // wave carries as much strain as kinetic energy), over the energy of
        // the left-going half
        double e_scattered = 0.;
        for (const auto &[i, j] : pairs)
          e_scattered += dem.particles.mass[i] * (dem.particles.velocity[i] - control.particles.velocity[j]).norm_square();
        return e_scattered / (0.5 * e0);
      }
    // controls: a long strip (the incident pulse runs on, nothing comes back
    // before the end); the second solid, on the coupled mesh, evaluates the
    // energy of a field
    FEM::ElasticSolid<2> open(fe_p, MPI_COMM_WORLD), probe(fe_p, MPI_COMM_WORLD);
    box(open, 270. * cell);
    box(probe, fe_hi);
    // right-going pulse u_x = A cos^2(pi s), s = (x - x0)/w, v = -c du/dx,
    // with the lateral contraction u_y = -nu eps_xx (y - y_mid) of the bar
    const double x0 = ov_lo - 0.5 * width - 2. * mm, A = 1e-6 * width / M_PI;
    auto         launch = [&](FEM::ElasticSolid<2> &s) {
      std::vector<dealii::types::global_dof_index> index;
      std::vector<double>                          u, v;
      for (const auto &q : s.dofs_in_region([](const dealii::Point<2> &) { return true; }))
        {
          const double sx = (q.point[0] - x0) / width, y = q.point[1] - 0.5 * (y0 + y1);
          const bool   in = std::abs(sx) < 0.5;
          const double eps = in ? -A * M_PI / width * std::sin(2. * M_PI * sx) : 0.; // du_x/dx
          const double rate = in ? speed * A * 2. * M_PI * M_PI / (width * width) * std::cos(2. * M_PI * sx) : 0.;
          index.push_back(q.dof);
          u.push_back(q.component == 0 ? (in ? A * std::pow(std::cos(M_PI * sx), 2) : 0.) : -nu * eps * y);
          v.push_back(q.component == 0 ? -speed * eps : -nu * rate * y);
        }
      s.add_to_displacements(index, u);
      s.add_to_velocities(index, v);
    };
    for (auto *s : {&fe, &open})
      launch(*s);
    const double e0 = fe.kinetic_energy() + fe.strain_energy();
    // the DoFs at x < cut of the coupled mesh, matched by support point in the others
    auto left = [&](const FEM::ElasticSolid<2> &s) {
      std::map<std::tuple<long, long, unsigned int>, dealii::types::global_dof_index> m;
      for (const auto &q : s.dofs_in_region([&](const dealii::Point<2> &x) { return x[0] < cut; }))
        m[{std::lround(q.point[0] / (1e-3 * cell)), std::lround(q.point[1] / (1e-3 * cell)), q.component}] = q.dof;
      std::vector<dealii::types::global_dof_index> dofs;
      for (const auto &q : fe.dofs_in_region([&](const dealii::Point<2> &x) { return x[0] < cut; }))
        dofs.push_back(m.at({std::lround(q.point[0] / (1e-3 * cell)), std::lround(q.point[1] / (1e-3 * cell)), q.component}));
      return dofs;
    };
    const auto          i_fe = left(fe), i_open = left(open), i_probe = left(probe);
    std::vector<double> x(i_fe.size()), y(i_fe.size());
    // energy on x < cut of (coupled - control), or of the field of `control`
    // alone when coupled is null: the probe is set to that field
    auto energy = [&](const FEM::ElasticSolid<2> *coupled, const FEM::ElasticSolid<2> &control,
                      const std::vector<dealii::types::global_dof_index> &ic) {
      std::vector<double> delta(x.size());
      for (const bool velocity : {false, true})
        {
          auto read = [velocity](const FEM::ElasticSolid<2> &s, const std::vector<dealii::types::global_dof_index> &i,
                                 std::vector<double> &out) {
            velocity ? s.read_velocities(i, out) : s.read_displacements(i, out);
          };
          read(probe, i_probe, x);
          read(control, ic, y);
          for (std::size_t k = 0; k < x.size(); ++k)
            delta[k] = (coupled ? -y[k] : y[k]) - x[k];
          if (coupled)
            {
              read(*coupled, i_fe, y);
              for (std::size_t k = 0; k < x.size(); ++k)
                delta[k] += y[k];
            }
          velocity ? probe.add_to_velocities(i_probe, delta) : probe.add_to_displacements(i_probe, delta);
        }
      return probe.kinetic_energy() + probe.strain_energy();
    };
    // twice the time for the reflection of the pulse's rear at fe_hi to be
    // back past the cut at the bar speed: the group velocities of the
    // discretisations are lower (~10 % at 10 d, lumped-mass FE and lattice
    // alike) and the slow short-wave content of a 5 d pulse comes back late
    const double t_end = 2. * (2. * fe_hi - (x0 - 0.5 * width) - cut) / speed;
    for (double t = 0.; t < t_end; t += dt)
      {
        zone.step();
        open.advance(dt);
      }
    return energy(&fe, open, i_open) / e0;
  }
} // namespace

TEST(BridgingZone2D, WaveTransmissionReflectedEnergy)
{
  start_mpi();
  std::printf("lattice strip: reflected energy fraction\n");
  std::printf("  width/d   FE -> DEM weak / strong   DEM -> FE weak / strong\n");
  double previous[2] = {1., 1.};
  for (const double n_d : {5., 10., 20.})
    {
      double r[4];
      int    k = 0;
      for (const bool from_dem : {false, true})
        for (const auto type : {BridgingConstraint::weak, BridgingConstraint::strong})
          r[k++] = reflected_fraction(n_d, type, 1., from_dem);
      std::printf("  %5.0f      %8.4f  %8.4f          %8.4f  %8.4f\n", n_d, r[0], r[1], r[2], r[3]);
      for (k = 0; k < 4; ++k)
        {
          EXPECT_GT(r[k], 0.);
          EXPECT_LT(r[k], n_d < 10. ? 0.10 : 0.01);
        }
      EXPECT_LT(r[0], previous[0]); // falls with the pulse width
      EXPECT_LT(r[2], previous[1]);
      previous[0] = r[0];
      previous[1] = r[2];
      if (n_d == 10.)
        {
          EXPECT_LT(r[0], 0.10); // the brief: weak coupling at 10 d
          EXPECT_LT(r[2], 0.10);
        }
    }
  // the measure sees a mismatch: FE modulus 4 x the lattice's (impedance
  // ratio 2, a sharp step reflects 1/9; the graded overlap less)
  const double mismatched[2] = {reflected_fraction(20., BridgingConstraint::weak, 4., false),
                                reflected_fraction(20., BridgingConstraint::weak, 4., true)};
  std::printf("  FE modulus 4 x the lattice's, 20 d, weak: FE -> DEM %.4f, DEM -> FE %.4f (sharp step 1/9)\n",
              mismatched[0], mismatched[1]);
  for (const double m : mismatched)
    {
      EXPECT_GT(m, 10. * previous[0]);
      EXPECT_LT(m, 1.05 / 9.);
    }
}

// Damage watch: with a low bond strength and a large imposed strain, bonds
// soften; the first one with a particle in the overlap stops the run with a
// message naming the place and the advice, and without the stop the events
// in the overlap are recorded (and only those).
TEST(BridgingZone2D, DamageInTheOverlapStopsTheRun)
{
  const double eps  = 2e-3;
  auto         pull = [eps](FEM::ElasticSolid<2> &fe) {
    auto u = [eps](const dealii::Point<2> &x, const double t) {
      dealii::Tensor<1, 2> r;
      r[0] = eps * (x[0] - 0.5 * length) * std::min(1., t / 20e-6);
      return r;
    };
    fe.prescribe_displacement(0, {true, false}, u);
    fe.prescribe_displacement(1, {true, false}, u);
  };
  Strip s(BridgingConstraint::weak, 0.7, pull);
  s.dem.materials()[0].bond.tensile_strength = 5e6; // Pa: E eps = 33 MPa exceeds it
  bool stopped                               = false;
  try
    {
      for (int k = 0; k < 4000; ++k)
        s.zone.step();
    }
  catch (const dealii::ExceptionBase &e)
    {
      const std::string what = e.what();
      stopped                = true;
      EXPECT_NE(what.find("inside the overlap"), std::string::npos) << what;
      EXPECT_NE(what.find("Enlarge"), std::string::npos) << what;
    }
  EXPECT_TRUE(stopped);
  ASSERT_EQ(s.zone.damage_events().size(), 1u);
  const double x = s.zone.damage_events()[0].position[0];
  EXPECT_TRUE((x > dem_lo - mm && x < core_lo + mm) || (x > core_hi - mm && x < dem_hi + mm)) << x;
}
