#include <dem/particles.h>

#include <gtest/gtest.h>

#include <cmath>

using namespace DEM;

TEST(Particles, MassAndInertia2D)
{
  ParticleStore<2> p;
  p.add(Vector<2>(), 0.5e-3, 2650., 0.02);
  // disk: m = rho pi R^2 t, I = m R^2 / 2
  const double m = 2650. * M_PI * 0.25e-6 * 0.02;
  EXPECT_NEAR(p.mass[0], m, 1e-15 * m);
  EXPECT_NEAR(p.inertia[0], 0.5 * m * 0.25e-6, 1e-15 * m * 1e-6);
}

TEST(Particles, MassAndInertia3D)
{
  ParticleStore<3> p;
  p.add(Vector<3>(), 1e-3, 2000., 0.);
  const double m = 2000. * 4. / 3. * M_PI * 1e-9;
  EXPECT_NEAR(p.mass[0], m, 1e-15 * m);
  EXPECT_NEAR(p.inertia[0], 0.4 * m * 1e-6, 1e-15 * m * 1e-6);
  EXPECT_EQ(p.size(), 1u);
}
