/**
 * @file assembly_forces.cc
 * BondedAssembly::compute_forces(), the hot loop of a step: point contacts
 * per candidate pair and bonds per bond (OpenMP over fixed-size chunks, into
 * per-pair buffers or scattered straight onto the particles on one thread),
 * the bond-event log, the gather per particle through the CSR adjacency, and
 * the particle–wall contacts (serial).
 * May call the per-contact and per-bond laws (contact_law.h, bond_law.h; they
 * inline through LTO), reset_bond_normals(), build_all_csr() (assembly.cc),
 * the helpers of assembly_internal.h and its own deposit() and gather().
 * Keep every function the loops call per contact or bond here, in a header or
 * in a law file, so that it stays inlined.
 */
#include <dem/assembly.h>
#include <dem/assembly_internal.h>
#include <dem/bond_law.h>

#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

namespace DEM
{
  using namespace internal::assembly;

  namespace
  {
    /** Force @p f on b (-f on a) and the torques of pair or bond @p k: straight
     *  onto the particles (scatter), or into slot k of the per-pair buffers
     *  for the gather. */
    template <int dim>
    inline void
    deposit(const bool scatter, ParticleStore<dim> &particles, const std::uint32_t a, const std::uint32_t b,
            const Vector<dim> &f, const AngularVector<dim> &torque_a, const AngularVector<dim> &torque_b,
            std::vector<Vector<dim>> &force_buffer, std::vector<std::array<AngularVector<dim>, 2>> &torque_buffer,
            const std::size_t k)
    {
      if (scatter)
        {
          particles.force[a] -= f;
          particles.torque[a] += torque_a;
          particles.force[b] += f;
          particles.torque[b] += torque_b;
        }
      else
        {
          force_buffer[k]  = f;
          torque_buffer[k] = {{torque_a, torque_b}};
        }
    }

    /** Add to @p f and @p m the buffered forces and torques of particle @p i's
     *  pairs (or bonds), in CSR order: entry = 2 * pair + role (1: i is b). */
    template <int dim>
    inline void
    gather(const std::vector<std::uint32_t> &offsets, const std::vector<std::uint32_t> &entries,
           const std::vector<Vector<dim>>                        &force_buffer,
           const std::vector<std::array<AngularVector<dim>, 2>> &torque_buffer, const std::size_t i, Vector<dim> &f,
           AngularVector<dim> &m)
    {
      for (std::uint32_t e = offsets[i]; e < offsets[i + 1]; ++e)
        {
          const std::uint32_t k = entries[e] >> 1, role = entries[e] & 1;
          if (role)
            f += force_buffer[k];
          else
            f -= force_buffer[k];
          m += torque_buffer[k][role];
        }
    }
  } // namespace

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
            deposit(scatter, particles, a, b, f, torque_a, torque_b, contact_force_, contact_torque_, k);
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
            deposit(scatter, particles, a, b, fb, torque_a, torque_b, bond_force_, bond_torque_, k);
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
            gather(contact_offsets_, contact_entries_, contact_force_, contact_torque_, i, f, m);
            gather(bond_offsets_, bond_entries_, bond_force_, bond_torque_, i, f, m);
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

  // explicit instantiations of the members defined here, one by one: a unit
  // with `template class` refers only weakly to the members it does not define,
  // and the link of the LTO archive would then leave out the unit that defines them
  template void BondedAssembly<2>::compute_forces();
  template void BondedAssembly<3>::compute_forces();
} // namespace DEM
