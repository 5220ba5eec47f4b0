#include <dem/parameters.h> // DEM::readable_message
#include <coupling/hybrid_setup.h>

#include <deal.II/base/exceptions.h>
#include <deal.II/grid/tria.h>
#include <deal.II/grid/tria_accessor.h>
#include <deal.II/grid/tria_iterator.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

namespace Coupling
{
  template <int dim>
  HybridFarField<dim>
  make_hybrid_far_field(const HybridParameters &parameters, DEM::BondedAssembly<dim> &a, const double diameter,
                        const double thickness, const double porosity, const double local_damping,
                        FEM::DiskMeshParameters mesh,
                        const std::function<void(FEM::ElasticSolid<dim> &)> &boundary_conditions,
                        const DEM::BondedAssembly<dim> *calibration_specimen,
                        const HybridSetupRecord *recorded)
  {
    HybridFarField<dim> out;
    auto &              P = a.particles;
    AssertThrow(P.size() > 0, dealii::ExcMessage("Hybrid disk: the specimen has no particles."));
    out.n_particles_all = P.size();
    double mean_d       = 0.;
    for (std::size_t i = 0; i < P.size(); ++i)
      mean_d += 2. * P.radius[i];
    mean_d /= P.size();
    if (recorded) // a resumed run: the whole disk's figures
      {
        out.n_particles_all = recorded->n_particles_all;
        mean_d              = recorded->mean_particle_diameter;
      }
    out.mean_particle_diameter = mean_d;
    DemRegion region           = parameters.region;
    region.disk_diameter       = diameter;
    region.check(mean_d);

    // 1. far-field constants: measured on the whole packing, or given (with a warning)
    ElasticCalibrationParameters cal;
    cal.strain         = parameters.calibration_strain;
    if (dim == 3)
      cal.boundary_layer = 1.; // a small calibration cylinder (ElasticCalibration.RandomCylinder3D)
    if (recorded) // a resumed run: the constants the run measured
      {
        out.measured              = recorded->measured;
        out.calibration_particles = recorded->calibration_particles;
      }
    else if (calibration_specimen)
      {
        out.measured              = measure_elastic_constants<dim>(*calibration_specimen, cal);
        out.calibration_particles = calibration_specimen->particles.size();
      }
    else
      {
        // a central sub-disk of the packing (same statistics, a fraction of the cost)
        const double cut_radius = 0.5 * parameters.calibration_diameter * mean_d;
        if (parameters.calibration_diameter > 0. && cut_radius < 0.5 * diameter - mean_d)
          {
            DEM::BondedAssembly<dim> sub = a;
            std::vector<std::uint8_t> inner(P.size());
            for (std::size_t i = 0; i < P.size(); ++i)
              {
                double r2 = 0.;
                for (int d = 0; d < 2; ++d) // the disk axis is z: a cylinder in 3D
                  r2 += P.position[i][d] * P.position[i][d];
                inner[i] = r2 < cut_radius * cut_radius ? 1 : 0;
              }
            keep_particles(sub, inner);
            sub.walls.clear();
            out.measured = measure_elastic_constants<dim>(sub, cal);
            out.calibration_particles = sub.particles.size();
          }
        else
          {
            out.measured              = measure_elastic_constants<dim>(a, cal);
            out.calibration_particles = P.size();
          }
      }
    out.youngs_modulus = parameters.youngs_modulus > 0. ? parameters.youngs_modulus : out.measured.youngs_modulus;
    out.poisson_ratio  = parameters.poisson_ratio >= 0. ? parameters.poisson_ratio : out.measured.poisson_ratio;
    if (parameters.youngs_modulus > 0. || parameters.poisson_ratio >= 0.)
      out.warning = far_field_constants_warning(out.youngs_modulus, out.poisson_ratio, out.measured.youngs_modulus,
                                                out.measured.poisson_ratio);

    // 1b. the automatic region: from the elastic stresses at the trial load (coupling/automatic_region.h)
    if (region.shape == DemRegion::Shape::automatic)
      {
        if (recorded && recorded->base_map)
          out.automatic = recorded->automatic; // a grown region: the same base
        else
          {
            const auto &bond = a.materials().front().bond;
            out.automatic = make_automatic_region(parameters.automatic, parameters.platens, 0.5 * diameter, thickness,
                                                  mean_d, out.youngs_modulus, out.poisson_ratio, dim == 2,
                                                  bond.tensile_strength, bond.modulus, region.overlap_width);
          }
        region.map = out.automatic.map;
      }
    if (recorded && !recorded->growth_discs.empty())
      {
        AssertThrow(region.map, dealii::ExcMessage("Hybrid disk: only DEM region/Shape = automatic can grow."));
        region.map = std::make_shared<const RegionMap>(*region.map, recorded->growth_discs);
      }
    out.region = region;

    // 2. particles only where alpha > 0 (a resumed or grown region keeps the particles it is given)
    if (!recorded)
      {
        std::vector<std::uint8_t> keep(P.size());
        for (std::size_t i = 0; i < P.size(); ++i)
          {
            dealii::Point<dim> x;
            for (int d = 0; d < dim; ++d)
              x[d] = P.position[i][d];
            keep[i] = region.has_particles(x) ? 1 : 0;
          }
        keep_particles(a, keep);
      }

    // 3. the far field: the whole disk, weighted by 1 - alpha (set by the zone)
    FEM::ElasticSolidParameters fp;
    fp.youngs_modulus   = out.youngs_modulus;
    fp.poisson_ratio    = out.poisson_ratio;
    fp.density          = a.materials().front().density * (1. - porosity);
    fp.degree           = 1;
    fp.plane_model      = FEM::Analytical::PlaneModel::plane_stress; // 2D only: the 3D solid is 3D elastic
    fp.thickness        = thickness;                                 // 2D only (3D: the mesh has it)
    fp.local_damping    = local_damping;
    fp.time_step_safety = a.settings().time_step_safety;
    out.solid           = std::make_unique<FEM::ElasticSolid<dim>>(fp, MPI_COMM_WORLD);
    typename BridgingZone<dim>::Settings zs;
    zs.constraint     = parameters.constraint;
    zs.stop_on_damage = parameters.stop_on_damage && !parameters.growth.enabled; // growth: HybridDisk watches
    zs.keep_dem_history = recorded && recorded->mid_run;
    out.zone          = std::make_unique<BridgingZone<dim>>(
      zs, a, *out.solid, [region](const dealii::Point<dim> &x) { return region.alpha(x); },
      [region](const dealii::Point<dim> &x) { return region.advice(x); });
    mesh.radius               = 0.5 * diameter;
    mesh.thickness            = thickness;
    mesh.n_global_refinements = parameters.refinements;
    if (dim == 3)
      {
        // the packing spans |z| <= t/2; refining the extruded cylinder would
        // halve the layers with each refinement (cells of t/16 after three,
        // too thin for particles in each node's support): refine the disk in
        // its plane and extrude layers about as thick as the rim cells are
        // wide (pi R / 2^(r+1))
        mesh.z_min               = -0.5 * thickness;
        mesh.in_plane_refinement = true;
        const double h = M_PI * mesh.radius / std::pow(2., parameters.refinements + 1.);
        mesh.n_slices  = static_cast<unsigned int>(std::max(1., std::round(thickness / h)));
      }
    FEM::make_disk<dim>(out.solid->triangulation(), mesh);

    // the overlap's resolution: the weights 1 - alpha ramp across it, so it needs several FE cells
    // (the coarsest cell that reaches into it sets the worst case; 3D: in-plane size of the cell)
    {
      double coarsest = 0.;
      for (const auto &cell : out.solid->triangulation().active_cell_iterators())
        {
          bool in_overlap = false;
          for (const unsigned int v : cell->vertex_indices())
            {
              const double a = region.alpha(cell->vertex(v));
              in_overlap     = in_overlap || (a > 0. && a < 1.);
            }
          if (!in_overlap)
            continue;
          double h = 0.; // the longest in-plane edge
          for (const unsigned int l : cell->line_indices())
            {
              const auto e = cell->line(l)->vertex(1) - cell->line(l)->vertex(0);
              h            = std::max(h, std::hypot(e[0], e[1]));
            }
          coarsest = std::max(coarsest, h);
        }
      out.overlap_cells_across = coarsest > 0. ? region.overlap_width / coarsest : 0.;
      if (coarsest > 0. && out.overlap_cells_across < 3.)
        {
          std::ostringstream w;
          w.precision(3);
          w << "Far field: the overlap (DEM region/Overlap width = " << region.overlap_width << " m) is "
            << out.overlap_cells_across << " FE cells across (cells up to " << coarsest
            << " m); the bridging weights need at least 3. Widen the overlap to " << 3. * coarsest
            << " m, or raise Far field/Mesh refinements (each halves the cells; with cells near a particle diameter ("
            << mean_d << " m) use Far field/Constraint = strong: the weak multipliers become singular).";
          out.resolution_warning = w.str();
        }
    }

    // 4. the caller's boundary conditions, then dynamics and the multiplier system
    if (boundary_conditions)
      boundary_conditions(*out.solid);
    out.solid->setup();
    out.solid->initialize_dynamics();
    try
      {
        out.zone->initialize();
      }
    catch (const std::exception &e)
      {
        // a coarse mesh is a polygon inside the rim: particles near the rim lie outside it
        const std::string what = DEM::readable_message(e.what()), tail = "outside the finite-element mesh.";
        const auto        end = what.find(tail), begin = what.rfind("ElasticSolid:", end);
        if (end == std::string::npos || begin == std::string::npos)
          throw;
        AssertThrow(false, dealii::ExcMessage(
                             what.substr(begin, end + tail.size() - begin) +
                             " It is a particle of the overlap: the far-field mesh of "
                             "Far field/Mesh refinements = " + std::to_string(parameters.refinements) +
                             " is too coarse to cover the disk up to its rim (its boundary is a polygon inside the "
                             "circle); raise Mesh refinements."));
      }
    return out;
  }

  template HybridFarField<2>
  make_hybrid_far_field<2>(const HybridParameters &, DEM::BondedAssembly<2> &, const double, const double,
                           const double, const double, FEM::DiskMeshParameters,
                           const std::function<void(FEM::ElasticSolid<2> &)> &, const DEM::BondedAssembly<2> *,
                           const HybridSetupRecord *);
  template HybridFarField<3>
  make_hybrid_far_field<3>(const HybridParameters &, DEM::BondedAssembly<3> &, const double, const double,
                           const double, const double, FEM::DiskMeshParameters,
                           const std::function<void(FEM::ElasticSolid<3> &)> &, const DEM::BondedAssembly<3> *,
                           const HybridSetupRecord *);
} // namespace Coupling
