#include <dem/particle_output.h>
#include <dem/vtu_writer.h>

#include <gtest/gtest.h>
#include <zlib.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <sstream>

#include "../temporary_directory.h"

using namespace DEM;

namespace
{
  // ---- an independent reader for what write_vtu() produces ---------------------

  /** RFC 4648 base64 decoder; fails the test on characters outside the alphabet. */
  std::vector<unsigned char>
  base64_decode(const std::string &text)
  {
    auto value_of = [](const char c) -> int {
      if (c >= 'A' && c <= 'Z')
        return c - 'A';
      if (c >= 'a' && c <= 'z')
        return c - 'a' + 26;
      if (c >= '0' && c <= '9')
        return c - '0' + 52;
      if (c == '+')
        return 62;
      if (c == '/')
        return 63;
      return -1;
    };
    std::vector<unsigned char> out;
    EXPECT_EQ(text.size() % 4, 0u) << "base64 length must be a multiple of 4";
    for (std::size_t i = 0; i + 4 <= text.size(); i += 4)
      {
        unsigned int group = 0, n_padding = 0;
        for (unsigned int k = 0; k < 4; ++k)
          {
            const char c = text[i + k];
            if (c == '=')
              {
                EXPECT_GE(i + 4, text.size()) << "padding only at the end";
                ++n_padding;
                group <<= 6;
                continue;
              }
            const int v = value_of(c);
            EXPECT_GE(v, 0) << "invalid base64 character '" << c << "'";
            group = (group << 6) | static_cast<unsigned int>(std::max(v, 0));
          }
        out.push_back((group >> 16) & 0xFF);
        if (n_padding < 2)
          out.push_back((group >> 8) & 0xFF);
        if (n_padding < 1)
          out.push_back(group & 0xFF);
      }
    return out;
  }

  std::string
  read_file(const std::string &filename)
  {
    std::ifstream      in(filename);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  }

  std::size_t
  count(const std::string &text, const std::string &part)
  {
    std::size_t n = 0;
    for (std::size_t at = text.find(part); at != std::string::npos; at = text.find(part, at + 1))
      ++n;
    return n;
  }

  /** Value of the first attribute @p name="..." in @p xml. */
  std::string
  attribute(const std::string &xml, const std::string &name)
  {
    const std::string key   = name + "=\"";
    const std::size_t begin = xml.find(key);
    if (begin == std::string::npos)
      return "<missing>";
    const std::size_t value = begin + key.size();
    return xml.substr(value, xml.find('"', value) - value);
  }

  /** The opening tag and the base64 text of the DataArray called @p name. */
  std::pair<std::string, std::string>
  data_array(const std::string &xml, const std::string &name)
  {
    const std::size_t name_at = xml.find("Name=\"" + name + "\"");
    if (name_at == std::string::npos)
      {
        ADD_FAILURE() << "no DataArray " << name;
        return {};
      }
    const std::size_t tag_begin = xml.rfind('<', name_at);
    const std::size_t tag_end   = xml.find('>', name_at);
    const std::size_t data_end  = xml.find("</DataArray>", tag_end);
    std::string       data      = xml.substr(tag_end + 1, data_end - tag_end - 1);
    data.erase(std::remove_if(data.begin(), data.end(), [](const char c) { return std::isspace(c); }), data.end());
    return {xml.substr(tag_begin, tag_end - tag_begin + 1), data};
  }

  /** Decode a DataArray: check its UInt64 byte-count header (uncompressed) or
   *  its block header and zlib blocks (the file's compressor
   *  vtkZLibDataCompressor), return the values. */
  template <typename T>
  std::vector<T>
  decode_array(const std::string &xml, const std::string &name)
  {
    const std::string text = data_array(xml, name).second;
    std::vector<unsigned char> data;
    if (xml.find("compressor=\"vtkZLibDataCompressor\"") == std::string::npos)
      {
        const std::vector<unsigned char> bytes   = base64_decode(text);
        std::uint64_t                    n_bytes = 0;
        EXPECT_GE(bytes.size(), sizeof(n_bytes)) << name;
        if (bytes.size() < sizeof(n_bytes))
          return {};
        std::memcpy(&n_bytes, bytes.data(), sizeof(n_bytes));
        EXPECT_EQ(n_bytes, bytes.size() - sizeof(n_bytes)) << name << ": header and data length differ";
        data.assign(bytes.begin() + sizeof(n_bytes), bytes.end());
      }
    else
      {
        // The header is its own base64 stream: 3 + n_blocks UInt64.
        const std::vector<unsigned char> first = base64_decode(text.substr(0, 32)); // 24 bytes
        std::uint64_t                    head[3];
        std::memcpy(head, first.data(), sizeof(head));
        const std::size_t header_bytes = 8 * (3 + head[0]);
        const std::size_t header_chars = 4 * ((header_bytes + 2) / 3);
        const std::vector<unsigned char> header_raw = base64_decode(text.substr(0, header_chars));
        std::vector<std::uint64_t>       header(3 + head[0]);
        std::memcpy(header.data(), header_raw.data(), header_bytes);
        const std::vector<unsigned char> blocks = base64_decode(text.substr(header_chars));
        std::size_t                      at     = 0;
        for (std::uint64_t b = 0; b < header[0]; ++b)
          {
            uLongf size = b + 1 < header[0] ? header[1] : header[2];
            std::vector<unsigned char> out(size);
            EXPECT_EQ(uncompress(out.data(), &size, blocks.data() + at, header[3 + b]), Z_OK) << name << " block " << b;
            EXPECT_EQ(size, b + 1 < header[0] ? header[1] : header[2]) << name << " block " << b;
            at += header[3 + b];
            data.insert(data.end(), out.begin(), out.end());
          }
        EXPECT_EQ(at, blocks.size()) << name << ": the compressed sizes do not add up to the data";
      }
    EXPECT_EQ(data.size() % sizeof(T), 0u) << name;
    std::vector<T> values(data.size() / sizeof(T));
    if (!values.empty()) // memcpy from or to the null data() of an empty vector is undefined (UBSan)
      std::memcpy(values.data(), data.data(), values.size() * sizeof(T));
    return values;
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

  template <int dim>
  Vector<3>
  to_3d(const Vector<dim> &v)
  {
    Vector<3> w;
    for (unsigned int d = 0; d < dim; ++d)
      w[d] = v[d];
    return w;
  }

  Vector<3>
  point(const std::vector<double> &points, const std::size_t i)
  {
    Vector<3> x;
    for (unsigned int d = 0; d < 3; ++d)
      x[d] = points[3 * i + d];
    return x;
  }
} // namespace

// ---- base64 -------------------------------------------------------------------------

TEST(Base64, MatchesTheRfc4648TestVectors)
{
  const std::pair<std::string, std::string> vectors[] = {{"", ""},
                                                         {"f", "Zg=="},
                                                         {"fo", "Zm8="},
                                                         {"foo", "Zm9v"},
                                                         {"foob", "Zm9vYg=="},
                                                         {"fooba", "Zm9vYmE="},
                                                         {"foobar", "Zm9vYmFy"}};
  for (const auto &[plain, encoded] : vectors)
    EXPECT_EQ(internal::base64_encode(plain.data(), plain.size()), encoded) << plain;
}

TEST(Base64, DecodesBackToTheOriginalBytes)
{
  std::mt19937                       rng(3);
  std::uniform_int_distribution<int> byte(0, 255);
  for (std::size_t n = 0; n < 70; ++n)
    {
      std::vector<unsigned char> data(n);
      for (auto &b : data)
        b = static_cast<unsigned char>(byte(rng));
      EXPECT_EQ(base64_decode(internal::base64_encode(data.data(), n)), data) << n << " bytes";
    }
}

// ---- VTU and PVD -------------------------------------------------------------------

TEST(VtuWriter, ArraysDecodeToTheOriginalBytes)
{
  const Testing::TemporaryDirectory directory;
  const std::string                 filename = directory.file("grid.vtu");

  VtuGrid grid;
  grid.add_point(0., 0., 0.);
  grid.add_point(1. / 3., 0., 0.);
  grid.add_point(0., 2. / 3., -1e-300);
  grid.add_point(0.1, 0.2, 0.3);
  grid.add_cell(VtkCellType::vertex, {3});
  grid.add_cell(VtkCellType::line, {0, 1});
  grid.add_cell(VtkCellType::polygon, {0, 1, 2});
  const std::vector<double>       radius = {1e-3, 2e-3, M_PI, -0.};
  const std::vector<std::int64_t> id     = {7, -1, 1ll << 40, 0};
  const std::vector<double>       normal = {1., 0., 0., 0., 1., 0., 0., 0., 1.};
  grid.point_data                        = {{"radius", 1, radius}, {"id", 1, id}};
  grid.cell_data                         = {{"normal", 3, normal}};
  write_vtu(filename, grid);

  const std::string xml = read_file(filename);
  EXPECT_EQ(attribute(xml, "type"), "UnstructuredGrid");
  EXPECT_EQ(attribute(xml, "header_type"), "UInt64");
  EXPECT_EQ(attribute(xml, "byte_order"), "LittleEndian");
  EXPECT_EQ(attribute(xml, "NumberOfPoints"), "4");
  EXPECT_EQ(attribute(xml, "NumberOfCells"), "3");
  EXPECT_EQ(count(xml, "<DataArray"), 3u + 3u + 1u);
  EXPECT_EQ(count(xml, "</DataArray>"), 7u);
  EXPECT_EQ(count(xml, "</VTKFile>"), 1u);

  auto same_bytes = [](const auto &expected, const auto &actual) {
    return expected.size() == actual.size() &&
           std::memcmp(expected.data(), actual.data(), expected.size() * sizeof(expected[0])) == 0;
  };
  EXPECT_TRUE(same_bytes(grid.points, decode_array<double>(xml, "Points")));
  EXPECT_TRUE(same_bytes(radius, decode_array<double>(xml, "radius")));
  EXPECT_TRUE(same_bytes(id, decode_array<std::int64_t>(xml, "id")));
  EXPECT_TRUE(same_bytes(normal, decode_array<double>(xml, "normal")));
  EXPECT_EQ(decode_array<std::int64_t>(xml, "connectivity"), (std::vector<std::int64_t>{3, 0, 1, 0, 1, 2}));
  EXPECT_EQ(decode_array<std::int64_t>(xml, "offsets"), (std::vector<std::int64_t>{1, 3, 6}));
  EXPECT_EQ(decode_array<std::uint8_t>(xml, "types"), (std::vector<std::uint8_t>{1, 3, 7}));

  EXPECT_NE(data_array(xml, "radius").first.find("type=\"Float64\""), std::string::npos);
  EXPECT_NE(data_array(xml, "id").first.find("type=\"Int64\""), std::string::npos);
  EXPECT_NE(data_array(xml, "normal").first.find("NumberOfComponents=\"3\""), std::string::npos);
}

TEST(VtuWriter, CompressedArraysOfManyBlocksDecodeToTheUncompressedOnes)
{
  const Testing::TemporaryDirectory directory;
  // 10^4 points: 240 kB of coordinates, 8 blocks of 32 KiB, the last one shorter.
  VtuGrid                   grid;
  std::vector<double>       radius;
  std::vector<std::int64_t> id;
  std::mt19937_64           random(3);
  std::uniform_real_distribution<double> u(-1., 1.);
  for (int i = 0; i < 10000; ++i)
    {
      grid.add_point(u(random), u(random), 0.);
      grid.add_cell(VtkCellType::vertex, {i});
      radius.push_back(1e-3);
      id.push_back(i);
    }
  grid.point_data = {{"radius", 1, radius}, {"id", 1, id}};
  write_vtu(directory.file("z.vtu"), grid);
  write_vtu(directory.file("raw.vtu"), grid, VtuCompression::none);
  const std::string z = read_file(directory.file("z.vtu")), raw = read_file(directory.file("raw.vtu"));
  EXPECT_EQ(attribute(z, "compressor"), "vtkZLibDataCompressor");
  EXPECT_EQ(attribute(raw, "compressor"), "<missing>");
  for (const std::string name : {"Points", "radius"})
    EXPECT_EQ(decode_array<double>(z, name), decode_array<double>(raw, name)) << name;
  for (const std::string name : {"id", "connectivity", "offsets"})
    EXPECT_EQ(decode_array<std::int64_t>(z, name), decode_array<std::int64_t>(raw, name)) << name;
  EXPECT_EQ(decode_array<std::int64_t>(z, "id"), id);
  EXPECT_EQ(decode_array<double>(z, "Points"), grid.points);
  // Constant radii, counting ids and offsets compress to a small fraction; random
  // coordinates hardly at all: the file must still be smaller.
  EXPECT_LT(data_array(z, "radius").second.size(), data_array(raw, "radius").second.size() / 20);
  EXPECT_LT(z.size(), raw.size());
}

TEST(VtuWriter, EmptyGridIsValid)
{
  const Testing::TemporaryDirectory directory;
  const std::string                 filename = directory.file("empty.vtu");
  VtuGrid                           grid;
  grid.cell_data = {{"status", 1, std::vector<std::int64_t>()}};
  write_vtu(filename, grid);
  const std::string xml = read_file(filename);
  EXPECT_EQ(attribute(xml, "NumberOfPoints"), "0");
  EXPECT_EQ(attribute(xml, "NumberOfCells"), "0");
  EXPECT_TRUE(decode_array<double>(xml, "Points").empty());
  EXPECT_TRUE(decode_array<std::int64_t>(xml, "status").empty());
}

TEST(VtuWriter, FieldOfTheWrongLengthThrows)
{
  const Testing::TemporaryDirectory directory;
  const std::string                 filename = directory.file("bad.vtu");
  VtuGrid                           grid;
  grid.add_point(0., 0., 0.);
  grid.add_point(1., 0., 0.);
  grid.add_cell(VtkCellType::line, {0, 1});
  grid.point_data        = {{"velocity", 3, std::vector<double>(5)}};
  const std::string what = message_of([&] { write_vtu(filename, grid); });
  EXPECT_NE(what.find(filename), std::string::npos) << what;
  EXPECT_NE(what.find("velocity"), std::string::npos) << what;

  grid.point_data.clear();
  grid.add_cell(VtkCellType::line, {0, 2}); // point 2 does not exist
  EXPECT_THROW(write_vtu(filename, grid), dealii::ExceptionBase);
}

TEST(VtuWriter, UnwritableFileThrowsNamingIt)
{
  const Testing::TemporaryDirectory directory;
  const std::string                 filename = directory.file("no_such_directory/grid.vtu");
  const std::string                 what     = message_of([&] { write_vtu(filename, VtuGrid()); });
  EXPECT_NE(what.find(filename), std::string::npos) << what;
}

TEST(PvdCollection, HasOneDataSetPerEntryWithItsTime)
{
  const Testing::TemporaryDirectory directory;
  const std::string                 filename = directory.file("particles.pvd");
  PvdCollection                     pvd(filename);
  EXPECT_FALSE(std::filesystem::exists(filename));

  const double times[] = {0., 1e-6, 0.1 + 0.2, 12.5};
  for (unsigned int k = 0; k < 4; ++k)
    {
      const std::string data_file = "particles_" + std::to_string(k) + ".vtu";
      pvd.add(times[k], data_file);

      // After every entry the collection on disk is complete.
      const std::string xml = read_file(filename);
      EXPECT_EQ(attribute(xml, "type"), "Collection");
      EXPECT_EQ(count(xml, "<DataSet "), k + 1);
      EXPECT_EQ(count(xml, "</Collection>"), 1u);
      EXPECT_EQ(count(xml, "</VTKFile>"), 1u);
      EXPECT_FALSE(std::filesystem::exists(filename + ".tmp"));

      // The last DataSet names the new file and its exact time.
      const std::string last = xml.substr(xml.rfind("<DataSet "));
      EXPECT_EQ(attribute(last, "file"), data_file);
      EXPECT_EQ(std::strtod(attribute(last, "timestep").c_str(), nullptr), times[k]);
    }
  ASSERT_EQ(pvd.entries().size(), 4u);
  EXPECT_EQ(pvd.entries()[2].first, 0.1 + 0.2);
}

// ---- particles, bonds and cracks in 2D and 3D ----------------------------------------

template <typename Dimension>
class ParticleOutput : public ::testing::Test
{
protected:
  static constexpr int        dim = Dimension::value;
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
TYPED_TEST_SUITE(ParticleOutput, Dimensions, DimensionName);

TYPED_TEST(ParticleOutput, ParticlesAreVerticesWithTheirData)
{
  constexpr int      dim = TestFixture::dim;
  ParticleStore<dim> p;
  for (unsigned int i = 0; i < 3; ++i)
    {
      Vector<dim> x;
      for (unsigned int d = 0; d < dim; ++d)
        x[d] = 0.1 * i + 0.01 * d;
      p.add(x, 1e-3 * (i + 1), 2650., 0.02, i);
      for (unsigned int d = 0; d < dim; ++d)
        {
          p.velocity[i][d] = i + 0.5 * d;
          p.force[i][d]    = -1. * i - d;
        }
      if constexpr (dim == 2)
        p.angular_velocity[i] = 10. * (i + 1);
      else
        for (unsigned int d = 0; d < 3; ++d)
          p.angular_velocity[i][d] = 10. * (i + 1) + d;
    }
  const std::vector<double> broken_bonds = {0., 2., 1.};
  const std::string         filename     = this->directory.file("particles.vtu");
  write_particles_vtu(filename, p, {{"broken_bonds", 1, broken_bonds}, {"stress", 9, std::vector<double>(27, 1.)}});

  const std::string xml = read_file(filename);
  EXPECT_EQ(attribute(xml, "NumberOfPoints"), "3");
  EXPECT_EQ(attribute(xml, "NumberOfCells"), "3");
  EXPECT_EQ(decode_array<std::uint8_t>(xml, "types"), std::vector<std::uint8_t>(3, 1));
  EXPECT_EQ(decode_array<std::int64_t>(xml, "connectivity"), (std::vector<std::int64_t>{0, 1, 2}));
  EXPECT_EQ(decode_array<double>(xml, "radius"), p.radius);
  EXPECT_EQ(decode_array<std::int64_t>(xml, "id"), (std::vector<std::int64_t>{0, 1, 2}));
  EXPECT_EQ(decode_array<std::int64_t>(xml, "material"), (std::vector<std::int64_t>{0, 1, 2}));
  EXPECT_EQ(decode_array<double>(xml, "broken_bonds"), broken_bonds);
  EXPECT_EQ(decode_array<double>(xml, "stress").size(), 27u);

  const std::vector<double> points   = decode_array<double>(xml, "Points");
  const std::vector<double> velocity = decode_array<double>(xml, "velocity");
  const std::vector<double> force    = decode_array<double>(xml, "force");
  const std::vector<double> omega    = decode_array<double>(xml, "angular_velocity");
  ASSERT_EQ(points.size(), 9u);
  ASSERT_EQ(velocity.size(), 9u);
  ASSERT_EQ(force.size(), 9u);
  ASSERT_EQ(omega.size(), 9u);
  for (unsigned int i = 0; i < 3; ++i)
    {
      EXPECT_EQ(point(points, i), to_3d<dim>(p.position[i]));
      EXPECT_EQ(point(velocity, i), to_3d<dim>(p.velocity[i]));
      EXPECT_EQ(point(force, i), to_3d<dim>(p.force[i]));
      if constexpr (dim == 2)
        {
          Vector<3> about_z;
          about_z[2] = p.angular_velocity[i];
          EXPECT_EQ(point(omega, i), about_z);
        }
      else
        EXPECT_EQ(point(omega, i), p.angular_velocity[i]);
    }
}

namespace
{
  /** @p n particles of radius 1 mm in a row along x, touching. */
  template <int dim>
  ParticleStore<dim>
  touching_row(const unsigned int n)
  {
    ParticleStore<dim> p;
    for (unsigned int i = 0; i < n; ++i)
      {
        Vector<dim> x;
        x[0] = 2e-3 * i;
        p.add(x, 1e-3, 2650., 0.02);
      }
    return p;
  }
} // namespace

TYPED_TEST(ParticleOutput, BondsOutputSkipsBrokenOnes)
{
  constexpr int            dim = TestFixture::dim;
  const ParticleStore<dim> p   = touching_row<dim>(4);
  BondStore<dim> bonds(3);
  const BondStatus status[3] = {BondStatus::intact, BondStatus::broken, BondStatus::softening};
  for (unsigned int k = 0; k < 3; ++k)
    {
      bonds[k].a                 = k;
      bonds[k].b                 = k + 1;
      bonds[k].state.status      = status[k];
      bonds[k].state.opening     = 1e-7 * k;
      bonds[k].state.max_opening = 2e-7 * k;
    }
  // Bond 2 softening at the middle of the softening branch: default bond material
  // (E = 50 GPa, sigma_c = 20 MPa, beta = 0.1, lambda = 1), R_a = R_b = 1 mm:
  // u_c = sigma_c (R_a + R_b)/E = 0.8 um, u_f = u_c (1 + 1/beta) = 8.8 um, w = 4.8 um:
  // T_env = T_max/2 (T_max = sigma_c A: 2D A = 2 R t = 4e-5 m^2 with t = 0.02 m, 800 N;
  // 3D A = pi R^2, 20 pi N); secant damage 1 - T_env/(k_n w) = 1 - u_c/(2 w) = 11/12.
  bonds[2].state.opening     = 4.8e-6;
  bonds[2].state.max_opening = 4.8e-6;
  bonds[2].state.shear_force[0] = 3.;
  bonds[2].state.shear_force[1] = -4.;
  if constexpr (dim == 2)
    bonds[2].state.moment = 0.25;
  else
    bonds[2].state.moment[2] = 0.25;
  const std::vector<Material> materials(1);
  const std::string filename = this->directory.file("bonds.vtu");
  write_bonds_vtu(filename, p, bonds, materials, 0.02);

  const std::string xml = read_file(filename);
  EXPECT_EQ(attribute(xml, "NumberOfPoints"), "4");
  EXPECT_EQ(attribute(xml, "NumberOfCells"), "2");
  EXPECT_EQ(decode_array<std::uint8_t>(xml, "types"), std::vector<std::uint8_t>(2, 3));
  EXPECT_EQ(decode_array<std::int64_t>(xml, "connectivity"), (std::vector<std::int64_t>{0, 1, 2, 3}));
  EXPECT_EQ(decode_array<std::int64_t>(xml, "status"), (std::vector<std::int64_t>{0, 1}));
  EXPECT_EQ(decode_array<std::int64_t>(xml, "bond"), (std::vector<std::int64_t>{0, 2}));
  EXPECT_EQ(decode_array<std::int64_t>(xml, "id_a"), (std::vector<std::int64_t>{0, 2}));
  EXPECT_EQ(decode_array<std::int64_t>(xml, "id_b"), (std::vector<std::int64_t>{1, 3}));
  EXPECT_EQ(decode_array<double>(xml, "opening"), (std::vector<double>{0., 4.8e-6}));
  EXPECT_EQ(decode_array<double>(xml, "max_opening"), (std::vector<double>{0., 4.8e-6}));
  const std::vector<double> tension = decode_array<double>(xml, "tension");
  const std::vector<double> damage  = decode_array<double>(xml, "damage");
  ASSERT_EQ(tension.size(), 2u);
  ASSERT_EQ(damage.size(), 2u);
  EXPECT_EQ(tension[0], 0.);
  EXPECT_EQ(damage[0], 0.);
  EXPECT_NEAR(tension[1], dim == 2 ? 400. : 10. * M_PI, 1e-9 * 400.);
  EXPECT_NEAR(damage[1], 11. / 12., 1e-12);
  const std::vector<double> shear  = decode_array<double>(xml, "shear_force");
  const std::vector<double> moment = decode_array<double>(xml, "moment");
  ASSERT_EQ(shear.size(), 6u);
  ASSERT_EQ(moment.size(), 6u);
  EXPECT_EQ(shear[3], 3.);
  EXPECT_EQ(shear[4], -4.);
  EXPECT_EQ(moment[5], 0.25);
}

TYPED_TEST(ParticleOutput, ContactNetworkHasTheContactForces)
{
  constexpr int            dim = TestFixture::dim;
  const ParticleStore<dim> p   = touching_row<dim>(3);
  std::vector<ContactForce<dim>> contacts(1);
  contacts[0].a        = 2;
  contacts[0].b        = 1;
  contacts[0].normal   = 12.;
  contacts[0].shear[1] = 5.;
  const std::string filename = this->directory.file("contacts.vtu");
  write_contacts_vtu(filename, p, contacts);
  const std::string xml = read_file(filename);
  EXPECT_EQ(attribute(xml, "NumberOfPoints"), "3");
  EXPECT_EQ(attribute(xml, "NumberOfCells"), "1");
  EXPECT_EQ(decode_array<std::int64_t>(xml, "connectivity"), (std::vector<std::int64_t>{2, 1}));
  EXPECT_EQ(decode_array<double>(xml, "normal_force"), std::vector<double>{12.});
  EXPECT_EQ(decode_array<double>(xml, "shear_force"), (std::vector<double>{0., 5., 0.}));
  EXPECT_EQ(decode_array<double>(xml, "force"), std::vector<double>{13.}); // 5-12-13
  contacts[0].b = 3;
  EXPECT_NE(message_of([&] { write_contacts_vtu(filename, p, contacts); }).find("particle 3"), std::string::npos);
}

namespace
{
  /** Two particles along a skew direction with a gap, bond 1 (of 2) broken. */
  template <int dim>
  struct CrackScene
  {
    ParticleStore<dim>    particles;
    BondStore<dim>        bonds;
    std::vector<Material> materials;
    Vector<dim>           normal;
    Vector<dim>           contact_point;
    double                bond_radius;

    CrackScene()
    {
      const double r_a = 1e-3, r_b = 0.8e-3, gap = 0.3e-3;
      for (unsigned int d = 0; d < dim; ++d)
        normal[d] = 1. + d * d; // (1, 2) or (1, 2, 5)
      normal /= normal.norm();
      Vector<dim> x_a;
      x_a[0] = 0.01;
      x_a[1] = -0.02;
      particles.add(x_a, r_a, 2650., 0.02, 1);
      particles.add(x_a + (r_a + r_b + gap) * normal, r_b, 2650., 0.02, 0);
      particles.add(x_a - 3. * r_a * normal, r_a, 2650., 0.02, 0);

      materials.resize(2);
      materials[0].bond.radius_multiplier = 0.9;
      materials[1].bond.radius_multiplier = 0.7; // particle a's material is the one used
      bond_radius                         = 0.7 * r_b;
      contact_point                       = x_a + (r_a + 0.5 * gap) * normal;

      bonds.resize(2);
      bonds[0].a            = 0;
      bonds[0].b            = 2;
      bonds[1].a            = 0;
      bonds[1].b            = 1;
      bonds[1].state.status = BondStatus::broken;
    }
  };
} // namespace

TEST(CrackOutput, TwoDimensionalCrackIsASegmentAcrossTheCentreLine)
{
  const Testing::TemporaryDirectory directory;
  const std::string                 filename = directory.file("cracks.vtu");
  const CrackScene<2>               scene;
  write_cracks_vtu(filename, scene.particles, scene.bonds, scene.materials, {-1, 2});

  const std::string xml = read_file(filename);
  EXPECT_EQ(attribute(xml, "NumberOfPoints"), "2");
  EXPECT_EQ(attribute(xml, "NumberOfCells"), "1");
  EXPECT_EQ(decode_array<std::uint8_t>(xml, "types"), std::vector<std::uint8_t>{3});
  EXPECT_EQ(decode_array<std::int64_t>(xml, "type"), std::vector<std::int64_t>{2});
  EXPECT_EQ(decode_array<std::int64_t>(xml, "bond"), std::vector<std::int64_t>{1});

  const std::vector<double> points = decode_array<double>(xml, "Points");
  ASSERT_EQ(points.size(), 6u);
  const Vector<3> start = point(points, 0), end = point(points, 1);
  const Vector<3> n = to_3d<2>(scene.normal), c = to_3d<2>(scene.contact_point);
  const double    tolerance = 1e-12 * scene.bond_radius;
  EXPECT_EQ(start[2], 0.);
  EXPECT_EQ(end[2], 0.);
  EXPECT_NEAR((end - start).norm(), 2. * scene.bond_radius, tolerance);
  EXPECT_NEAR((end - start) * n, 0., tolerance) << "perpendicular to the centre line";
  EXPECT_NEAR((0.5 * (start + end) - c).norm(), 0., tolerance) << "centred on the contact point";
}

TEST(CrackOutput, ThreeDimensionalCrackIsA16GonInTheContactPlane)
{
  const Testing::TemporaryDirectory directory;
  const std::string                 filename = directory.file("cracks.vtu");
  const CrackScene<3>               scene;
  write_cracks_vtu(filename, scene.particles, scene.bonds, scene.materials);

  const std::string xml = read_file(filename);
  EXPECT_EQ(attribute(xml, "NumberOfPoints"), "16");
  EXPECT_EQ(attribute(xml, "NumberOfCells"), "1");
  EXPECT_EQ(decode_array<std::uint8_t>(xml, "types"), std::vector<std::uint8_t>{7});
  EXPECT_EQ(decode_array<std::int64_t>(xml, "offsets"), std::vector<std::int64_t>{16});
  EXPECT_EQ(decode_array<std::int64_t>(xml, "type"), std::vector<std::int64_t>{-1});
  EXPECT_EQ(decode_array<std::int64_t>(xml, "bond"), std::vector<std::int64_t>{1});

  const std::vector<double> points = decode_array<double>(xml, "Points");
  ASSERT_EQ(points.size(), 3u * crack_polygon_sides);
  const double tolerance = 1e-12 * scene.bond_radius;
  Vector<3>    mean;
  for (unsigned int k = 0; k < crack_polygon_sides; ++k)
    {
      const Vector<3> r = point(points, k) - scene.contact_point;
      EXPECT_NEAR(r.norm(), scene.bond_radius, tolerance) << "vertex " << k;
      EXPECT_NEAR(r * scene.normal, 0., tolerance) << "vertex " << k;
      // Consecutive vertices are 2 pi / 16 apart (an ordered polygon, not a star).
      const Vector<3> next = point(points, (k + 1) % crack_polygon_sides) - scene.contact_point;
      EXPECT_NEAR((next - r).norm(), 2. * scene.bond_radius * std::sin(M_PI / crack_polygon_sides), tolerance);
      EXPECT_GT(cross(r, next) * scene.normal, 0.) << "counter-clockwise about the normal";
      mean += point(points, k) / crack_polygon_sides;
    }
  EXPECT_NEAR((mean - scene.contact_point).norm(), 0., tolerance);
}

TEST(CrackOutput, CrackTypesOfTheWrongLengthThrow)
{
  const Testing::TemporaryDirectory directory;
  const CrackScene<2>               scene;
  EXPECT_THROW(write_cracks_vtu(directory.file("cracks.vtu"), scene.particles, scene.bonds, scene.materials, {1}),
               dealii::ExceptionBase);
}
