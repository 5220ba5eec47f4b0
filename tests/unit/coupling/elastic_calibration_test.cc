// Elastic constants of a bonded packing by homogeneous strain tests
// (coupling/elastic_calibration.h): against the closed form of a triangular
// lattice, and for random packings by consistency (strain amplitude,
// measurement radius, isotropy).
#include <coupling/elastic_calibration.h>
#include <dem/bond_law.h>
#include <dem/packing.h>

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

using namespace Coupling;

namespace
{
  DEM::Material
  rock()
  {
    DEM::Material m;
    m.contact.contact_modulus = 40e9;
    m.bond.modulus            = 40e9;
    m.bond.stiffness_ratio    = 2.5;
    return m;
  }

  template <int dim>
  DEM::BondedAssembly<dim>
  make_assembly(const double thickness)
  {
    typename DEM::BondedAssembly<dim>::Settings s;
    s.thickness     = thickness;
    s.local_damping = 0.7;
    return DEM::BondedAssembly<dim>(s, {rock()});
  }

  /** A generated bonded disk (2D) or cylinder (3D) with R_min = 0.4 mm. */
  template <int dim>
  DEM::BondedAssembly<dim>
  bonded_disk(const double diameter, const double thickness, const double porosity)
  {
    auto                   A = make_assembly<dim>(dim == 2 ? thickness : 1.);
    DEM::PackingParameters p;
    p.diameter   = diameter;
    p.thickness  = thickness;
    p.min_radius = 0.4e-3;
    p.porosity   = porosity;
    DEM::generate_packing<dim>(p, A);
    return A;
  }
} // namespace

// A triangular lattice of equal disks, every neighbour pair bonded (normal
// stiffness k_n, shear k_s per bond) and no contact closed: uniform strain is
// affine (each particle is a centre of symmetry, and the shear-spring torques
// cancel), and the strain energy per volume of the three bond directions gives
// lambda = sqrt(3)/4 (k_n - k_s)/t, mu = sqrt(3)/4 (k_n + k_s)/t, so
// C11 = sqrt(3)/4 (3 k_n + k_s)/t, C12 = sqrt(3)/4 (k_n - k_s)/t, G = mu, and the
// plane-stress nu = (k_n - k_s)/(3 k_n + k_s).
TEST(ElasticCalibration, TriangularLatticeMatchesClosedForm)
{
  const double t = 0.002, r = 0.5e-3, a = 2. * r * (1. + 1e-3);
  auto         A = make_assembly<2>(t);
  const int    m = 30;
  for (int j = -m; j <= m; ++j)
    for (int i = -m; i <= m; ++i)
      {
        DEM::Vector<2> x;
        x[0] = a * (i + 0.5 * (j & 1));
        x[1] = a * std::sqrt(3.) / 2. * j;
        if (x.norm() < m * a * 0.95)
          A.particles.add(x, r, 2650., t);
      }
  A.initialize();
  A.install_bonds(0.01);
  const auto   g  = DEM::bond_geometry<2>(rock().bond, r, r, t);
  const double kn = g.k_normal, ks = g.k_shear;
  const double c11 = std::sqrt(3.) / 4. * (3. * kn + ks) / t, c12 = std::sqrt(3.) / 4. * (kn - ks) / t;
  const double nu = c12 / c11, E = c11 * (1. - nu * nu), G = std::sqrt(3.) / 4. * (kn + ks) / t;

  const auto c = measure_elastic_constants<2>(A);
  std::cout << "lattice: " << c.summary() << " (closed form E = " << E / 1e9 << " GPa, nu = " << nu << ")\n";
  // the measurement circle holds ~1600 bond centres; the count fluctuates by
  // its perimeter, O(a/R) ~ 1-2 %
  EXPECT_NEAR(c.youngs_modulus / E, 1., 0.025) << c.summary();
  EXPECT_NEAR(c.poisson_ratio, nu, 0.005) << c.summary();
  EXPECT_NEAR(c.shear_modulus / G, 1., 0.025) << c.summary();
  EXPECT_LT(c.normal_anisotropy, 0.02);
  EXPECT_LT(c.shear_mismatch, 0.02);
  EXPECT_NEAR(c.tension_compression_ratio, 1., 1e-3); // no contact is closed
  EXPECT_NEAR(c.stiffness[0][2] / c11, 0., 1e-3); // no normal-shear coupling
}

// A random bonded disk: the constants do not depend on the strain amplitude
// (linear response, residual contact forces cancelled), hardly on the
// measurement radius, and the packing is isotropic to within its statistics.
TEST(ElasticCalibration, RandomDiskIsLinearAndIsotropic)
{
  auto A = bonded_disk<2>(0.04, 0.01, 0.16);

  ElasticCalibrationParameters q;
  const auto                   c1 = measure_elastic_constants<2>(A, q);
  q.strain                        = 2e-4;
  const auto c2                   = measure_elastic_constants<2>(A, q);
  q.strain               = 1e-4;
  q.measurement_fraction = 0.4;
  const auto c3          = measure_elastic_constants<2>(A, q);
  std::cout << "random disk: " << c1.summary() << "\n  2e-4: " << c2.summary() << "\n  R 0.4: " << c3.summary()
            << "\n";
  EXPECT_NEAR(c2.youngs_modulus / c1.youngs_modulus, 1., 0.01) << c1.summary() << "\n" << c2.summary();
  EXPECT_NEAR(c2.poisson_ratio, c1.poisson_ratio, 0.01);
  EXPECT_NEAR(c3.youngs_modulus / c1.youngs_modulus, 1., 0.08) << c3.summary();
  EXPECT_LT(c1.normal_anisotropy, 0.1) << c1.summary();
  EXPECT_LT(c1.shear_mismatch, 0.15) << c1.summary();
  EXPECT_GT(c1.poisson_ratio, 0.);
  EXPECT_LT(c1.poisson_ratio, 0.5);
  // touching contacts act in compression only
  EXPECT_LT(c1.tension_compression_ratio, 1.) << c1.summary();
  // bounds: below the triangular lattice (coordination 6, every neighbour
  // bonded, closed form above) with each bond stiffened by a closed contact of
  // equal modulus (x2); above a fifth of the bond modulus (a loose network)
  const auto   g   = DEM::bond_geometry<2>(rock().bond, 0.5e-3, 0.5e-3, 0.01);
  const double kn  = g.k_normal, ks = g.k_shear, t = 0.01;
  const double c11 = std::sqrt(3.) / 4. * (3. * kn + ks) / t, c12 = std::sqrt(3.) / 4. * (kn - ks) / t;
  const double lattice = c11 * (1. - (c12 / c11) * (c12 / c11));
  EXPECT_GT(c1.youngs_modulus, 0.2 * rock().bond.modulus) << c1.summary();
  EXPECT_LT(c1.youngs_modulus, 2. * lattice) << c1.summary();
}

// 3D: a bonded cylinder gives positive constants with 0 < nu < 0.5 and is
// isotropic within its statistics.
TEST(ElasticCalibration, RandomCylinder3D)
{
  auto A = bonded_disk<3>(0.012, 0.012, 0.42);
  ElasticCalibrationParameters q;
  q.boundary_layer = 1.;
  const auto c     = measure_elastic_constants<3>(A, q);
  std::cout << "random cylinder: " << c.summary() << "\n";
  EXPECT_GT(c.poisson_ratio, 0.) << c.summary();
  EXPECT_LT(c.poisson_ratio, 0.5) << c.summary();
  EXPECT_LT(c.normal_anisotropy, 0.25) << c.summary();
}

// Too small a specimen and out-of-range settings are refused with the entry named.
TEST(ElasticCalibration, RefusesBadInput)
{
  auto A = make_assembly<2>(0.01);
  for (int i = 0; i < 5; ++i)
    {
      DEM::Vector<2> x;
      x[0] = i * 1e-3;
      A.particles.add(x, 0.5e-3, 2650., 0.01);
    }
  A.initialize();
  A.install_bonds(0.01);
  try
    {
      measure_elastic_constants<2>(A);
      FAIL() << "a 5-particle chain was accepted";
    }
  catch (const std::exception &e)
    {
      EXPECT_NE(std::string(e.what()).find("too small"), std::string::npos) << e.what();
    }
  ElasticCalibrationParameters q;
  q.strain = 0.1;
  try
    {
      q.validate();
      FAIL();
    }
  catch (const std::exception &e)
    {
      EXPECT_NE(std::string(e.what()).find("Elastic calibration/Strain = 0.1"), std::string::npos) << e.what();
    }
  ElasticConstants m;
  m.youngs_modulus = 30e9;
  m.poisson_ratio  = 0.2;
  EXPECT_EQ(compare_elastic_constants(30.5e9, 0.205, m), "");
  EXPECT_NE(compare_elastic_constants(33e9, 0.2, m).find("differ"), std::string::npos);
  EXPECT_NE(compare_elastic_constants(30e9, 0.22, m).find("differ"), std::string::npos);
}
