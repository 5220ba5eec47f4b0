/**
 * @file assembly_forces.cc
 * BondedAssembly::compute_forces(), the hot loop of a step: point contacts
 * per candidate pair and bonds per bond (fixed-size chunks; on several
 * threads one partition of chunks per thread, each scattering its forces onto
 * the particles it owns and buffering those of the few particles it shares
 * with another partition), the gather of the shared particles, the bond-event
 * log, and the particle–wall contacts (serial).
 * May call the per-contact and per-bond laws (contact_law.h inline, bond_law.h
 * through LTO), reset_bond_normals(), build_partition() (assembly.cc),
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
    /** Force @p f on b (-f on a) and the torques of a pair or bond with route
     *  @p route (null: one thread, everything scattered): scattered straight
     *  onto the particles the calling thread owns, into the route's buffer slot
     *  for the shared ones, which gather it after the loop. */
    template <int dim>
    inline void
    deposit(const std::uint32_t *route, ParticleStore<dim> &particles, const std::uint32_t a, const std::uint32_t b,
            const Vector<dim> &f, const AngularVector<dim> &torque_a, const AngularVector<dim> &torque_b,
            std::vector<Vector<dim>> &force_buffer, std::vector<std::array<AngularVector<dim>, 2>> &torque_buffer)
    {
      const std::uint32_t r = route ? *route : 0;
      if (r)
        {
          const std::uint32_t slot = r & route_slot_mask;
          force_buffer[slot]       = f;
          torque_buffer[slot]      = {{torque_a, torque_b}};
        }
      if (!(r & route_shared_a))
        {
          particles.force[a] -= f;
          particles.torque[a] += torque_a;
        }
      if (!(r & route_shared_b))
        {
          particles.force[b] += f;
          particles.torque[b] += torque_b;
        }
    }

    /** A pair or bond that adds nothing this step: a zero in its buffer slot
     *  if it has one (the gather of its shared particles reads it). */
    template <int dim>
    inline void
    deposit_nothing(const std::uint32_t *route, std::vector<Vector<dim>> &force_buffer,
                    std::vector<std::array<AngularVector<dim>, 2>> &torque_buffer)
    {
      if (route && *route)
        {
          force_buffer[*route & route_slot_mask]  = Vector<dim>();
          torque_buffer[*route & route_slot_mask] = {};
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

    const std::size_t ncp = neighbors_.pairs().size();
    const std::size_t ncc = n_chunks(ncp);
    const std::size_t nb  = bonds.size();
    const std::size_t nbc = n_chunks(nb);
    // Every particle receives the same terms in the same order whatever the
    // thread count: its contacts by pair index, then its bonds by bond index,
    // added to zero.  One thread (or a small system) scatters each pair's force
    // straight onto its two particles in that order.  Several threads: the
    // chunks are cut into one partition per thread (build_partition()); the
    // thread of a partition scatters, in the same order, onto the particles
    // whose pairs and bonds all lie in its partition, and buffers the terms of
    // the few particles shared with another partition, which gather them in
    // pair order after the loop.  The per-chunk energy sums are added in chunk
    // order.  So the results are bit-identical for any thread count.
    const std::size_t  small  = settings_.min_parallel_size;
    const bool         serial = omp_get_max_threads() == 1 || (ncp < small && nb < small && n < small);
    const unsigned int n_parts = serial ? 1u : static_cast<unsigned int>(omp_get_max_threads());
    if (dim == 3 && bond_normal_.size() != nb)
      reset_bond_normals(); // bonds added by hand: their state belongs to now
    if (!serial && (!partition_valid_ || partition_parts_ != n_parts || contact_route_.size() != ncp ||
                    bond_route_.size() != nb))
      build_partition(n_parts);
    const std::size_t  one_part_contacts[2] = {0, ncc}, one_part_bonds[2] = {0, nbc};
    const std::size_t *contact_split = serial ? one_part_contacts : contact_split_.data();
    const std::size_t *bond_split    = serial ? one_part_bonds : bond_split_.data();
    // null: no routes, everything scattered
    const std::uint32_t *const contact_route = serial ? nullptr : contact_route_.data();
    const std::uint32_t *const bond_route    = serial ? nullptr : bond_route_.data();

    auto &sums = chunk_sums_;
    sums.assign(ncc, {{0., 0., 0., 0.}});
    bond_chunk_sums_.assign(nbc, 0.);
    auto &bond_diss = bond_chunk_sums_;
    chunk_events_.assign(nbc, 0);
    // reference overlaps (imported packings only): null without, one test per pair
    double *const reference = contact_reference_overlap_.empty() ? nullptr : contact_reference_overlap_.data();

    // --- point contacts of chunk c, per pair ---------------------------------------
    const auto contact_chunk = [&](const std::size_t c) {
      double            slip = 0., viscous = 0.;
      const std::size_t end  = std::min(ncp, (c + 1) * chunk_size);
      for (std::size_t k = c * chunk_size; k < end; ++k)
        {
          const std::uint32_t  a = neighbors_.pairs()[k].first, b = neighbors_.pairs()[k].second;
          const std::uint32_t *route = contact_route ? contact_route + k : nullptr;
          const Vector<dim>    dx    = difference(x[b], x[a]);
          const double         rsum  = r[a] + r[b];
          const double         d2    = dx.norm_square();
          auto &               st    = contact_state_[k];
          bool                 open  = d2 >= rsum * rsum;
          double               d = 0., gap = 0., normal_gap = 0.;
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
              deposit_nothing(route, route_force_, route_torque_);
              continue;
            }
          const Vector<dim> nrm     = dx / d;
          const double      lever_a = r[a] + 0.5 * gap, lever_b = r[b] + 0.5 * gap;
          const Vector<dim> vrel    = v[b] + cross(w[b], (-lever_b) * nrm) - v[a] - cross(w[a], lever_a * nrm);
          const double      vn      = vrel * nrm;
          const Vector<dim> vs      = vrel - vn * nrm;
          const auto &      m       = materials_[particles.material[a]];
          const auto        s       = contact_stiffness<dim>(m.contact, r[a], r[b], t);
          st.shear_force            = rotate_into_plane<dim>(st.shear_force, nrm, spin_about(w[a], w[b], nrm, dt));
          const auto resp           = evaluate_point_contact<dim>(s, m.contact.friction, normal_gap, nrm, vs * dt, st);
          // bridging weight of the pair (exactly 1 without weights)
          const double wp = pair_weight(a, b);
          Vector<dim>  f  = wp * resp.force;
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
          deposit(route, particles, a, b, f, torque_a, torque_b, route_force_, route_torque_);
        }
      sums[c][0] = slip;
      sums[c][1] = viscous;
    };

    // --- bonds of chunk c, per bond --------------------------------------------------
    const auto bond_chunk = [&](const std::size_t c) {
      double            diss = 0.;
      std::uint32_t     nev  = 0;
      const std::size_t end  = std::min(nb, (c + 1) * chunk_size);
      for (std::size_t k = c * chunk_size; k < end; ++k)
        {
          Bond<dim> &          bd    = bonds[k];
          const std::uint32_t *route = bond_route ? bond_route + k : nullptr;
          if (bd.state.status == BondStatus::broken)
            {
              deposit_nothing(route, route_force_, route_torque_);
              continue;
            }
          const std::uint32_t a = bd.a, b = bd.b;
          const Vector<dim>   dx      = difference(x[b], x[a]);
          const double        d       = dx.norm();
          const Vector<dim>   nrm     = dx / d;
          const double        gap     = d - r[a] - r[b];
          const double        lever_a = r[a] + 0.5 * gap, lever_b = r[b] + 0.5 * gap;
          const Vector<dim>   vrel    = v[b] + cross(w[b], (-lever_b) * nrm) - v[a] - cross(w[a], lever_a * nrm);
          const double        vn      = vrel * nrm;
          const auto &        m       = materials_[particles.material[a]];
          const BondGeometry  g       = bond_geometry<dim>(m.bond, r[a], r[b], t);
          const double        spin    = spin_about(w[a], w[b], nrm, dt);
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
          const double             wp = pair_weight(a, b);
          const Vector<dim>        fb = wp * resp.force;
          const AngularVector<dim> mb = wp * resp.moment;
          diss += wp * resp.dissipated;
          const AngularVector<dim> torque_a = cross(lever_a * nrm, -fb) - mb;
          const AngularVector<dim> torque_b = cross((-lever_b) * nrm, fb) + mb;
          deposit(route, particles, a, b, fb, torque_a, torque_b, route_force_, route_torque_);
          const std::uint8_t flags = (resp.soft_onset ? 1 : 0) | (resp.broke ? 2 : 0) |
                                     (resp.broke && resp.break_type == BondEventType::break_shear ? 4 : 0);
          bond_flags_[k] = flags;
          nev += flags != 0;
        }
      bond_diss[c]     = diss;
      chunk_events_[c] = nev;
    };

    // --- one partition per thread, then the gather of the shared particles ----------
#pragma omp parallel if (!serial) num_threads(n_parts)
    {
#pragma omp for schedule(static)
      for (std::ptrdiff_t i = 0; i < static_cast<std::ptrdiff_t>(n); ++i)
        {
          particles.force[i]  = Vector<dim>();
          particles.torque[i] = AngularVector<dim>();
        }
      // (a smaller team than asked for takes several partitions per thread)
      const unsigned int team = omp_get_num_threads();
      for (unsigned int p = omp_get_thread_num(); p < n_parts; p += team)
        {
          for (std::size_t c = contact_split[p]; c < contact_split[p + 1]; ++c)
            contact_chunk(c);
          for (std::size_t c = bond_split[p]; c < bond_split[p + 1]; ++c)
            bond_chunk(c);
        }
      if (!serial)
        {
#pragma omp barrier
#pragma omp for schedule(static)
          for (std::ptrdiff_t s = 0; s < static_cast<std::ptrdiff_t>(shared_particles_.size()); ++s)
            {
              Vector<dim>        f;
              AngularVector<dim> m{};
              for (std::uint32_t e = shared_offsets_[s]; e < shared_offsets_[s + 1]; ++e)
                {
                  const std::uint32_t slot = shared_entries_[e] >> 1, role = shared_entries_[e] & 1;
                  if (role)
                    f += route_force_[slot];
                  else
                    f -= route_force_[slot];
                  m += route_torque_[slot][role];
                }
              particles.force[shared_particles_[s]]  = f;
              particles.torque[shared_particles_[s]] = m;
            }
        }
    }
    for (std::size_t c = 0; c < ncc; ++c)
      {
        energy_.friction += sums[c][0];
        energy_.viscous_damping += sums[c][1];
      }

    // --- the bond-event log, in bond order -----------------------------------------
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
