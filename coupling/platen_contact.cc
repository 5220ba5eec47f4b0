#include <coupling/platen_contact.h>

#include <deal.II/base/exceptions.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace Coupling
{
  namespace
  {
    /** Gauss–Newton iterations of the closest-point projection (exact in one for affine facets). */
    constexpr unsigned int max_projection_iterations = 12;
    /** Largest number of bins of the facet search grid. */
    constexpr std::size_t max_bins = 1u << 20;

    template <int dim>
    dealii::Tensor<1, dim>
    facet_normal(const dealii::Tensor<1, dim - 1> *, const dealii::Tensor<1, dim> *tangents);

    /** Unit normal of a 2D segment from its tangent (orientation fixed by the caller). */
    template <>
    dealii::Tensor<1, 2>
    facet_normal<2>(const dealii::Tensor<1, 1> *, const dealii::Tensor<1, 2> *t)
    {
      dealii::Tensor<1, 2> n;
      n[0] = t[0][1];
      n[1] = -t[0][0];
      return n / n.norm();
    }

    template <>
    dealii::Tensor<1, 3>
    facet_normal<3>(const dealii::Tensor<1, 2> *, const dealii::Tensor<1, 3> *t)
    {
      const dealii::Tensor<1, 3> n = cross_product_3d(t[0], t[1]);
      return n / n.norm();
    }
  } // namespace

  template <int dim>
  PlatenContact<dim>::PlatenContact(FEM::ElasticSolid<dim> &        solid,
                                    const dealii::types::boundary_id contact_boundary,
                                    const double                    friction,
                                    const double                    thickness,
                                    const dealii::Tensor<1, dim> &  outward,
                                    const double                    skin)
    : solid_(solid)
    , surface_(solid.contact_surface(contact_boundary))
    , friction_(friction)
    , thickness_(thickness)
    , outward_(outward / outward.norm())
    , skin_(skin)
  {
    AssertThrow(friction >= 0. && std::isfinite(friction),
                dealii::ExcMessage("Platens/Friction coefficient = " + std::to_string(friction) + " must be >= 0."));
    AssertThrow(skin > 0., dealii::ExcMessage("PlatenContact: the search skin must be > 0."));
    AssertThrow(surface_.nodes_per_facet <= 9, dealii::ExcMessage("PlatenContact: facets of degree <= 2 only."));
    node_force_.assign(surface_.n_nodes(), dealii::Tensor<1, dim>());
    node_force_old_ = node_force_;
  }

  template <int dim>
  void
  PlatenContact<dim>::closest_point(const unsigned int        f,
                                    const dealii::Point<dim> &c,
                                    dealii::Point<dim - 1> &  xi,
                                    dealii::Point<dim> &      x,
                                    dealii::Tensor<1, dim> &  outward_normal) const
  {
    const unsigned int  np    = surface_.nodes_per_facet;
    const unsigned int *nodes = &surface_.facet_nodes[f * np];
    double              N[9];
    dealii::Tensor<1, dim - 1> dN[9];
    dealii::Tensor<1, dim>     t[dim - 1];
    for (unsigned int d = 0; d + 1 < dim; ++d)
      xi[d] = 0.5;
    // x(xi) and its tangents dx/dxi_d
    auto evaluate = [&]() {
      FEM::ElasticSolid<dim>::face_shape_values(surface_.degree, xi, N, dN);
      x = dealii::Point<dim>();
      for (unsigned int d = 0; d + 1 < dim; ++d)
        t[d] = dealii::Tensor<1, dim>();
      for (unsigned int k = 0; k < np; ++k)
        {
          const auto &p = node_x_[nodes[k]];
          for (unsigned int e = 0; e < dim; ++e)
            {
              x[e] += N[k] * p[e];
              for (unsigned int d = 0; d + 1 < dim; ++d)
                t[d][e] += dN[k][d] * p[e];
            }
        }
    };
    for (unsigned int it = 0; it < max_projection_iterations; ++it)
      {
        evaluate();
        // Gauss–Newton step for min |x(xi) - c|^2: (J^T J) dxi = J^T (c - x), clamped
        const dealii::Tensor<1, dim> r = c - x;
        double                       step_norm = 0.;
        if constexpr (dim == 2)
          {
            const double a  = t[0] * t[0];
            const double dx = (t[0] * r) / a;
            const double x0 = std::clamp(xi[0] + dx, 0., 1.);
            step_norm       = std::abs(x0 - xi[0]);
            xi[0]           = x0;
          }
        else
          {
            const double a = t[0] * t[0], b = t[0] * t[1], d = t[1] * t[1];
            const double g0 = t[0] * r, g1 = t[1] * r;
            const double det = a * d - b * b;
            const double d0  = (d * g0 - b * g1) / det;
            const double d1  = (a * g1 - b * g0) / det;
            const double x0  = std::clamp(xi[0] + d0, 0., 1.);
            const double x1  = std::clamp(xi[1] + d1, 0., 1.);
            step_norm        = std::abs(x0 - xi[0]) + std::abs(x1 - xi[1]);
            xi[0]            = x0;
            xi[1]            = x1;
          }
        if (step_norm < 1e-12)
          break;
      }
    evaluate();
    outward_normal = facet_normal<dim>(dN, t);
    if (outward_normal * outward_ < 0.)
      outward_normal = -outward_normal;
  }

  template <int dim>
  void
  PlatenContact<dim>::rebuild(const DEM::BondedAssembly<dim> &assembly)
  {
    const auto &      P  = assembly.particles;
    const std::size_t n  = P.size();
    double            rmax = 0.;
    for (std::size_t i = 0; i < n; ++i)
      rmax = std::max(rmax, P.radius[i]);
    const double margin = rmax + skin_;
    // facet bounding boxes (node hull; Q2 facets bulge by at most 1/8 of the node
    // deviation from the chord, covered by the skin for moderate curvature)
    const unsigned int nf = surface_.n_facets(), np = surface_.nodes_per_facet;
    std::vector<dealii::Point<dim>> lo(nf), hi(nf);
    dealii::Point<dim>              glo, ghi;
    double                          mean_size = 0.;
    for (unsigned int d = 0; d < dim; ++d)
      {
        glo[d] = std::numeric_limits<double>::infinity();
        ghi[d] = -std::numeric_limits<double>::infinity();
      }
    for (unsigned int f = 0; f < nf; ++f)
      {
        lo[f] = hi[f] = node_x_[surface_.facet_nodes[f * np]];
        for (unsigned int k = 1; k < np; ++k)
          {
            const auto &p = node_x_[surface_.facet_nodes[f * np + k]];
            for (unsigned int d = 0; d < dim; ++d)
              {
                lo[f][d] = std::min(lo[f][d], p[d]);
                hi[f][d] = std::max(hi[f][d], p[d]);
              }
          }
        double size = 0.;
        for (unsigned int d = 0; d < dim; ++d)
          {
            size = std::max(size, hi[f][d] - lo[f][d]);
            lo[f][d] -= margin;
            hi[f][d] += margin;
            glo[d] = std::min(glo[d], lo[f][d]);
            ghi[d] = std::max(ghi[d], hi[f][d]);
          }
        mean_size += size / nf;
      }
    // bin grid over the inflated boxes
    double bin = std::max(mean_size, 2. * margin);
    std::array<std::size_t, dim> nb;
    auto                         count_bins = [&]() {
      std::size_t total = 1;
      for (unsigned int d = 0; d < dim; ++d)
        {
          nb[d] = std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil((ghi[d] - glo[d]) / bin)));
          total *= nb[d];
        }
      return total;
    };
    while (count_bins() > max_bins)
      bin *= 2.;
    auto bin_of = [&](const double v, const unsigned int d) {
      const auto k = static_cast<long>(std::floor((v - glo[d]) / bin));
      return std::clamp<long>(k, 0, static_cast<long>(nb[d]) - 1);
    };
    std::size_t total = 1;
    for (unsigned int d = 0; d < dim; ++d)
      total *= nb[d];
    std::vector<std::uint32_t> bin_offsets(total + 1, 0), bin_facets;
    auto for_bins = [&](const unsigned int f, auto &&op) {
      std::array<long, dim> a, b;
      for (unsigned int d = 0; d < dim; ++d)
        {
          a[d] = bin_of(lo[f][d], d);
          b[d] = bin_of(hi[f][d], d);
        }
      if constexpr (dim == 2)
        {
          for (long j = a[1]; j <= b[1]; ++j)
            for (long i = a[0]; i <= b[0]; ++i)
              op(static_cast<std::size_t>(j) * nb[0] + i);
        }
      else
        {
          for (long k = a[2]; k <= b[2]; ++k)
            for (long j = a[1]; j <= b[1]; ++j)
              for (long i = a[0]; i <= b[0]; ++i)
                op((static_cast<std::size_t>(k) * nb[1] + j) * nb[0] + i);
        }
    };
    for (unsigned int f = 0; f < nf; ++f)
      for_bins(f, [&](const std::size_t k) { ++bin_offsets[k + 1]; });
    for (std::size_t k = 0; k < total; ++k)
      bin_offsets[k + 1] += bin_offsets[k];
    bin_facets.resize(bin_offsets[total]);
    {
      std::vector<std::uint32_t> fill(bin_offsets.begin(), bin_offsets.end() - 1);
      for (unsigned int f = 0; f < nf; ++f)
        for_bins(f, [&](const std::size_t k) { bin_facets[fill[k]++] = f; });
    }

    candidate_particles_.clear();
    candidate_offsets_.assign(1, 0);
    candidate_facets_.clear();
    for (std::size_t i = 0; i < n; ++i)
      {
        const auto &c     = P.position[i];
        bool        in    = true;
        std::size_t index = 0, stride = 1;
        for (unsigned int d = 0; d < dim; ++d)
          {
            if (c[d] < glo[d] || c[d] > ghi[d])
              in = false;
            index += static_cast<std::size_t>(bin_of(c[d], d)) * stride;
            stride *= nb[d];
          }
        if (!in)
          continue;
        const std::size_t before = candidate_facets_.size();
        const double      reach  = P.radius[i] + skin_;
        for (std::uint32_t k = bin_offsets[index]; k < bin_offsets[index + 1]; ++k)
          {
            // distance from the centre to the facet's (un-inflated) node box <= r + skin
            const unsigned int f  = bin_facets[k];
            double             d2 = 0.;
            for (unsigned int d = 0; d < dim; ++d)
              {
                const double e = std::max({lo[f][d] + margin - c[d], 0., c[d] - (hi[f][d] - margin)});
                d2 += e * e;
              }
            if (d2 <= reach * reach)
              candidate_facets_.push_back(f);
          }
        if (candidate_facets_.size() > before)
          {
            candidate_particles_.push_back(static_cast<std::uint32_t>(i));
            candidate_offsets_.push_back(static_cast<std::uint32_t>(candidate_facets_.size()));
          }
      }
    particle_reference_.assign(P.position.begin(), P.position.end());
    node_reference_ = node_x_;
    built_          = true;
    ++n_rebuilds_;
  }

  template <int dim>
  void
  PlatenContact<dim>::add_forces(DEM::BondedAssembly<dim> &assembly, const double dt)
  {
    auto &            P = assembly.particles;
    const std::size_t n = P.size();
    solid_.surface_state(surface_, node_x_, node_v_);
    if (state_.size() != n)
      {
        if (built_ && state_.size() < n)
          state_.resize(n, State()); // particles appended (a growing hybrid region): the others keep their history
        else
          {
            state_.assign(n, State());
            active_.clear();
          }
        built_ = false;
      }
    // rebuild when particles and facet nodes together may have closed the skin
    bool rebuild_now = !built_ || particle_reference_.size() != n;
    if (!rebuild_now)
      {
        double max_p = 0., max_n = 0.;
        for (std::size_t i = 0; i < n; ++i)
          max_p = std::max(max_p, (P.position[i] - particle_reference_[i]).norm_square());
        for (unsigned int k = 0; k < node_x_.size(); ++k)
          max_n = std::max(max_n, (node_x_[k] - node_reference_[k]).norm_square());
        rebuild_now = std::sqrt(max_p) + std::sqrt(max_n) > skin_;
      }
    if (rebuild_now)
      rebuild(assembly);

    std::swap(active_old_, active_);
    active_.clear();
    contacts_.clear();
    stiffness_cache_.clear();
    std::swap(node_force_old_, node_force_);
    std::fill(node_force_.begin(), node_force_.end(), dealii::Tensor<1, dim>());
    force_on_platen_    = dealii::Tensor<1, dim>();
    force_on_particles_ = dealii::Tensor<1, dim>();
    const double inf    = std::numeric_limits<double>::infinity();
    const auto & mats   = assembly.materials();
    double       work_p = 0.;
    ++n_calls_;
    for (std::size_t c = 0; c < candidate_particles_.size(); ++c)
      {
        const std::uint32_t i = candidate_particles_[c];
        const dealii::Point<dim> x(P.position[i]);
        const double        r = P.radius[i];
        // nearest facet
        double                 best_gap = inf;
        unsigned int           best_f   = 0;
        dealii::Point<dim - 1> best_xi, xi;
        dealii::Point<dim>     best_x, q;
        dealii::Tensor<1, dim> best_n, nout;
        for (std::uint32_t k = candidate_offsets_[c]; k < candidate_offsets_[c + 1]; ++k)
          {
            const unsigned int f = candidate_facets_[k];
            closest_point(f, x, xi, q, nout);
            const dealii::Tensor<1, dim> dq = q - x;
            const double                 s  = -(dq * nout); // centre's height above the face
            const double                 d  = dq.norm();
            const double                 gap = (s >= 0. ? d - r : s - r);
            if (gap < best_gap)
              {
                best_gap = gap;
                best_f   = f;
                best_xi  = xi;
                best_x   = q;
                // normal particle -> facet: toward the closest point, or against the
                // facet's outward normal if the centre is inside the platen
                best_n = (s > 1e-12 * r && d > 1e-12 * r) ? dq / d : -nout;
              }
          }
        State &st = state_[i];
        if (best_gap >= 0.)
          {
            if (st.active)
              {
                // contact lost: the stored shear energy is released (as the DEM does)
                const auto  s = DEM::contact_stiffness<dim>(mats[P.material[i]].contact, r, inf, thickness_);
                friction_work_ += 0.5 * st.history.shear_force.norm_square() / s.shear;
                st.history.shear_force = DEM::Vector<dim>();
                st.active              = false;
              }
            continue;
          }
        const auto & cm    = mats[P.material[i]].contact;
        const auto   stiff = DEM::contact_stiffness<dim>(cm, r, inf, thickness_);
        const auto & n     = best_n;
        const double lever = r + 0.5 * best_gap;
        // facet velocity at the contact point
        double                 N[9];
        const unsigned int     np    = surface_.nodes_per_facet;
        const unsigned int *   nodes = &surface_.facet_nodes[best_f * np];
        FEM::ElasticSolid<dim>::face_shape_values(surface_.degree, best_xi, N);
        dealii::Tensor<1, dim> vf;
        for (unsigned int k = 0; k < np; ++k)
          vf += N[k] * node_v_[nodes[k]];
        const DEM::Vector<dim> vrel = vf - P.velocity[i] - DEM::cross(P.angular_velocity[i], lever * n);
        const double           vn   = vrel * n;
        const DEM::Vector<dim> vs   = vrel - vn * n;
        if (!st.active)
          st.history.shear_force = DEM::Vector<dim>();
        st.history.shear_force = DEM::rotate_into_plane<dim>(st.history.shear_force, n, 0.);
        const auto resp        = DEM::evaluate_point_contact<dim>(stiff, friction_, best_gap, n, vs * dt, st.history);
        friction_work_ += resp.slip_work;
        const DEM::Vector<dim> f = resp.force; // on the facet
        P.force[i] -= f;
        const auto torque = DEM::cross(lever * n, -f);
        P.torque[i] += torque;
        solid_.add_facet_force(surface_, best_f, best_xi, f);
        for (unsigned int k = 0; k < np; ++k)
          node_force_[nodes[k]] += N[k] * f;
        force_on_platen_ += f;
        force_on_particles_ -= f;
        // work on the particle over this step, trapezoidal (mid-step velocities)
        work_p += 0.5 * ((st.force_on_particle - f) * (dt * P.velocity[i]) +
                         DEM::angular_dot(st.torque_on_particle + torque, dt * P.angular_velocity[i]));
        st.force_on_particle  = -f;
        st.torque_on_particle = torque;
        st.active             = true;
        st.stamp              = n_calls_;
        active_.push_back(i);
        Contact rec;
        rec.particle     = i;
        rec.facet        = best_f;
        rec.xi           = best_xi;
        rec.point        = best_x;
        rec.normal       = n;
        rec.gap          = best_gap;
        rec.normal_force = resp.normal_force;
        rec.force        = f;
        rec.shear_force  = st.history.shear_force;
        contacts_.push_back(rec);
        stiffness_cache_.push_back(stiff);
      }
    // particles that were in contact at the last step and are not now: the second
    // half of their trapezoid with zero force
    for (const std::uint32_t i : active_old_)
      {
        State &st = state_[i];
        if (st.stamp == n_calls_)
          continue; // still in contact
        work_p += 0.5 * (st.force_on_particle * (dt * P.velocity[i]) +
                           DEM::angular_dot(st.torque_on_particle, dt * P.angular_velocity[i]));
        st.force_on_particle  = dealii::Tensor<1, dim>();
        st.torque_on_particle = DEM::AngularVector<dim>{};
        if (st.active)
          {
            const auto s = DEM::contact_stiffness<dim>(mats[P.material[i]].contact, P.radius[i], inf, thickness_);
            friction_work_ += 0.5 * st.history.shear_force.norm_square() / s.shear;
            st.history.shear_force = DEM::Vector<dim>();
            st.active              = false;
          }
      }
    work_particles_ += work_p;
    assembly.add_boundary_work(work_p);
    // work on the platen's nodes: mid-step nodal velocities
    double work_n = 0.;
    for (unsigned int k = 0; k < node_v_.size(); ++k)
      work_n += 0.5 * ((node_force_old_[k] + node_force_[k]) * (dt * node_v_[k]));
    work_platen_ += work_n;
  }

  namespace
  {
    /** Doubles per particle in the "particles" array of PlatenContact::save_state(). */
    template <int dim>
    constexpr std::size_t
    contact_state_size()
    {
      // shear history, force on the particle, torque on it, active, stamp
      return dim + dim + (dim == 2 ? 1 : 3) + 2;
    }

    template <typename T>
    std::vector<double>
    as_doubles(const std::vector<T> &v)
    {
      return std::vector<double>(v.begin(), v.end());
    }

    template <typename T>
    void
    from_doubles(const std::vector<double> &in, std::vector<T> &out)
    {
      out.resize(in.size());
      for (std::size_t k = 0; k < in.size(); ++k)
        out[k] = static_cast<T>(in[k]);
    }

    template <int dim, typename P>
    std::vector<double>
    flatten_points(const std::vector<P> &points)
    {
      std::vector<double> out;
      out.reserve(dim * points.size());
      for (const auto &x : points)
        DEM::append<dim>(out, x);
      return out;
    }

    template <int dim, typename P>
    void
    unflatten_points(const std::vector<double> &in, std::vector<P> &points)
    {
      points.resize(in.size() / dim);
      const double *q = in.data();
      for (auto &x : points)
        {
          dealii::Tensor<1, dim> v;
          DEM::take<dim>(q, v);
          x = P(v);
        }
    }
  } // namespace

  template <int dim>
  void
  PlatenContact<dim>::save_state(DEM::StateArrays &state, const std::string &prefix) const
  {
    state[prefix + "scalars"] = {built_ ? 1. : 0.,
                                 static_cast<double>(n_rebuilds_),
                                 static_cast<double>(n_calls_),
                                 friction_work_,
                                 work_particles_,
                                 work_platen_,
                                 static_cast<double>(state_.size()),
                                 static_cast<double>(node_force_.size())};
    std::vector<double> &p = state[prefix + "particles"];
    p.clear();
    p.reserve(contact_state_size<dim>() * state_.size());
    for (const State &st : state_)
      {
        DEM::append<dim>(p, st.history.shear_force);
        DEM::append<dim>(p, st.force_on_particle);
        DEM::append(p, st.torque_on_particle);
        p.push_back(st.active ? 1. : 0.);
        p.push_back(static_cast<double>(st.stamp));
      }
    state[prefix + "active"]              = as_doubles(active_);
    state[prefix + "node_force"]          = flatten_points<dim>(node_force_);
    state[prefix + "candidate_particles"] = as_doubles(candidate_particles_);
    state[prefix + "candidate_offsets"]   = as_doubles(candidate_offsets_);
    state[prefix + "candidate_facets"]    = as_doubles(candidate_facets_);
    state[prefix + "particle_reference"]  = flatten_points<dim>(particle_reference_);
    state[prefix + "node_reference"]      = flatten_points<dim>(node_reference_);
  }

  template <int dim>
  void
  PlatenContact<dim>::load_state(const DEM::StateArrays &state, const std::string &prefix)
  {
    const auto &       scalars = DEM::state_array(state, prefix + "scalars", 8);
    const std::size_t  n       = static_cast<std::size_t>(scalars[6]);
    const std::size_t  n_nodes = static_cast<std::size_t>(scalars[7]);
    AssertThrow(n_nodes == surface_.n_nodes(),
                dealii::ExcMessage("The checkpoint's platen contact '" + prefix + "' has " + std::to_string(n_nodes) +
                                   " surface nodes, the platen rebuilt from the parameters " +
                                   std::to_string(surface_.n_nodes()) +
                                   "; resume with the parameters of the run or rerun the scene from the start."));
    const auto &p = DEM::state_array(state, prefix + "particles", contact_state_size<dim>() * n);
    state_.assign(n, State());
    const double *q = p.data();
    for (State &st : state_)
      {
        DEM::take<dim>(q, st.history.shear_force);
        DEM::take<dim>(q, st.force_on_particle);
        DEM::take(q, st.torque_on_particle);
        st.active = *q++ != 0.;
        st.stamp  = static_cast<std::uint64_t>(*q++);
      }
    from_doubles(DEM::state_array(state, prefix + "active"), active_);
    unflatten_points<dim>(DEM::state_array(state, prefix + "node_force", dim * n_nodes), node_force_);
    from_doubles(DEM::state_array(state, prefix + "candidate_particles"), candidate_particles_);
    const bool built = scalars[0] != 0.; // before the first add_forces() there is no candidate list
    from_doubles(DEM::state_array(state, prefix + "candidate_offsets", built ? candidate_particles_.size() + 1 : 0),
                 candidate_offsets_);
    from_doubles(DEM::state_array(state, prefix + "candidate_facets", built ? candidate_offsets_.back() : 0),
                 candidate_facets_);
    unflatten_points<dim>(DEM::state_array(state, prefix + "particle_reference"), particle_reference_);
    unflatten_points<dim>(DEM::state_array(state, prefix + "node_reference"), node_reference_);
    for (const std::uint32_t i : active_)
      AssertThrow(i < n, dealii::ExcMessage("The checkpoint's platen contact '" + prefix + "' is damaged."));
    for (const std::uint32_t f : candidate_facets_)
      AssertThrow(f < surface_.n_facets(),
                  dealii::ExcMessage("The checkpoint's platen contact '" + prefix + "' names facets the platen "
                                     "rebuilt from the parameters does not have; resume with the parameters of "
                                     "the run or rerun the scene from the start."));
    built_          = built;
    n_rebuilds_     = static_cast<std::size_t>(scalars[1]);
    n_calls_        = static_cast<std::uint64_t>(scalars[2]);
    friction_work_  = scalars[3];
    work_particles_ = scalars[4];
    work_platen_    = scalars[5];
    node_force_old_.assign(n_nodes, dealii::Tensor<1, dim>());
  }

  template <int dim>
  double
  PlatenContact<dim>::stored_energy() const
  {
    double e = 0.;
    for (std::size_t c = 0; c < contacts_.size(); ++c)
      {
        DEM::PointContactState<dim> s;
        s.shear_force = contacts_[c].shear_force;
        e += DEM::stored_energy<dim>(stiffness_cache_[c], contacts_[c].normal_force, s);
      }
    return e;
  }

  template <int dim>
  double
  PlatenContact<dim>::critical_time_step(const DEM::BondedAssembly<dim> &assembly,
                                         const double                    dem_step,
                                         const double                    dem_safety) const
  {
    const auto & P   = assembly.particles;
    const double inf = std::numeric_limits<double>::infinity();
    double       max_k_over_m = 0., r_min = inf;
    for (std::size_t i = 0; i < P.size(); ++i)
      {
        const auto s = DEM::contact_stiffness<dim>(assembly.materials()[P.material[i]].contact, P.radius[i], inf,
                                                   thickness_);
        max_k_over_m = std::max(max_k_over_m, std::max(s.normal, s.shear) / P.mass[i]);
        r_min        = std::min(r_min, P.radius[i]);
      }
    // particles: DEM bound with one more facet contact (eigenvalues add)
    const double w_dem   = dem_safety / dem_step; // = sqrt(k/m) of the DEM's critical particle
    const double dt_part = dem_safety / std::sqrt(w_dem * w_dem + max_k_over_m);

    // platen nodes: FE bound plus the contact stiffness of the particles that fit on the node's facets
    const double             dt_fe = solid_.critical_time_step();
    const double             f_fe  = solid_.parameters().time_step_safety;
    const std::vector<double> mass = solid_.surface_node_mass(surface_);
    std::vector<double>       extent(surface_.n_nodes(), 0.);
    std::vector<dealii::Point<dim>> x;
    std::vector<dealii::Tensor<1, dim>> v;
    solid_.surface_state(surface_, x, v);
    const unsigned int np = surface_.nodes_per_facet;
    for (unsigned int f = 0; f < surface_.n_facets(); ++f)
      {
        double size = 0.;
        for (unsigned int a = 0; a < np; ++a)
          for (unsigned int b = a + 1; b < np; ++b)
            size = std::max(size, x[surface_.facet_nodes[f * np + a]].distance(x[surface_.facet_nodes[f * np + b]]));
        for (unsigned int a = 0; a < np; ++a)
          extent[surface_.facet_nodes[f * np + a]] += size;
      }
    const double k_n = [&]() {
      double k = 0.;
      for (std::size_t i = 0; i < P.size(); ++i)
        k = std::max(k, DEM::contact_stiffness<dim>(assembly.materials()[P.material[i]].contact, P.radius[i], inf,
                                                    thickness_)
                          .normal);
      return k;
    }();
    const double L = std::pow(surface_.degree == 1 ? 1. : 1.25, dim - 1);
    double       dt_node = inf;
    for (unsigned int k = 0; k < surface_.n_nodes(); ++k)
      {
        if (!std::isfinite(mass[k]))
          continue;
        const double n_fit = std::pow(extent[k] / (2. * r_min) + 1., dim - 1);
        const double w2    = 4. / (dt_fe * dt_fe) + n_fit * k_n * L / mass[k];
        dt_node            = std::min(dt_node, f_fe * 2. / std::sqrt(w2));
      }
    return std::min(dt_part, dt_node);
  }

  template class PlatenContact<2>;
  template class PlatenContact<3>;
} // namespace Coupling
