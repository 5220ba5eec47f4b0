/**
 * @file checkpoint.cc
 * BondedAssembly::save_state() and load_state(): the full engine state in one
 * HDF5 file (datasets under /particles, /bonds as in particle_io, the rest
 * under /engine and the caller's arrays under /extra).
 */
#include <dem/assembly.h>
#include <dem/hdf5_file.h>

#include <deal.II/base/exceptions.h>

#include <cstdio>
#include <filesystem>

namespace DEM
{
  using namespace internal::hdf5;

  namespace
  {
    constexpr const char *checkpoint_format = "carneiro-checkpoint";

    /** Number of doubles that describe one wall. */
    template <int dim>
    constexpr unsigned int
    wall_size()
    {
      // shape, point, normal, radius, inside, arc_direction, arc_half_angle,
      // friction, velocity, ramp_time, force, moment, displacement
      return 1 + dim + dim + 1 + 1 + dim + 1 + 1 + dim + 1 + dim + (dim == 2 ? 1 : 3) + dim;
    }

    template <int dim>
    void
    put(std::vector<double> &out, const Vector<dim> &v)
    {
      for (int d = 0; d < dim; ++d)
        out.push_back(v[d]);
    }
    inline void
    put_angular(std::vector<double> &out, const double m)
    {
      out.push_back(m);
    }
    inline void
    put_angular(std::vector<double> &out, const Vector<3> &m)
    {
      put<3>(out, m);
    }
    template <int dim>
    Vector<dim>
    take(const double *&in)
    {
      Vector<dim> v;
      for (int d = 0; d < dim; ++d)
        v[d] = *in++;
      return v;
    }
    inline void
    take_angular(const double *&in, double &m)
    {
      m = *in++;
    }
    inline void
    take_angular(const double *&in, Vector<3> &m)
    {
      m = take<3>(in);
    }

    template <typename T>
    std::vector<T>
    read_all(const Reader &in, const std::string &path)
    {
      std::vector<T> v;
      const auto     s = in.shape(path);
      in.read_rows(path, s.empty() ? 0 : s[0], path, v);
      return v;
    }
  } // namespace

  template <int dim>
  void
  BondedAssembly<dim>::save_state(const std::string &filename, const std::map<std::string, std::vector<double>> &extra) const
  {
    const std::string tmp = filename + ".tmp";
    {
      SilenceHdf5Errors quiet;
      Writer            out(tmp);
      out.write_attribute(out.root(), "format", std::string(checkpoint_format));
      out.write_attribute<std::int32_t>(out.root(), "dimension", dim);
      const hid_t p = out.create_group("particles");
      const auto &P = particles;
      out.write_rows(p, "position", P.position);
      out.write_rows(p, "velocity", P.velocity);
      out.write_rows(p, "angular_velocity", P.angular_velocity);
      out.write_rows(p, "force", P.force);
      out.write_rows(p, "torque", P.torque);
      out.write_rows(p, "radius", P.radius);
      out.write_rows(p, "mass", P.mass);
      out.write_rows(p, "inertia", P.inertia);
      out.write_rows(p, "material", P.material);
      out.write_rows(p, "id", P.id);
      out.write_rows(p, "fixed", P.fixed);

      const hid_t               b = out.create_group("bonds");
      std::vector<std::uint32_t> ba, bb;
      std::vector<double>        opening, max_opening;
      std::vector<Vector<dim>>   shear;
      std::vector<AngularVector<dim>> moment;
      std::vector<std::uint8_t>  status;
      for (const auto &bd : bonds)
        {
          ba.push_back(bd.a);
          bb.push_back(bd.b);
          opening.push_back(bd.state.opening);
          max_opening.push_back(bd.state.max_opening);
          shear.push_back(bd.state.shear_force);
          moment.push_back(bd.state.moment);
          status.push_back(static_cast<std::uint8_t>(bd.state.status));
        }
      out.write_rows(b, "a", ba);
      out.write_rows(b, "b", bb);
      out.write_rows(b, "opening", opening);
      out.write_rows(b, "max_opening", max_opening);
      out.write_rows(b, "shear_force", shear);
      out.write_rows(b, "moment", moment);
      out.write_rows(b, "status", status);
      // T of each bond (kept in the file for readers of it; the engine
      // recomputes it from the state, bond_tension())
      std::vector<double> tension(bonds.size());
      for (std::size_t k = 0; k < bonds.size(); ++k)
        {
          const auto &m = materials_[particles.material[bonds[k].a]].bond;
          tension[k]    = bond_tension<dim>(
            m, bond_geometry<dim>(m, particles.radius[bonds[k].a], particles.radius[bonds[k].b], settings_.thickness),
            bonds[k].state);
        }
      out.write_rows(b, "tension", tension);

      const hid_t e = out.create_group("engine");
      out.write_attribute(e, "time", time_);
      out.write_attribute<std::uint64_t>(e, "step", step_);
      out.write_attribute(e, "time_step", dt_);
      out.write_attribute<std::int32_t>(e, "automatic_time_step", automatic_dt_ ? 1 : 0);
      out.write_attribute(e, "skin", neighbors_.skin());
      std::vector<std::uint32_t> pa, pb;
      for (const auto &pr : neighbors_.pairs())
        {
          pa.push_back(pr.first);
          pb.push_back(pr.second);
        }
      out.write_rows(e, "pair_a", pa);
      out.write_rows(e, "pair_b", pb);
      std::vector<Vector<dim>> contact_shear;
      for (const auto &s : contact_state_)
        contact_shear.push_back(s.shear_force);
      out.write_rows(e, "contact_shear_force", contact_shear);
      // reference overlaps delta_0 of an imported stress-free packing, aligned with the pairs (empty without)
      out.write_rows(e, "contact_reference_overlap", contact_reference_overlap_);
      out.write_rows(e, "reference_position", neighbors_.reference_positions());
      std::vector<std::uint32_t> cw, cp;
      std::vector<Vector<dim>>   wall_shear;
      for (std::size_t c = 0; c < wall_candidates_.size(); ++c)
        {
          cw.push_back(wall_candidates_[c].wall);
          cp.push_back(wall_candidates_[c].particle);
          wall_shear.push_back(wall_state_[c].shear_force);
        }
      out.write_rows(e, "wall_candidate_wall", cw);
      out.write_rows(e, "wall_candidate_particle", cp);
      out.write_rows(e, "wall_shear_force", wall_shear);
      out.write_rows(e, "wall_reference_point", wall_reference_point_);
      std::vector<double> w;
      for (const auto &wl : walls)
        {
          w.push_back(wl.shape == Wall<dim>::Shape::plane ? 0. : 1.);
          put<dim>(w, wl.point);
          put<dim>(w, wl.normal);
          w.push_back(wl.radius);
          w.push_back(wl.inside ? 1. : 0.);
          put<dim>(w, wl.arc_direction);
          w.push_back(wl.arc_half_angle);
          w.push_back(wl.friction);
          put<dim>(w, wl.velocity);
          w.push_back(wl.ramp_time);
          put<dim>(w, wl.force);
          put_angular(w, wl.moment);
          put<dim>(w, wl.displacement);
        }
      out.write_rows(e, "walls", w);
      const std::vector<double> budget = {energy_.kinetic,         energy_.stored_contacts, energy_.stored_bonds,
                                          energy_.boundary_work,   energy_.local_damping,   energy_.viscous_damping,
                                          energy_.friction,        energy_.bond_damage,     energy_.initial};
      out.write_rows(e, "energy", budget);
      // forces of a bridging zone's constraints seen by the next half kick's local damping (empty without)
      out.write_rows(e, "damping_force_offset", damping_offset_);
      std::vector<std::uint64_t> ev_step, ev_a, ev_b;
      std::vector<double>        ev_time, ev_radius;
      std::vector<std::uint32_t> ev_bond;
      std::vector<std::uint8_t>  ev_type;
      std::vector<Vector<dim>>   ev_pos, ev_nrm;
      for (const auto &ev : events_)
        {
          ev_step.push_back(ev.step);
          ev_time.push_back(ev.time);
          ev_bond.push_back(ev.bond);
          ev_type.push_back(static_cast<std::uint8_t>(ev.type));
          ev_pos.push_back(ev.position);
          ev_nrm.push_back(ev.normal);
          ev_radius.push_back(ev.radius);
          ev_a.push_back(ev.id_a);
          ev_b.push_back(ev.id_b);
        }
      out.write_rows(e, "event_step", ev_step);
      out.write_rows(e, "event_time", ev_time);
      out.write_rows(e, "event_bond", ev_bond);
      out.write_rows(e, "event_type", ev_type);
      out.write_rows(e, "event_position", ev_pos);
      out.write_rows(e, "event_normal", ev_nrm);
      out.write_rows(e, "event_radius", ev_radius);
      out.write_rows(e, "event_id_a", ev_a);
      out.write_rows(e, "event_id_b", ev_b);

      const hid_t x = out.create_group("extra");
      for (const auto &kv : extra)
        out.write_rows(x, kv.first, kv.second);
      out.close();
    }
    std::error_code ec;
    std::filesystem::rename(tmp, filename, ec);
    AssertThrow(!ec, dealii::ExcMessage("Cannot move the checkpoint '" + tmp + "' to '" + filename + "': " +
                                        ec.message()));
  }

  template <int dim>
  std::map<std::string, std::vector<double>>
  BondedAssembly<dim>::load_state(const std::string &filename)
  {
    SilenceHdf5Errors quiet;
    const Reader      in(filename);
    const std::string format = in.read_string_attribute(in.root(), filename, "format");
    in.check_content(format == checkpoint_format, "it is not a Carneiro checkpoint (format '" + format + "')");
    const int file_dim = in.read_attribute<std::int32_t>(in.root(), filename, "dimension");
    in.check_content(file_dim == dim, "it holds a " + std::to_string(file_dim) + "D state, the scene is " +
                                        std::to_string(dim) + "D");
    ParticleStore<dim> P;
    P.position = read_all<Vector<dim>>(in, "/particles/position");
    const std::size_t n = P.position.size();
    in.read_rows("/particles/velocity", n, "the positions", P.velocity);
    in.read_rows("/particles/angular_velocity", n, "the positions", P.angular_velocity);
    in.read_rows("/particles/force", n, "the positions", P.force);
    in.read_rows("/particles/torque", n, "the positions", P.torque);
    in.read_rows("/particles/radius", n, "the positions", P.radius);
    in.read_rows("/particles/mass", n, "the positions", P.mass);
    in.read_rows("/particles/inertia", n, "the positions", P.inertia);
    in.read_rows("/particles/material", n, "the positions", P.material);
    in.read_rows("/particles/id", n, "the positions", P.id);
    in.read_rows("/particles/fixed", n, "the positions", P.fixed);

    const auto ba = read_all<std::uint32_t>(in, "/bonds/a");
    const std::size_t m = ba.size();
    std::vector<std::uint32_t>      bb;
    std::vector<double>             opening, max_opening, tension;
    std::vector<Vector<dim>>        shear;
    std::vector<AngularVector<dim>> moment;
    std::vector<std::uint8_t>       status;
    in.read_rows("/bonds/b", m, "the bonds", bb);
    in.read_rows("/bonds/opening", m, "the bonds", opening);
    in.read_rows("/bonds/max_opening", m, "the bonds", max_opening);
    in.read_rows("/bonds/shear_force", m, "the bonds", shear);
    in.read_rows("/bonds/moment", m, "the bonds", moment);
    in.read_rows("/bonds/status", m, "the bonds", status);
    in.read_rows("/bonds/tension", m, "the bonds", tension);
    BondStore<dim> B(m);
    for (std::size_t k = 0; k < m; ++k)
      {
        in.check_content(ba[k] < n && bb[k] < n, "bond " + std::to_string(k) + " names a missing particle");
        B[k].a                 = ba[k];
        B[k].b                 = bb[k];
        B[k].state.opening     = opening[k];
        B[k].state.max_opening = max_opening[k];
        B[k].state.shear_force = shear[k];
        B[k].state.moment      = moment[k];
        B[k].state.status      = static_cast<BondStatus>(status[k]);
      }

    const Handle engine(H5Gopen2(in.root(), "engine", H5P_DEFAULT), H5Gclose);
    in.check_content(engine.valid(), "the group /engine is missing");
    const double        time      = in.read_attribute<double>(engine.get(), "/engine", "time");
    const std::uint64_t step      = in.read_attribute<std::uint64_t>(engine.get(), "/engine", "step");
    const double        dt        = in.read_attribute<double>(engine.get(), "/engine", "time_step");
    const bool          automatic = in.read_attribute<std::int32_t>(engine.get(), "/engine", "automatic_time_step");
    const double        skin      = in.read_attribute<double>(engine.get(), "/engine", "skin");
    const auto          pa        = read_all<std::uint32_t>(in, "/engine/pair_a");
    std::vector<std::uint32_t> pb;
    in.read_rows("/engine/pair_b", pa.size(), "the pairs", pb);
    std::vector<Vector<dim>> contact_shear, reference;
    in.read_rows("/engine/contact_shear_force", pa.size(), "the pairs", contact_shear);
    in.read_rows("/engine/reference_position", n, "the positions", reference);
    std::vector<double> reference_overlap; // absent in checkpoints of older versions: none
    if (H5Lexists(engine.get(), "contact_reference_overlap", H5P_DEFAULT) > 0)
      reference_overlap = read_all<double>(in, "/engine/contact_reference_overlap");
    in.check_content(reference_overlap.empty() || reference_overlap.size() == pa.size(),
                     "the contact reference overlaps are damaged");
    const auto cw = read_all<std::uint32_t>(in, "/engine/wall_candidate_wall");
    std::vector<std::uint32_t> cp;
    std::vector<Vector<dim>>   wall_shear, wall_reference;
    in.read_rows("/engine/wall_candidate_particle", cw.size(), "the wall candidates", cp);
    in.read_rows("/engine/wall_shear_force", cw.size(), "the wall candidates", wall_shear);
    wall_reference           = read_all<Vector<dim>>(in, "/engine/wall_reference_point");
    const auto w             = read_all<double>(in, "/engine/walls");
    const auto budget        = read_all<double>(in, "/engine/energy");
    in.check_content(w.size() % wall_size<dim>() == 0 && budget.size() == 9, "the wall or energy records are damaged");
    std::vector<Vector<dim>> damping_offset; // absent in checkpoints of older versions: none
    if (H5Lexists(engine.get(), "damping_force_offset", H5P_DEFAULT) > 0)
      damping_offset = read_all<Vector<dim>>(in, "/engine/damping_force_offset");
    in.check_content(damping_offset.empty() || damping_offset.size() == n, "the damping force offsets are damaged");

    // events
    const auto ev_step = read_all<std::uint64_t>(in, "/engine/event_step");
    const std::size_t ne = ev_step.size();
    std::vector<double>        ev_time, ev_radius;
    std::vector<std::uint32_t> ev_bond;
    std::vector<std::uint8_t>  ev_type;
    std::vector<Vector<dim>>   ev_pos, ev_nrm;
    std::vector<std::uint64_t> ev_a, ev_b;
    in.read_rows("/engine/event_time", ne, "the events", ev_time);
    in.read_rows("/engine/event_bond", ne, "the events", ev_bond);
    in.read_rows("/engine/event_type", ne, "the events", ev_type);
    in.read_rows("/engine/event_position", ne, "the events", ev_pos);
    in.read_rows("/engine/event_normal", ne, "the events", ev_nrm);
    in.read_rows("/engine/event_radius", ne, "the events", ev_radius);
    in.read_rows("/engine/event_id_a", ne, "the events", ev_a);
    in.read_rows("/engine/event_id_b", ne, "the events", ev_b);

    std::map<std::string, std::vector<double>> extra;
    {
      const Handle group(H5Gopen2(in.root(), "extra", H5P_DEFAULT), H5Gclose);
      in.check_content(group.valid(), "the group /extra is missing");
      H5G_info_t info;
      H5Gget_info(group.get(), &info);
      for (hsize_t k = 0; k < info.nlinks; ++k)
        {
          char name[256];
          H5Lget_name_by_idx(group.get(), ".", H5_INDEX_NAME, H5_ITER_INC, k, name, sizeof(name), H5P_DEFAULT);
          extra[name] = read_all<double>(in, std::string("/extra/") + name);
        }
    }

    // all read: now replace the state
    particles = std::move(P);
    bonds     = std::move(B);
    walls.clear();
    for (const double *q = w.data(); q < w.data() + w.size();)
      {
        Wall<dim> wl;
        wl.shape          = *q++ == 0. ? Wall<dim>::Shape::plane : Wall<dim>::Shape::cylinder;
        wl.point          = take<dim>(q);
        wl.normal         = take<dim>(q);
        wl.radius         = *q++;
        wl.inside         = *q++ != 0.;
        wl.arc_direction  = take<dim>(q);
        wl.arc_half_angle = *q++;
        wl.friction       = *q++;
        wl.velocity       = take<dim>(q);
        wl.ramp_time      = *q++;
        wl.force          = take<dim>(q);
        take_angular(q, wl.moment);
        wl.displacement = take<dim>(q);
        walls.push_back(wl);
      }
    std::vector<ParticlePair> pairs(pa.size());
    for (std::size_t k = 0; k < pa.size(); ++k)
      pairs[k] = {pa[k], pb[k]};
    neighbors_.set_skin(skin);
    neighbors_.restore(pairs, reference);
    contact_state_.resize(pairs.size());
    for (std::size_t k = 0; k < pairs.size(); ++k)
      contact_state_[k].shear_force = contact_shear[k];
    contact_reference_overlap_ = std::move(reference_overlap);
    wall_candidates_.resize(cw.size());
    wall_state_.resize(cw.size());
    for (std::size_t c = 0; c < cw.size(); ++c)
      {
        wall_candidates_[c]         = {cw[c], cp[c]};
        wall_state_[c].shear_force = wall_shear[c];
      }
    wall_reference_point_ = wall_reference;
    damping_offset_       = std::move(damping_offset);
    bond_flags_.assign(bonds.size(), 0);
    reset_bond_normals(); // the positions are those of the last bond update
    partition_valid_ = false;
    energy_    = EnergyBudget{budget[0], budget[1], budget[2], budget[3], budget[4],
                           budget[5], budget[6], budget[7], budget[8]};
    events_.clear();
    for (std::size_t k = 0; k < ne; ++k)
      {
        BondEvent<dim> ev;
        ev.step     = ev_step[k];
        ev.time     = ev_time[k];
        ev.bond     = ev_bond[k];
        ev.type     = static_cast<BondEventType>(ev_type[k]);
        ev.position = ev_pos[k];
        ev.normal   = ev_nrm[k];
        ev.radius   = ev_radius[k];
        ev.id_a     = ev_a[k];
        ev.id_b     = ev_b[k];
        events_.push_back(ev);
      }
    time_         = time;
    step_         = step;
    dt_           = dt;
    automatic_dt_ = automatic;
    return extra;
  }

  template void BondedAssembly<2>::save_state(const std::string &,
                                              const std::map<std::string, std::vector<double>> &) const;
  template void BondedAssembly<3>::save_state(const std::string &,
                                              const std::map<std::string, std::vector<double>> &) const;
  template std::map<std::string, std::vector<double>> BondedAssembly<2>::load_state(const std::string &);
  template std::map<std::string, std::vector<double>> BondedAssembly<3>::load_state(const std::string &);
} // namespace DEM
