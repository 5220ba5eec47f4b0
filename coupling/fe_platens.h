/**
 * @file fe_platens.h
 * Elastic (FE) platens for the Brazilian scene: two FEM::ElasticSolid
 * platens (built-in flat block or ISRM jaw, or a gmsh mesh) whose back faces
 * are driven toward each other at the platen speed (smooth start), in contact
 * with the disk's particles through Coupling::PlatenContact.
 *
 * One coupled step (explicit, one Delta t for particles and FE nodes):
 * assembly.begin_step(); solid.begin_step(dt) for each platen; contact forces
 * (particles and facet nodes); solid.end_step(); assembly.end_step().
 * The time step is the DEM's automatic step capped by min(FE stable step,
 * contact step) through BondedAssembly::set_time_step_limit().
 */
#pragma once

#include <coupling/platen_contact.h>
#include <dem/state_arrays.h>
#include <dem/assembly.h>
#include <dem/vtu_writer.h>
#include <fem/elastic_solid.h>

#include <array>
#include <memory>
#include <string>

namespace dealii
{
  class ParameterHandler;
}

namespace Coupling
{
  /** Entries of Platens/FE (and the shape from Platens/Type). */
  struct FePlatenParameters
  {
    enum class Shape
    {
      flat, ///< built-in block (FE flat)
      jaw,  ///< built-in ISRM jaw (FE jaw)
      mesh  ///< gmsh file (mesh)
    };
    Shape        shape          = Shape::flat;
    double       youngs_modulus = 200e9; ///< E, Pa
    double       poisson_ratio  = 0.3;   ///< nu
    double       density        = 7850.; ///< kg/m^3
    unsigned int degree         = 1;     ///< Q1 or Q2
    double       local_damping  = 0.;    ///< PFC local damping of the platen nodes
    /** Element size at the contact face / mean particle diameter. */
    double       mesh_size_ratio = 1.;
    double       height_ratio    = 0.2; ///< built-in platens: height / D
    double       width_ratio     = 1.;  ///< flat block: width / D
    std::string  mesh_file;             ///< Shape::mesh
    unsigned int contact_id = 1, back_id = 2;
    /** Stop before stepping if the coupled step is smaller than the DEM's own by more than this factor. */
    double       max_step_reduction = 100.;

    static void
    declare(dealii::ParameterHandler &prm); ///< inside subsection Platens
    void
    parse(dealii::ParameterHandler &prm); ///< inside subsection Platens
  };

  /** What the scene needs besides FePlatenParameters. */
  struct FePlatenScene
  {
    double diameter = 0.05, thickness = 0.025; ///< m
    double speed = 0.05, ramp_time = 1e-4;    ///< each platen, m/s; s
    double friction = 0.;                      ///< particle–platen Coulomb coefficient
    double jaw_radius_ratio = 1.5, jaw_half_angle = 0.5;
    double dem_time_step_safety = 0.8;
  };

  /**
   * The two FE platens of a Brazilian test and their contacts.
   * @tparam dim 2 (plane stress with the disk thickness t) or 3
   */
  template <int dim>
  class FePlatens
  {
  public:
    /**
     * Build both platens touching the specimen in @p assembly, their contacts,
     * and cap the assembly's time step.
     * @throws dealii::ExceptionBase (before any step) naming the entry and the
     *         fix if the mesh file is missing/unreadable or the coupled time
     *         step would be more than max_step_reduction times the DEM step.
     */
    FePlatens(const FePlatenParameters &parameters, const FePlatenScene &scene, DEM::BondedAssembly<dim> &assembly);

    /**
     * Continue from a checkpoint: @p assembly holds the state read from it and
     * @p checkpoint the arrays save_state() wrote.  The platens are rebuilt
     * from the parameters and placed where the checkpoint says (not from the
     * particles, which have moved since), the coupled time step is the one of
     * the run, and the FE and contact states are restored.
     * @throws dealii::ExceptionBase naming the array and the fix if the
     *         checkpoint holds no FE platens or platens of other parameters.
     */
    FePlatens(const FePlatenParameters &parameters, const FePlatenScene &scene, DEM::BondedAssembly<dim> &assembly,
              const DEM::StateArrays &checkpoint);

    /** Checkpoint: add the placement, the time-step cap, the frame counter and
     *  both platens' FE (FEM::ElasticSolid::save_state()) and contact states
     *  (arrays "fe_platen_..."). */
    void
    save_state(DEM::StateArrays &state) const;

    /** After a resume: list the VTU frames written before it (their times) in
     *  platen_{top,bottom}.pvd again, without writing them. */
    void
    add_existing_frames(const std::string &directory, const std::vector<double> &times);

    /** One coupled step of the assembly and both platens. */
    void
    step(DEM::BondedAssembly<dim> &assembly);
    /** The platens' part of a step of length @p dt whose particles have moved
     *  and have their internal forces (between BondedAssembly::begin_step()
     *  and end_step(), e.g. inside Coupling::BridgingZone::step()): both
     *  platens' first half, the contact forces, their second half. */
    void
    advance_with(DEM::BondedAssembly<dim> &assembly, const double dt);

    /** Load on the top/bottom platen from the reaction of its driven back face (compression positive), N. */
    double
    load(const bool top) const;
    /** Load on the top/bottom platen from the sum of the contact forces, N. */
    double
    contact_load(const bool top) const;
    /** Displacement of the top/bottom back face toward the centre, m. */
    double
    displacement(const bool top) const;

    /** Combined energies, J. */
    struct Energy
    {
      double kinetic = 0., stored = 0., dissipated = 0., work = 0., initial = 0.;
      double fe_kinetic = 0., fe_strain = 0., contact_stored = 0., contact_friction = 0.;
      /** |initial + work - (kinetic + stored + dissipated)| / the largest term. */
      double balance_error = 0.;
    };
    Energy
    energy(const DEM::BondedAssembly<dim> &assembly) const;
    /** The platens' share of energy(): {work done on them from outside (the
     *  driven back faces; the contact work is internal), their kinetic +
     *  strain + contact stored + damped + friction energy}, J: what a far
     *  field's balance (HybridDisk::balance_error()) must add. */
    std::array<double, 2>
    energy_outside_assembly() const;

    /** Write both platens' FE fields into @p directory/vtu and add them to platen_{top,bottom}.pvd. */
    void
    write_vtu(const std::string &directory, const double time);

    std::size_t
    n_dofs() const;
    /** The time-step cap: min(FE stable steps, contact steps), s. */
    double
    time_step_limit() const
    {
      return limit_;
    }
    /** Wall time spent in the DEM, FE and contact parts of step(), s. */
    std::array<double, 3>
    timings() const
    {
      return {{time_dem_, time_fe_, time_contact_}};
    }
    const FEM::ElasticSolid<dim> &
    solid(const bool top) const
    {
      return *solids_[top ? 0 : 1];
    }
    const PlatenContact<dim> &
    contact(const bool top) const
    {
      return *contacts_[top ? 0 : 1];
    }

  private:
    /** Build both platens; with @p checkpoint placed as it says, else touching the particles. */
    void
    build(DEM::BondedAssembly<dim> &assembly, const DEM::StateArrays *checkpoint);

    FePlatenParameters                                     prm_;
    FePlatenScene                                          scene_;
    std::array<std::unique_ptr<FEM::ElasticSolid<dim>>, 2> solids_;   ///< top, bottom
    std::array<std::unique_ptr<PlatenContact<dim>>, 2>     contacts_; ///< top, bottom
    std::array<dealii::Tensor<1, dim>, 2>                  velocity_;
    double                                                 limit_ = 0.;
    std::array<double, 2>                                  offset_{}; ///< placement of each platen (FEM::place_platen), m
    double mean_diameter_ = 0.; ///< of the specimen at the first build (sets the mesh size), m
    double time_dem_ = 0., time_fe_ = 0., time_contact_ = 0.;
    unsigned int                                           n_frames_ = 0;
    std::array<std::unique_ptr<DEM::PvdCollection>, 2>     pvd_;
  };
} // namespace Coupling
