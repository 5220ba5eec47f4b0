#include <dem/assembly.h>
#include <dem/bond_law.h>

#include <deal.II/base/exceptions.h>

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace DEM
{
  namespace
  {
    /** Work is cut into chunks of fixed size, independent of the thread count;
     *  partial sums per chunk are added in chunk order (deterministic). */
    constexpr std::size_t chunk_size = 1024;

    std::size_t
    n_chunks(const std::size_t n)
    {
      return (n + chunk_size - 1) / chunk_size;
    }

    inline double
    damped(const double f, const double v, const double alpha)
    {
      // PFC local damping: F_d = -alpha |F| sign(v), per component; the sign is
      // formed without branches (velocity signs are unpredictable)
      const double sign = static_cast<double>((v > 0.) - (v < 0.));
      return f - alpha * std::abs(f) * sign;
    }
    template <int d>
    inline Vector<d>
    damped(const Vector<d> &f, const Vector<d> &v, const double alpha)
    {
      Vector<d> r;
      for (unsigned int c = 0; c < d; ++c)
        r[c] = damped(f[c], v[c], alpha);
      return r;
    }

    inline double
    sq(const double a)
    {
      return a * a;
    }
    inline double
    sq(const Vector<3> &a)
    {
      return a * a;
    }
    inline double
    sq(const Vector<2> &a)
    {
      return a * a;
    }

    inline bool
    finite(const double a)
    {
      return std::isfinite(a);
    }
    template <int d>
    inline bool
    finite(const Vector<d> &a)
    {
      for (unsigned int c = 0; c < d; ++c)
        if (!std::isfinite(a[c]))
          return false;
      return true;
    }

    inline double
    spin_about(const double, const double, const Vector<2> &, const double)
    {
      return 0.;
    }
    inline double
    spin_about(const Vector<3> &wa, const Vector<3> &wb, const Vector<3> &n, const double dt)
    {
      return 0.5 * ((wa + wb) * n) * dt;
    }
  } // namespace

  double
  EnergyBudget::balance_error() const
  {
    const double lhs   = initial + boundary_work;
    const double rhs   = kinetic + stored_contacts + stored_bonds + total_dissipated();
    const double scale = std::max({std::abs(lhs), std::abs(rhs), std::numeric_limits<double>::min()});
    return std::abs(lhs - rhs) / scale;
  }

  template <int dim>
  BondedAssembly<dim>::BondedAssembly(const Settings &settings, const std::vector<Material> &materials)
    : settings_(settings)
    , materials_(materials)
  {
    AssertThrow(settings.thickness > 0.,
                dealii::ExcMessage("DEM/Thickness = " + std::to_string(settings.thickness) +
                                   " m: the out-of-plane thickness must be > 0."));
    AssertThrow(settings.local_damping >= 0. && settings.local_damping < 1.,
                dealii::ExcMessage("DEM/Local damping = " + std::to_string(settings.local_damping) +
                                   ": allowed range is [0, 1)."));
    AssertThrow(settings.time_step_safety > 0. && settings.time_step_safety <= 1.,
                dealii::ExcMessage("DEM/Time step safety factor = " + std::to_string(settings.time_step_safety) +
                                   ": allowed range is (0, 1]."));
    AssertThrow(settings.skin_fraction > 0.,
                dealii::ExcMessage("DEM/Verlet skin = " + std::to_string(settings.skin_fraction) +
                                   " mean radii: must be > 0."));
    AssertThrow(!materials.empty(), dealii::ExcMessage("No material given to the DEM assembly."));
  }

  template <int dim>
  void
  BondedAssembly<dim>::initialize()
  {
    const std::size_t n = particles.size();
    for (std::size_t i = 0; i < n; ++i)
      AssertThrow(particles.material[i] < materials_.size(),
                  dealii::ExcMessage("Particle " + std::to_string(particles.id[i]) + " has material id " +
                                     std::to_string(particles.material[i]) + " but only " +
                                     std::to_string(materials_.size()) + " materials are defined."));
    double mean_r = 0.;
    for (std::size_t i = 0; i < n; ++i)
      mean_r += particles.radius[i];
    mean_r = n > 0 ? mean_r / n : 1.;
    neighbors_.set_skin(settings_.skin_fraction * mean_r);
    contact_state_.clear(); // history of a new configuration starts afresh
    // reference overlaps belong to the packing, not to the history: carried
    // to the rebuilt pair list (update_neighbors) unless the particles changed
    if (neighbors_.reference_positions().size() != n)
      contact_reference_overlap_.clear();
    wall_candidates_.clear();
    wall_state_.clear();
    update_neighbors(true);
    bond_flags_.assign(bonds.size(), 0);
    reset_bond_normals();
    csr_valid_ = false;
    compute_forces();
    if (automatic_dt_)
      dt_ = stable_time_step();
  }

  template <int dim>
  void
  BondedAssembly<dim>::reset_bond_normals()
  {
    if constexpr (dim == 3)
      {
        bond_normal_.resize(bonds.size());
        for (std::size_t k = 0; k < bonds.size(); ++k)
          {
            const Vector<dim> dx = particles.position[bonds[k].b] - particles.position[bonds[k].a];
            bond_normal_[k]      = dx / dx.norm();
          }
      }
  }

  template <int dim>
  void
  BondedAssembly<dim>::build_csr(const std::vector<std::uint32_t> &first, const std::vector<std::uint32_t> &second,
                                 std::vector<std::uint32_t> &offsets, std::vector<std::uint32_t> &entries) const
  {
    // entry = 2*pair + role (0: particle is a, 1: particle is b), in pair order per particle
    const std::size_t n = particles.size();
    offsets.assign(n + 1, 0);
    for (std::size_t k = 0; k < first.size(); ++k)
      {
        ++offsets[first[k] + 1];
        ++offsets[second[k] + 1];
      }
    for (std::size_t i = 0; i < n; ++i)
      offsets[i + 1] += offsets[i];
    entries.resize(offsets[n]);
    std::vector<std::uint32_t> fill(offsets.begin(), offsets.end() - 1);
    for (std::size_t k = 0; k < first.size(); ++k)
      {
        entries[fill[first[k]]++]  = 2 * k;
        entries[fill[second[k]]++] = 2 * k + 1;
      }
  }

  template <int dim>
  void
  BondedAssembly<dim>::build_all_csr()
  {
    std::vector<std::uint32_t> first(neighbors_.pairs().size()), second(neighbors_.pairs().size());
    for (std::size_t k = 0; k < neighbors_.pairs().size(); ++k)
      {
        first[k]  = neighbors_.pairs()[k].first;
        second[k] = neighbors_.pairs()[k].second;
      }
    build_csr(first, second, contact_offsets_, contact_entries_);
    first.resize(bonds.size());
    second.resize(bonds.size());
    for (std::size_t m = 0; m < bonds.size(); ++m)
      {
        first[m]  = bonds[m].a;
        second[m] = bonds[m].b;
      }
    build_csr(first, second, bond_offsets_, bond_entries_);
    csr_valid_ = true;
  }

  template <int dim>
  void
  BondedAssembly<dim>::update_neighbors(const bool force_rebuild)
  {
    bool walls_moved = force_rebuild || wall_reference_point_.size() != walls.size();
    const double half_skin2 = 0.25 * neighbors_.skin() * neighbors_.skin();
    if (!walls_moved)
      for (std::size_t w = 0; w < walls.size(); ++w)
        if ((walls[w].point - wall_reference_point_[w]).norm_square() > half_skin2)
          walls_moved = true;

    bool rebuilt = false;
    if (force_rebuild)
      {
        neighbors_.rebuild(particles.position, particles.radius);
        rebuilt = true;
      }
    else
      rebuilt = neighbors_.update(particles.position, particles.radius);

    if (rebuilt)
      {
        if (contact_state_.size() == neighbors_.previous_pairs().size())
          contact_state_ = transfer_history(neighbors_.previous_pairs(), contact_state_, neighbors_.pairs());
        else
          contact_state_.assign(neighbors_.pairs().size(), PointContactState<dim>());
        if (!contact_reference_overlap_.empty())
          contact_reference_overlap_ =
            contact_reference_overlap_.size() == neighbors_.previous_pairs().size() ?
              transfer_history(neighbors_.previous_pairs(), contact_reference_overlap_, neighbors_.pairs()) :
              std::vector<double>();
        neighbors_.release_previous_pairs();
        csr_valid_ = false;
      }

    if (rebuilt || walls_moved)
      {
        // particles within the skin of a wall; wall moved at most skin/2 since
        std::vector<ParticlePair>           old_keys, new_keys;
        std::vector<WallCandidate>          cand;
        for (const auto &c : wall_candidates_)
          old_keys.emplace_back(c.wall, c.particle);
        for (std::size_t w = 0; w < walls.size(); ++w)
          for (std::size_t i = 0; i < particles.size(); ++i)
            {
              double      gap;
              Vector<dim> n;
              if (walls[w].gap_and_normal(particles.position[i], particles.radius[i], gap, n) &&
                  gap < neighbors_.skin())
                {
                  cand.push_back({static_cast<std::uint32_t>(w), static_cast<std::uint32_t>(i)});
                  new_keys.emplace_back(w, i);
                }
            }
        wall_state_      = transfer_history(old_keys, wall_state_, new_keys);
        wall_candidates_ = std::move(cand);
        wall_reference_point_.resize(walls.size());
        for (std::size_t w = 0; w < walls.size(); ++w)
          wall_reference_point_[w] = walls[w].point;
      }
  }

  template <int dim>
  std::size_t
  BondedAssembly<dim>::install_bonds(const double gap_tolerance)
  {
    AssertThrow(gap_tolerance >= 0.,
                dealii::ExcMessage("Bond gap tolerance = " + std::to_string(gap_tolerance) + ": must be >= 0."));
    update_neighbors(true);
    bonds.clear();
    // pairs up to the tolerance: the contact list only reaches the skin
    double r_max = 0.;
    for (const double r : particles.radius)
      r_max = std::max(r_max, r);
    NeighborList<dim> wide(std::max(neighbors_.skin(), 1.001 * gap_tolerance * r_max));
    wide.rebuild(particles.position, particles.radius);
    for (const auto &pr : wide.pairs())
      {
        const double d   = (particles.position[pr.second] - particles.position[pr.first]).norm();
        const double ra  = particles.radius[pr.first], rb = particles.radius[pr.second];
        const double gap = d - ra - rb;
        if (gap < gap_tolerance * std::min(ra, rb))
          {
            Bond<dim> b;
            b.a = pr.first;
            b.b = pr.second;
            bonds.push_back(b);
          }
      }
    initialize();
    return bonds.size();
  }

  template <int dim>
  std::size_t
  BondedAssembly<dim>::set_contact_reference_overlaps()
  {
    const auto &pairs = neighbors_.pairs();
    AssertThrow(neighbors_.reference_positions().size() == particles.size(),
                dealii::ExcMessage("set_contact_reference_overlaps() needs an initialized assembly."));
    contact_reference_overlap_.assign(pairs.size(), 0.);
    std::size_t n_overlapping = 0;
    for (std::size_t k = 0; k < pairs.size(); ++k)
      {
        const auto   a = pairs[k].first, b = pairs[k].second;
        const double d = (particles.position[b] - particles.position[a]).norm();
        // the same gap as the force loop computes, so that gap + delta_0 is exactly 0
        const double gap = d - (particles.radius[a] + particles.radius[b]);
        if (gap < 0.)
          {
            contact_reference_overlap_[k] = -gap;
            ++n_overlapping;
          }
      }
    if (n_overlapping == 0)
      contact_reference_overlap_.clear();
    // the forces of the current step without the locked-in part
    compute_forces();
    return n_overlapping;
  }

  template <int dim>
  double
  BondedAssembly<dim>::critical_time_step() const
  {
    const std::size_t n = particles.size();
    const double      t = settings_.thickness;
    std::vector<double> k_tran(n, 0.), k_rot(n, 0.);
    // contact dashpots (Material/Contact/... viscous damping): their summed
    // coefficients per particle, for the damped bound below
    bool dashpots = false;
    for (const auto &m : materials_)
      dashpots = dashpots || m.contact.normal_damping > 0. || m.contact.shear_damping > 0.;
    std::vector<double> c_tran(dashpots ? n : 0, 0.);
    for (std::size_t k = 0; k < neighbors_.pairs().size(); ++k)
      {
        const auto   a = neighbors_.pairs()[k].first, b = neighbors_.pairs()[k].second;
        const auto  &m = materials_[particles.material[a]];
        const auto   s = contact_stiffness<dim>(m.contact, particles.radius[a], particles.radius[b], t);
        const double wp = pair_weight(a, b);
        const double kt = wp * std::max(s.normal, s.shear);
        k_tran[a] += kt;
        k_tran[b] += kt;
        k_rot[a] += wp * s.shear * sq(particles.radius[a]);
        k_rot[b] += wp * s.shear * sq(particles.radius[b]);
        if (dashpots)
          {
            // the force loop's dashpot: 2 beta sqrt(m_ab k) with the reduced mass m_ab
            const double mc = particles.mass[a] * particles.mass[b] / (particles.mass[a] + particles.mass[b]);
            const double c  = 2. * std::max(m.contact.normal_damping * std::sqrt(mc * wp * s.normal),
                                           m.contact.shear_damping * std::sqrt(mc * wp * s.shear));
            c_tran[a] += c;
            c_tran[b] += c;
          }
      }
    for (const auto &bd : bonds)
      {
        if (bd.state.status == BondStatus::broken)
          continue;
        const auto &m = materials_[particles.material[bd.a]];
        const auto  g = bond_geometry<dim>(m.bond, particles.radius[bd.a], particles.radius[bd.b], t);
        const double wp = pair_weight(bd.a, bd.b);
        const double kt = wp * std::max(g.k_normal, g.k_shear);
        k_tran[bd.a] += kt;
        k_tran[bd.b] += kt;
        k_rot[bd.a] += wp * (g.k_shear * sq(particles.radius[bd.a]) + g.k_bending + g.k_twist);
        k_rot[bd.b] += wp * (g.k_shear * sq(particles.radius[bd.b]) + g.k_bending + g.k_twist);
      }
    for (const auto &c : wall_candidates_)
      {
        const auto &m = materials_[particles.material[c.particle]];
        const auto  s = contact_stiffness<dim>(m.contact, particles.radius[c.particle],
                                               std::numeric_limits<double>::infinity(), t);
        const double wp = pair_weight(c.particle, c.particle);
        k_tran[c.particle] += wp * std::max(s.normal, s.shear);
        k_rot[c.particle] += wp * s.shear * sq(particles.radius[c.particle]);
      }
    double dt = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < n; ++i)
      {
        double ktr = k_tran[i], kro = k_rot[i];
        if (ktr == 0.)
          {
            // a free particle: assume one contact with an equal particle, so the
            // step is already safe when it first touches something
            const auto &m = materials_[particles.material[i]];
            const auto  s = contact_stiffness<dim>(m.contact, particles.radius[i], particles.radius[i], t);
            const double wp = pair_weight(i, i);
            ktr           = wp * std::max(s.normal, s.shear);
            kro           = wp * s.shear * sq(particles.radius[i]);
          }
        // viscous damping shrinks the stable step of the central difference
        // scheme from 2/omega to 2/omega (sqrt(1 + zeta^2) - zeta) (Belytschko,
        // Liu & Moran 2000, 6.2): zeta = c/(2 sqrt(m k)) of the particle; with
        // Normal viscous damping = 1 the undamped step blew the genesis up
        const double zeta   = dashpots ? c_tran[i] / (2. * std::sqrt(particles.mass[i] * ktr)) : 0.;
        const double factor = zeta > 0. ? std::sqrt(1. + zeta * zeta) - zeta : 1.;
        dt = std::min(dt, factor * std::sqrt(particles.mass[i] / ktr));
        if (kro > 0.)
          dt = std::min(dt, factor * std::sqrt(particles.inertia[i] / kro));
      }
    return dt;
  }

  template <int dim>
  double
  BondedAssembly<dim>::stable_time_step() const
  {
    const double dt = settings_.time_step_safety * critical_time_step();
    return time_step_limit_ > 0. ? std::min(dt, time_step_limit_) : dt;
  }

  template <int dim>
  void
  BondedAssembly<dim>::set_time_step(const double dt)
  {
    AssertThrow(dt >= 0. && std::isfinite(dt),
                dealii::ExcMessage("DEM/Time step = " + std::to_string(dt) + " s: must be >= 0 (0 = automatic)."));
    if (dt == 0.)
      {
        automatic_dt_ = true;
        dt_           = stable_time_step();
        return;
      }
    // the particles' own limit, without the safety factor and without a
    // coupling's cap: the coupled side checks its own critical step
    // (FEM::ElasticSolid::begin_step())
    const double critical = critical_time_step();
    if (dt > critical)
      {
        std::ostringstream s;
        s << "DEM/Time step = " << dt << " s exceeds the stable time step " << critical
          << " s (min sqrt(m/k) over the particles for the current bonds and contacts); "
             "set a smaller value or 0 for the automatic step.";
        AssertThrow(false, dealii::ExcMessage(s.str()));
      }
    automatic_dt_ = false;
    dt_           = dt;
  }

  template <int dim>
  void
  BondedAssembly<dim>::kick(const double h)
  {
    const std::size_t n     = particles.size();
    const double      alpha = settings_.local_damping;
    const std::size_t nc    = n_chunks(n);
    AssertThrow(damping_offset_.empty() || damping_offset_.size() == n,
                dealii::ExcMessage("damping_force_offsets(): " + std::to_string(damping_offset_.size()) +
                                   " offsets for " + std::to_string(n) + " particles."));
    const bool offsets = !damping_offset_.empty() && alpha > 0.;
    chunk_sums_.assign(nc, {{0., 0., 0., 0.}});
#pragma omp parallel for schedule(static) if (n >= settings_.min_parallel_size)
    for (std::ptrdiff_t c = 0; c < static_cast<std::ptrdiff_t>(nc); ++c)
      {
        double            dissipated = 0., driven = 0.;
        const std::size_t end        = std::min(n, (c + 1) * chunk_size);
        for (std::size_t i = c * chunk_size; i < end; ++i)
          {
            if (particles.fixed[i])
              {
                // a prescribed particle: what holds it to its motion does the
                // work -F.v - M.w on the rest; half the step with the force of
                // each kick (trapezoid over the step, as for the walls)
                driven -= h * (particles.force[i] * particles.velocity[i] +
                               angular_dot(particles.torque[i], particles.angular_velocity[i]));
                continue;
              }
            const Vector<dim> v0 = particles.velocity[i];
            Vector<dim>       f  = damped(particles.force[i], v0, alpha);
            if (offsets)
              {
                // damp the unbalanced force F + F_offset; apply F + F_d
                const Vector<dim> fr = particles.force[i] + damping_offset_[i];
                f                    = particles.force[i] + (damped(fr, v0, alpha) - fr);
              }
            const Vector<dim> v1 = v0 + (h / particles.mass[i]) * f;
            particles.velocity[i] = v1;
            const auto w0 = particles.angular_velocity[i];
            const auto m  = damped(particles.torque[i], w0, alpha);
            const auto w1 = w0 + (h / particles.inertia[i]) * m;
            particles.angular_velocity[i] = w1;
            if (alpha > 0.)
              {
                // work of the damping force over the kick: F_d . (v0+v1)/2 h
                const Vector<dim> fd = f - particles.force[i];
                const auto        md = m - particles.torque[i];
                dissipated -= 0.5 * h * (fd * (v0 + v1) + angular_dot(md, w0 + w1));
              }
          }
        chunk_sums_[c][0] = dissipated;
        chunk_sums_[c][1] = driven;
      }
    for (std::size_t c = 0; c < nc; ++c)
      {
        energy_.local_damping += chunk_sums_[c][0];
        energy_.boundary_work += chunk_sums_[c][1];
      }
  }

  template <int dim>
  void
  BondedAssembly<dim>::drift(const double h)
  {
    const std::size_t n = particles.size();
#pragma omp parallel for schedule(static) if (n >= settings_.min_parallel_size)
    for (std::ptrdiff_t i = 0; i < static_cast<std::ptrdiff_t>(n); ++i)
      particles.position[i] += h * particles.velocity[i];
    for (auto &w : walls)
      {
        const Vector<dim> du = h * w.velocity_at(time_ + 0.5 * h);
        w.point += du;
        w.displacement += du;
        // half of the boundary work with the force before the motion ...
        energy_.boundary_work -= 0.5 * (w.force * du);
      }
  }

  template <int dim>
  void
  BondedAssembly<dim>::compute_forces()
  {
    const std::size_t n  = particles.size();
    const double      t  = settings_.thickness;
    const double      dt = dt_;
    const auto &      x  = particles.position;
    const auto &      v  = particles.velocity;
    const auto &      w  = particles.angular_velocity;
    const auto &      r  = particles.radius;

    // --- point contacts, per pair -------------------------------------------------
    const std::size_t ncp = neighbors_.pairs().size();
    const std::size_t ncc = n_chunks(ncp);
    const std::size_t nb  = bonds.size();
    const std::size_t nbc = n_chunks(nb);
    // One thread (or a small system): scatter each pair's force straight onto
    // its two particles, in pair order.  Several threads: per-pair buffers and a
    // gather per particle in the same order.  Both add, for every particle, the
    // same terms in the same order (contacts by pair index, then bonds), so the
    // results are bit-identical whatever the thread count.
    const std::size_t small = settings_.min_parallel_size;
    const bool scatter = omp_get_max_threads() == 1 || (ncp < small && nb < small && n < small);
    if (scatter)
      {
        std::fill(particles.force.begin(), particles.force.end(), Vector<dim>());
        std::fill(particles.torque.begin(), particles.torque.end(), AngularVector<dim>());
      }
    else
      {
        contact_force_.resize(ncp);
        bond_force_.resize(nb);
        contact_torque_.resize(ncp);
        bond_torque_.resize(nb);
        if (!csr_valid_)
          build_all_csr();
      }
    auto &sums = chunk_sums_;
    sums.assign(ncc, {{0., 0., 0., 0.}});
    // reference overlaps (imported packings only): null without, one test per pair
    double *const reference = contact_reference_overlap_.empty() ? nullptr : contact_reference_overlap_.data();
#pragma omp parallel for schedule(static) if (!scatter)
    for (std::ptrdiff_t c = 0; c < static_cast<std::ptrdiff_t>(ncc); ++c)
      {
        double            slip = 0., viscous = 0.;
        const std::size_t end  = std::min(ncp, (c + 1) * chunk_size);
        for (std::size_t k = c * chunk_size; k < end; ++k)
          {
            const std::uint32_t a = neighbors_.pairs()[k].first, b = neighbors_.pairs()[k].second;
            const Vector<dim>   dx   = x[b] - x[a];
            const double        rsum = r[a] + r[b];
            const double        d2   = dx.norm_square();
            auto &              st   = contact_state_[k];
            bool                open = d2 >= rsum * rsum;
            double              d = 0., gap = 0., normal_gap = 0.;
            if (open)
              {
                if (reference)
                  reference[k] = 0.; // separated: a later contact starts without reference
              }
            else
              {
                d   = std::sqrt(d2);
                gap = d - rsum;
                // normal force K_n max(0, delta - delta_0): the law sees gap + delta_0
                normal_gap = reference ? gap + reference[k] : gap;
                open       = reference && !(normal_gap < 0.);
              }
            if (open)
              {
                if (st.shear_force.norm_square() > 0.)
                  {
                    const auto &m = materials_[particles.material[a]];
                    slip += pair_weight(a, b) * 0.5 * st.shear_force.norm_square() /
                            contact_stiffness<dim>(m.contact, r[a], r[b], t).shear;
                    st.shear_force = Vector<dim>();
                  }
                if (!scatter)
                  {
                    contact_force_[k]  = Vector<dim>();
                    contact_torque_[k] = {};
                  }
                continue;
              }
            const Vector<dim> nrm     = dx / d;
            const double      lever_a = r[a] + 0.5 * gap, lever_b = r[b] + 0.5 * gap;
            const Vector<dim> vrel =
              v[b] + cross(w[b], (-lever_b) * nrm) - v[a] - cross(w[a], lever_a * nrm);
            const double      vn = vrel * nrm;
            const Vector<dim> vs = vrel - vn * nrm;
            const auto &      m  = materials_[particles.material[a]];
            const auto        s  = contact_stiffness<dim>(m.contact, r[a], r[b], t);
            st.shear_force       = rotate_into_plane<dim>(st.shear_force, nrm, spin_about(w[a], w[b], nrm, dt));
            const auto resp      = evaluate_point_contact<dim>(s, m.contact.friction, normal_gap, nrm, vs * dt, st);
            // bridging weight of the pair (exactly 1 without weights)
            const double wp      = pair_weight(a, b);
            Vector<dim> f        = wp * resp.force;
            slip += wp * resp.slip_work;
            if (m.contact.normal_damping > 0. || m.contact.shear_damping > 0.)
              {
                // dashpots of the weighted masses and stiffness: same damping ratio
                const double      mc = particles.mass[a] * particles.mass[b] / (particles.mass[a] + particles.mass[b]);
                const Vector<dim> fd = -(2. * m.contact.normal_damping * std::sqrt(mc * (wp * s.normal)) * vn) * nrm -
                                       (2. * m.contact.shear_damping * std::sqrt(mc * (wp * s.shear))) * vs;
                f += fd;
                viscous -= (fd * vrel) * dt;
              }
            const AngularVector<dim> torque_a = cross(lever_a * nrm, -f);
            const AngularVector<dim> torque_b = cross((-lever_b) * nrm, f);
            if (scatter)
              {
                particles.force[a] -= f;
                particles.torque[a] += torque_a;
                particles.force[b] += f;
                particles.torque[b] += torque_b;
              }
            else
              {
                contact_force_[k]  = f;
                contact_torque_[k] = {{torque_a, torque_b}};
              }
          }
        sums[c][0] = slip;
        sums[c][1] = viscous;
      }
    for (std::size_t c = 0; c < ncc; ++c)
      {
        energy_.friction += sums[c][0];
        energy_.viscous_damping += sums[c][1];
      }

    // --- bonds, per bond -----------------------------------------------------------
    if (dim == 3 && bond_normal_.size() != nb)
      reset_bond_normals(); // bonds added by hand: their state belongs to now
    bond_chunk_sums_.assign(nbc, 0.);
    auto &bond_diss = bond_chunk_sums_;
    chunk_events_.assign(nbc, 0);
#pragma omp parallel for schedule(static) if (!scatter)
    for (std::ptrdiff_t c = 0; c < static_cast<std::ptrdiff_t>(nbc); ++c)
      {
        double            diss = 0.;
        std::uint32_t     nev  = 0;
        const std::size_t end  = std::min(nb, (c + 1) * chunk_size);
        for (std::size_t k = c * chunk_size; k < end; ++k)
          {
            Bond<dim> &bd = bonds[k];
            if (bd.state.status == BondStatus::broken)
              {
                if (!scatter)
                  {
                    bond_force_[k]  = Vector<dim>();
                    bond_torque_[k] = {};
                  }
                continue;
              }
            const std::uint32_t a = bd.a, b = bd.b;
            const Vector<dim>   dx      = x[b] - x[a];
            const double        d       = dx.norm();
            const Vector<dim>   nrm     = dx / d;
            const double        gap     = d - r[a] - r[b];
            const double        lever_a = r[a] + 0.5 * gap, lever_b = r[b] + 0.5 * gap;
            const Vector<dim>   vrel =
              v[b] + cross(w[b], (-lever_b) * nrm) - v[a] - cross(w[a], lever_a * nrm);
            const double        vn   = vrel * nrm;
            const auto &        m    = materials_[particles.material[a]];
            const BondGeometry  g    = bond_geometry<dim>(m.bond, r[a], r[b], t);
            const double        spin = spin_about(w[a], w[b], nrm, dt);
            if constexpr (dim == 3)
              {
                rotate_bond_history<dim>(bd.state, bond_normal_[k], nrm, spin);
                bond_normal_[k] = nrm;
              }
            else
              rotate_bond_history<dim>(bd.state, nrm, nrm, spin);
            BondKinematics<dim> kin;
            kin.normal             = nrm;
            kin.normal_increment   = vn * dt;
            kin.shear_increment    = (vrel - vn * nrm) * dt;
            kin.rotation_increment = (w[b] - w[a]) * dt;
            const auto resp        = evaluate_bond<dim>(m.bond, g, kin, bd.state);
            // bridging weight of the bond (exactly 1 without weights)
            const double             wp       = pair_weight(a, b);
            const Vector<dim>        fb       = wp * resp.force;
            const AngularVector<dim> mb       = wp * resp.moment;
            diss += wp * resp.dissipated;
            const AngularVector<dim> torque_a = cross(lever_a * nrm, -fb) - mb;
            const AngularVector<dim> torque_b = cross((-lever_b) * nrm, fb) + mb;
            if (scatter)
              {
                particles.force[a] -= fb;
                particles.torque[a] += torque_a;
                particles.force[b] += fb;
                particles.torque[b] += torque_b;
              }
            else
              {
                bond_force_[k]  = fb;
                bond_torque_[k] = {{torque_a, torque_b}};
              }
            const std::uint8_t flags = (resp.soft_onset ? 1 : 0) | (resp.broke ? 2 : 0) |
                                       (resp.broke && resp.break_type == BondEventType::break_shear ? 4 : 0);
            bond_flags_[k] = flags;
            nev += flags != 0;
          }
        bond_diss[c]     = diss;
        chunk_events_[c] = nev;
      }
    for (std::size_t c = 0; c < nbc; ++c)
      {
        energy_.bond_damage += bond_diss[c];
        if (chunk_events_[c] == 0)
          continue;
        const std::size_t end = std::min(nb, (c + 1) * chunk_size);
        for (std::size_t k = c * chunk_size; k < end; ++k)
          if (bond_flags_[k])
            {
              const auto &      bd  = bonds[k];
              const Vector<dim> dx  = x[bd.b] - x[bd.a];
              const double      d   = dx.norm();
              BondEvent<dim>    ev;
              ev.step     = step_;
              ev.time     = time_;
              ev.bond     = k;
              ev.normal   = dx / d;
              ev.position = x[bd.a] + (r[bd.a] + 0.5 * (d - r[bd.a] - r[bd.b])) * ev.normal;
              ev.radius   = materials_[particles.material[bd.a]].bond.radius_multiplier * std::min(r[bd.a], r[bd.b]);
              ev.id_a     = particles.id[bd.a];
              ev.id_b     = particles.id[bd.b];
              if (bond_flags_[k] & 1)
                {
                  ev.type = BondEventType::soft_onset;
                  events_.push_back(ev);
                }
              if (bond_flags_[k] & 2)
                {
                  ev.type = (bond_flags_[k] & 4) ? BondEventType::break_shear : BondEventType::break_tensile;
                  events_.push_back(ev);
                }
              bond_flags_[k] = 0;
            }
      }

    // --- gather per particle (several threads) ---------------------------------------
    if (!scatter)
      {
#pragma omp parallel for schedule(static) if (n >= settings_.min_parallel_size)
        for (std::ptrdiff_t i = 0; i < static_cast<std::ptrdiff_t>(n); ++i)
          {
            Vector<dim>        f;
            AngularVector<dim> m{};
            for (std::uint32_t e = contact_offsets_[i]; e < contact_offsets_[i + 1]; ++e)
              {
                const std::uint32_t k = contact_entries_[e] >> 1, role = contact_entries_[e] & 1;
                if (role)
                  f += contact_force_[k];
                else
                  f -= contact_force_[k];
                m += contact_torque_[k][role];
              }
            for (std::uint32_t e = bond_offsets_[i]; e < bond_offsets_[i + 1]; ++e)
              {
                const std::uint32_t k = bond_entries_[e] >> 1, role = bond_entries_[e] & 1;
                if (role)
                  f += bond_force_[k];
                else
                  f -= bond_force_[k];
                m += bond_torque_[k][role];
              }
            particles.force[i]  = f;
            particles.torque[i] = m;
          }
      }

    // --- walls (serial: few contacts, fixed order) -----------------------------------
    for (auto &wl : walls)
      {
        wl.force  = Vector<dim>();
        wl.moment = AngularVector<dim>();
      }
    const double inf = std::numeric_limits<double>::infinity();
    for (std::size_t c = 0; c < wall_candidates_.size(); ++c)
      {
        const auto  i  = wall_candidates_[c].particle;
        auto &      wl = walls[wall_candidates_[c].wall];
        auto &      st = wall_state_[c];
        double      gap;
        Vector<dim> nrm;
        const auto &m = materials_[particles.material[i]];
        const auto  s = contact_stiffness<dim>(m.contact, r[i], inf, t);
        if (!wl.gap_and_normal(x[i], r[i], gap, nrm) || gap >= 0.)
          {
            if (st.shear_force.norm_square() > 0.)
              {
                energy_.friction += pair_weight(i, i) * 0.5 * st.shear_force.norm_square() / s.shear;
                st.shear_force = Vector<dim>();
              }
            continue;
          }
        const double      lever = r[i] + 0.5 * gap;
        const Vector<dim> vrel  = wl.velocity_at(time_) - v[i] - cross(w[i], lever * nrm);
        const double      vn    = vrel * nrm;
        const Vector<dim> vs    = vrel - vn * nrm;
        st.shear_force          = rotate_into_plane<dim>(st.shear_force, nrm, 0.);
        const auto resp         = evaluate_point_contact<dim>(s, wl.friction, gap, nrm, vs * dt, st);
        const double wp = pair_weight(i, i);
        energy_.friction += wp * resp.slip_work;
        const Vector<dim> f = wp * resp.force; // on the wall
        particles.force[i] -= f;
        particles.torque[i] += cross(lever * nrm, -f);
        wl.force += f;
        wl.moment += cross(x[i] + lever * nrm - wl.point, f);
      }
  }

  template <int dim>
  void
  BondedAssembly<dim>::step()
  {
    begin_step();
    end_step();
  }

  template <int dim>
  void
  BondedAssembly<dim>::begin_step()
  {
    begin_motion(); // checks the time step
    begin_forces();
  }

  template <int dim>
  void
  BondedAssembly<dim>::begin_motion()
  {
    AssertThrow(dt_ > 0. && std::isfinite(dt_),
                dealii::ExcMessage("DEM time step is " + std::to_string(dt_) +
                                   " s; call initialize() (and install bonds) before stepping."));
    kick(0.5 * dt_);
    drift(dt_);
  }

  template <int dim>
  void
  BondedAssembly<dim>::begin_forces()
  {
    update_neighbors(false);
    compute_forces();
  }

  template <int dim>
  void
  BondedAssembly<dim>::set_bridging_weights(const std::vector<double> &alpha)
  {
    const std::size_t n = particles.size();
    AssertThrow(alpha.empty() || alpha.size() == n,
                dealii::ExcMessage("set_bridging_weights: " + std::to_string(alpha.size()) +
                                   " weights for " + std::to_string(n) + " particles."));
    for (std::size_t i = 0; i < alpha.size(); ++i)
      AssertThrow(alpha[i] >= minimum_bridging_weight && alpha[i] <= 1.,
                  dealii::ExcMessage("Bridging weight of particle " + std::to_string(particles.id[i]) + " is " +
                                     std::to_string(alpha[i]) + ", outside [" +
                                     std::to_string(minimum_bridging_weight) + ", 1]."));
    // mass weights: alpha_p raised to the largest weight of the particle's
    // bonds, so that no particle has more weighted stiffness per weighted
    // mass than unweighted and the stable step is not cut (with alpha_p alone
    // a particle at the floor bonded to one at alpha = 0.1 would get 5.5x
    // the stiffness per mass)
    std::vector<double> mass_weight = alpha;
    if (!alpha.empty())
      for (const auto &bd : bonds)
        {
          const double wp      = 0.5 * (alpha[bd.a] + alpha[bd.b]);
          mass_weight[bd.a] = std::max(mass_weight[bd.a], wp);
          mass_weight[bd.b] = std::max(mass_weight[bd.b], wp);
        }
    for (std::size_t i = 0; i < n; ++i)
      {
        const double old_w = mass_weight_.empty() ? 1. : mass_weight_[i];
        const double new_w = mass_weight.empty() ? 1. : mass_weight[i];
        if (new_w != old_w)
          {
            particles.mass[i] *= new_w / old_w;
            particles.inertia[i] *= new_w / old_w;
          }
      }
    weight_      = alpha;
    mass_weight_ = mass_weight;
    if (automatic_dt_ && n > 0)
      dt_ = stable_time_step();
  }

  template <int dim>
  void
  BondedAssembly<dim>::end_step()
  {
    const double dt = dt_;
    // ... and the other half with the force after it (trapezoid)
    for (auto &wl : walls)
      energy_.boundary_work -= 0.5 * (wl.force * (dt * wl.velocity_at(time_ + 0.5 * dt)));
    kick(0.5 * dt);
    time_ += dt;
    ++step_;
    if (step_ % settings_.check_interval == 0)
      check_stability();
  }

  template <int dim>
  void
  BondedAssembly<dim>::set_time_step_limit(const double limit)
  {
    AssertThrow(limit >= 0. && !std::isnan(limit),
                dealii::ExcMessage("time step limit = " + std::to_string(limit) + " s: must be >= 0 (0: none)."));
    time_step_limit_ = limit;
    if (automatic_dt_ && particles.size() > 0)
      dt_ = stable_time_step();
  }

  template <int dim>
  void
  BondedAssembly<dim>::set_local_damping(const double alpha)
  {
    AssertThrow(alpha >= 0. && alpha < 1.,
                dealii::ExcMessage("local damping = " + std::to_string(alpha) + ": must be in [0, 1)."));
    settings_.local_damping = alpha;
  }

  template <int dim>
  void
  BondedAssembly<dim>::check_stability()
  {
    double      max_v2 = 0.;
    double      min_r  = std::numeric_limits<double>::infinity();
    std::size_t worst  = 0;
    for (std::size_t i = 0; i < particles.size(); ++i)
      {
        if (!finite(particles.position[i]) || !finite(particles.velocity[i]))
          {
            std::ostringstream s;
            s << "The DEM run became unstable at step " << step_ << " (t = " << time_ << " s): particle "
              << particles.id[i] << " has a non-finite position or velocity. Time step " << dt_
              << " s; lower 'DEM/Time step safety factor' (now " << settings_.time_step_safety
              << ") or the prescribed time step.";
            AssertThrow(false, dealii::ExcMessage(s.str()));
          }
        const double v2 = particles.velocity[i].norm_square();
        if (v2 > max_v2)
          {
            max_v2 = v2;
            worst  = i;
          }
        min_r = std::min(min_r, particles.radius[i]);
      }
    if (particles.size() > 0 && std::sqrt(max_v2) * dt_ > 0.05 * particles.radius[worst])
      {
        std::ostringstream s;
        s << "The DEM run became unstable at step " << step_ << " (t = " << time_ << " s): particle "
          << particles.id[worst] << " moved " << std::sqrt(max_v2) * dt_ / particles.radius[worst]
          << " of its radius in one step (limit 0.05). Time step " << dt_ << " s vs stable "
          << critical_time_step() << " s; lower 'DEM/Time step safety factor' or the prescribed time step, or slow the loading.";
        AssertThrow(false, dealii::ExcMessage(s.str()));
      }
    if (automatic_dt_)
      dt_ = stable_time_step();
    else
      {
        const double stable = critical_time_step();
        if (dt_ > stable)
          {
            std::ostringstream s;
            s << "DEM/Time step = " << dt_ << " s exceeds the stable step " << stable << " s at step " << step_
              << " (new contacts stiffened the assembly); set a smaller value or 0 for the automatic step.";
            AssertThrow(false, dealii::ExcMessage(s.str()));
          }
      }
  }

  template <int dim>
  EnergyBudget
  BondedAssembly<dim>::energy() const
  {
    EnergyBudget e = energy_;
    e.kinetic = e.stored_contacts = e.stored_bonds = 0.;
    const double t = settings_.thickness;
    for (std::size_t i = 0; i < particles.size(); ++i)
      e.kinetic += 0.5 * particles.mass[i] * particles.velocity[i].norm_square() +
                   0.5 * particles.inertia[i] * sq(particles.angular_velocity[i]);
    for (std::size_t k = 0; k < neighbors_.pairs().size(); ++k)
      {
        const auto   a = neighbors_.pairs()[k].first, b = neighbors_.pairs()[k].second;
        const double gap = force_gap(k, (particles.position[b] - particles.position[a]).norm() -
                                            particles.radius[a] - particles.radius[b]);
        if (gap >= 0.)
          continue;
        const auto &m = materials_[particles.material[a]];
        const auto  s = contact_stiffness<dim>(m.contact, particles.radius[a], particles.radius[b], t);
        e.stored_contacts += pair_weight(a, b) * stored_energy<dim>(s, s.normal * gap, contact_state_[k]);
      }
    for (std::size_t c = 0; c < wall_candidates_.size(); ++c)
      {
        const auto  i = wall_candidates_[c].particle;
        double      gap;
        Vector<dim> nrm;
        if (!walls[wall_candidates_[c].wall].gap_and_normal(particles.position[i], particles.radius[i], gap, nrm) ||
            gap >= 0.)
          continue;
        const auto &m = materials_[particles.material[i]];
        const auto  s = contact_stiffness<dim>(m.contact, particles.radius[i], std::numeric_limits<double>::infinity(), t);
        e.stored_contacts += pair_weight(i, i) * stored_energy<dim>(s, s.normal * gap, wall_state_[c]);
      }
    for (std::size_t k = 0; k < bonds.size(); ++k)
      {
        const auto &bd = bonds[k];
        if (bd.state.status == BondStatus::broken)
          continue;
        const auto &m = materials_[particles.material[bd.a]];
        const auto  g = bond_geometry<dim>(m.bond, particles.radius[bd.a], particles.radius[bd.b], t);
        if constexpr (dim == 3)
          {
            // the twist (moment along the bond axis) has its own stiffness
            // k_bar_s J: split the moment about the axis it was updated with
            const Vector<dim> nrm = bond_normal_.size() == bonds.size() ?
                                      bond_normal_[k] :
                                      (particles.position[bd.b] - particles.position[bd.a]) /
                                        (particles.position[bd.b] - particles.position[bd.a]).norm();
            e.stored_bonds += pair_weight(bd.a, bd.b) * stored_energy<dim>(m.bond, g, bd.state, nrm);
          }
        else
          e.stored_bonds += pair_weight(bd.a, bd.b) * stored_energy<dim>(m.bond, g, bd.state);
      }
    return e;
  }

  template <int dim>
  void
  BondedAssembly<dim>::reset_energy_accounting()
  {
    energy_         = EnergyBudget();
    const auto e    = energy();
    energy_.initial = e.kinetic + e.stored_contacts + e.stored_bonds;
  }

  template <int dim>
  BondCounts
  BondedAssembly<dim>::bond_counts() const
  {
    BondCounts c;
    for (const auto &b : bonds)
      {
        if (b.state.status == BondStatus::intact)
          ++c.intact;
        else if (b.state.status == BondStatus::softening)
          ++c.softening;
        else
          ++c.broken;
      }
    return c;
  }

  template <int dim>
  std::vector<unsigned int>
  BondedAssembly<dim>::coordination() const
  {
    std::vector<unsigned int> z(particles.size(), 0);
    for (const auto &pr : neighbors_.pairs())
      {
        const double d = (particles.position[pr.second] - particles.position[pr.first]).norm();
        if (d < particles.radius[pr.first] + particles.radius[pr.second])
          {
            ++z[pr.first];
            ++z[pr.second];
          }
      }
    for (const auto &c : wall_candidates_)
      {
        double      gap;
        Vector<dim> nrm;
        if (walls[c.wall].gap_and_normal(particles.position[c.particle], particles.radius[c.particle], gap, nrm) &&
            gap < 0.)
          ++z[c.particle];
      }
    return z;
  }

  template <int dim>
  double
  BondedAssembly<dim>::mean_coordination() const
  {
    const auto z = coordination();
    double     s = 0.;
    for (const auto zi : z)
      s += zi;
    return z.empty() ? 0. : s / z.size();
  }

  template <int dim>
  std::size_t
  BondedAssembly<dim>::n_contacts() const
  {
    std::size_t n = 0;
    for (const auto &pr : neighbors_.pairs())
      if ((particles.position[pr.second] - particles.position[pr.first]).norm() <
          particles.radius[pr.first] + particles.radius[pr.second])
        ++n;
    return n;
  }

  template <int dim>
  template <typename F>
  void
  BondedAssembly<dim>::for_each_pair_force(F &&f) const
  {
    // forces rebuilt from the states (the per-pair buffers exist only with
    // several threads): contact -F_n n + F_s with F_n = K_n g (dashpots left
    // out), bond -T n + F_s_bar; all as force on b.
    const double t = settings_.thickness;
    const auto & P = particles;
    for (std::size_t k = 0; k < neighbors_.pairs().size(); ++k)
      {
        const auto        a = neighbors_.pairs()[k].first, b = neighbors_.pairs()[k].second;
        const Vector<dim> L = P.position[b] - P.position[a];
        const double      d = L.norm(), gap = force_gap(k, d - P.radius[a] - P.radius[b]);
        if (gap >= 0.)
          continue;
        const auto s = contact_stiffness<dim>(materials_[P.material[a]].contact, P.radius[a], P.radius[b], t);
        f(a, b, pair_weight(a, b) * ((-(s.normal * gap) / d) * L + contact_state_[k].shear_force));
      }
    for (std::size_t k = 0; k < bonds.size(); ++k)
      if (bonds[k].state.status != BondStatus::broken)
        {
          const Vector<dim> L = P.position[bonds[k].b] - P.position[bonds[k].a];
          const auto &      m = materials_[P.material[bonds[k].a]].bond;
          const double      T =
            bond_tension<dim>(m, bond_geometry<dim>(m, P.radius[bonds[k].a], P.radius[bonds[k].b], t), bonds[k].state);
          f(bonds[k].a, bonds[k].b,
            pair_weight(bonds[k].a, bonds[k].b) * ((-T / L.norm()) * L + bonds[k].state.shear_force));
        }
  }

  template <int dim>
  dealii::Tensor<2, dim>
  BondedAssembly<dim>::average_stress(const Vector<dim> &center, const double radius) const
  {
    dealii::Tensor<2, dim> s;
    auto add = [&](const std::uint32_t a, const std::uint32_t b, const Vector<dim> &f) {
      const Vector<dim> L  = particles.position[b] - particles.position[a];
      const double      d  = L.norm();
      const double      g  = d - particles.radius[a] - particles.radius[b];
      const Vector<dim> xc = particles.position[a] + (particles.radius[a] + 0.5 * g) / d * L;
      if ((xc - center).norm_square() <= radius * radius)
        s -= dealii::outer_product(f, L);
    };
    for_each_pair_force(add);
    const double volume =
      dim == 2 ? M_PI * radius * radius * settings_.thickness : 4. / 3. * M_PI * radius * radius * radius;
    s /= volume;
    return 0.5 * (s + dealii::transpose(s));
  }

  template <int dim>
  std::vector<dealii::Tensor<2, dim>>
  BondedAssembly<dim>::particle_stress() const
  {
    const std::size_t                   n = particles.size();
    std::vector<dealii::Tensor<2, dim>> s(n);
    auto add = [&](const std::uint32_t a, const std::uint32_t b, const Vector<dim> &f) {
      const Vector<dim> L  = particles.position[b] - particles.position[a];
      const double      d  = L.norm();
      const double      g  = d - particles.radius[a] - particles.radius[b];
      const Vector<dim> nn = L / d;
      // (x_c - x_p) (x) f(c -> p)
      s[a] += dealii::outer_product((particles.radius[a] + 0.5 * g) * nn, -f);
      s[b] += dealii::outer_product(-(particles.radius[b] + 0.5 * g) * nn, f);
    };
    for_each_pair_force(add);
    for (std::size_t c = 0; c < wall_candidates_.size(); ++c)
      {
        const auto  i = wall_candidates_[c].particle;
        double      gap;
        Vector<dim> nrm;
        if (!walls[wall_candidates_[c].wall].gap_and_normal(particles.position[i], particles.radius[i], gap, nrm) ||
            gap >= 0.)
          continue;
        const auto &m = materials_[particles.material[i]];
        const auto  st = contact_stiffness<dim>(m.contact, particles.radius[i],
                                               std::numeric_limits<double>::infinity(), settings_.thickness);
        const Vector<dim> f_on_p = -pair_weight(i, i) * (-(st.normal * gap) * nrm + wall_state_[c].shear_force);
        s[i] += dealii::outer_product((particles.radius[i] + 0.5 * gap) * nrm, f_on_p);
      }
    for (std::size_t i = 0; i < n; ++i)
      {
        const double r = particles.radius[i];
        const double volume = dim == 2 ? M_PI * r * r * settings_.thickness : 4. / 3. * M_PI * r * r * r;
        s[i]                = 0.5 * (s[i] + dealii::transpose(s[i])) / volume;
      }
    return s;
  }

  template <int dim>
  std::size_t
  BondedAssembly<dim>::memory_consumption() const
  {
    return particles.size() * ParticleStore<dim>::bytes_per_particle() + bonds.capacity() * sizeof(Bond<dim>) +
           bond_force_.capacity() * sizeof(Vector<dim>) + bond_normal_.capacity() * sizeof(Vector<dim>) + bond_torque_.capacity() * sizeof(bond_torque_[0]) +
           bond_flags_.capacity() +
           bond_entries_.capacity() * sizeof(std::uint32_t) + bond_offsets_.capacity() * sizeof(std::uint32_t) +
           contact_state_.capacity() * sizeof(PointContactState<dim>) +
           contact_reference_overlap_.capacity() * sizeof(double) +
           contact_force_.capacity() * sizeof(Vector<dim>) + contact_torque_.capacity() * sizeof(contact_torque_[0]) +
           contact_entries_.capacity() * sizeof(std::uint32_t) + contact_offsets_.capacity() * sizeof(std::uint32_t) +
           neighbors_.memory_consumption();
  }

  template class BondedAssembly<2>;
  template class BondedAssembly<3>;
} // namespace DEM
