/**
 * @file assembly_integration.cc
 * BondedAssembly time integration (velocity Verlet, PHYSICS.md §3.1): the
 * half kick with PFC local damping (§3.4) and its dissipation and prescribed-
 * particle work (and the particles' drift in the same pass), the drift of particles and walls with the walls' boundary
 * work, and the step sequence step() = begin_step() (begin_motion() +
 * begin_forces()) + end_step().
 * May call update_neighbors() (assembly.cc), compute_forces()
 * (assembly_forces.cc), check_stability() (assembly_time_step.cc) and the
 * helpers of assembly_internal.h.
 */
#include <dem/assembly.h>
#include <dem/assembly_internal.h>

#include <deal.II/base/exceptions.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace DEM
{
  using namespace internal::assembly;

  template <int dim>
  void
  BondedAssembly<dim>::kick(const double h, const double drift_h)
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
                if (drift_h != 0.)
                  particles.position[i] += drift_h * particles.velocity[i];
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
            if (drift_h != 0.)
              particles.position[i] += drift_h * v1; // the drift, in the same pass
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
  BondedAssembly<dim>::drift(const double h, const bool walls_only)
  {
    const std::size_t n = particles.size();
    if (!walls_only)
      {
#pragma omp parallel for schedule(static) if (n >= settings_.min_parallel_size)
        for (std::ptrdiff_t i = 0; i < static_cast<std::ptrdiff_t>(n); ++i)
          particles.position[i] += h * particles.velocity[i];
      }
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
    kick(0.5 * dt_, dt_); // with the particles' drift
    drift(dt_, true);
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
  double
  BondedAssembly<dim>::relax(const std::vector<std::uint8_t> &free, const unsigned int steps, const double damping,
                             double *kinetic_left)
  {
    const std::size_t n = particles.size();
    AssertThrow(free.size() == n, dealii::ExcMessage("BondedAssembly::relax(): one flag per particle is needed."));
    AssertThrow(dt_ > 0. && std::isfinite(dt_), dealii::ExcMessage("BondedAssembly::relax(): call initialize() first."));
    AssertThrow(damping >= 0. && damping < 1., dealii::ExcMessage("BondedAssembly::relax(): damping in [0, 1)."));
    const auto   fixed = particles.fixed;
    const auto   v     = particles.velocity;
    const auto   w     = particles.angular_velocity;
    const double alpha = settings_.local_damping, before = energy_.local_damping;
    std::vector<Vector<dim>> offsets;
    offsets.swap(damping_offset_); // no constraint forces during the relaxation
    settings_.local_damping = damping;
    for (std::size_t i = 0; i < n; ++i)
      {
        if (!free[i])
          particles.fixed[i] = 1;
        particles.velocity[i]         = Vector<dim>();
        particles.angular_velocity[i] = AngularVector<dim>{};
      }
    for (unsigned int s = 0; s < steps; ++s)
      {
        kick(0.5 * dt_); // the held particles have no velocity: no work
        for (std::size_t i = 0; i < n; ++i)
          particles.position[i] += dt_ * particles.velocity[i];
        update_neighbors(false);
        compute_forces();
        kick(0.5 * dt_);
      }
    if (kinetic_left)
      {
        *kinetic_left = 0.;
        for (std::size_t i = 0; i < n; ++i)
          *kinetic_left += 0.5 * particles.mass[i] * particles.velocity[i].norm_square() +
                           0.5 * particles.inertia[i] * angular_dot(particles.angular_velocity[i], particles.angular_velocity[i]);
      }
    settings_.local_damping = alpha;
    offsets.swap(damping_offset_);
    particles.fixed            = fixed;
    particles.velocity         = v;
    particles.angular_velocity = w;
    return energy_.local_damping - before;
  }

  // explicit instantiations of the members defined here, one by one: a unit
  // with `template class` refers only weakly to the members it does not define,
  // and the link of the LTO archive would then leave out the unit that defines them
  template void BondedAssembly<2>::kick(const double, const double);
  template void BondedAssembly<3>::kick(const double, const double);
  template void BondedAssembly<2>::drift(const double, const bool);
  template void BondedAssembly<3>::drift(const double, const bool);
  template void BondedAssembly<2>::step();
  template void BondedAssembly<3>::step();
  template void BondedAssembly<2>::begin_step();
  template void BondedAssembly<3>::begin_step();
  template void BondedAssembly<2>::begin_motion();
  template void BondedAssembly<3>::begin_motion();
  template void BondedAssembly<2>::begin_forces();
  template void BondedAssembly<3>::begin_forces();
  template void BondedAssembly<2>::end_step();
  template void BondedAssembly<3>::end_step();
  template double BondedAssembly<2>::relax(const std::vector<std::uint8_t> &, const unsigned int, const double,
                                             double *);
  template double BondedAssembly<3>::relax(const std::vector<std::uint8_t> &, const unsigned int, const double,
                                             double *);
} // namespace DEM
