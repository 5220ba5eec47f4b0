/**
 * @file assembly.cc
 * BondedAssembly: construction (settings checks), set-up and state changes —
 * initialize(), the neighbour and particle–wall candidate update with its
 * history transfer, the partition of the force loop over the threads, bond installation,
 * reference overlaps, bridging weights, local damping and memory use.
 * May call the contact search (neighbor_list.h), compute_forces()
 * (assembly_forces.cc) and stable_time_step() (assembly_time_step.cc).
 * The other members are in assembly_{forces,integration,time_step,energy,
 * measures}.cc and checkpoint.cc; the helpers they share in assembly_internal.h.
 */
#include <dem/assembly.h>
#include <dem/assembly_internal.h>

#include <deal.II/base/exceptions.h>

#include <algorithm>
#include <string>

namespace DEM
{
  using namespace internal::assembly;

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
    partition_valid_ = false;
    compute_forces();
    if (automatic_dt_)
      dt_ = stable_time_step();
  }

  template <int dim>
  void
  BondedAssembly<dim>::initialize_keeping_history()
  {
    AssertThrow(contact_reference_overlap_.empty(),
                dealii::ExcMessage("A particle set that changes during the run (a growing DEM region) cannot carry "
                                   "the reference overlaps of an imported packing (Packing/Imported overlaps = "
                                   "stress free); use Imported overlaps = forces, or switch the growth off."));
    const std::vector<ParticlePair>           old_pairs = neighbors_.pairs();
    const std::vector<PointContactState<dim>> old_state = contact_state_;
    std::vector<ParticlePair>                 old_wall_keys, new_wall_keys;
    for (const auto &c : wall_candidates_)
      old_wall_keys.emplace_back(c.wall, c.particle);
    const std::vector<PointContactState<dim>> old_wall_state = wall_state_;
    const double                              dt             = dt_;
    dt_ = 0.; // forces of the current state: no increment
    initialize();
    contact_state_ = transfer_history(old_pairs, old_state, neighbors_.pairs());
    for (const auto &c : wall_candidates_)
      new_wall_keys.emplace_back(c.wall, c.particle);
    wall_state_ = transfer_history(old_wall_keys, old_wall_state, new_wall_keys);
    dt_ = 0.;
    compute_forces(); // with the history
    dt_ = automatic_dt_ ? stable_time_step() : dt;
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
  BondedAssembly<dim>::build_partition(const unsigned int n_parts)
  {
    const std::size_t n = particles.size();
    const auto &      pairs = neighbors_.pairs();
    const std::size_t ncp = pairs.size(), nb = bonds.size();
    const std::size_t ncc = n_chunks(ncp), nbc = n_chunks(nb);
    AssertThrow(n_parts >= 1 && ncp + nb < route_slot_mask,
                dealii::ExcMessage("build_partition(): " + std::to_string(n_parts) + " partitions of " +
                                   std::to_string(ncp) + " pairs and " + std::to_string(nb) + " bonds."));
    // Cut the longer loop into equal shares of chunks and the other one at the
    // same particle index (pairs are sorted by their first particle; bonds made
    // by install_bonds() too, any other order only shares more particles).
    contact_split_.assign(n_parts + 1, ncc);
    bond_split_.assign(n_parts + 1, nbc);
    contact_split_[0] = bond_split_[0] = 0;
    const auto first_chunk_from = [](const std::size_t n_items, const std::size_t from, const std::uint32_t p,
                                     const auto &first_of) {
      std::size_t c = from;
      while (c * chunk_size < n_items && first_of(c * chunk_size) < p)
        ++c;
      return c;
    };
    const auto pair_first = [&](const std::size_t k) { return pairs[k].first; };
    const auto bond_first = [&](const std::size_t k) { return bonds[k].a; };
    for (unsigned int t = 1; t < n_parts; ++t)
      if (ncp >= nb)
        {
          contact_split_[t]     = t * ncc / n_parts;
          const std::uint32_t p = contact_split_[t] < ncc ? pairs[contact_split_[t] * chunk_size].first : n;
          bond_split_[t]        = first_chunk_from(nb, bond_split_[t - 1], p, bond_first);
        }
      else
        {
          bond_split_[t]        = t * nbc / n_parts;
          const std::uint32_t p = bond_split_[t] < nbc ? bonds[bond_split_[t] * chunk_size].a : n;
          contact_split_[t]     = first_chunk_from(ncp, contact_split_[t - 1], p, pair_first);
        }

    // owner partition of each particle, or shared (pairs or bonds in two partitions)
    constexpr std::uint32_t unset = 0xFFFFFFFFu, shared = 0xFFFFFFFEu;
    std::vector<std::uint32_t> owner(n, unset);
    const auto claim = [&](const std::uint32_t i, const std::uint32_t t) {
      if (owner[i] == unset)
        owner[i] = t;
      else if (owner[i] != t)
        owner[i] = shared;
    };
    for (unsigned int t = 0; t < n_parts; ++t)
      {
        for (std::size_t k = contact_split_[t] * chunk_size; k < std::min(ncp, contact_split_[t + 1] * chunk_size); ++k)
          {
            claim(pairs[k].first, t);
            claim(pairs[k].second, t);
          }
        // a broken bond adds nothing, ever: it binds no particle to its partition
        for (std::size_t k = bond_split_[t] * chunk_size; k < std::min(nb, bond_split_[t + 1] * chunk_size); ++k)
          if (bonds[k].state.status != BondStatus::broken)
            {
              claim(bonds[k].a, t);
              claim(bonds[k].b, t);
            }
      }

    // routes: a buffer slot for every pair or bond with a shared particle
    std::uint32_t slot = 0;
    const auto    route = [&](const std::uint32_t a, const std::uint32_t b) -> std::uint32_t {
      const bool sa = owner[a] == shared, sb = owner[b] == shared;
      if (!sa && !sb)
        return 0;
      return (slot++) | (sa ? route_shared_a : 0u) | (sb ? route_shared_b : 0u);
    };
    contact_route_.resize(ncp);
    for (std::size_t k = 0; k < ncp; ++k)
      contact_route_[k] = route(pairs[k].first, pairs[k].second);
    bond_route_.resize(nb);
    for (std::size_t k = 0; k < nb; ++k)
      bond_route_[k] = bonds[k].state.status == BondStatus::broken ? 0 : route(bonds[k].a, bonds[k].b);
    route_force_.resize(slot);
    route_torque_.resize(slot);

    // gather lists of the shared particles: entry = 2 slot + role (1: the particle
    // is b), contacts in pair order, then bonds in bond order (the scatter's order)
    shared_particles_.clear();
    for (std::size_t i = 0; i < n; ++i)
      if (owner[i] == shared)
        {
          owner[i] = shared_particles_.size(); // from now on: index in the list
          shared_particles_.push_back(i);
        }
      else
        owner[i] = unset;
    shared_offsets_.assign(shared_particles_.size() + 1, 0);
    const auto for_each_routed = [&](const auto &f) {
      for (std::size_t k = 0; k < ncp; ++k)
        if (contact_route_[k])
          f(contact_route_[k], pairs[k].first, pairs[k].second);
      for (std::size_t k = 0; k < nb; ++k)
        if (bond_route_[k])
          f(bond_route_[k], bonds[k].a, bonds[k].b);
    };
    for_each_routed([&](const std::uint32_t r, const std::uint32_t a, const std::uint32_t b) {
      if (r & route_shared_a)
        ++shared_offsets_[owner[a] + 1];
      if (r & route_shared_b)
        ++shared_offsets_[owner[b] + 1];
    });
    for (std::size_t s = 0; s < shared_particles_.size(); ++s)
      shared_offsets_[s + 1] += shared_offsets_[s];
    shared_entries_.resize(shared_offsets_.back());
    std::vector<std::uint32_t> fill(shared_offsets_.begin(), shared_offsets_.end() - 1);
    for_each_routed([&](const std::uint32_t r, const std::uint32_t a, const std::uint32_t b) {
      const std::uint32_t s = r & route_slot_mask;
      if (r & route_shared_a)
        shared_entries_[fill[owner[a]]++] = 2 * s;
      if (r & route_shared_b)
        shared_entries_[fill[owner[b]]++] = 2 * s + 1;
    });
    partition_parts_ = n_parts;
    partition_valid_ = true;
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
        partition_valid_ = false;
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
  BondedAssembly<dim>::set_local_damping(const double alpha)
  {
    AssertThrow(alpha >= 0. && alpha < 1.,
                dealii::ExcMessage("local damping = " + std::to_string(alpha) + ": must be in [0, 1)."));
    settings_.local_damping = alpha;
  }

  template <int dim>
  std::size_t
  BondedAssembly<dim>::memory_consumption() const
  {
    return particles.size() * ParticleStore<dim>::bytes_per_particle() + bonds.capacity() * sizeof(Bond<dim>) +
           bond_normal_.capacity() * sizeof(Vector<dim>) + bond_flags_.capacity() +
           contact_state_.capacity() * sizeof(PointContactState<dim>) +
           contact_reference_overlap_.capacity() * sizeof(double) +
           (contact_route_.capacity() + bond_route_.capacity() + shared_particles_.capacity() +
            shared_offsets_.capacity() + shared_entries_.capacity()) * sizeof(std::uint32_t) +
           (contact_split_.capacity() + bond_split_.capacity()) * sizeof(std::size_t) +
           route_force_.capacity() * sizeof(Vector<dim>) + route_torque_.capacity() * sizeof(route_torque_[0]) +
           neighbors_.memory_consumption();
  }

  // explicit instantiations of the members defined here, one by one: a unit
  // with `template class` refers only weakly to the members it does not define,
  // and the link of the LTO archive would then leave out the unit that defines them
  template BondedAssembly<2>::BondedAssembly(const BondedAssembly<2>::Settings &, const std::vector<Material> &);
  template BondedAssembly<3>::BondedAssembly(const BondedAssembly<3>::Settings &, const std::vector<Material> &);
  template void BondedAssembly<2>::initialize();
  template void BondedAssembly<3>::initialize();
  template void BondedAssembly<2>::initialize_keeping_history();
  template void BondedAssembly<3>::initialize_keeping_history();
  template void BondedAssembly<2>::reset_bond_normals();
  template void BondedAssembly<3>::reset_bond_normals();
  template void BondedAssembly<2>::build_partition(const unsigned int);
  template void BondedAssembly<3>::build_partition(const unsigned int);
  template void BondedAssembly<2>::update_neighbors(const bool);
  template void BondedAssembly<3>::update_neighbors(const bool);
  template std::size_t BondedAssembly<2>::install_bonds(const double);
  template std::size_t BondedAssembly<3>::install_bonds(const double);
  template std::size_t BondedAssembly<2>::set_contact_reference_overlaps();
  template std::size_t BondedAssembly<3>::set_contact_reference_overlaps();
  template void BondedAssembly<2>::set_bridging_weights(const std::vector<double> &);
  template void BondedAssembly<3>::set_bridging_weights(const std::vector<double> &);
  template void BondedAssembly<2>::set_local_damping(const double);
  template void BondedAssembly<3>::set_local_damping(const double);
  template std::size_t BondedAssembly<2>::memory_consumption() const;
  template std::size_t BondedAssembly<3>::memory_consumption() const;
} // namespace DEM
