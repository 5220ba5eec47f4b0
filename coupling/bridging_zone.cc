#include <coupling/bridging_zone.h>

#include <deal.II/base/exceptions.h>

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <sstream>

namespace Coupling
{
  namespace
  {
    using SparseMatrix = Eigen::SparseMatrix<double, Eigen::RowMajor>;
    using Triplet      = Eigen::Triplet<double>;

    /** Shape-function values below this are treated as zero (point on a face). */
    constexpr double negligible_shape_value = 1e-12;
    /** A pivot of G M^-1 G^T below this fraction of the largest one before it
     *  marks a multiplier row implied by the others (dropped). */
    constexpr double redundancy_tolerance = 1e-10;
  } // namespace

  template <int dim> class BridgingZone<dim>::Implementation
  {
  public:
    Implementation(const Settings &settings, DEM::BondedAssembly<dim> &dem, FEM::ElasticSolid<dim> &fe,
                   const WeightFunction &alpha, const AdviceFunction &advice)
        : settings(settings)
        , dem(dem)
        , fe(fe)
        , alpha(alpha)
        , advice(advice)
    {
    }

    /** The constraint system of one vector component. */
    struct Component
    {
      std::vector<dealii::types::global_dof_index> fe_dofs; ///< FE columns after the particle columns
      SparseMatrix                                 G;
      Eigen::VectorXd                              inverse_mass; ///< per column, 1/kg (0: infinite mass)
      Eigen::VectorXd                              reference;    ///< FE displacements at initialize(), m
      std::unique_ptr<Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>>> solver; // not copyable
      // strong constraints, G = [I | -N]: H = M_p^-1 + N M_I^-1 N^T is solved by
      // the Woodbury identity, H^-1 = M_p - M_p N S^-1 N^T M_p with the FE-sized
      // S = M_I + N^T M_p N (the FE mass-matrix pattern): its factor is far
      // sparser than that of H, whose particles sharing an FE node form dense
      // cliques. Infinite-mass FE columns add nothing to H and are left out of N.
      bool                                                                woodbury = false;
      Eigen::SparseMatrix<double>                                         N; ///< np x (finite-mass FE columns)
      std::vector<std::ptrdiff_t> finite_column; ///< per FE column: its column in N, -1 for infinite mass
      Eigen::VectorXd                                                     particle_mass; ///< m_p, kg
      std::unique_ptr<Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>>> schur;
      Eigen::VectorXd                                                     t, s, y;
      // work space (no allocation per step)
      Eigen::VectorXd     q, g, lambda, correction;
      std::vector<double> fe_values, fe_delta, fe_offset;
    };

    enum class Field
    {
      velocity,
      displacement
    };

    void
    initialize();
    void
    gather(Component &c, const unsigned int comp, const Field field) const;
    /** Project @p field; for the displacements with @p dt > 0 the half-step
     *  velocities get the same correction divided by dt. */
    void
    project(const Field field, const double dt = 0.);
    double
    mismatch(const Field field) const;
    void
    watch_damage();

    Settings                  settings;
    DEM::BondedAssembly<dim> &dem;
    FEM::ElasticSolid<dim>   &fe;
    WeightFunction            alpha;
    AdviceFunction            advice;

    std::vector<std::uint32_t>    particles; ///< constrained overlap particles
    std::vector<DEM::Vector<dim>> reference_position;
    std::vector<std::uint8_t>     in_overlap; ///< per particle: alpha(X_p) < 1
    std::vector<Component>        components;
    std::vector<DamageEvent>      damage;
    std::size_t                   events_seen        = 0;
    double                        overlap_width_hint = 0.;
    bool                          initialized        = false;
    std::array<double, 3>         seconds{};     ///< DEM, FE, constraints
    std::size_t                   redundant_rows = 0; ///< dependent multiplier rows dropped
  };

  template <int dim>
  void
  BridgingZone<dim>::Implementation::initialize()
  {
    auto             &P     = dem.particles;
    const std::size_t n     = P.size();
    const double      floor = DEM::BondedAssembly<dim>::minimum_bridging_weight;
    const double      t     = dem.settings().thickness;

    // --- weights --------------------------------------------------------------
    std::vector<double> w(n);
    in_overlap.assign(n, 0);
    for (std::size_t i = 0; i < n; ++i)
      {
        const double a = alpha(dealii::Point<dim>(P.position[i]));
        AssertThrow(a >= 0. && a <= 1. && std::isfinite(a),
                    dealii::ExcMessage("Bridging zone: the weight alpha at particle " + std::to_string(P.id[i]) +
                                       " is " + std::to_string(a) + ", outside [0, 1]."));
        w[i]          = std::max(a, floor);
        in_overlap[i] = a < 1.;
      }
    // set_bridging_weights rescales by new/old: start from the unweighted masses
    dem.set_bridging_weights({});
    dem.set_bridging_weights(w);
    if (settings.keep_dem_history)
      dem.initialize_keeping_history(); // a grown region: forces of the current state, history kept
    else
      dem.initialize(); // forces of the current step with the weights

    // --- overlap particles and their shape-function rows
    // --------------------------
    std::vector<std::uint32_t>      candidates;
    std::vector<dealii::Point<dim>> points;
    for (std::size_t i = 0; i < n; ++i)
      if (in_overlap[i] && !P.fixed[i])
        {
          candidates.push_back(static_cast<std::uint32_t>(i));
          points.emplace_back(P.position[i]);
        }
    const auto rows_all = fe.shape_function_rows(points);
    // a particle whose FE cell has a constrained DoF (a zero-mass DoF at the
    // edge of the DEM-only region, or a prescribed one) is left unconstrained:
    // tying it to a fixed DoF would pin it
    std::vector<std::vector<typename FEM::ElasticSolid<dim>::ShapeValue>> rows;
    particles.clear();
    reference_position.clear();
    for (std::size_t k = 0; k < candidates.size(); ++k)
      {
        bool free = true;
        for (const auto &s : rows_all[k])
          if (std::abs(s.value) > negligible_shape_value && fe.is_constrained(s.dof))
            free = false;
        if (!free)
          continue;
        particles.push_back(candidates[k]);
        reference_position.push_back(P.position[candidates[k]]);
        rows.push_back(rows_all[k]);
      }
    AssertThrow(!particles.empty(), dealii::ExcMessage("Bridging zone: no particle lies in the "
                                                       "overlap (0 < alpha < 1 with free FE "
                                                       "nodes around it); widen the overlap or check "
                                                       "the DEM region and the mesh."));

    const std::vector<double> fe_mass = fe.lumped_mass();
    const std::size_t         np      = particles.size();
    components.clear();
    redundant_rows = 0;
    components.resize(dim);
    for (unsigned int comp = 0; comp < dim; ++comp)
      {
        Component &c = components[comp];
        // FE columns of this component
        std::map<dealii::types::global_dof_index, std::size_t> column;
        for (const auto &row : rows)
          for (const auto &s : row)
            if (s.component == comp && std::abs(s.value) > negligible_shape_value && !column.count(s.dof))
              column.emplace(s.dof, 0);
        c.fe_dofs.clear();
        for (auto &entry : column)
          {
            entry.second = np + c.fe_dofs.size();
            c.fe_dofs.push_back(entry.first);
          }
        const std::size_t n_cols = np + c.fe_dofs.size();
        c.inverse_mass.resize(n_cols);
        for (std::size_t k = 0; k < np; ++k)
          c.inverse_mass[k] = 1. / P.mass[particles[k]];
        for (std::size_t j = 0; j < c.fe_dofs.size(); ++j)
          {
            const double m         = fe_mass[c.fe_dofs[j]];
            c.inverse_mass[np + j] = (m > 0. ? 1. / m : 0.);
          }

        std::vector<Triplet> triplets;
        std::size_t          n_rows = 0;
        if (settings.constraint == BridgingConstraint::strong)
          {
            n_rows = np;
            for (std::size_t k = 0; k < np; ++k)
              {
                triplets.emplace_back(k, k, 1.);
                for (const auto &s : rows[k])
                  if (s.component == comp && std::abs(s.value) > negligible_shape_value)
                    triplets.emplace_back(k, column.at(s.dof), -s.value);
              }
          }
        else
          {
            // one row per FE DoF I: sum_p V_p N_I(X_p) (sum_J N_J(X_p) v_J - v_p)
            n_rows = c.fe_dofs.size();
            for (std::size_t k = 0; k < np; ++k)
              {
                const double r = P.radius[particles[k]];
                const double V = dim == 2 ? M_PI * r * r * t : 4. / 3. * M_PI * r * r * r;
                for (const auto &si : rows[k])
                  {
                    if (si.component != comp || std::abs(si.value) <= negligible_shape_value)
                      continue;
                    const std::size_t row = column.at(si.dof) - np;
                    triplets.emplace_back(row, k, -V * si.value);
                    for (const auto &sj : rows[k])
                      if (sj.component == comp && std::abs(sj.value) > negligible_shape_value)
                        triplets.emplace_back(row, column.at(sj.dof), V * si.value * sj.value);
                  }
              }
          }
        c.G.resize(n_rows, n_cols);
        c.G.setFromTriplets(triplets.begin(),
                            triplets.end()); // duplicates are summed
        c.G.makeCompressed();

        if (settings.constraint == BridgingConstraint::strong)
          {
            // H = M_p^-1 + N M_I^-1 N^T is positive definite (no dependent rows)
            std::vector<std::ptrdiff_t> compact(c.fe_dofs.size(), -1);
            std::ptrdiff_t              n_finite = 0;
            for (std::size_t j = 0; j < c.fe_dofs.size(); ++j)
              if (c.inverse_mass[np + j] > 0.)
                compact[j] = n_finite++;
            std::vector<Eigen::Triplet<double>> nt;
            for (std::size_t k = 0; k < np; ++k)
              for (SparseMatrix::InnerIterator it(c.G, k); it; ++it)
                if (it.col() >= static_cast<Eigen::Index>(np) && compact[it.col() - np] >= 0)
                  nt.emplace_back(k, compact[it.col() - np], -it.value());
            c.finite_column = compact;
            c.N.resize(np, n_finite);
            c.N.setFromTriplets(nt.begin(), nt.end());
            c.N.makeCompressed();
            c.particle_mass.resize(np);
            for (std::size_t k = 0; k < np; ++k)
              c.particle_mass[k] = 1. / c.inverse_mass[k];
            Eigen::VectorXd mass_fe(n_finite);
            for (std::size_t j = 0; j < c.fe_dofs.size(); ++j)
              if (compact[j] >= 0)
                mass_fe[compact[j]] = 1. / c.inverse_mass[np + j];
            Eigen::SparseMatrix<double> S = c.N.transpose() * c.particle_mass.asDiagonal() * c.N;
            S += Eigen::SparseMatrix<double>(mass_fe.asDiagonal());
            c.schur = std::make_unique<Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>>>(S);
            AssertThrow(c.schur->info() == Eigen::Success,
                        dealii::ExcMessage("Bridging zone: the factorisation of M_I + N^T M_p N failed."));
            c.woodbury = true;
            c.t.resize(np);
            c.s.resize(n_finite);
            c.y.resize(n_finite);
          }
        // H = G M^-1 G^T is positive semi-definite; weak rows are dependent
        // when an FE node's support holds few particles (G = B [-I | N] has
        // rank <= rank B).  A dependent row gives a vanishing pivot: it is
        // implied by the others, so it is dropped and H refactorised.
        std::size_t n_dropped = 0;
        while (!c.woodbury)
          {
            const Eigen::SparseMatrix<double> H = c.G * c.inverse_mass.asDiagonal() * c.G.transpose();
            c.solver = std::make_unique<Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>>>(H);
            const Eigen::VectorXd &D   = c.solver->vectorD();
            std::ptrdiff_t         bad = -1;
            double                 top = 0.;
            for (std::ptrdiff_t k = 0; k < D.size(); ++k)
              {
                if (!(D[k] > redundancy_tolerance * top)) // also NaN
                  {
                    bad = k;
                    break;
                  }
                top = std::max(top, D[k]);
              }
            if (bad < 0 && c.solver->info() == Eigen::Success)
              break;
            AssertThrow(bad >= 0 && top > 0. && static_cast<Eigen::Index>(n_dropped) < c.G.rows() / 2,
                        dealii::ExcMessage("Bridging zone: the multiplier system G M^-1 G^T (" +
                                           std::to_string(c.G.rows()) + " multipliers, " +
                                           std::to_string(n_dropped) +
                                           " redundant ones dropped) is singular; with weak constraints "
                                           "every FE node in the overlap needs particles in its support: "
                                           "coarsen the FE mesh in the overlap, widen the overlap or use "
                                           "strong constraints."));
            // the row of H at permuted position bad: P H P^T = L D L^T
            const auto   &perm = c.solver->permutationP().indices();
            std::ptrdiff_t row = -1;
            for (std::ptrdiff_t r = 0; r < perm.size(); ++r)
              if (perm[r] == bad)
                row = r;
            std::vector<Triplet> kept;
            for (int r = 0; r < c.G.outerSize(); ++r)
              if (r != row)
                for (SparseMatrix::InnerIterator it(c.G, r); it; ++it)
                  kept.emplace_back(r < row ? r : r - 1, it.col(), it.value());
            SparseMatrix G(c.G.rows() - 1, c.G.cols());
            G.setFromTriplets(kept.begin(), kept.end());
            G.makeCompressed();
            c.G = std::move(G);
            ++n_dropped;
          }
        n_rows = c.G.rows();
        redundant_rows += n_dropped;
        c.reference.resize(c.fe_dofs.size());
        c.fe_values.assign(c.fe_dofs.size(), 0.);
        c.fe_delta.assign(c.fe_dofs.size(), 0.);
        c.fe_offset.assign(c.fe_dofs.size(), 0.);
        fe.read_displacements(c.fe_dofs, c.fe_values);
        for (std::size_t j = 0; j < c.fe_dofs.size(); ++j)
          c.reference[j] = c.fe_values[j];
        c.q.resize(n_cols);
        c.g.resize(n_rows);
        c.lambda.resize(n_rows);
        c.correction.resize(n_cols);
      }

    // a cap set before (FE platens) holds when it is the smaller one
    const double cap = dem.time_step_limit();
    dem.set_time_step_limit(cap > 0. ? std::min(cap, fe.stable_time_step()) : fe.stable_time_step());
    // local damping sees the constraint forces (set by each projection)
    dem.damping_force_offsets().assign(P.size(), DEM::Vector<dim>());
    events_seen = dem.events().size();
    damage.clear();
    initialized = true;
  }

  template <int dim>
  void
  BridgingZone<dim>::Implementation::gather(Component &c, const unsigned int comp, const Field field) const
  {
    const auto       &P  = dem.particles;
    const std::size_t np = particles.size();
    if (field == Field::velocity)
      {
        for (std::size_t k = 0; k < np; ++k)
          c.q[k] = P.velocity[particles[k]][comp];
        fe.read_velocities(c.fe_dofs, c.fe_values);
        for (std::size_t j = 0; j < c.fe_dofs.size(); ++j)
          c.q[np + j] = c.fe_values[j];
      }
    else
      {
        for (std::size_t k = 0; k < np; ++k)
          c.q[k] = P.position[particles[k]][comp] - reference_position[k][comp];
        fe.read_displacements(c.fe_dofs, c.fe_values);
        for (std::size_t j = 0; j < c.fe_dofs.size(); ++j)
          c.q[np + j] = c.fe_values[j] - c.reference[j];
      }
  }

  template <int dim>
  void
  BridgingZone<dim>::Implementation::project(const Field field, const double dt)
  {
    Assert(initialized, dealii::ExcInternalError());
    auto             &P  = dem.particles;
    const std::size_t np = particles.size();
    for (unsigned int comp = 0; comp < dim; ++comp)
      {
        Component &c = components[comp];
        gather(c, comp, field);
        c.g.noalias()          = c.G * c.q;
        if (c.woodbury)
          {
            // lambda = H^-1 g = M_p (g - N y) with y = S^-1 N^T M_p g, so the
            // correction M^-1 G^T lambda is g - N y on the particles and, as
            // N^T lambda = N^T M_p g - (S - M_I) y = M_I y, -y on the
            // finite-mass FE columns (0 on the others): lambda is never formed
            c.t           = c.g.cwiseProduct(c.particle_mass);
            c.s.noalias() = c.N.transpose() * c.t;
            c.y           = c.schur->solve(c.s);
            c.correction.head(np) = c.g;
            c.correction.head(np).noalias() -= c.N * c.y;
            for (std::size_t j = 0; j < c.fe_dofs.size(); ++j)
              c.correction[np + j] = c.finite_column[j] >= 0 ? -c.y[c.finite_column[j]] : 0.;
          }
        else
          {
            c.lambda               = c.solver->solve(c.g);
            c.correction.noalias() = c.G.transpose() * c.lambda;
            c.correction           = c.correction.cwiseProduct(c.inverse_mass);
          }
        // the bond and contact laws are incremental (they integrate the
        // relative velocity over the step), so a position correction must
        // reach the half-step velocity too: x += dt v_1/2 then holds for the
        // corrected x and v_1/2 (RATTLE's first half kick)
        const double to_velocity = (field == Field::displacement && dt > 0.) ? 1. / dt : 0.;
        // the constraint force of this projection, m dv / (h/2): the unbalanced
        // force seen by the local damping of the next half kick is F + F_c
        const double h        = dem.time_step();
        const double to_force = (field == Field::velocity ? 1. : to_velocity) * 2. / h;
        auto        &offset   = dem.damping_force_offsets();
        for (std::size_t k = 0; k < np; ++k)
          {
            const std::uint32_t i = particles[k];
            if (field == Field::velocity)
              P.velocity[i][comp] -= c.correction[k];
            else
              {
                P.position[i][comp] -= c.correction[k];
                P.velocity[i][comp] -= to_velocity * c.correction[k];
              }
            if (!offset.empty() && to_force > 0.)
              offset[i][comp] = -P.mass[i] * to_force * c.correction[k];
          }
        for (std::size_t j = 0; j < c.fe_dofs.size(); ++j)
          c.fe_delta[j] = -c.correction[np + j];
        if (!offset.empty() && to_force > 0.)
          {
            // the same for the FE DoFs: m_I dv_I / (h/2)
            for (std::size_t j = 0; j < c.fe_dofs.size(); ++j)
              c.fe_offset[j] = (c.inverse_mass[np + j] > 0. ? c.fe_delta[j] * to_force / c.inverse_mass[np + j] : 0.);
            fe.set_damping_force_offsets(c.fe_dofs, c.fe_offset);
          }
        if (field == Field::velocity)
          fe.add_to_velocities(c.fe_dofs, c.fe_delta);
        else
          {
            fe.add_to_displacements(c.fe_dofs, c.fe_delta);
            if (to_velocity > 0.)
              {
                for (auto &d : c.fe_delta)
                  d *= to_velocity;
                fe.add_to_velocities(c.fe_dofs, c.fe_delta);
              }
          }
      }
  }

  template <int dim>
  double
  BridgingZone<dim>::Implementation::mismatch(const Field field) const
  {
    double worst = 0.;
    for (unsigned int comp = 0; comp < dim; ++comp)
      {
        Component &c = const_cast<Component &>(components[comp]); // work space only
        gather(c, comp, field);
        const Eigen::VectorXd g     = c.G * c.q;
        const Eigen::VectorXd scale = c.G.cwiseAbs() * c.q.cwiseAbs();
        const double          s     = scale.lpNorm<Eigen::Infinity>();
        if (s > 0.)
          worst = std::max(worst, g.lpNorm<Eigen::Infinity>() / s);
      }
    return worst;
  }

  template <int dim>
  void
  BridgingZone<dim>::Implementation::watch_damage()
  {
    const auto &events = dem.events();
    if (events.size() < events_seen) // the clock was reset
      events_seen = 0;
    for (; events_seen < events.size(); ++events_seen)
      {
        const auto &ev = events[events_seen];
        const auto &bd = dem.bonds[ev.bond];
        if (!in_overlap[bd.a] && !in_overlap[bd.b])
          continue;
        DamageEvent d;
        d.time     = ev.time;
        d.position = dealii::Point<dim>(ev.position);
        d.broke    = ev.type != DEM::BondEventType::soft_onset;
        damage.push_back(d);
        if (settings.stop_on_damage)
          {
            std::ostringstream s;
            s << "Bridging zone: a bond " << (d.broke ? "broke" : "started softening")
              << " inside the overlap at (" << d.position << ") m, t = " << d.time
              << " s; the elastic FE far field cannot follow damage there, so the "
                 "results would be wrong. "
              << (advice ? advice(d.position) : std::string("Enlarge the DEM region to contain this point."));
            AssertThrow(false, dealii::ExcMessage(s.str()));
          }
      }
  }

  // ---------------------------------------------------------------------------

  template <int dim>
  void
  BridgingZone<dim>::set_stop_on_damage(const bool stop)
  {
    impl->settings.stop_on_damage = stop;
  }

  template <int dim>
  BridgingZone<dim>::BridgingZone(const Settings &settings, DEM::BondedAssembly<dim> &dem,
                                  FEM::ElasticSolid<dim> &fe, const WeightFunction &alpha,
                                  const AdviceFunction &advice)
      : impl(std::make_unique<Implementation>(settings, dem, fe, alpha, advice))
  {
    AssertThrow(static_cast<bool>(alpha), dealii::ExcMessage("BridgingZone: empty weight function."));
    fe.set_weight_function([alpha](const dealii::Point<dim> &x) {
      return 1. - alpha(x);
    });
  }

  template <int dim> BridgingZone<dim>::~BridgingZone() = default;

  template <int dim>
  void
  BridgingZone<dim>::initialize()
  {
    impl->initialize();
  }

  template <int dim>
  double
  BridgingZone<dim>::step()
  {
    return step(std::function<void(double)>());
  }

  template <int dim>
  double
  BridgingZone<dim>::step(const std::function<void(double)> &forces)
  {
    AssertThrow(impl->initialized, dealii::ExcMessage("BridgingZone::step(): call initialize() first."));
    auto        &dem = impl->dem;
    auto        &fe  = impl->fe;
    const double dt  = dem.time_step(); // end_step() may update it for the next step
    using clock      = std::chrono::steady_clock;
    auto  &sec       = impl->seconds;
    auto   lap       = [](clock::time_point &t0) {
      const auto t1 = clock::now();
      const double s = std::chrono::duration<double>(t1 - t0).count();
      t0             = t1;
      return s;
    };
    auto t = clock::now();
    dem.begin_motion();
    sec[0] += lap(t);
    fe.begin_step(dt);
    sec[1] += lap(t);
    impl->project(Implementation::Field::displacement, dt);
    sec[2] += lap(t);
    dem.begin_forces();
    sec[0] += lap(t);
    if (forces)
      {
        forces(dt);
        lap(t); // timed by the caller
      }
    dem.end_step();
    sec[0] += lap(t);
    fe.end_step();
    sec[1] += lap(t);
    impl->project(Implementation::Field::velocity);
    impl->watch_damage();
    sec[2] += lap(t);
    return dt;
  }

  template <int dim>
  void
  BridgingZone<dim>::project_velocities()
  {
    impl->project(Implementation::Field::velocity);
  }

  template <int dim>
  void
  BridgingZone<dim>::project_displacements()
  {
    impl->project(Implementation::Field::displacement);
  }

  template <int dim>
  double
  BridgingZone<dim>::velocity_mismatch() const
  {
    return impl->mismatch(Implementation::Field::velocity);
  }

  template <int dim>
  double
  BridgingZone<dim>::displacement_mismatch() const
  {
    return impl->mismatch(Implementation::Field::displacement);
  }

  template <int dim>
  double
  BridgingZone<dim>::total_energy() const
  {
    const auto e = impl->dem.energy();
    return e.kinetic + e.stored_bonds + e.stored_contacts + impl->fe.kinetic_energy() + impl->fe.strain_energy();
  }

  template <int dim>
  double
  BridgingZone<dim>::dissipated_energy() const
  {
    return impl->dem.energy().total_dissipated() + impl->fe.energy_balance().damping_work;
  }

  template <int dim>
  std::size_t
  BridgingZone<dim>::n_overlap_particles() const
  {
    return impl->particles.size();
  }

  template <int dim>
  std::size_t
  BridgingZone<dim>::n_redundant_multipliers() const
  {
    return impl->redundant_rows;
  }

  template <int dim>
  std::size_t
  BridgingZone<dim>::n_multipliers() const
  {
    std::size_t n = 0;
    for (const auto &c : impl->components)
      n += c.G.rows();
    return n;
  }

  template <int dim>
  const std::vector<typename BridgingZone<dim>::DamageEvent> &
  BridgingZone<dim>::damage_events() const
  {
    return impl->damage;
  }

  template <int dim>
  std::array<double, 3>
  BridgingZone<dim>::timings() const
  {
    return impl->seconds;
  }

  template <int dim>
  void
  BridgingZone<dim>::reset_references()
  {
    auto &m = *impl;
    AssertThrow(m.initialized, dealii::ExcMessage("BridgingZone::reset_references(): call initialize() first."));
    for (std::size_t k = 0; k < m.particles.size(); ++k)
      m.reference_position[k] = m.dem.particles.position[m.particles[k]];
    for (auto &c : m.components)
      {
        m.fe.read_displacements(c.fe_dofs, c.fe_values);
        for (std::size_t j = 0; j < c.fe_dofs.size(); ++j)
          c.reference[j] = c.fe_values[j];
      }
  }

  template <int dim>
  void
  BridgingZone<dim>::save_state(DEM::StateArrays &state, const std::string &prefix) const
  {
    // per damage event: time, position, broke
    std::vector<double> &d = state[prefix + "damage"];
    d.clear();
    for (const auto &e : impl->damage)
      {
        d.push_back(e.time);
        DEM::append<dim>(d, e.position);
        d.push_back(e.broke ? 1. : 0.);
      }
    std::vector<double> &x = state[prefix + "reference_position"];
    x.clear();
    for (const auto &p : impl->reference_position)
      DEM::append<dim>(x, p);
    for (unsigned int comp = 0; comp < impl->components.size(); ++comp)
      {
        const auto &r = impl->components[comp].reference;
        state[prefix + "fe_reference_" + std::to_string(comp)].assign(r.data(), r.data() + r.size());
      }
  }

  template <int dim>
  void
  BridgingZone<dim>::load_state(const DEM::StateArrays &state, const std::string &prefix)
  {
    AssertThrow(impl->initialized, dealii::ExcMessage("BridgingZone::load_state(): call initialize() first."));
    const auto &d = DEM::state_array(state, prefix + "damage");
    AssertThrow(d.size() % (dim + 2) == 0,
                dealii::ExcMessage("The checkpoint's array '" + prefix + "damage' is damaged."));
    impl->damage.clear();
    for (const double *q = d.data(); q < d.data() + d.size();)
      {
        DamageEvent e;
        e.time = *q++;
        DEM::take<dim>(q, e.position);
        e.broke = *q++ != 0.;
        impl->damage.push_back(e);
      }
    impl->events_seen = impl->dem.events().size(); // the log covers every event so far
    // the references (checkpoints written before they were stored have none: then those of initialize())
    const auto it = state.find(prefix + "reference_position");
    if (it != state.end())
      {
        const auto &x = it->second;
        AssertThrow(x.size() == dim * impl->reference_position.size(),
                    dealii::ExcMessage("The checkpoint's array '" + prefix + "reference_position' has " +
                                       std::to_string(x.size() / dim) + " particles, the rebuilt overlap " +
                                       std::to_string(impl->reference_position.size()) +
                                       ": the DEM region differs from the run's."));
        const double *q = x.data();
        for (auto &p : impl->reference_position)
          DEM::take<dim>(q, p);
        for (unsigned int comp = 0; comp < impl->components.size(); ++comp)
          {
            auto       &r = impl->components[comp].reference;
            const auto &v = DEM::state_array(state, prefix + "fe_reference_" + std::to_string(comp),
                                             static_cast<std::size_t>(r.size()));
            for (Eigen::Index j = 0; j < r.size(); ++j)
              r[j] = v[j];
          }
      }
  }

  template class BridgingZone<2>;
  template class BridgingZone<3>;
} // namespace Coupling
