#include <dem/packing.h>

#include <deal.II/base/exceptions.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>

#include <unistd.h>

namespace DEM
{
  namespace
  {
    template <int dim>
    double
    solid_volume(const double r, const double thickness)
    {
      return dim == 2 ? M_PI * r * r * thickness : 4. / 3. * M_PI * r * r * r;
    }

    std::string
    str(const double v)
    {
      std::ostringstream s;
      s << v;
      return s.str();
    }

    void
    check(const PackingParameters &p, const int dim)
    {
      using dealii::ExcMessage;
      AssertThrow(p.min_radius > 0., ExcMessage("Packing/Minimum radius = " + str(p.min_radius) + " m: must be > 0."));
      AssertThrow(p.radius_ratio >= 1. && p.radius_ratio <= 10.,
                  ExcMessage("Packing/Radius ratio = " + str(p.radius_ratio) + ": allowed range is [1, 10]."));
      const double lo = dim == 2 ? 0.12 : 0.30;
      AssertThrow(p.porosity >= lo && p.porosity <= 0.6,
                  ExcMessage("Packing/Porosity = " + str(p.porosity) + ": allowed range for " + std::to_string(dim) +
                             "D is [" + str(lo) + ", 0.6] (random packings cannot be denser without large overlaps)."));
      AssertThrow(p.isotropic_stress >= 0.,
                  ExcMessage("Packing/Isotropic stress = " + str(p.isotropic_stress) + " Pa: must be >= 0."));
      AssertThrow(p.max_floater_fraction >= 0. && p.max_floater_fraction <= 1.,
                  ExcMessage("Packing/Maximum floater fraction = " + str(p.max_floater_fraction) +
                             ": allowed range is [0, 1]."));
      AssertThrow(p.bond_gap_tolerance >= 0. && p.bond_gap_tolerance <= 1.,
                  ExcMessage("Packing/Bond gap tolerance = " + str(p.bond_gap_tolerance) +
                             ": allowed range is [0, 1] (fraction of the smaller radius)."));
      const double rmax = p.min_radius * p.radius_ratio;
      if (p.shape == PackingParameters::Shape::disk)
        {
          AssertThrow(p.diameter >= 8. * rmax,
                      ExcMessage("Disk/Diameter = " + str(p.diameter) + " m is less than 4 particle diameters (" +
                                 str(8. * rmax) + " m, R_max = Packing/Minimum radius x Radius ratio = " + str(rmax) +
                                 " m); enlarge the disk or lower Packing/Minimum radius or Packing/Radius ratio."));
          if (dim == 3)
            AssertThrow(p.thickness >= 2. * rmax,
                        ExcMessage("Disk/Thickness = " + str(p.thickness) + " m is less than one particle diameter (" +
                                   str(2. * rmax) + " m)."));
        }
      else
        for (int d = 0; d < dim; ++d)
          AssertThrow(p.box_size[d] >= 4. * rmax,
                      ExcMessage(std::string("Specimen/") + (d == 0 ? "Width" : d == 1 ? "Height" : "Depth") + " = " +
                             str(p.box_size[d]) + " m (box size along " + "xyz"[d] +
                             ") is less than 2 particle diameters (" + str(4. * rmax) +
                             " m, R_max = Packing/Minimum radius x Radius ratio); enlarge the box or lower "
                             "Packing/Minimum radius or Packing/Radius ratio."));
    }

    /** Vessel walls (frictionless). */
    template <int dim>
    std::vector<Wall<dim>>
    vessel(const PackingParameters &p)
    {
      std::vector<Wall<dim>> walls;
      if (p.shape == PackingParameters::Shape::disk)
        {
          Wall<dim> c;
          c.name   = "vessel";
          c.shape  = Wall<dim>::Shape::cylinder;
          c.radius = 0.5 * p.diameter;
          c.inside = true;
          walls.push_back(c);
          if (dim == 3)
            for (int s = 0; s < 2; ++s)
              {
                Wall<dim> w;
                w.name      = s == 0 ? "vessel bottom" : "vessel top";
                w.point[2]  = (s == 0 ? -0.5 : 0.5) * p.thickness;
                w.normal[2] = s == 0 ? 1. : -1.;
                walls.push_back(w);
              }
        }
      else
        for (int d = 0; d < dim; ++d)
          for (int s = 0; s < 2; ++s)
            {
              Wall<dim> w;
              w.name      = "vessel";
              w.point[d]  = s == 0 ? 0. : p.box_size[d];
              w.normal[d] = s == 0 ? 1. : -1.;
              walls.push_back(w);
            }
      return walls;
    }

    /** Random point where a particle of radius r fits inside the vessel. */
    template <int dim>
    Vector<dim>
    random_point(const PackingParameters &p, const double r, std::mt19937_64 &rng)
    {
      std::uniform_real_distribution<double> u(0., 1.);
      Vector<dim>                            x;
      if (p.shape == PackingParameters::Shape::disk)
        {
          const double R = 0.5 * p.diameter - r;
          do
            {
              x[0] = R * (2. * u(rng) - 1.);
              x[1] = R * (2. * u(rng) - 1.);
          } while (x[0] * x[0] + x[1] * x[1] > R * R);
          if (dim == 3)
            x[dim - 1] = (0.5 * p.thickness - r) * (2. * u(rng) - 1.);
        }
      else
        for (int d = 0; d < dim; ++d)
          x[d] = r + (p.box_size[d] - 2. * r) * u(rng);
      return x;
    }

    /** Relax until the kinetic energy is a small fraction of the stored one
     *  (or @p max_steps); returns the steps taken. */
    template <int dim>
    std::uint64_t
    relax(BondedAssembly<dim> &a, const std::uint64_t max_steps, const double ratio = 1e-4)
    {
      std::uint64_t s = 0;
      while (s < max_steps)
        {
          for (unsigned int k = 0; k < 50; ++k)
            a.step();
          s += 50;
          const auto e = a.energy();
          if (e.kinetic <= ratio * (e.stored_contacts + e.stored_bonds))
            break;
        }
      return s;
    }

    template <int dim>
    void
    calm(BondedAssembly<dim> &a)
    {
      for (std::size_t i = 0; i < a.particles.size(); ++i)
        {
          a.particles.velocity[i]         = Vector<dim>();
          a.particles.angular_velocity[i] = angular_zero<dim>();
        }
    }

    /** Mean compressive stress inside the vessel, measured in a central region. */
    template <int dim>
    double
    mean_pressure(const PackingParameters &p, const BondedAssembly<dim> &a)
    {
      Vector<dim> c;
      double      rad;
      if (p.shape == PackingParameters::Shape::disk)
        {
          rad = 0.4 * p.diameter;
          if (dim == 3)
            rad = std::min(rad, 0.5 * p.thickness);
        }
      else
        {
          rad = 1e300;
          for (int d = 0; d < dim; ++d)
            {
              c[d] = 0.5 * p.box_size[d];
              rad  = std::min(rad, 0.4 * p.box_size[d]);
            }
        }
      const auto s = a.average_stress(c, rad);
      return -dealii::trace(s) / dim;
    }
  } // namespace

  template <int dim>
  double
  vessel_volume(const PackingParameters &p)
  {
    if (p.shape == PackingParameters::Shape::disk)
      return M_PI * 0.25 * p.diameter * p.diameter * p.thickness;
    double v = dim == 2 ? p.thickness : 1.;
    for (int d = 0; d < dim; ++d)
      v *= p.box_size[d];
    return v;
  }

  template <int dim>
  double
  estimated_particles(const PackingParameters &p)
  {
    // mean solid volume of a radius uniform in [R_min, R_max]: E[r^2] (2D), E[r^3] (3D)
    const double a = p.min_radius, b = p.min_radius * p.radius_ratio;
    const double mean_power =
      b > a ? (std::pow(b, dim + 1) - std::pow(a, dim + 1)) / ((dim + 1) * (b - a)) : std::pow(a, dim);
    const double mean_volume = dim == 2 ? M_PI * mean_power * p.thickness : 4. / 3. * M_PI * mean_power;
    return (1. - p.porosity) * vessel_volume<dim>(p) / mean_volume;
  }

  template <int dim>
  ImportedOverlapStatistics
  check_imported_packing(const BondedAssembly<dim> &a)
  {
    ImportedOverlapStatistics s;
    s.checked = true;
    const auto &P = a.particles;
    AssertThrow(P.size() > 0, dealii::ExcMessage("A packing without particles cannot be checked."));
    // every overlapping pair is a candidate pair of the (initialized) contact list
    std::vector<double> overlap;
    for (const auto &pr : a.contact_pairs())
      {
        const double ra = P.radius[pr.first], rb = P.radius[pr.second];
        const double delta = ra + rb - (P.position[pr.second] - P.position[pr.first]).norm();
        if (delta > 0.)
          overlap.push_back(delta / std::min(ra, rb));
      }
    s.n_overlapping_pairs = overlap.size();
    if (!overlap.empty())
      {
        std::sort(overlap.begin(), overlap.end());
        const std::size_t n = overlap.size();
        s.median_overlap    = n % 2 == 1 ? overlap[n / 2] : 0.5 * (overlap[n / 2 - 1] + overlap[n / 2]);
        s.p95_overlap = overlap[static_cast<std::size_t>(std::ceil(0.95 * static_cast<double>(n))) - 1];
        s.max_overlap = overlap.back();
      }
    {
      // central region of the particles' bounding box (the vessel of a file is unknown)
      Vector<dim> lo = P.position[0], hi = P.position[0];
      for (const auto &x : P.position)
        for (int d = 0; d < dim; ++d)
          {
            lo[d] = std::min(lo[d], x[d]);
            hi[d] = std::max(hi[d], x[d]);
          }
      double radius = std::numeric_limits<double>::infinity();
      for (int d = 0; d < dim; ++d)
        radius = std::min(radius, 0.4 * (hi[d] - lo[d]));
      s.mean_stress = -dealii::trace(a.average_stress(0.5 * (lo + hi), radius)) / dim;
    }
    // the genesis's check after bonding, on a copy: the packing itself stays as read
    BondedAssembly<dim> copy = a;
    copy.set_local_damping(std::max(a.settings().local_damping, genesis_local_damping));
    const std::size_t broken_before = a.bond_counts().broken;
    s.relaxation_steps              = relax(copy, 5000);
    s.n_bonds                       = a.bonds.size();
    s.n_broken                      = copy.bond_counts().broken - broken_before;
    if (s.n_bonds > 0)
      s.broken_fraction = static_cast<double>(s.n_broken) / s.n_bonds;
    return s;
  }

  template <int dim>
  PackingReport
  generate_packing(const PackingParameters &p, BondedAssembly<dim> &a)
  {
    check(p, dim);
    {
      // a packing that cannot fit in memory would fail only after minutes of
      // drawing radii (bad_alloc) or push the machine into swapping
      const double n_estimate = estimated_particles<dim>(p);
      const double bytes      = n_estimate * bytes_per_particle<dim>;
      const long   pages = sysconf(_SC_PHYS_PAGES), page_size = sysconf(_SC_PAGE_SIZE);
      const double memory = pages > 0 && page_size > 0 ? static_cast<double>(pages) * page_size : 0.;
      if (n_estimate > 4e9 || (memory > 0. && bytes > memory))
        {
          std::ostringstream m;
          m << "Packing: the specimen ("
            << (p.shape == PackingParameters::Shape::disk ?
                  "Disk/Diameter = " + str(p.diameter) + " m" :
                  std::string("Specimen/Width x Height") + (dim == 3 ? " x Depth" : "") + " = " + str(p.box_size[0]) +
                    " x " + str(p.box_size[1]) + (dim == 3 ? " x " + str(p.box_size[2]) : "") + " m")
            << ") holds about " << n_estimate << " particles of Packing/Minimum radius = " << p.min_radius
            << " m (Radius ratio " << p.radius_ratio << ", Porosity " << p.porosity << "), about "
            << bytes / 1e9 << " GB of memory";
          if (memory > 0.)
            m << ", more than this machine's " << memory / 1e9 << " GB";
          m << (n_estimate > 4e9 ? " and more than the 4e9 particles that 32-bit indices address" : "")
            << "; use a smaller specimen or larger particles.";
          AssertThrow(false, dealii::ExcMessage(m.str()));
        }
    }
    const double t = a.settings().thickness;
    if (dim == 2)
      AssertThrow(std::abs(t - p.thickness) <= 1e-12 * p.thickness,
                  dealii::ExcMessage("The DEM thickness (" + str(t) + " m) differs from the packing thickness (" +
                                     str(p.thickness) + " m); they must be the same in 2D."));
    // the genesis is a sequence of quasi-static relaxations: it needs
    // dissipation whatever the assembly is set up for (undamped, the growth
    // steps pile up kinetic energy until the stability check stops the run,
    // and the bonds are installed on a packing still in motion)
    const double user_damping = a.settings().local_damping;
    a.set_local_damping(std::max(user_damping, genesis_local_damping));
    std::mt19937_64                        rng(p.seed);
    std::uniform_real_distribution<double> radius_dist(p.min_radius, p.min_radius * p.radius_ratio);
    const double                           volume = vessel_volume<dim>(p);

    // 1. radii for the target porosity (largest first, for the placement)
    std::vector<double> radii;
    double              solid = 0.;
    while (solid < (1. - p.porosity) * volume)
      {
        radii.push_back(radius_dist(rng));
        solid += solid_volume<dim>(radii.back(), t);
      }
    // the last particle overshoots: drop it if that is closer to the target
    if (radii.size() > 1 &&
        std::abs(solid - solid_volume<dim>(radii.back(), t) - (1. - p.porosity) * volume) <
          std::abs(solid - (1. - p.porosity) * volume))
      radii.pop_back();
    std::sort(radii.begin(), radii.end(), std::greater<double>());

    // 2. random sequential addition at a reduced radius, with a cell grid
    const double scale0 = 0.7;
    const double rmax   = p.min_radius * p.radius_ratio;
    const double h      = 2. * scale0 * rmax;
    Vector<dim>  lo, hi;
    if (p.shape == PackingParameters::Shape::disk)
      {
        for (int d = 0; d < 2; ++d)
          {
            lo[d] = -0.5 * p.diameter;
            hi[d] = 0.5 * p.diameter;
          }
        if (dim == 3)
          {
            lo[dim - 1] = -0.5 * p.thickness;
            hi[dim - 1] = 0.5 * p.thickness;
          }
      }
    else
      for (int d = 0; d < dim; ++d)
        hi[d] = p.box_size[d];
    unsigned int nc[3] = {1, 1, 1};
    for (int d = 0; d < dim; ++d)
      nc[d] = std::max(1u, static_cast<unsigned int>((hi[d] - lo[d]) / h));
    std::vector<std::vector<std::uint32_t>> cells(nc[0] * nc[1] * nc[2]);
    auto cell_of = [&](const Vector<dim> &x, int *idx) {
      for (int d = 0; d < 3; ++d)
        idx[d] = 0;
      for (int d = 0; d < dim; ++d)
        idx[d] = std::min<int>(nc[d] - 1, std::max(0, static_cast<int>((x[d] - lo[d]) / (hi[d] - lo[d]) * nc[d])));
    };

    ParticleStore<dim> &P = a.particles;
    P.clear();
    P.reserve(radii.size());
    const double density = a.materials()[0].density;
    for (const double r : radii)
      {
        const double rs = scale0 * r;
        bool         placed = false;
        for (unsigned int attempt = 0; attempt < 5000 && !placed; ++attempt)
          {
            const Vector<dim> x = random_point<dim>(p, rs, rng);
            int               c[3];
            cell_of(x, c);
            bool ok = true;
            for (int i = std::max(0, c[0] - 1); ok && i <= std::min<int>(nc[0] - 1, c[0] + 1); ++i)
              for (int j = std::max(0, c[1] - 1); ok && j <= std::min<int>(nc[1] - 1, c[1] + 1); ++j)
                for (int k = std::max(0, c[2] - 1); ok && k <= std::min<int>(nc[2] - 1, c[2] + 1); ++k)
                  for (const auto q : cells[(k * nc[1] + j) * nc[0] + i])
                    if ((P.position[q] - x).norm_square() < (P.radius[q] + rs) * (P.radius[q] + rs))
                      {
                        ok = false;
                        break;
                      }
            if (ok)
              {
                cells[(c[2] * nc[1] + c[1]) * nc[0] + c[0]].push_back(P.size());
                P.add(x, rs, density, t);
                placed = true;
              }
          }
        AssertThrow(placed, dealii::ExcMessage("Packing: could not place particle " + std::to_string(P.size()) +
                                               " of " + std::to_string(radii.size()) +
                                               " without overlap; raise Packing/Porosity (now " + str(p.porosity) +
                                               ")."));
      }

    // 3. frictionless growth to full size, relaxing in between
    std::vector<double> friction;
    for (auto &m : a.materials())
      {
        friction.push_back(m.contact.friction);
        m.contact.friction = 0.;
      }
    a.bonds.clear();
    a.walls = vessel<dim>(p);
    PackingReport report;
    const unsigned int stages = 20;
    for (unsigned int s = 1; s <= stages; ++s)
      {
        const double f = scale0 + (1. - scale0) * s / stages;
        for (std::size_t i = 0; i < P.size(); ++i)
          P.radius[i] = f * radii[i];
        P.update_mass(density, t);
        calm(a);
        a.initialize();
        report.steps += relax(a, s == stages ? 20000 : 400);
      }

    // 4. floaters: grow them a little and relax, until few are left (before the
    //    servo: growing them adds stress that the servo then takes out)
    for (unsigned int it = 0; it < 20; ++it)
      {
        const auto  z = a.coordination();
        std::size_t n_float = 0;
        for (std::size_t i = 0; i < P.size(); ++i)
          if (z[i] < p.min_contacts)
            ++n_float;
        report.floater_fraction = double(n_float) / P.size();
        if (report.floater_fraction <= p.max_floater_fraction)
          break;
        for (std::size_t i = 0; i < P.size(); ++i)
          if (z[i] < p.min_contacts)
            P.radius[i] *= 1.01;
        P.update_mass(density, t);
        calm(a);
        a.initialize();
        report.steps += relax(a, 3000);
      }

    const double servo_tolerance =
      std::max(0.1 * p.isotropic_stress, 1e-7 * a.materials()[0].contact.contact_modulus);
    // 5. servo the mean stress to the target by a uniform radius scaling; a
    //    target of 0 too (the growth to the target porosity leaves the packing
    //    at hundreds of MPa, which the bonds would lock in), to within a
    //    contact strain of 1e-7 (5 kPa for E_c = 50 GPa)
    {
      double       stiffness = a.materials()[0].contact.contact_modulus; // d(pressure)/d(strain), first guess
      double       pressure  = mean_pressure(p, a);
      const double tolerance = servo_tolerance;
      for (unsigned int it = 0; it < 40 && std::abs(pressure - p.isotropic_stress) > tolerance; ++it)
          {
            double strain = (p.isotropic_stress - pressure) / stiffness;
            strain        = std::max(-0.005, std::min(0.005, strain));
            for (std::size_t i = 0; i < P.size(); ++i)
              P.radius[i] *= 1. + strain;
            P.update_mass(density, t);
            calm(a);
            a.initialize();
            report.steps += relax(a, 5000);
            const double new_pressure = mean_pressure(p, a);
            if (std::abs(new_pressure - pressure) > 1e-2 * tolerance && std::abs(strain) > 0.)
              stiffness = std::max(1e-3 * a.materials()[0].contact.contact_modulus,
                                   std::abs((new_pressure - pressure) / strain));
            pressure = new_pressure;
          }
      }

    report.mean_stress       = mean_pressure(p, a);
    report.mean_coordination = a.mean_coordination();
    double solid_now         = 0.;
    for (std::size_t i = 0; i < P.size(); ++i)
      solid_now += solid_volume<dim>(P.radius[i], t);
    report.porosity    = 1. - solid_now / volume;
    report.volume      = volume;
    report.n_particles = P.size();

    // spatial order (cells of one mean diameter, row by row): neighbours sit
    // close in memory, which the force loops need to be cache friendly
    {
      const double cell = 2. * p.min_radius * 0.5 * (1. + p.radius_ratio);
      std::vector<std::pair<std::uint64_t, std::uint32_t>> key(P.size());
      std::uint64_t n_cells[3] = {1, 1, 1};
      for (int d = 0; d < dim; ++d)
        n_cells[d] = static_cast<std::uint64_t>((hi[d] - lo[d]) / cell) + 2;
      for (std::size_t i = 0; i < P.size(); ++i)
        {
          std::uint64_t c[3] = {0, 0, 0};
          for (int d = 0; d < dim; ++d)
            c[d] = static_cast<std::uint64_t>(std::max(0., (P.position[i][d] - lo[d]) / cell));
          key[i] = {(c[2] * n_cells[1] + c[1]) * n_cells[0] + c[0], static_cast<std::uint32_t>(i)};
        }
      std::sort(key.begin(), key.end());
      ParticleStore<dim> sorted;
      sorted.reserve(P.size());
      for (const auto &k : key)
        sorted.add(P.position[k.second], P.radius[k.second], density, t);
      P = std::move(sorted);
    }

    // 6. bond, remove the vessel, restore friction, let locked-in forces relax
    for (std::size_t m = 0; m < a.materials().size(); ++m)
      a.materials()[m].contact.friction = friction[m];
    calm(a);
    report.n_bonds = a.install_bonds(p.bond_gap_tolerance);
    a.walls.clear();
    a.initialize();
    report.steps += relax(a, 5000);
    {
      // the bonds hold the locked-in contact forces when the vessel goes: if
      // those exceed the bond strengths, the specimen is broken before any
      // loading (all bonds, for 1 GPa against 20 MPa) and a test on it would
      // measure a heap of loose particles
      std::size_t n_broken = 0;
      for (const auto &b : a.bonds)
        n_broken += b.state.status == BondStatus::broken;
      if (a.bonds.size() > 0 && n_broken > max_genesis_broken_fraction * a.bonds.size())
        {
          const auto        &bm = a.materials()[0].bond;
          std::ostringstream m;
          m << "Packing: " << n_broken << " of " << a.bonds.size() << " bonds broke while the locked-in stress of the "
            << "genesis (mean " << report.mean_stress << " Pa; Packing/Isotropic stress = " << p.isotropic_stress
            << " Pa) relaxed after bonding, before any loading; the bonds (Material/Bond/Tensile strength = "
            << bm.tensile_strength << " Pa, Shear strength = " << bm.shear_strength
            << " Pa) cannot hold it. ";
          if (report.mean_stress > 2. * std::max(p.isotropic_stress, servo_tolerance))
            m << "The servo did not bring the stress down to the target: the floater growth inflated the packing "
                 "(Packing/Floater contacts = "
              << p.min_contacts << ", floater fraction " << report.floater_fraction << " after it, Maximum floater "
              << "fraction = " << p.max_floater_fraction << "); lower Floater contacts (usual: 3).";
          else
            m << "Lower Packing/Isotropic stress well below the bond strengths, or raise them.";
          AssertThrow(false, dealii::ExcMessage(m.str()));
        }
    }
    a.set_local_damping(user_damping);
    calm(a);
    a.initialize();
    return report;
  }

  template PackingReport generate_packing<2>(const PackingParameters &, BondedAssembly<2> &);
  template PackingReport generate_packing<3>(const PackingParameters &, BondedAssembly<3> &);
  template ImportedOverlapStatistics check_imported_packing<2>(const BondedAssembly<2> &);
  template ImportedOverlapStatistics check_imported_packing<3>(const BondedAssembly<3> &);
  template double estimated_particles<2>(const PackingParameters &);
  template double estimated_particles<3>(const PackingParameters &);
  template double vessel_volume<2>(const PackingParameters &);
  template double vessel_volume<3>(const PackingParameters &);
} // namespace DEM
