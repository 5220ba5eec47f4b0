/**
 * DEM throughput benchmark (not a test): particle-steps per second,
 * contact and bond updates per second and bytes per particle for
 *  - bonded assemblies (2D and 3D, 1e4 and 1e5 particles, ~5 bonds per particle),
 *  - an unbonded dense granular box of spheres (2e4 and 1e5, ~1.3 contacts per particle),
 *  - a dense random packing of 2e4 spheres made by the genesis (generate_packing(),
 *    box, radius ratio 1.66), unbonded and confined by the box's walls, at its own
 *    coordination (contacts/particle in the table),
 * on 1 and 2 threads.  The lattice specimens are perturbed cubic lattices, built in
 * milliseconds (genesis would dominate at 1e5 particles); the lattice spacing
 * and radius spread set the contact numbers.  A constant strain rate keeps the
 * contact set changing slowly, as in a quasi-static test.  The genesis is not timed.
 *
 *   dem_benchmark [--quick] [--granular] [--threads N] [--only NAME] [--no-triad] [--check] [--packing FILE]
 *     prints a Markdown table; --only keeps the cases whose name (e.g. "granular 3D")
 *     contains NAME; --check adds a hash of the final state (positions, velocities,
 *     forces, torques, energies) to each row, to show that two builds or two thread
 *     counts give bit-identical results; --packing names the text file of the random case's
 *     packing (default dem_benchmark_random_packing.txt, written by a genesis if missing)
 */
#include <dem/assembly.h>
#include <dem/packing.h>
#include <dem/particle_io.h>

#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <random>
#include <string>
#include <vector>

using namespace DEM;

namespace
{
  struct Case
  {
    std::string name;
    int         dim;
    std::size_t n;
    bool        bonded;
    bool        random = false; ///< genesis packing instead of a lattice
  };

  struct Result
  {
    double particle_steps_per_s, pair_updates_per_s, bond_updates_per_s, bytes_per_particle;
    double pairs_per_particle, contacts_per_particle, bonds_per_particle;
    std::uint64_t state_hash;
    std::size_t   n_particles;
  };

  /** FNV-1a over the bytes of @p data. */
  template <typename T>
  void
  hash_bytes(std::uint64_t &h, const std::vector<T> &data)
  {
    const auto *p = reinterpret_cast<const unsigned char *>(data.data());
    for (std::size_t i = 0; i < data.size() * sizeof(T); ++i)
      h = (h ^ p[i]) * 1099511628211ull;
  }

  std::size_t
  side_count(const std::size_t n, const int dim)
  {
    return static_cast<std::size_t>(std::ceil(std::pow(double(n), 1. / dim)));
  }

  /** Text file of the genesis packing of the random case (made on first use). */
  std::string packing_file = "dem_benchmark_random_packing.txt";

  template <int dim>
  Result
  run_case(const Case &c, const int threads, const unsigned int steps)
  {
    omp_set_num_threads(threads);
    typename BondedAssembly<dim>::Settings s;
    s.thickness     = 1e-3;
    s.local_damping = 0.7;
    Material m;
    m.contact.contact_modulus = 30e9;
    m.bond.modulus            = 30e9;
    m.bond.tensile_strength   = 1e9;
    m.bond.shear_strength     = 1e9;
    BondedAssembly<dim> a(s, {m});
    const double        r0   = 0.5e-3;
    if (c.random)
      {
        // genesis in a box holding about c.n spheres, then unbonded and confined
        // again by the box's frictionless walls (the genesis removes them)
        PackingParameters p;
        p.shape        = PackingParameters::Shape::box;
        p.min_radius   = r0 / 1.33;
        p.radius_ratio = 1.66;
        p.porosity     = 0.38;
        p.thickness    = s.thickness;
        p.seed         = 42;
        const double mean_volume = 4. / 3. * M_PI * std::pow(0.5 * (1. + p.radius_ratio) * p.min_radius, 3);
        const double edge        = std::cbrt(c.n * mean_volume / (1. - p.porosity));
        p.box_size[0] = p.box_size[1] = p.box_size[2] = edge;
        if (std::ifstream(packing_file).good())
          import_packing_text<dim>(packing_file, m.density, s.thickness, a.particles);
        else
          {
            const auto t0 = std::chrono::steady_clock::now();
            {
              // a genesis assembly of its own: the one that runs must not keep the
              // genesis's step count, neighbour list and contact history (with them
              // the first run after a genesis ended in another state than the later
              // ones, which read the file)
              BondedAssembly<dim> genesis(s, {m});
              generate_packing<dim>(p, genesis);
              std::fprintf(stderr, "genesis of %zu spheres: %.1f s, written to %s\n", genesis.particles.size(),
                           std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
                           packing_file.c_str());
              export_packing_text<dim>(packing_file, genesis.particles);
            }
            // read back, so that the first run starts from the same state as the later ones
            import_packing_text<dim>(packing_file, m.density, s.thickness, a.particles);
          }
        a.bonds.clear();
        for (int d = 0; d < dim; ++d)
          for (int side = 0; side < 2; ++side)
            {
              Wall<dim> w;
              w.point[d]  = side == 0 ? 0. : edge;
              w.normal[d] = side == 0 ? 1. : -1.;
              a.walls.push_back(w);
            }
        a.initialize();
      }
    else
      {
        const auto          side = side_count(c.n, dim);
        std::mt19937_64     rng(42);
        // bonded: radii in [0.985, 1.01] r0 and a bond gap tolerance of 0.018 r bond
        // ~5 of the 2 dim lattice neighbours in 3D; granular: radii in [0.97, 1.03] r0
        // make about half the lattice neighbours touch (~1.3-1.5 contacts per particle)
        const double spacing = 2. * r0;
        std::uniform_real_distribution<double> radius(c.bonded ? 0.985 * r0 : 0.97 * r0, c.bonded ? 1.01 * r0 : 1.03 * r0);
        std::uniform_real_distribution<double> jitter(-0.002 * r0, 0.002 * r0);
        std::size_t                            count = 0;
        for (std::size_t k = 0; k < (dim == 3 ? side : 1) && count < c.n; ++k)
          for (std::size_t j = 0; j < side && count < c.n; ++j)
            for (std::size_t i = 0; i < side && count < c.n; ++i, ++count)
              {
                Vector<dim> x;
                x[0] = i * spacing + jitter(rng);
                x[1] = j * spacing + jitter(rng);
                if (dim == 3)
                  x[2] = k * spacing + jitter(rng);
                a.particles.add(x, radius(rng), m.density, s.thickness);
              }
        // lattice order = spatial order, as generate_packing() leaves a packing
        if (c.bonded)
          a.install_bonds(0.018);
        else
          {
            // confine the granular box with frictionless planes so that it stays dense
            for (int d = 0; d < dim; ++d)
              for (int side = 0; side < 2; ++side)
                {
                  Wall<dim> w;
                  w.point[d]  = side == 0 ? -r0 : (side_count(c.n, dim) - 1) * spacing + r0;
                  w.normal[d] = side == 0 ? 1. : -1.;
                  a.walls.push_back(w);
                }
            a.initialize();
          }
      }
    // uniform compression at a constant rate
    const double rate = 2.;
    for (std::size_t i = 0; i < a.particles.size(); ++i)
      a.particles.velocity[i] = -rate * (a.particles.position[i] - a.particles.position[0]) * 1e-3;
    for (int w = 0; w < 20; ++w)
      a.step();
    const auto   t0 = std::chrono::steady_clock::now();
    for (unsigned int k = 0; k < steps; ++k)
      a.step();
    const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    Result       res;
    const double N            = a.particles.size();
    res.particle_steps_per_s  = N * steps / dt;
    res.pair_updates_per_s    = double(a.n_candidate_pairs()) * steps / dt;
    res.bond_updates_per_s    = double(a.bonds.size()) * steps / dt;
    res.bytes_per_particle    = a.memory_consumption() / N;
    res.pairs_per_particle    = a.n_candidate_pairs() / N;
    res.contacts_per_particle = a.n_contacts() / N;
    res.bonds_per_particle    = 2. * a.bonds.size() / N;
    std::uint64_t h           = 1469598103934665603ull;
    hash_bytes(h, a.particles.position);
    hash_bytes(h, a.particles.velocity);
    hash_bytes(h, a.particles.angular_velocity);
    hash_bytes(h, a.particles.force);
    hash_bytes(h, a.particles.torque);
    const auto                e = a.energy();
    const std::vector<double> energies{e.friction, e.local_damping, e.viscous_damping, e.bond_damage,
                                       e.boundary_work};
    hash_bytes(h, energies);
    res.state_hash  = h;
    res.n_particles = a.particles.size();
    return res;
  }
} // namespace

/** STREAM-like triad a = b + s c on arrays far larger than the caches, GB/s
 *  (24 bytes moved per element), as a bound for memory-bound loops. */
double
triad_bandwidth(const int threads)
{
  omp_set_num_threads(threads);
  const std::size_t   n = 1u << 25; // 3 x 256 MiB
  std::vector<double> a(n, 0.), b(n, 1.), c(n, 2.);
  double              best = 0.;
  for (int rep = 0; rep < 5; ++rep)
    {
      const auto t0 = std::chrono::steady_clock::now();
#pragma omp parallel for schedule(static)
      for (std::ptrdiff_t i = 0; i < static_cast<std::ptrdiff_t>(n); ++i)
        a[i] = b[i] + 3. * c[i];
      const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      best            = std::max(best, 24. * n / dt / 1e9);
    }
  if (a[n / 2] != 7.)
    std::printf("triad check failed\n");
  return best;
}

int
main(int argc, char **argv)
{
  bool        quick         = false;
  bool        granular_only = false;
  bool        triad         = true;
  bool        check         = false;
  std::string only;
  int         max_threads = 2;
  for (int i = 1; i < argc; ++i)
    {
      if (std::strcmp(argv[i], "--quick") == 0)
        quick = true;
      else if (std::strcmp(argv[i], "--granular") == 0)
        granular_only = true;
      else if (std::strcmp(argv[i], "--threads") == 0 && i + 1 < argc)
        max_threads = std::atoi(argv[++i]);
      else if (std::strcmp(argv[i], "--only") == 0 && i + 1 < argc)
        only = argv[++i];
      else if (std::strcmp(argv[i], "--no-triad") == 0)
        triad = false;
      else if (std::strcmp(argv[i], "--check") == 0)
        check = true;
      else if (std::strcmp(argv[i], "--packing") == 0 && i + 1 < argc)
        packing_file = argv[++i];
      else
        {
          std::fprintf(stderr, "usage: %s [--quick] [--granular] [--threads N] [--only NAME] [--no-triad] [--check] "
                       "[--packing FILE]\n",
                       argv[0]);
          return 1;
        }
    }
  std::vector<Case> cases = {{"bonded 2D", 2, 10000, true},  {"bonded 2D", 2, 100000, true},
                             {"bonded 3D", 3, 10000, true},  {"bonded 3D", 3, 100000, true},
                             {"granular 3D", 3, 20000, false}, {"granular 3D", 3, 100000, false},
                             {"random granular 3D", 3, 20000, false, true}};
  if (quick)
    cases = {{"bonded 3D", 3, 10000, true}, {"granular 3D", 3, 20000, false}};
  if (granular_only)
    cases = {{"granular 3D", 3, 20000, false}};
  if (!only.empty())
    {
      std::vector<Case> kept;
      for (const auto &c : cases)
        if ((c.name + " " + std::to_string(c.n)).find(only) != std::string::npos)
          kept.push_back(c);
      cases = kept;
    }
  for (int t = 1; triad && t <= max_threads; ++t)
    std::printf("memory bandwidth (triad), %d thread(s): %.1f GB/s\n", t, triad_bandwidth(t));
  std::printf("\n| case | N | threads | particle-steps/s | pair updates/s | bond updates/s | pairs/particle | "
              "contacts/particle | bonds/particle (coordination) | bytes/particle |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|\n");
  for (const auto &c : cases)
    for (int t = 1; t <= max_threads; ++t)
      {
        const unsigned int steps = static_cast<unsigned int>(std::max(50., 2e7 / c.n));
        const Result       r = c.dim == 2 ? run_case<2>(c, t, steps) : run_case<3>(c, t, steps);
        std::printf("| %s | %zu | %d | %.3g | %.3g | %.3g | %.2f | %.2f | %.2f | %.0f |", c.name.c_str(), r.n_particles, t,
                    r.particle_steps_per_s, r.pair_updates_per_s, r.bond_updates_per_s, r.pairs_per_particle,
                    r.contacts_per_particle, r.bonds_per_particle, r.bytes_per_particle);
        if (check)
          std::printf(" %016llx |", static_cast<unsigned long long>(r.state_hash));
        std::printf("\n");
        std::fflush(stdout);
      }
  return 0;
}
