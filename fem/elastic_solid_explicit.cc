/**
 * @file elastic_solid_explicit.cc
 * ElasticSolid, part 2 of 3: the explicit central-difference dynamics
 * (net forces, damped kicks, begin_step()/end_step(), critical time step,
 * energy balance), the DoF-level state access of the bridging zone, the
 * checkpoint (save_state(), load_state()) and the driven boundaries.
 *
 * Needs no deal.II header beyond fem/elastic_solid_internal.h (no FEValues,
 * no PETSc). Calls the assembly of elastic_solid.cc (assemble_external_force(),
 * assemble_lumped_mass(), prescribed_displacement()) and prescribe_displacement().
 */
#include <fem/elastic_solid_internal.h>

#include <cstdint>
#include <algorithm>
#include <cmath>
#include <map>

namespace FEM
{
  template <int dim>
  void
  ElasticSolid<dim>::Implementation::evaluate_forces(const double t)
  {
    if (n_ranks == 1)
      {
        assemble_external_force(t, external_force);
        stiffness.vmult(internal_force, solution);
      }
    else
      {
        // this rank's f_ext and K u summed in one MPI_Allreduce, then the
        // replicated facet forces: the arithmetic of assemble_external_force()
        assemble_external_force(t, external_force, false);
        stiffness.vmult(internal_force, solution);
        const std::size_t n = solution.size();
        reduction_buffer.resize(2 * n);
        std::copy(external_force.begin(), external_force.end(), reduction_buffer.begin());
        std::copy(internal_force.begin(), internal_force.end(), reduction_buffer.begin() + n);
        FEM::sum_over_ranks(reduction_buffer.data(), 2 * n, communicator);
        std::copy(reduction_buffer.begin(), reduction_buffer.begin() + n, external_force.begin());
        std::copy(reduction_buffer.begin() + n, reduction_buffer.end(), internal_force.begin());
        external_force += point_forces;
      }
    net_force = external_force;
    net_force -= internal_force;
    constraints.condense(net_force);
  }

  template <int dim>
  void
  ElasticSolid<dim>::Implementation::kick(const double h)
  {
    // Half kick with PFC local damping per nodal component, F_d = -alpha |F| sign(v);
    // the damping work over the kick is F_d . (v0 + v1)/2 h.
    const double alpha   = prm.local_damping;
    const bool   offsets = damping_offset.size() == solution.size();
    for (types::global_dof_index i = 0; i < solution.size(); ++i)
      {
        if (constraints.is_constrained(i))
          continue;
        const double v0   = velocity[i];
        const double f    = net_force[i];
        const double sign = static_cast<double>((v0 > 0.) - (v0 < 0.));
        const double fd   = -alpha * std::abs(offsets ? f + damping_offset[i] : f) * sign;
        const double v1   = v0 + h * (f + fd) / lumped_mass[i];
        velocity[i]       = v1;
        energy.damping_work -= fd * 0.5 * (v0 + v1) * h;
      }
  }

  template <int dim>
  double
  ElasticSolid<dim>::critical_time_step() const
  {
    const Implementation &m = *impl;
    AssertThrow(m.is_set_up, ExcMessage("ElasticSolid::critical_time_step(): call setup() first."));
    const double p_wave_speed = std::sqrt((m.lambda + 2. * m.mu) / m.prm.density);
    // omega_max^2 of the 1D element with lumped mass: 4 c^2/h^2 (Q1), 24 c^2/h^2 (Q2)
    const double k = (m.prm.degree == 1 ? 1. : std::sqrt(6.));
    return m.h_min / (p_wave_speed * std::sqrt(static_cast<double>(dim)) * k);
  }

  template <int dim>
  double
  ElasticSolid<dim>::stable_time_step() const
  {
    return impl->prm.time_step_safety * critical_time_step();
  }

  template <int dim>
  void
  ElasticSolid<dim>::initialize_dynamics(const double time)
  {
    Implementation &m = *impl;
    AssertThrow(m.is_set_up, ExcMessage("ElasticSolid::initialize_dynamics(): call setup() first."));
    m.assemble_lumped_mass();
    m.current_time = time;
    m.velocity     = 0.;
    m.point_forces = 0.;
    if (m.owned_point_forces.size() > 0)
      m.owned_point_forces = 0.;
    m.prescribed_displacement(time, m.prescribed_now);
    for (const auto &d : m.prescribed)
      m.solution[d.index] = m.prescribed_now[d.index];
    m.hanging_constraints.distribute(m.solution);
    m.evaluate_forces(time);
    m.energy               = EnergyBalance();
    m.energy.strain        = 0.5 * (m.solution * m.internal_force);
    m.energy.external_work = m.energy.strain; // the balance starts from the current state
    m.dynamics             = true;
    m.in_step              = false;
  }

  template <int dim>
  void
  ElasticSolid<dim>::begin_step(const double dt)
  {
    Implementation &m = *impl;
    AssertThrow(m.dynamics, ExcMessage("ElasticSolid::begin_step(): call initialize_dynamics() first."));
    AssertThrow(!m.in_step, ExcMessage("ElasticSolid::begin_step(): the previous step was not finished by end_step()."));
    const double limit = critical_time_step();
    AssertThrow(dt > 0. && dt <= limit * (1. + 1e-12),
                ExcMessage("FEM time step = " + str(dt) + " s is not in (0, critical time step " + str(limit) +
                           " s] (smallest element " + str(m.h_min) +
                           " m over the P-wave speed); use at most the stable time step, Time step "
                           "safety factor x critical time step = " +
                           str(stable_time_step()) + " s."));
    m.old_solution       = m.solution;
    m.old_external_force = m.external_force;
    m.old_reaction       = m.internal_force;
    m.old_reaction -= m.external_force;
    m.old_prescribed = m.prescribed_now;
    m.step_dt        = dt;
    m.in_step        = true;

    // half kick, drift
    m.kick(0.5 * dt);
    for (types::global_dof_index i = 0; i < m.solution.size(); ++i)
      if (!m.constraints.is_constrained(i))
        m.solution[i] += dt * m.velocity[i];
    // prescribed DoFs at t + dt, their velocity by the difference over the step
    m.current_time += dt;
    m.prescribed_displacement(m.current_time, m.prescribed_now);
    for (const auto &d : m.prescribed)
      {
        m.solution[d.index] = m.prescribed_now[d.index];
        m.velocity[d.index] = (m.prescribed_now[d.index] - m.old_prescribed[d.index]) / dt;
      }
    m.hanging_constraints.distribute(m.solution);
    m.hanging_constraints.distribute(m.velocity);
  }

  template <int dim>
  void
  ElasticSolid<dim>::end_step()
  {
    Implementation &m = *impl;
    AssertThrow(m.in_step, ExcMessage("ElasticSolid::end_step(): call begin_step() first."));
    const double dt = m.step_dt;
    // forces at t + dt (with the point forces added since begin_step()), second half kick
    m.evaluate_forces(m.current_time);
    m.kick(0.5 * dt);
    m.hanging_constraints.distribute(m.velocity);
    m.point_forces = 0.;
    if (m.owned_point_forces.size() > 0)
      m.owned_point_forces = 0.;
    m.in_step      = false;

    // work over the step by the trapezoidal rule: external forces on all DoFs,
    // supports (K u - f) on the prescribed motion g
    Vector<double> du = m.solution, dg = m.prescribed_now, reaction = m.internal_force;
    du -= m.old_solution;
    dg -= m.old_prescribed;
    reaction -= m.external_force;
    reaction += m.old_reaction;
    Vector<double> f = m.external_force;
    f += m.old_external_force;
    m.energy.external_work += 0.5 * (f * du) + 0.5 * (reaction * dg);
    m.energy.strain  = 0.5 * (m.solution * m.internal_force);
    m.energy.kinetic = 0.;
    for (types::global_dof_index i = 0; i < m.solution.size(); ++i)
      if (!m.constraints.is_constrained(i))
        m.energy.kinetic += 0.5 * m.lumped_mass[i] * m.velocity[i] * m.velocity[i];
  }

  template <int dim>
  void
  ElasticSolid<dim>::advance(const double dt)
  {
    begin_step(dt);
    end_step();
  }

  template <int dim>
  std::vector<double>
  ElasticSolid<dim>::lumped_mass() const
  {
    AssertThrow(impl->dynamics, ExcMessage("ElasticSolid::lumped_mass(): call initialize_dynamics() first."));
    return std::vector<double>(impl->lumped_mass.begin(), impl->lumped_mass.end());
  }

  namespace
  {
    void
    read_entries(const Vector<double> &field, const std::vector<types::global_dof_index> &dofs,
                 std::vector<double> &values)
    {
      AssertDimension(values.size(), dofs.size());
      for (std::size_t k = 0; k < dofs.size(); ++k)
        values[k] = field[dofs[k]];
    }

    void
    add_to_free_entries(Vector<double> &field, const AffineConstraints<double> &constraints,
                        const std::vector<types::global_dof_index> &dofs, const std::vector<double> &delta)
    {
      AssertDimension(delta.size(), dofs.size());
      for (std::size_t k = 0; k < dofs.size(); ++k)
        if (!constraints.is_constrained(dofs[k]))
          field[dofs[k]] += delta[k];
    }
  } // namespace

  template <int dim>
  void
  ElasticSolid<dim>::read_velocities(const std::vector<types::global_dof_index> &dofs,
                                     std::vector<double> &                       values) const
  {
    read_entries(impl->velocity, dofs, values);
  }

  template <int dim>
  void
  ElasticSolid<dim>::add_to_velocities(const std::vector<types::global_dof_index> &dofs,
                                       const std::vector<double> &                 delta)
  {
    add_to_free_entries(impl->velocity, impl->constraints, dofs, delta);
  }

  template <int dim>
  void
  ElasticSolid<dim>::set_damping_force_offsets(const std::vector<types::global_dof_index> &dofs,
                                               const std::vector<double>                   &offsets)
  {
    AssertThrow(dofs.size() == offsets.size(),
                ExcMessage("set_damping_force_offsets(): one offset per DoF is needed."));
    if (impl->damping_offset.size() != impl->solution.size())
      impl->damping_offset.reinit(impl->solution.size());
    for (std::size_t k = 0; k < dofs.size(); ++k)
      impl->damping_offset[dofs[k]] = offsets[k];
  }

  template <int dim>
  void
  ElasticSolid<dim>::read_displacements(const std::vector<types::global_dof_index> &dofs,
                                        std::vector<double> &                       values) const
  {
    read_entries(impl->solution, dofs, values);
  }

  template <int dim>
  void
  ElasticSolid<dim>::add_to_displacements(const std::vector<types::global_dof_index> &dofs,
                                          const std::vector<double> &                 delta)
  {
    add_to_free_entries(impl->solution, impl->constraints, dofs, delta);
  }

  template <int dim>
  double
  ElasticSolid<dim>::kinetic_energy() const
  {
    const Implementation &m = *impl;
    double                e = 0.;
    if (m.lumped_mass.size() != m.velocity.size())
      return 0.;
    for (types::global_dof_index i = 0; i < m.velocity.size(); ++i)
      if (!m.constraints.is_constrained(i))
        e += 0.5 * m.lumped_mass[i] * m.velocity[i] * m.velocity[i];
    return e;
  }

  template <int dim>
  double
  ElasticSolid<dim>::strain_energy() const
  {
    const Implementation &m = *impl;
    Vector<double>        ku(m.solution.size());
    m.stiffness.vmult(ku, m.solution);
    m.sum_over_ranks(ku);
    return 0.5 * (m.solution * ku);
  }

  template <int dim>
  double
  ElasticSolid<dim>::time() const
  {
    return impl->current_time;
  }

  template <int dim>
  const EnergyBalance &
  ElasticSolid<dim>::energy_balance() const
  {
    return impl->energy;
  }

  namespace
  {
    /** Layout of the "header" array of ElasticSolid::save_state(). */
    enum StateHeader : unsigned int
    {
      header_n_dofs,
      header_n_ranks,
      header_time,
      header_total_mass,
      header_kinetic,
      header_strain,
      header_external_work,
      header_damping_work,
      header_size
    };

    double
    total_mass(const Vector<double> &lumped_mass)
    {
      double m = 0.;
      for (const double x : lumped_mass)
        m += x;
      return m;
    }
  } // namespace

  template <int dim>
  void
  ElasticSolid<dim>::save_state(std::map<std::string, std::vector<double>> &state, const std::string &prefix) const
  {
    const Implementation &m = *impl;
    AssertThrow(m.dynamics && !m.in_step,
                ExcMessage("ElasticSolid::save_state(): only between steps of the explicit dynamics "
                           "(after initialize_dynamics() or end_step())."));
    AssertThrow(m.owned_point_forces.size() == 0 || m.owned_point_forces.linfty_norm() == 0.,
                ExcMessage("ElasticSolid::save_state(): point forces added on more than one rank are pending; "
                           "save the state after end_step()."));
    std::vector<double> &header = state[prefix + "header"];
    header.assign(header_size, 0.);
    header[header_n_dofs]        = static_cast<double>(m.solution.size());
    header[header_n_ranks]       = static_cast<double>(m.n_ranks);
    header[header_time]          = m.current_time;
    header[header_total_mass]    = total_mass(m.lumped_mass);
    header[header_kinetic]       = m.energy.kinetic;
    header[header_strain]        = m.energy.strain;
    header[header_external_work] = m.energy.external_work;
    header[header_damping_work]  = m.energy.damping_work;
    const std::pair<const char *, const Vector<double> *> vectors[] = {
      {"solution", &m.solution},           {"velocity", &m.velocity},
      {"external_force", &m.external_force}, {"internal_force", &m.internal_force},
      {"net_force", &m.net_force},         {"prescribed", &m.prescribed_now},
      {"point_forces", &m.point_forces},   {"damping_offset", &m.damping_offset}};
    for (const auto &v : vectors)
      state[prefix + v.first].assign(v.second->begin(), v.second->end());
  }

  template <int dim>
  void
  ElasticSolid<dim>::load_state(const std::map<std::string, std::vector<double>> &state, const std::string &prefix)
  {
    Implementation &m = *impl;
    AssertThrow(m.dynamics && !m.in_step,
                ExcMessage("ElasticSolid::load_state(): rebuild the solid and call initialize_dynamics() first."));
    const std::string fix = " Resume with the parameters of the run that wrote the checkpoint (its parameters.prm, "
                            "on as many MPI ranks), or rerun the scene from the start.";
    auto array = [&](const std::string &name) -> const std::vector<double> & {
      const auto it = state.find(prefix + name);
      AssertThrow(it != state.end(), ExcMessage("The checkpoint holds no FE state '" + prefix + name +
                                                "' (it was written by another scene or version)." + fix));
      return it->second;
    };
    const std::vector<double> &header = array("header");
    AssertThrow(header.size() == header_size,
                ExcMessage("The checkpoint's FE state '" + prefix + "header' is damaged." + fix));
    const std::size_t n = m.solution.size();
    AssertThrow(header[header_n_dofs] == static_cast<double>(n),
                ExcMessage("The checkpoint's FE state '" + prefix + "' has " + str(header[header_n_dofs]) +
                           " degrees of freedom, the mesh rebuilt from the parameters has " + str(n) +
                           ": the mesh or element entries differ from those of the run." + fix));
    AssertThrow(header[header_n_ranks] == static_cast<double>(m.n_ranks),
                ExcMessage("The checkpoint's FE state '" + prefix + "' was written on " + str(header[header_n_ranks]) +
                           " MPI rank(s), this run has " + str(m.n_ranks) +
                           " (the numbering of the degrees of freedom depends on it)." + fix));
    const double mass = total_mass(m.lumped_mass);
    AssertThrow(std::abs(header[header_total_mass] - mass) <= 1e-10 * std::abs(mass),
                ExcMessage("The checkpoint's FE state '" + prefix + "' has the total mass " +
                           str(header[header_total_mass]) + " kg, the solid rebuilt from the parameters " + str(mass) +
                           " kg: the mesh, density or weights differ from those of the run." + fix));
    const std::pair<const char *, Vector<double> *> vectors[] = {
      {"solution", &m.solution},             {"velocity", &m.velocity},
      {"external_force", &m.external_force}, {"internal_force", &m.internal_force},
      {"net_force", &m.net_force},           {"prescribed", &m.prescribed_now},
      {"point_forces", &m.point_forces},     {"damping_offset", &m.damping_offset}};
    for (const auto &v : vectors)
      {
        const std::vector<double> &values = array(v.first);
        const bool optional = std::string(v.first) == "damping_offset"; // empty unless a bridging zone set it
        AssertThrow(values.size() == n || (optional && values.empty()),
                    ExcMessage("The checkpoint's FE state '" + prefix + v.first + "' has " + str(values.size()) +
                               " values for " + str(n) + " degrees of freedom." + fix));
        v.second->reinit(values.size());
        std::copy(values.begin(), values.end(), v.second->begin());
      }
    m.current_time          = header[header_time];
    m.energy.kinetic        = header[header_kinetic];
    m.energy.strain         = header[header_strain];
    m.energy.external_work  = header[header_external_work];
    m.energy.damping_work   = header[header_damping_work];
  }

  template <int dim>
  double
  ElasticSolid<dim>::load_state_reweighted(const std::map<std::string, std::vector<double>> &state,
                                           const std::string                                 &prefix)
  {
    Implementation &m = *impl;
    // the check of the total mass is the only one that fails by design: pass it
    const auto header = state.find(prefix + "header");
    AssertThrow(header != state.end() && header->second.size() == header_size,
                ExcMessage("ElasticSolid::load_state_reweighted(): no FE state '" + prefix + "header'."));
    const double old_energy = header->second[header_kinetic] + header->second[header_strain];
    std::map<std::string, std::vector<double>> copy;
    for (const auto &[name, values] : state)
      if (name.compare(0, prefix.size(), prefix) == 0)
        copy[name] = values;
    copy[prefix + "header"][header_total_mass] = total_mass(m.lumped_mass);
    load_state(copy, prefix);
    std::vector<std::uint8_t> prescribed(m.solution.size(), 0);
    for (const auto &d : m.prescribed)
      prescribed[d.index] = 1;
    for (types::global_dof_index i = 0; i < m.solution.size(); ++i)
      if (m.constraints.is_constrained(i) && !prescribed[i])
        m.solution[i] = m.velocity[i] = 0.;
    m.hanging_constraints.distribute(m.solution);
    m.hanging_constraints.distribute(m.velocity);
    m.evaluate_forces(m.current_time);
    m.energy.strain  = 0.5 * (m.solution * m.internal_force);
    m.energy.kinetic = 0.;
    for (types::global_dof_index i = 0; i < m.solution.size(); ++i)
      if (!m.constraints.is_constrained(i))
        m.energy.kinetic += 0.5 * m.lumped_mass[i] * m.velocity[i] * m.velocity[i];
    const double change = m.energy.kinetic + m.energy.strain - old_energy;
    m.energy.external_work += change;
    return change;
  }

  template <int dim>
  Tensor<1, dim>
  ElasticSolid<dim>::driven_displacement(const Tensor<1, dim> &velocity, const double ramp_time, const double time)
  {
    if (time <= 0.)
      return Tensor<1, dim>();
    if (ramp_time <= 0. || time >= ramp_time)
      return velocity * (time - 0.5 * std::max(ramp_time, 0.));
    const double x = time / ramp_time;
    // integral of 3x^2 - 2x^3 over [0, x], times T
    return velocity * (ramp_time * x * x * x * (1. - 0.5 * x));
  }

  template <int dim>
  void
  ElasticSolid<dim>::drive_boundary(const types::boundary_id boundary,
                                    const Tensor<1, dim> &   velocity,
                                    const double             ramp_time)
  {
    AssertThrow(ramp_time >= 0. && std::isfinite(ramp_time),
                ExcMessage("ElasticSolid::drive_boundary(): ramp time = " + str(ramp_time) + " s must be >= 0."));
    prescribe_displacement(boundary, std::vector<bool>(dim, true),
                           [velocity, ramp_time](const Point<dim> &, const double t) {
                             return driven_displacement(velocity, ramp_time, t);
                           });
  }

  template <int dim>
  Tensor<1, dim>
  ElasticSolid<dim>::driven_reaction(const types::boundary_id boundary) const
  {
    const Implementation &m = *impl;
    AssertThrow(m.is_set_up, ExcMessage("ElasticSolid::driven_reaction(): call setup() first."));
    auto it = m.driven_dofs.find(boundary);
    if (it == m.driven_dofs.end())
      {
        // the DoFs prescribed by a condition on this boundary
        std::vector<types::global_dof_index> dofs;
        for (const auto &d : m.prescribed)
          if (m.displacement_conditions[d.condition].boundary == boundary)
            dofs.push_back(d.index);
        AssertThrow(!dofs.empty(), ExcMessage("ElasticSolid::driven_reaction(): boundary " + std::to_string(boundary) +
                                              " has no prescribed displacement (drive_boundary() before setup())."));
        it = m.driven_dofs.emplace(boundary, std::move(dofs)).first;
      }
    Tensor<1, dim> reaction;
    for (const auto i : it->second)
      reaction[m.dof_component[i]] += m.internal_force[i] - m.external_force[i];
    return reaction;
  }

  // Explicit instantiation of the members defined in this file (the class
  // itself is instantiated in elastic_solid.cc).
#define FEM_ELASTIC_SOLID_INSTANTIATE(dim)                                                                         \
  template void ElasticSolid<dim>::Implementation::evaluate_forces(const double);                                  \
  template void ElasticSolid<dim>::Implementation::kick(const double);                                             \
  template double ElasticSolid<dim>::critical_time_step() const;                                                   \
  template double ElasticSolid<dim>::stable_time_step() const;                                                     \
  template void   ElasticSolid<dim>::initialize_dynamics(const double);                                            \
  template void   ElasticSolid<dim>::begin_step(const double);                                                     \
  template void   ElasticSolid<dim>::end_step();                                                                   \
  template void   ElasticSolid<dim>::advance(const double);                                                        \
  template std::vector<double> ElasticSolid<dim>::lumped_mass() const;                                             \
  template void ElasticSolid<dim>::read_velocities(const std::vector<types::global_dof_index> &,                   \
                                                   std::vector<double> &) const;                                   \
  template void ElasticSolid<dim>::add_to_velocities(const std::vector<types::global_dof_index> &,                 \
                                                     const std::vector<double> &);                                 \
  template void ElasticSolid<dim>::set_damping_force_offsets(const std::vector<types::global_dof_index> &,         \
                                                             const std::vector<double> &);                         \
  template void ElasticSolid<dim>::read_displacements(const std::vector<types::global_dof_index> &,                \
                                                      std::vector<double> &) const;                                \
  template void ElasticSolid<dim>::add_to_displacements(const std::vector<types::global_dof_index> &,              \
                                                        const std::vector<double> &);                              \
  template double               ElasticSolid<dim>::kinetic_energy() const;                                         \
  template double               ElasticSolid<dim>::strain_energy() const;                                          \
  template double               ElasticSolid<dim>::time() const;                                                   \
  template const EnergyBalance &ElasticSolid<dim>::energy_balance() const;                                         \
  template void ElasticSolid<dim>::save_state(std::map<std::string, std::vector<double>> &, const std::string &)   \
    const;                                                                                                         \
  template void ElasticSolid<dim>::load_state(const std::map<std::string, std::vector<double>> &,                  \
                                              const std::string &);                                                \
  template double ElasticSolid<dim>::load_state_reweighted(const std::map<std::string, std::vector<double>> &,      \
                                                          const std::string &);                                    \
  template Tensor<1, dim> ElasticSolid<dim>::driven_displacement(const Tensor<1, dim> &, const double,             \
                                                                 const double);                                    \
  template void ElasticSolid<dim>::drive_boundary(const types::boundary_id, const Tensor<1, dim> &, const double); \
  template Tensor<1, dim> ElasticSolid<dim>::driven_reaction(const types::boundary_id) const;

  FEM_ELASTIC_SOLID_INSTANTIATE(2)
  FEM_ELASTIC_SOLID_INSTANTIATE(3)
#undef FEM_ELASTIC_SOLID_INSTANTIATE
} // namespace FEM
