#include <deal.II/base/exceptions.h>

#include <dem/neighbor_list.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <type_traits>
#include <vector>

using namespace DEM;

namespace
{
  constexpr double r_min        = 1e-3; // m
  constexpr double radius_ratio = 1.66; // R_max / R_min of the packings

  template <int dim>
  struct Packing
  {
    std::vector<Vector<dim>> position;
    std::vector<double>      radius;
  };

  template <int dim>
  double
  ball_volume(const double r)
  {
    return dim == 2 ? M_PI * r * r : 4. / 3. * M_PI * r * r * r;
  }

  /** @p n particles, radii uniform in [r_min, 1.66 r_min], centres uniform in a
   *  cube sized so that the summed particle volume is @p solid_fraction of it
   *  (above ~0.6 many particles overlap, as in a packed specimen). */
  template <int dim>
  Packing<dim>
  random_packing(const unsigned int n, const double solid_fraction, const unsigned int seed)
  {
    std::mt19937                           rng(seed);
    std::uniform_real_distribution<double> radius_distribution(r_min, radius_ratio * r_min);
    Packing<dim>                           p;
    double                                 volume = 0.;
    for (unsigned int i = 0; i < n; ++i)
      {
        p.radius.push_back(radius_distribution(rng));
        volume += ball_volume<dim>(p.radius.back());
      }
    const double                           side = std::pow(volume / solid_fraction, 1. / dim);
    std::uniform_real_distribution<double> coordinate(0., side);
    for (unsigned int i = 0; i < n; ++i)
      {
        Vector<dim> x;
        for (unsigned int d = 0; d < dim; ++d)
          x[d] = coordinate(rng);
        p.position.push_back(x);
      }
    return p;
  }

  /** O(N^2) reference: every pair i < j with |x_i - x_j| < R_i + R_j + skin. */
  template <int dim>
  std::vector<ParticlePair>
  brute_force(const Packing<dim> &p, const double skin)
  {
    std::vector<ParticlePair> pairs;
    for (std::uint32_t i = 0; i < p.position.size(); ++i)
      for (std::uint32_t j = i + 1; j < p.position.size(); ++j)
        {
          const double reach = p.radius[i] + p.radius[j] + skin;
          if ((p.position[i] - p.position[j]).norm_square() < reach * reach)
            pairs.emplace_back(i, j);
        }
    return pairs;
  }

  /** Strictly increasing (so no duplicates) and i < j in every pair. */
  bool
  sorted_and_ordered(const std::vector<ParticlePair> &pairs)
  {
    for (std::size_t k = 0; k < pairs.size(); ++k)
      if (pairs[k].first >= pairs[k].second || (k > 0 && !(pairs[k - 1] < pairs[k])))
        return false;
    return true;
  }

  /** A displacement of length @p length in a random direction. */
  template <int dim>
  Vector<dim>
  random_displacement(std::mt19937 &rng, const double length)
  {
    std::normal_distribution<double> normal(0., 1.);
    Vector<dim>                      u;
    do
      for (unsigned int d = 0; d < dim; ++d)
        u[d] = normal(rng);
    while (u.norm() < 1e-3);
    return u * (length / u.norm());
  }
} // namespace

template <typename T>
class NeighborListTest : public ::testing::Test
{};
using Dimensions = ::testing::Types<std::integral_constant<int, 2>, std::integral_constant<int, 3>>;
TYPED_TEST_SUITE(NeighborListTest, Dimensions);

TYPED_TEST(NeighborListTest, DenseMatchesBruteForce)
{
  constexpr int      dim  = TypeParam::value;
  const double       skin = 0.2 * r_min;
  const Packing<dim> p    = random_packing<dim>(2000, 0.9, 1);
  NeighborList<dim>  list(skin);
  EXPECT_TRUE(list.update(p.position, p.radius));
  EXPECT_EQ(list.n_builds(), 1u);
  const auto reference = brute_force(p, skin);
  EXPECT_GT(reference.size(), 2000u); // dense: several neighbours per particle
  EXPECT_EQ(list.pairs(), reference);
  EXPECT_TRUE(sorted_and_ordered(list.pairs()));
  EXPECT_TRUE(list.previous_pairs().empty());
}

TYPED_TEST(NeighborListTest, SparseMatchesBruteForce)
{
  constexpr int      dim  = TypeParam::value;
  const double       skin = 0.5 * r_min;
  const Packing<dim> p    = random_packing<dim>(2000, 0.02, 2);
  NeighborList<dim>  list(skin);
  list.rebuild(p.position, p.radius);
  const auto reference = brute_force(p, skin);
  EXPECT_GT(reference.size(), 0u);
  EXPECT_LT(reference.size(), 2000u);
  EXPECT_EQ(list.pairs(), reference);
  EXPECT_TRUE(sorted_and_ordered(list.pairs()));
}

TYPED_TEST(NeighborListTest, ZeroSkinMatchesBruteForce)
{
  constexpr int      dim = TypeParam::value;
  const Packing<dim> p   = random_packing<dim>(1000, 0.8, 3);
  NeighborList<dim>  list(0.);
  list.update(p.position, p.radius);
  EXPECT_EQ(list.pairs(), brute_force(p, 0.));
  // Without skin any motion rebuilds, none does not.
  EXPECT_FALSE(list.update(p.position, p.radius));
}

TYPED_TEST(NeighborListTest, SmallMotionKeepsListAndContacts)
{
  constexpr int     dim  = TypeParam::value;
  const double      skin = 0.2 * r_min;
  Packing<dim>      p    = random_packing<dim>(2000, 0.9, 4);
  NeighborList<dim> list(skin);
  list.update(p.position, p.radius);
  const auto built = list.pairs();

  // Every particle moves, each by less than skin/2.
  std::mt19937                           rng(40);
  std::uniform_real_distribution<double> length(0., 0.499 * skin);
  for (auto &x : p.position)
    x += random_displacement<dim>(rng, length(rng));
  EXPECT_FALSE(list.update(p.position, p.radius));
  EXPECT_EQ(list.n_builds(), 1u);
  EXPECT_EQ(list.pairs(), built);

  // Every pair now in contact (gap < 0) is still listed.
  const auto contacts = brute_force(p, 0.);
  EXPECT_GT(contacts.size(), 1000u);
  for (const auto &pair : contacts)
    EXPECT_TRUE(std::binary_search(list.pairs().begin(), list.pairs().end(), pair))
      << pair.first << ' ' << pair.second;
}

TYPED_TEST(NeighborListTest, LargeMotionRebuilds)
{
  constexpr int     dim  = TypeParam::value;
  const double      skin = 0.2 * r_min;
  Packing<dim>      p    = random_packing<dim>(2000, 0.9, 5);
  NeighborList<dim> list(skin);
  list.update(p.position, p.radius);
  const auto first_pairs = list.pairs();

  std::mt19937 rng(50);
  p.position[777] += random_displacement<dim>(rng, 0.51 * skin);
  EXPECT_TRUE(list.update(p.position, p.radius));
  EXPECT_EQ(list.n_builds(), 2u);
  EXPECT_EQ(list.pairs(), brute_force(p, skin));
  EXPECT_EQ(list.previous_pairs(), first_pairs);

  // The reference positions are those of the last build.
  EXPECT_FALSE(list.update(p.position, p.radius));
  EXPECT_EQ(list.n_builds(), 2u);
}

TYPED_TEST(NeighborListTest, SetSkinForcesRebuild)
{
  constexpr int      dim = TypeParam::value;
  const Packing<dim> p   = random_packing<dim>(500, 0.7, 6);
  NeighborList<dim>  list(0.1 * r_min);
  EXPECT_TRUE(list.update(p.position, p.radius));
  EXPECT_FALSE(list.update(p.position, p.radius));
  list.set_skin(0.4 * r_min);
  EXPECT_DOUBLE_EQ(list.skin(), 0.4 * r_min);
  EXPECT_TRUE(list.update(p.position, p.radius));
  EXPECT_EQ(list.n_builds(), 2u);
  EXPECT_EQ(list.pairs(), brute_force(p, 0.4 * r_min));
  EXPECT_FALSE(list.update(p.position, p.radius));
}

TYPED_TEST(NeighborListTest, ParticleCountChangeRebuilds)
{
  constexpr int     dim  = TypeParam::value;
  const double      skin = 0.2 * r_min;
  Packing<dim>      p    = random_packing<dim>(600, 0.8, 7);
  NeighborList<dim> list(skin);
  list.update(p.position, p.radius);
  p.position.pop_back();
  p.radius.pop_back();
  EXPECT_TRUE(list.update(p.position, p.radius));
  EXPECT_EQ(list.pairs(), brute_force(p, skin));
}

TYPED_TEST(NeighborListTest, TransferHistory)
{
  constexpr int     dim  = TypeParam::value;
  const double      skin = 0.2 * r_min;
  Packing<dim>      p    = random_packing<dim>(1500, 0.9, 8);
  NeighborList<dim> list(skin);
  list.update(p.position, p.radius);

  // Per-pair datum that identifies the pair (never the default 0).
  const auto tag = [](const ParticlePair &pair) { return 1. + pair.first * 1e4 + pair.second; };
  std::vector<double> history;
  for (const auto &pair : list.pairs())
    history.push_back(tag(pair));

  // Move a tenth of the particles by a few radii: pairs appear and disappear.
  std::mt19937 rng(80);
  for (std::size_t i = 0; i < p.position.size(); i += 10)
    p.position[i] += random_displacement<dim>(rng, 3. * r_min);
  ASSERT_TRUE(list.update(p.position, p.radius));

  const auto carried = transfer_history(list.previous_pairs(), history, list.pairs());
  ASSERT_EQ(carried.size(), list.pairs().size());
  std::size_t n_survived = 0, n_new = 0;
  for (std::size_t k = 0; k < carried.size(); ++k)
    {
      const auto &pair = list.pairs()[k];
      if (std::binary_search(list.previous_pairs().begin(), list.previous_pairs().end(), pair))
        {
          EXPECT_EQ(carried[k], tag(pair));
          ++n_survived;
        }
      else
        {
          EXPECT_EQ(carried[k], 0.);
          ++n_new;
        }
    }
  EXPECT_GT(n_survived, 0u);
  EXPECT_GT(n_new, 0u);
}

TYPED_TEST(NeighborListTest, NoParticles)
{
  constexpr int     dim = TypeParam::value;
  NeighborList<dim> list(0.1 * r_min);
  const Packing<dim> p;
  EXPECT_TRUE(list.update(p.position, p.radius));
  EXPECT_TRUE(list.pairs().empty());
  EXPECT_FALSE(list.update(p.position, p.radius));
  EXPECT_EQ(list.n_builds(), 1u);
  list.rebuild(p.position, p.radius);
  EXPECT_EQ(list.n_builds(), 2u);
  EXPECT_TRUE(list.pairs().empty());
}

TYPED_TEST(NeighborListTest, OneParticle)
{
  constexpr int     dim = TypeParam::value;
  NeighborList<dim> list(0.1 * r_min);
  Packing<dim>      p;
  p.position.emplace_back();
  p.radius.push_back(r_min);
  EXPECT_TRUE(list.update(p.position, p.radius));
  EXPECT_TRUE(list.pairs().empty());
  EXPECT_FALSE(list.update(p.position, p.radius));
  p.position[0][0] += r_min; // more than skin/2
  EXPECT_TRUE(list.update(p.position, p.radius));
  EXPECT_TRUE(list.pairs().empty());
}

TYPED_TEST(NeighborListTest, AllParticlesInOneCell)
{
  constexpr int dim  = TypeParam::value;
  const double  skin = 0.1 * r_min;
  // 100 particles in a cube of side 1.2 R_min: its diagonal is below
  // 2 R_min + skin, so all overlap, and it fits in one cell (2 R_max + skin).
  std::mt19937                           rng(11);
  std::uniform_real_distribution<double> coordinate(0., 1.2 * r_min), radius(r_min, radius_ratio * r_min);
  Packing<dim>                           p;
  for (unsigned int i = 0; i < 100; ++i)
    {
      Vector<dim> x;
      for (unsigned int d = 0; d < dim; ++d)
        x[d] = coordinate(rng);
      p.position.push_back(x);
      p.radius.push_back(radius(rng));
    }
  NeighborList<dim> list(skin);
  list.update(p.position, p.radius);
  EXPECT_EQ(list.pairs().size(), 100u * 99u / 2u); // all overlap
  EXPECT_EQ(list.pairs(), brute_force(p, skin));

  // All at one point: a bounding box of zero extent.
  for (auto &x : p.position)
    x = p.position[0];
  list.rebuild(p.position, p.radius);
  EXPECT_EQ(list.pairs(), brute_force(p, skin));
  EXPECT_EQ(list.pairs().size(), 100u * 99u / 2u);
}

TYPED_TEST(NeighborListTest, SpreadOverHugeBox)
{
  constexpr int dim  = TypeParam::value;
  const double  skin = 0.1 * r_min;
  // 1000 particles over a box 10^6 radii wide (10^18 cut-off cells in 3D),
  // grouped in threes: each group's first and second particles overlap.
  std::mt19937                           rng(12);
  std::uniform_real_distribution<double> coordinate(-5e2, 5e2), radius(r_min, radius_ratio * r_min);
  Packing<dim>                           p;
  for (unsigned int i = 0; i < 1000; ++i)
    {
      Vector<dim> x;
      if (i % 3 == 0)
        for (unsigned int d = 0; d < dim; ++d)
          x[d] = coordinate(rng);
      else
        x = p.position[i - i % 3] + random_displacement<dim>(rng, 2. * r_min * (i % 3));
      p.position.push_back(x);
      p.radius.push_back(radius(rng));
    }
  NeighborList<dim> list(skin);
  list.update(p.position, p.radius);
  const auto reference = brute_force(p, skin);
  EXPECT_GE(reference.size(), 333u);
  EXPECT_EQ(list.pairs(), reference);
  // The grid stays O(N): a few hundred bytes per particle, not one per cell.
  EXPECT_LT(list.memory_consumption(), 1000u * 200u);
}

TYPED_TEST(NeighborListTest, LatticeOnCellBoundaries)
{
  constexpr int dim = TypeParam::value;
  // Touching equal particles on a square/cubic lattice of spacing 2R: with a
  // skin below (2 sqrt(2) - 2) R only the axis neighbours are listed, and many
  // centres lie exactly on cell faces.
  const double  spacing = 2. * r_min, skin = 0.1 * r_min;
  const unsigned int n_side = dim == 2 ? 30 : 10;
  Packing<dim>       p;
  for (unsigned int k = 0; k < (dim == 2 ? 1u : n_side); ++k)
    for (unsigned int j = 0; j < n_side; ++j)
      for (unsigned int i = 0; i < n_side; ++i)
        {
          Vector<dim> x;
          x[0] = i * spacing;
          x[1] = j * spacing;
          if constexpr (dim == 3)
            x[2] = k * spacing;
          p.position.push_back(x);
          p.radius.push_back(r_min);
        }
  NeighborList<dim> list(skin);
  list.update(p.position, p.radius);
  const std::size_t n_axis_pairs = dim * (n_side - 1) * std::pow(n_side, dim - 1);
  EXPECT_EQ(list.pairs().size(), n_axis_pairs);
  EXPECT_EQ(list.pairs(), brute_force(p, skin));
}

TYPED_TEST(NeighborListTest, BuffersReusedAcrossRebuilds)
{
  constexpr int      dim = TypeParam::value;
  const Packing<dim> p   = random_packing<dim>(1000, 0.9, 13);
  NeighborList<dim>  list(0.2 * r_min);
  list.rebuild(p.position, p.radius);
  list.rebuild(p.position, p.radius); // both pair vectors now have capacity
  const std::size_t bytes = list.memory_consumption();
  EXPECT_GT(bytes, list.pairs().size() * sizeof(ParticlePair));
  for (unsigned int n = 0; n < 3; ++n)
    {
      list.rebuild(p.position, p.radius);
      EXPECT_EQ(list.memory_consumption(), bytes);
    }
  EXPECT_EQ(list.n_builds(), 5u);
  EXPECT_EQ(list.pairs(), list.previous_pairs());
}

TYPED_TEST(NeighborListTest, NegativeSkinThrows)
{
  constexpr int dim = TypeParam::value;
  EXPECT_THROW(NeighborList<dim>(-1e-6), dealii::ExceptionBase);
  NeighborList<dim> list(1e-6);
  EXPECT_THROW(list.set_skin(-1e-6), dealii::ExceptionBase);
}

// A dense packing plus a few particles thrown far away (fragments after
// failure), two of them touching each other: the grid covers the bulk and
// clamps the outliers into its edge cells; the list is still exact and the
// bulk is not collapsed into a few huge cells (the search stays O(N)).
TYPED_TEST(NeighborListTest, FarOutliersAreClampedExactly)
{
  constexpr int dim  = TypeParam::value;
  const double  skin = 0.2 * r_min;
  auto          p    = random_packing<dim>(2000, 0.6, 21);
  Vector<dim>   far;
  far[0] = 1e6 * r_min;
  for (int k = 0; k < 3; ++k)
    {
      Vector<dim> x = far;
      x[1] += 1.9 * r_min * k; // neighbours of each other
      x[dim - 1] -= 3e5 * r_min * (k == 2);
      p.position.push_back(x);
      p.radius.push_back(r_min);
    }
  NeighborList<dim> list(skin);
  list.update(p.position, p.radius);
  EXPECT_EQ(list.pairs(), brute_force(p, skin));
  // bulk cells stay near the cut-off size: the pair list of the bulk is not
  // polluted and memory is O(N)
  EXPECT_LT(list.memory_consumption(), 2003u * 400u);
}
