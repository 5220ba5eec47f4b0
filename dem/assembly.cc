/**
 * @file assembly.cc
 * BondedAssembly: construction (settings checks), set-up and state changes —
 * initialize(), the neighbour and particle–wall candidate update with its
 * history transfer, the CSR adjacency of the gather, bond installation,
 * reference overlaps, bridging weights, local damping and memory use.
 * May call the contact search (neighbor_list.h), compute_forces()
 * (assembly_forces.cc) and stable_time_step() (assembly_time_step.cc).
 * The other members are in assembly_{forces,integration,time_step,energy,
 * measures}.cc and checkpoint.cc; the helpers they share in assembly_internal.h.
 */
#include <dem/assembly.h>

#include <deal.II/base/exceptions.h>

#include <algorithm>
#include <string>

namespace DEM
{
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
           bond_force_.capacity() * sizeof(Vector<dim>) + bond_normal_.capacity() * sizeof(Vector<dim>) + bond_torque_.capacity() * sizeof(bond_torque_[0]) +
           bond_flags_.capacity() +
           bond_entries_.capacity() * sizeof(std::uint32_t) + bond_offsets_.capacity() * sizeof(std::uint32_t) +
           contact_state_.capacity() * sizeof(PointContactState<dim>) +
           contact_reference_overlap_.capacity() * sizeof(double) +
           contact_force_.capacity() * sizeof(Vector<dim>) + contact_torque_.capacity() * sizeof(contact_torque_[0]) +
           contact_entries_.capacity() * sizeof(std::uint32_t) + contact_offsets_.capacity() * sizeof(std::uint32_t) +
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
  template void BondedAssembly<2>::build_csr(const std::vector<std::uint32_t> &, const std::vector<std::uint32_t> &,
                                            std::vector<std::uint32_t> &, std::vector<std::uint32_t> &) const;
  template void BondedAssembly<3>::build_csr(const std::vector<std::uint32_t> &, const std::vector<std::uint32_t> &,
                                            std::vector<std::uint32_t> &, std::vector<std::uint32_t> &) const;
  template void BondedAssembly<2>::build_all_csr();
  template void BondedAssembly<3>::build_all_csr();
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
