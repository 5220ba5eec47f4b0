#include <coupling/fe_platens.h>
#include <dem/mpi_ranks.h>
#include <fem/platen_meshes.h>

#include <deal.II/base/exceptions.h>
#include <deal.II/base/parameter_handler.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace Coupling
{
  namespace
  {
    std::string
    str(const double x)
    {
      std::ostringstream s;
      s.precision(4);
      s << x;
      return s.str();
    }

    double
    seconds(const std::chrono::steady_clock::time_point &t0)
    {
      return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
  } // namespace

  void
  FePlatenParameters::declare(dealii::ParameterHandler &prm)
  {
    using namespace dealii::Patterns;
    prm.enter_subsection("FE");
    prm.declare_entry("Young's modulus", "200e9", Double(1e3, 1e15),
                      "Platen Young's modulus E, Pa (FE flat, FE jaw, mesh). Steel: 200e9.");
    prm.declare_entry("Poisson's ratio", "0.3", Double(-0.99, 0.49), "Platen Poisson's ratio.");
    prm.declare_entry("Density", "7850", Double(1., 1e8), "Platen density, kg/m^3.");
    prm.declare_entry("Polynomial degree", "1", Integer(1, 2), "FE_Q degree of the platens (1 or 2).");
    prm.declare_entry("Local damping", "0", Double(0., 0.99),
                      "PFC local damping of the platen nodes (0: none; the disk's own damping is DEM/Local damping).");
    prm.declare_entry("Mesh size at contact", "1", Double(0.05, 100.),
                      "Element size at the contact face of the built-in platens / mean particle diameter.");
    prm.declare_entry("Height", "0.2", Double(0.02, 10.),
                      "Built-in platens: height (back face to contact face on the axis) / disk diameter.");
    prm.declare_entry("Width", "1", Double(0.1, 10.), "FE flat: platen width / disk diameter.");
    prm.declare_entry("Mesh file", "", FileName(),
                      "Type = mesh: gmsh .msh of the top platen in its local frame (contact face toward -y, "
                      "see meshes/README.md); the bottom platen is the same mesh rotated by pi about z.");
    prm.declare_entry("Contact boundary id", "1", Integer(0, 255), "Type = mesh: physical group of the contact face.");
    prm.declare_entry("Back boundary id", "2", Integer(0, 255), "Type = mesh: physical group of the driven back face.");
    prm.declare_entry("Maximum time step reduction", "100", Double(1., 1e6),
                      "Refuse to run if the platens (FE wave speed, contact stiffness on small nodes) cut the "
                      "DEM's time step by more than this factor.");
    prm.leave_subsection();
  }

  void
  FePlatenParameters::parse(dealii::ParameterHandler &prm)
  {
    const std::string type = prm.get("Type");
    shape = type == "FE jaw" ? Shape::jaw : type == "mesh" ? Shape::mesh : Shape::flat;
    prm.enter_subsection("FE");
    youngs_modulus     = prm.get_double("Young's modulus");
    poisson_ratio      = prm.get_double("Poisson's ratio");
    density            = prm.get_double("Density");
    degree             = prm.get_integer("Polynomial degree");
    local_damping      = prm.get_double("Local damping");
    mesh_size_ratio    = prm.get_double("Mesh size at contact");
    height_ratio       = prm.get_double("Height");
    width_ratio        = prm.get_double("Width");
    mesh_file          = prm.get("Mesh file");
    contact_id         = prm.get_integer("Contact boundary id");
    back_id            = prm.get_integer("Back boundary id");
    max_step_reduction = prm.get_double("Maximum time step reduction");
    prm.leave_subsection();
    AssertThrow(type != "mesh" || !mesh_file.empty(),
                dealii::ExcMessage("Platens/Type = mesh needs Platens/FE/Mesh file (now empty); name a gmsh .msh file."));
    AssertThrow(type != "mesh" || std::filesystem::is_regular_file(mesh_file),
                dealii::ExcMessage("Platens/FE/Mesh file = '" + mesh_file +
                                   "': there is no such file; give the path of a gmsh .msh file (meshes/README.md "
                                   "shows how to make one)."));
    AssertThrow(contact_id != back_id,
                dealii::ExcMessage("Platens/FE/Contact boundary id and Back boundary id are both " +
                                   std::to_string(contact_id) + "; they must differ."));
  }

  template <int dim>
  FePlatens<dim>::FePlatens(const FePlatenParameters &parameters,
                            const FePlatenScene &      scene,
                            DEM::BondedAssembly<dim> & a)
    : prm_(parameters)
    , scene_(scene)
  {
    build(a, nullptr);
  }

  template <int dim>
  FePlatens<dim>::FePlatens(const FePlatenParameters &parameters,
                            const FePlatenScene &      scene,
                            DEM::BondedAssembly<dim> & a,
                            const DEM::StateArrays &        checkpoint)
    : prm_(parameters)
    , scene_(scene)
  {
    build(a, &checkpoint);
  }

  template <int dim>
  void
  FePlatens<dim>::build(DEM::BondedAssembly<dim> &a, const DEM::StateArrays *checkpoint)
  {
    // placement (offset top, bottom), time-step cap, VTU frames of the run that wrote the checkpoint
    const std::vector<double> *placement = checkpoint ? &DEM::state_array(*checkpoint, "fe_platen_placement", 4) : nullptr;
    const FePlatenScene &      scene     = scene_;
    const auto &P = a.particles;
    AssertThrow(P.size() > 0, dealii::ExcMessage("FE platens: the specimen has no particles."));
    // the mesh size follows the mean particle diameter of the specimen the
    // platens were first built on (a hybrid disk keeps fewer particles after
    // that; a resume rebuilds the same mesh from the stored value)
    double mean_d = 0.;
    if (checkpoint && checkpoint->count("fe_platen_mean_diameter") > 0)
      mean_d = DEM::state_array(*checkpoint, "fe_platen_mean_diameter", 1)[0];
    else
      for (const double r : P.radius)
        mean_d += 2. * r / P.size();
    mean_diameter_ = mean_d;
    const double D = scene.diameter, R = 0.5 * D;

    FEM::ElasticSolidParameters sp;
    sp.youngs_modulus   = prm_.youngs_modulus;
    sp.poisson_ratio    = prm_.poisson_ratio;
    sp.density          = prm_.density;
    sp.degree           = prm_.degree;
    sp.plane_model      = FEM::Analytical::PlaneModel::plane_stress; // a platen as thick as the 2D disk
    sp.thickness        = scene.thickness;
    sp.local_damping    = prm_.local_damping;
    sp.time_step_safety = 1.; // the coupled step below carries the DEM's safety factor

    FEM::PlatenMeshParameters mp;
    mp.contact_size = prm_.mesh_size_ratio * mean_d;
    mp.height       = std::max(prm_.height_ratio * D, 3. * mp.contact_size);
    mp.thickness    = scene.thickness;
    mp.max_size     = std::max(mp.contact_size, D / 8.);
    double jaw_radius = 0.;
    if (prm_.shape == FePlatenParameters::Shape::jaw)
      {
        mp.shape        = FEM::PlatenMeshParameters::Shape::jaw;
        jaw_radius      = scene.jaw_radius_ratio * R;
        mp.jaw_radius   = jaw_radius;
        mp.width        = 2. * jaw_radius * std::sin(scene.jaw_half_angle);
        mp.fine_half_width = 0.5 * R;
      }
    else
      {
        mp.width           = prm_.width_ratio * D;
        mp.fine_half_width = 0.3 * R;
      }
    mp.width = std::max(mp.width, 2. * mp.contact_size);

    const dealii::types::boundary_id contact_id =
      prm_.shape == FePlatenParameters::Shape::mesh ? prm_.contact_id : FEM::PlatenBoundary::contact;
    const dealii::types::boundary_id back_id =
      prm_.shape == FePlatenParameters::Shape::mesh ? prm_.back_id : FEM::PlatenBoundary::back;

    for (unsigned int s = 0; s < 2; ++s)
      {
        const bool top = (s == 0);
        solids_[s]     = std::make_unique<FEM::ElasticSolid<dim>>(sp);
        auto &tria     = solids_[s]->triangulation();
        if (prm_.shape == FePlatenParameters::Shape::mesh)
          FEM::read_platen_mesh<dim>(tria, prm_.mesh_file, "Platens/FE/Mesh file", contact_id, back_id);
        else
          FEM::make_platen<dim>(tria, mp);
        // particles in the platen's local frame (bottom: rotated by pi about z)
        std::vector<dealii::Point<dim>> centres(P.size());
        for (std::size_t i = 0; i < P.size(); ++i)
          {
            centres[i] = dealii::Point<dim>(P.position[i]);
            if (!top)
              {
                centres[i][0] = -centres[i][0];
                centres[i][1] = -centres[i][1];
              }
          }
        const double offset =
          placement ? (*placement)[s] : FEM::platen_offset<dim>(tria, contact_id, centres, P.radius);
        offset_[s] = offset;
        FEM::place_platen<dim>(tria, top, offset, jaw_radius);
        velocity_[s][1] = top ? -scene.speed : scene.speed;
        solids_[s]->drive_boundary(back_id, velocity_[s], scene.ramp_time);
        solids_[s]->setup();
        solids_[s]->initialize_dynamics(0.);
        dealii::Tensor<1, dim> outward;
        outward[1] = top ? -1. : 1.;
        contacts_[s] = std::make_unique<PlatenContact<dim>>(*solids_[s], contact_id, scene.friction, scene.thickness,
                                                            outward, 0.2 * mean_d);
      }

    if (placement)
      {
        // the cap of the run (the DEM's own step has changed with the bonds broken since)
        limit_    = (*placement)[2];
        n_frames_ = static_cast<unsigned int>((*placement)[3]);
        a.set_time_step_limit(limit_);
        for (unsigned int s = 0; s < 2; ++s)
          {
            const std::string prefix = s == 0 ? "fe_platen_top." : "fe_platen_bottom.";
            solids_[s]->load_state(*checkpoint, prefix);
            contacts_[s]->load_state(*checkpoint, prefix + "contact.");
          }
        return;
      }
    // coupled time step: DEM (without any cap) against the FE and contact bounds
    a.set_time_step_limit(0.);
    const double dem_step = a.stable_time_step();
    limit_                = std::numeric_limits<double>::infinity();
    double fe_step = limit_, contact_step = limit_;
    for (unsigned int s = 0; s < 2; ++s)
      {
        fe_step      = std::min(fe_step, scene.dem_time_step_safety * solids_[s]->critical_time_step());
        contact_step = std::min(contact_step, contacts_[s]->critical_time_step(a, dem_step, scene.dem_time_step_safety));
      }
    limit_ = std::min(fe_step, contact_step);
    const double reduction = dem_step / limit_;
    AssertThrow(reduction <= prm_.max_step_reduction,
                dealii::ExcMessage(
                  "FE platens: the coupled time step " + str(limit_) + " s would be " + str(reduction) +
                  " times smaller than the DEM's own step " + str(dem_step) + " s (FE stable step " + str(fe_step) +
                  " s for E = " + str(prm_.youngs_modulus) + " Pa, rho = " + str(prm_.density) +
                  " kg/m^3 and smallest element " + str(solids_[0]->minimum_cell_size()) +
                  " m; contact step " + str(contact_step) +
                  " s), more than Platens/FE/Maximum time step reduction = " + str(prm_.max_step_reduction) +
                  ". The run would take that many times longer. Coarsen the platen mesh (Platens/FE/Mesh size "
                  "at contact), lower the platen's Young's modulus or raise its density (the wave speed "
                  "sqrt(E/rho) sets the FE step), or raise the limit."));
    a.set_time_step_limit(limit_);
  }

  template <int dim>
  void
  FePlatens<dim>::step(DEM::BondedAssembly<dim> &a)
  {
    auto t0 = std::chrono::steady_clock::now();
    a.begin_step();
    time_dem_ += seconds(t0);
    advance_with(a, a.time_step());
    t0 = std::chrono::steady_clock::now();
    a.end_step();
    if (a.step_number() % 100 == 0)
      DEM::check_replicated_particles(a); // under mpirun (nothing on one rank)
    time_dem_ += seconds(t0);
  }

  template <int dim>
  void
  FePlatens<dim>::advance_with(DEM::BondedAssembly<dim> &a, const double dt)
  {
    auto t0 = std::chrono::steady_clock::now();
    for (auto &s : solids_)
      s->begin_step(dt);
    time_fe_ += seconds(t0);
    t0 = std::chrono::steady_clock::now();
    for (auto &c : contacts_)
      c->add_forces(a, dt);
    time_contact_ += seconds(t0);
    t0 = std::chrono::steady_clock::now();
    for (auto &s : solids_)
      s->end_step();
    time_fe_ += seconds(t0);
  }

  template <int dim>
  double
  FePlatens<dim>::load(const bool top) const
  {
    const auto &s = *solids_[top ? 0 : 1];
    const auto  back =
      prm_.shape == FePlatenParameters::Shape::mesh ? prm_.back_id : FEM::PlatenBoundary::back;
    const double R = s.driven_reaction(static_cast<dealii::types::boundary_id>(back))[1];
    return top ? -R : R;
  }

  template <int dim>
  double
  FePlatens<dim>::contact_load(const bool top) const
  {
    const double F = contacts_[top ? 0 : 1]->force_on_platen()[1];
    return top ? F : -F;
  }

  template <int dim>
  double
  FePlatens<dim>::displacement(const bool top) const
  {
    const auto &s = *solids_[top ? 0 : 1];
    const auto  u = FEM::ElasticSolid<dim>::driven_displacement(velocity_[top ? 0 : 1], scene_.ramp_time, s.time());
    return top ? -u[1] : u[1];
  }

  template <int dim>
  typename FePlatens<dim>::Energy
  FePlatens<dim>::energy(const DEM::BondedAssembly<dim> &a) const
  {
    const auto d = a.energy();
    Energy     e;
    e.initial    = d.initial;
    e.kinetic    = d.kinetic;
    e.stored     = d.stored_contacts + d.stored_bonds;
    e.dissipated = d.total_dissipated();
    e.work       = d.boundary_work;
    for (unsigned int s = 0; s < 2; ++s)
      {
        const auto &f = solids_[s]->energy_balance();
        const auto &c = *contacts_[s];
        e.fe_kinetic += f.kinetic;
        e.fe_strain += f.strain;
        e.contact_stored += c.stored_energy();
        e.contact_friction += c.friction_dissipation();
        e.kinetic += f.kinetic;
        e.stored += f.strain + c.stored_energy();
        e.dissipated += f.damping_work + c.friction_dissipation();
        // the contact work on the particles (in the DEM's boundary work) and on the
        // nodes (in the FE's external work) is internal to the coupled system
        e.work += f.external_work - c.work_on_platen() - c.work_on_particles();
      }
    const double scale = std::max({std::abs(e.initial), std::abs(e.work), e.kinetic + e.stored + e.dissipated, 1e-300});
    e.balance_error    = std::abs(e.initial + e.work - (e.kinetic + e.stored + e.dissipated)) / scale;
    return e;
  }

  template <int dim>
  std::array<double, 2>
  FePlatens<dim>::energy_outside_assembly() const
  {
    std::array<double, 2> w{};
    for (unsigned int s = 0; s < 2; ++s)
      {
        const auto &f = solids_[s]->energy_balance();
        const auto &c = *contacts_[s];
        w[0] += f.external_work - c.work_on_platen() - c.work_on_particles();
        w[1] += f.kinetic + f.strain + c.stored_energy() + f.damping_work + c.friction_dissipation();
      }
    return w;
  }

  template <int dim>
  void
  FePlatens<dim>::write_vtu(const std::string &directory, const double time)
  {
    for (unsigned int s = 0; s < 2; ++s)
      {
        const std::string name = s == 0 ? "platen_top" : "platen_bottom";
        if (!pvd_[s] && DEM::is_output_rank()) // the .pvd on rank 0, the pieces on every rank
          pvd_[s] = std::make_unique<DEM::PvdCollection>(directory + "/" + name + ".pvd");
        const std::string record = solids_[s]->write_vtu(directory + "/vtu", name, n_frames_);
        if (pvd_[s])
          pvd_[s]->add(time, record.substr(directory.size() + 1));
      }
    ++n_frames_;
  }

  template <int dim>
  void
  FePlatens<dim>::save_state(DEM::StateArrays &state) const
  {
    state["fe_platen_placement"]     = {offset_[0], offset_[1], limit_, static_cast<double>(n_frames_)};
    state["fe_platen_mean_diameter"] = {mean_diameter_};
    for (unsigned int s = 0; s < 2; ++s)
      {
        const std::string prefix = s == 0 ? "fe_platen_top." : "fe_platen_bottom.";
        solids_[s]->save_state(state, prefix);
        contacts_[s]->save_state(state, prefix + "contact.");
      }
  }

  template <int dim>
  void
  FePlatens<dim>::add_existing_frames(const std::string &directory, const std::vector<double> &times)
  {
    if (!DEM::is_output_rank())
      return;
    for (unsigned int s = 0; s < 2; ++s)
      {
        const std::string name = s == 0 ? "platen_top" : "platen_bottom";
        if (!pvd_[s])
          pvd_[s] = std::make_unique<DEM::PvdCollection>(directory + "/" + name + ".pvd");
        for (std::size_t k = 0; k < times.size(); ++k)
          {
            char counter[16]; // the record name of write_vtu() (deal.II: 4-digit counter)
            std::snprintf(counter, sizeof(counter), "%04u", static_cast<unsigned int>(k));
            pvd_[s]->add(times[k], "vtu/" + name + "_" + counter + ".pvtu");
          }
      }
  }

  template <int dim>
  std::size_t
  FePlatens<dim>::n_dofs() const
  {
    return solids_[0]->n_dofs() + solids_[1]->n_dofs();
  }

  template class FePlatens<2>;
  template class FePlatens<3>;
} // namespace Coupling
