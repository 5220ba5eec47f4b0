#include <dem/particle_io.h>

#include <gtest/gtest.h>

#include <hdf5.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <limits>
#include <random>
#include <type_traits>

#include "../temporary_directory.h"

using namespace DEM;

namespace
{
  // ---- bit-exact comparison ---------------------------------------------------

  std::uint64_t
  bits(const double x)
  {
    std::uint64_t b;
    std::memcpy(&b, &x, sizeof(b));
    return b;
  }

  ::testing::AssertionResult
  identical(const double a, const double b)
  {
    if (bits(a) == bits(b))
      return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure() << a << " and " << b << " differ in their bits";
  }

  template <int d>
  ::testing::AssertionResult
  identical(const dealii::Tensor<1, d> &a, const dealii::Tensor<1, d> &b)
  {
    for (unsigned int c = 0; c < d; ++c)
      if (!identical(a[c], b[c]))
        return ::testing::AssertionFailure() << "component " << c << ": " << a[c] << " vs " << b[c];
    return ::testing::AssertionSuccess();
  }

  template <typename Integer, typename = std::enable_if_t<std::is_integral_v<Integer>>>
  ::testing::AssertionResult
  identical(const Integer a, const Integer b)
  {
    if (a == b)
      return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure() << +a << " vs " << +b;
  }

  template <typename T>
  void
  expect_identical(const std::vector<T> &expected, const std::vector<T> &actual, const std::string &what)
  {
    ASSERT_EQ(expected.size(), actual.size()) << what;
    for (std::size_t i = 0; i < expected.size(); ++i)
      EXPECT_TRUE(identical(expected[i], actual[i])) << what << "[" << i << "]";
  }

  // ---- sample data -------------------------------------------------------------

  template <int dim>
  Vector<dim>
  random_vector(std::mt19937_64 &rng, const double scale)
  {
    std::uniform_real_distribution<double> u(-1., 1.);
    Vector<dim>                            v;
    for (unsigned int d = 0; d < dim; ++d)
      v[d] = scale * u(rng);
    return v;
  }

  template <int dim>
  AngularVector<dim>
  random_angular(std::mt19937_64 &rng, const double scale)
  {
    if constexpr (dim == 2)
      return std::uniform_real_distribution<double>(-scale, scale)(rng);
    else
      return random_vector<3>(rng, scale);
  }

  /** Particles whose every array holds values that a recomputation would not reproduce (n >= 5). */
  template <int dim>
  ParticleStore<dim>
  sample_particles(const std::size_t n)
  {
    std::mt19937_64                        rng(20240611);
    std::uniform_real_distribution<double> u(0., 1.);
    ParticleStore<dim>                     p;
    for (std::size_t i = 0; i < n; ++i)
      p.add(random_vector<dim>(rng, 0.05), 1e-3 * (1. + u(rng)), 2650., 0.02, static_cast<std::uint32_t>(i % 3));
    for (std::size_t i = 0; i < n; ++i)
      {
        p.velocity[i]         = random_vector<dim>(rng, 0.1);
        p.angular_velocity[i] = random_angular<dim>(rng, 10.);
        p.inertia[i] *= 1. + u(rng);
        p.mass[i] *= 1. + 1e-3 * u(rng);
        p.id[i]    = 1000 + 7 * i;
        p.fixed[i] = i % 2;
      }
    // Values whose text form is awkward: negative zero, a subnormal, huge ids.
    p.position[0][0] = -0.;
    p.velocity[1][0] = std::numeric_limits<double>::denorm_min();
    p.radius[2]      = 0.1;
    p.id[3]          = std::numeric_limits<std::uint64_t>::max();
    p.material[4]    = std::numeric_limits<std::uint32_t>::max();
    return p;
  }

  template <int dim>
  BondStore<dim>
  sample_bonds(const std::size_t n_particles, const std::size_t n_bonds)
  {
    std::mt19937_64                            rng(77);
    std::uniform_int_distribution<std::size_t> pick(0, n_particles - 2);
    std::uniform_real_distribution<double>     u(0., 1e-6);
    BondStore<dim>                             bonds(n_bonds);
    for (std::size_t i = 0; i < n_bonds; ++i)
      {
        bonds[i].a                 = static_cast<std::uint32_t>(pick(rng));
        bonds[i].b                 = bonds[i].a + 1;
        bonds[i].state.opening     = u(rng) - 0.5e-6;
        bonds[i].state.max_opening = u(rng);
        bonds[i].state.shear_force = random_vector<dim>(rng, 5.);
        bonds[i].state.moment      = random_angular<dim>(rng, 1e-3);
        bonds[i].state.status      = static_cast<BondStatus>(i % 3);
      }
    return bonds;
  }

  PackingInfo
  sample_info()
  {
    PackingInfo info;
    info.shape                           = "disk";
    info.thickness                       = 0.025;
    info.density                         = 2700.1;
    info.seed                            = 0xFEDCBA9876543210ull;
    info.attributes["porosity"]          = 0.1 + 0.2; // not 0.3 exactly
    info.attributes["mean coordination"] = 4.123456789012345;
    info.attributes["diameter"]          = 0.05;
    return info;
  }

  std::string
  message_of(const std::function<void()> &f)
  {
    try
      {
        f();
      }
    catch (const std::exception &e)
      {
        return e.what();
      }
    ADD_FAILURE() << "no exception was thrown";
    return "";
  }

  // ---- editing HDF5 files behind save_packing()'s back ---------------------------

  void
  delete_object(const std::string &filename, const std::string &path)
  {
    const hid_t file = H5Fopen(filename.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(file, 0);
    EXPECT_GE(H5Ldelete(file, path.c_str(), H5P_DEFAULT), 0);
    H5Fclose(file);
  }

  void
  create_double_dataset(const std::string &filename, const std::string &path, const std::vector<double> &values)
  {
    const hid_t file = H5Fopen(filename.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(file, 0);
    const hsize_t n       = values.size();
    const hid_t   space   = H5Screate_simple(1, &n, nullptr);
    const hid_t   dataset = H5Dcreate2(file, path.c_str(), H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    ASSERT_GE(dataset, 0);
    EXPECT_GE(H5Dwrite(dataset, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()), 0);
    H5Dclose(dataset);
    H5Sclose(space);
    H5Fclose(file);
  }

  void
  overwrite_pairs(const std::string &filename, const std::vector<std::uint32_t> &pairs)
  {
    const hid_t file = H5Fopen(filename.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(file, 0);
    const hid_t dataset = H5Dopen2(file, "/bonds/pairs", H5P_DEFAULT);
    ASSERT_GE(dataset, 0);
    EXPECT_GE(H5Dwrite(dataset, H5T_NATIVE_UINT32, H5S_ALL, H5S_ALL, H5P_DEFAULT, pairs.data()), 0);
    H5Dclose(dataset);
    H5Fclose(file);
  }

  void
  write_text(const std::string &filename, const std::string &text)
  {
    std::ofstream out(filename);
    out << text;
  }

  bool
  contains(const std::string &text, const std::string &part)
  {
    return text.find(part) != std::string::npos;
  }
} // namespace

// ---- HDF5 packings, 2D and 3D ---------------------------------------------------

template <typename Dimension>
class PackingIo : public ::testing::Test
{
protected:
  static constexpr int dim = Dimension::value;
  Testing::TemporaryDirectory directory;
};

struct DimensionName
{
  template <typename T>
  static std::string
  GetName(int)
  {
    return std::to_string(T::value) + "D";
  }
};

using Dimensions = ::testing::Types<std::integral_constant<int, 2>, std::integral_constant<int, 3>>;
TYPED_TEST_SUITE(PackingIo, Dimensions, DimensionName);

TYPED_TEST(PackingIo, SaveLoadRoundTripIsBitIdentical)
{
  constexpr int              dim       = TestFixture::dim;
  const ParticleStore<dim>   particles = sample_particles<dim>(20);
  const BondStore<dim>       bonds     = sample_bonds<dim>(20, 13);
  const PackingInfo          info      = sample_info();
  const std::string          filename  = this->directory.file("packing.h5");
  save_packing(filename, particles, bonds, info);

  ParticleStore<dim> p;
  BondStore<dim>     b;
  PackingInfo        i;
  p.add(Vector<dim>(), 1., 1., 1.); // old contents must be replaced
  load_packing(filename, p, b, i);

  expect_identical(particles.position, p.position, "position");
  expect_identical(particles.velocity, p.velocity, "velocity");
  expect_identical(particles.angular_velocity, p.angular_velocity, "angular_velocity");
  expect_identical(particles.radius, p.radius, "radius");
  expect_identical(particles.mass, p.mass, "mass");
  expect_identical(particles.inertia, p.inertia, "inertia");
  expect_identical(particles.material, p.material, "material");
  expect_identical(particles.id, p.id, "id");
  expect_identical(particles.fixed, p.fixed, "fixed");
  expect_identical(std::vector<Vector<dim>>(20), p.force, "force (zero after load)");
  expect_identical(std::vector<AngularVector<dim>>(20, angular_zero<dim>()), p.torque, "torque (zero after load)");
  EXPECT_TRUE(std::signbit(p.position[0][0])) << "negative zero kept";

  ASSERT_EQ(b.size(), bonds.size());
  for (std::size_t k = 0; k < bonds.size(); ++k)
    {
      EXPECT_EQ(b[k].a, bonds[k].a);
      EXPECT_EQ(b[k].b, bonds[k].b);
      EXPECT_TRUE(identical(b[k].state.opening, bonds[k].state.opening));
      EXPECT_TRUE(identical(b[k].state.max_opening, bonds[k].state.max_opening));
      EXPECT_TRUE(identical(b[k].state.shear_force, bonds[k].state.shear_force));
      EXPECT_TRUE(identical(b[k].state.moment, bonds[k].state.moment));
      EXPECT_EQ(b[k].state.status, bonds[k].state.status);
    }

  EXPECT_EQ(i.shape, info.shape);
  EXPECT_TRUE(identical(i.thickness, info.thickness));
  EXPECT_TRUE(identical(i.density, info.density));
  EXPECT_EQ(i.seed, info.seed);
  ASSERT_EQ(i.attributes.size(), info.attributes.size());
  for (const auto &[name, value] : info.attributes)
    {
      ASSERT_EQ(i.attributes.count(name), 1u) << name;
      EXPECT_TRUE(identical(i.attributes.at(name), value)) << name;
    }
}

TYPED_TEST(PackingIo, RoundTripWithoutBondsOrAttributes)
{
  constexpr int            dim       = TestFixture::dim;
  const ParticleStore<dim> particles = sample_particles<dim>(6);
  PackingInfo              info; // empty shape, no attributes
  const std::string        filename = this->directory.file("no_bonds.h5");
  save_packing(filename, particles, BondStore<dim>(), info);

  ParticleStore<dim> p;
  BondStore<dim>     b = sample_bonds<dim>(6, 3);
  PackingInfo        i = sample_info();
  load_packing(filename, p, b, i);
  expect_identical(particles.position, p.position, "position");
  expect_identical(particles.radius, p.radius, "radius");
  EXPECT_TRUE(b.empty());
  EXPECT_EQ(i.shape, "");
  EXPECT_TRUE(i.attributes.empty());
  EXPECT_EQ(i.seed, 0u);
}

TYPED_TEST(PackingIo, LoadingWithTheOtherDimensionThrows)
{
  constexpr int     dim      = TestFixture::dim;
  constexpr int     other    = 5 - dim;
  const std::string filename = this->directory.file("packing.h5");
  save_packing(filename, sample_particles<dim>(5), sample_bonds<dim>(5, 2), sample_info());

  ParticleStore<other> p;
  BondStore<other>     b;
  PackingInfo          i;
  const std::string    message = message_of([&] { load_packing(filename, p, b, i); });
  EXPECT_TRUE(contains(message, filename)) << message;
  EXPECT_TRUE(contains(message, std::to_string(dim) + "D packing")) << message;
  EXPECT_TRUE(contains(message, "Set Dimension = " + std::to_string(dim))) << message;
}

TYPED_TEST(PackingIo, MissingFileThrowsNamingIt)
{
  constexpr int      dim      = TestFixture::dim;
  const std::string  filename = this->directory.file("does_not_exist.h5");
  ParticleStore<dim> p;
  BondStore<dim>     b;
  PackingInfo        i;
  EXPECT_THROW(load_packing(filename, p, b, i), dealii::ExceptionBase);
  const std::string message = message_of([&] { load_packing(filename, p, b, i); });
  EXPECT_TRUE(contains(message, filename)) << message;
  EXPECT_TRUE(contains(message, "does not exist")) << message;
}

TYPED_TEST(PackingIo, NonHdf5FileThrows)
{
  constexpr int     dim      = TestFixture::dim;
  const std::string filename = this->directory.file("text.h5");
  write_text(filename, "0 0 1\n");
  ParticleStore<dim> p;
  BondStore<dim>     b;
  PackingInfo        i;
  const std::string  message = message_of([&] { load_packing(filename, p, b, i); });
  EXPECT_TRUE(contains(message, filename) && contains(message, "not an HDF5 file")) << message;
}

TYPED_TEST(PackingIo, MissingDatasetThrowsAndKeepsTheOldContents)
{
  constexpr int     dim      = TestFixture::dim;
  const std::string filename = this->directory.file("packing.h5");
  save_packing(filename, sample_particles<dim>(5), sample_bonds<dim>(5, 2), sample_info());
  delete_object(filename, "/particles/mass");

  ParticleStore<dim> p;
  p.add(Vector<dim>(), 0.5, 1., 1.);
  BondStore<dim>    b;
  PackingInfo       i;
  const std::string message = message_of([&] { load_packing(filename, p, b, i); });
  EXPECT_TRUE(contains(message, filename) && contains(message, "/particles/mass")) << message;
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p.radius[0], 0.5);
}

TYPED_TEST(PackingIo, InconsistentSizesThrow)
{
  constexpr int     dim      = TestFixture::dim;
  const std::string filename = this->directory.file("packing.h5");
  save_packing(filename, sample_particles<dim>(5), sample_bonds<dim>(5, 2), sample_info());
  delete_object(filename, "/particles/radius");
  create_double_dataset(filename, "/particles/radius", {1e-3, 1e-3, 1e-3, 1e-3}); // 4 radii, 5 particles

  ParticleStore<dim> p;
  BondStore<dim>     b;
  PackingInfo        i;
  const std::string  message = message_of([&] { load_packing(filename, p, b, i); });
  EXPECT_TRUE(contains(message, filename) && contains(message, "/particles/radius") &&
              contains(message, "inconsistent"))
    << message;
}

TYPED_TEST(PackingIo, BondIndexOutOfRangeThrows)
{
  constexpr int     dim      = TestFixture::dim;
  const std::string filename = this->directory.file("packing.h5");
  save_packing(filename, sample_particles<dim>(5), sample_bonds<dim>(5, 2), sample_info());
  overwrite_pairs(filename, {0, 1, 2, 5}); // particle 5 does not exist

  ParticleStore<dim> p;
  BondStore<dim>     b;
  PackingInfo        i;
  const std::string  message = message_of([&] { load_packing(filename, p, b, i); });
  EXPECT_TRUE(contains(message, filename) && contains(message, "bond 1") && contains(message, "5 particles"))
    << message;
}

TYPED_TEST(PackingIo, SavingABondToAMissingParticleThrows)
{
  constexpr int  dim   = TestFixture::dim;
  BondStore<dim> bonds = sample_bonds<dim>(5, 2);
  bonds[1].b           = 7;
  EXPECT_THROW(save_packing(this->directory.file("bad.h5"), sample_particles<dim>(5), bonds, sample_info()),
               dealii::ExceptionBase);
}

TYPED_TEST(PackingIo, UnwritableFileThrowsNamingIt)
{
  constexpr int     dim      = TestFixture::dim;
  const std::string filename = this->directory.file("missing_directory/packing.h5");
  const std::string message =
    message_of([&] { save_packing(filename, sample_particles<dim>(5), BondStore<dim>(), PackingInfo()); });
  EXPECT_TRUE(contains(message, filename)) << message;
}

// ---- text packings -----------------------------------------------------------------

TYPED_TEST(PackingIo, TextExportImportRoundTripIsExact)
{
  constexpr int            dim       = TestFixture::dim;
  const ParticleStore<dim> particles = sample_particles<dim>(25);
  const std::string        filename  = this->directory.file("packing.txt");
  export_packing_text(filename, particles);

  ParticleStore<dim> p;
  import_packing_text(filename, 2650., 0.02, p);
  expect_identical(particles.position, p.position, "position");
  expect_identical(particles.radius, p.radius, "radius");
}

TYPED_TEST(PackingIo, TextWithWrongColumnCountThrowsNamingTheLine)
{
  constexpr int     dim      = TestFixture::dim;
  const std::string filename = this->directory.file("columns.txt");
  // Line 3 has the column count of the other dimension.
  const std::string good = (dim == 2 ? "0 0 1e-3\n" : "0 0 0 1e-3\n");
  const std::string bad  = (dim == 2 ? "1 2 3 4e-3\n" : "1 2 4e-3\n");
  write_text(filename, "# header\n" + good + bad + good);

  ParticleStore<dim> p;
  const std::string  message = message_of([&] { import_packing_text(filename, 2650., 0.02, p); });
  EXPECT_TRUE(contains(message, filename) && contains(message, "line 3") && contains(message, "columns"))
    << message;
}

TYPED_TEST(PackingIo, TextWithNonPositiveRadiusThrows)
{
  constexpr int     dim      = TestFixture::dim;
  const std::string filename = this->directory.file("radius.txt");
  write_text(filename, dim == 2 ? "0 0 1e-3\n1 1 -2e-3\n" : "0 0 0 1e-3\n1 1 1 0\n");

  ParticleStore<dim> p;
  const std::string  message = message_of([&] { import_packing_text(filename, 2650., 0.02, p); });
  EXPECT_TRUE(contains(message, filename) && contains(message, "line 2") && contains(message, "not positive"))
    << message;
}

TEST(PackingText, Import2DGivesExactValuesAndDiskMasses)
{
  const Testing::TemporaryDirectory directory;
  const std::string                 filename = directory.file("disks.txt");
  write_text(filename,
             "# x y r (m)\n"
             "\n"
             "0.001 -0.002 0.0005   # first\n"
             "   \t\n"
             "1.5e-3 2.5e-3 7.5e-4\r\n"
             "-0.01 0 0.001\n");
  const double density = 2650., thickness = 0.02;

  ParticleStore<2> p;
  import_packing_text(filename, density, thickness, p);
  ASSERT_EQ(p.size(), 3u);
  const double x[3] = {0.001, 1.5e-3, -0.01}, y[3] = {-0.002, 2.5e-3, 0.}, r[3] = {0.0005, 7.5e-4, 0.001};
  for (unsigned int i = 0; i < 3; ++i)
    {
      EXPECT_EQ(p.position[i][0], x[i]);
      EXPECT_EQ(p.position[i][1], y[i]);
      EXPECT_EQ(p.radius[i], r[i]);
      const double mass = density * M_PI * r[i] * r[i] * thickness;
      EXPECT_NEAR(p.mass[i], mass, 1e-15 * mass);
      EXPECT_NEAR(p.inertia[i], 0.5 * mass * r[i] * r[i], 1e-15 * mass * r[i] * r[i]);
      EXPECT_EQ(p.id[i], i);
      EXPECT_EQ(p.material[i], 0u);
      EXPECT_EQ(p.fixed[i], 0u);
      EXPECT_EQ(p.angular_velocity[i], 0.);
    }
}

TEST(PackingText, Import3DGivesExactValuesAndSphereMasses)
{
  const Testing::TemporaryDirectory directory;
  const std::string                 filename = directory.file("spheres.txt");
  write_text(filename, "0.1 0.2 0.3 0.01\n#\n-1e-3 +2e-3 3e-3 2e-4\n");
  const double density = 2000.;

  ParticleStore<3> p;
  import_packing_text(filename, density, 0., p);
  ASSERT_EQ(p.size(), 2u);
  const double x[2][3] = {{0.1, 0.2, 0.3}, {-1e-3, 2e-3, 3e-3}}, r[2] = {0.01, 2e-4};
  for (unsigned int i = 0; i < 2; ++i)
    {
      for (unsigned int d = 0; d < 3; ++d)
        EXPECT_EQ(p.position[i][d], x[i][d]);
      EXPECT_EQ(p.radius[i], r[i]);
      const double mass = density * 4. / 3. * M_PI * r[i] * r[i] * r[i];
      EXPECT_NEAR(p.mass[i], mass, 1e-15 * mass);
    }
}

TEST(PackingText, MalformedLineThrowsNamingTheLineNumber)
{
  const Testing::TemporaryDirectory directory;
  const std::string                 filename = directory.file("malformed.txt");
  write_text(filename, "# comment\n0 0 1e-3\n\n1e-3 abc 2e-4\n");

  ParticleStore<2>  p;
  const std::string message = message_of([&] { import_packing_text(filename, 2650., 0.02, p); });
  EXPECT_TRUE(contains(message, filename)) << message;
  EXPECT_TRUE(contains(message, "line 4")) << message;
  EXPECT_TRUE(contains(message, "1e-3 abc 2e-4")) << message;
  EXPECT_TRUE(contains(message, "'abc'")) << message;
  EXPECT_EQ(p.size(), 0u) << "nothing imported on failure";
}

TEST(PackingText, NumberWithTrailingGarbageThrows)
{
  const Testing::TemporaryDirectory directory;
  const std::string                 filename = directory.file("garbage.txt");
  write_text(filename, "0 0 1e-3x\n");
  ParticleStore<2> p;
  EXPECT_THROW(import_packing_text(filename, 2650., 0.02, p), dealii::ExceptionBase);
  write_text(filename, "0 nan 1e-3\n");
  EXPECT_THROW(import_packing_text(filename, 2650., 0.02, p), dealii::ExceptionBase);
}

TEST(PackingText, MissingFileThrowsNamingIt)
{
  const Testing::TemporaryDirectory directory;
  const std::string                 filename = directory.file("nothing.txt");
  ParticleStore<3>                  p;
  const std::string message = message_of([&] { import_packing_text(filename, 2650., 0., p); });
  EXPECT_TRUE(contains(message, filename)) << message;
}
