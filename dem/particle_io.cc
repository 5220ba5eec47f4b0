#include <deal.II/base/exceptions.h>

#include <dem/hdf5_file.h>
#include <dem/particle_io.h>

#include <hdf5.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <type_traits>
#include <vector>

namespace DEM
{
  namespace
  {
    using dealii::ExcMessage;

    /** Name of the file format, stored in the root attribute "format". */
    constexpr const char *format_name = "carneiro-packing";
    /** Version of the layout described in particle_io.h. */
    constexpr int format_version = 1;

    using namespace internal::hdf5;

    struct AttributeCollector
    {
      std::map<std::string, double> values;
      std::string                   failed_name; ///< set if one could not be read as a double
    };

    herr_t
    collect_double_attribute(const hid_t location, const char *name, const H5A_info_t *, void *data)
    {
      auto & collector = *static_cast<AttributeCollector *>(data);
      Handle attribute(H5Aopen(location, name, H5P_DEFAULT), H5Aclose);
      Handle type(attribute.valid() ? H5Aget_type(attribute.get()) : -1, H5Tclose);
      double value = 0.;
      if (!type.valid() || H5Tget_class(type.get()) != H5T_FLOAT ||
          H5Aread(attribute.get(), H5T_NATIVE_DOUBLE, &value) < 0)
        {
          collector.failed_name = name;
          return -1; // stops the iteration
        }
      collector.values[name] = value;
      return 0;
    }

    /** Size check of the particle arrays before writing. */
    template <int dim>
    void
    check_particle_arrays(const ParticleStore<dim> &p, const std::string &filename)
    {
      const std::size_t n  = p.size();
      const bool        ok = p.velocity.size() == n && p.angular_velocity.size() == n && p.radius.size() == n &&
                      p.mass.size() == n && p.inertia.size() == n && p.material.size() == n &&
                      p.id.size() == n && p.fixed.size() == n;
      AssertThrow(ok,
                  ExcMessage("Cannot save the packing '" + filename +
                             "': the particle arrays have different lengths (" + std::to_string(n) +
                             " positions); add particles only through ParticleStore::add()."));
    }
  } // namespace

  // --------------------------------------------------------------------------
  // HDF5
  // --------------------------------------------------------------------------

  template <int dim>
  void
  save_packing(const std::string &       filename,
               const ParticleStore<dim> &particles,
               const BondStore<dim> &    bonds,
               const PackingInfo &       info)
  {
    const std::size_t n_particles = particles.size();
    check_particle_arrays(particles, filename);
    for (std::size_t i = 0; i < bonds.size(); ++i)
      AssertThrow(bonds[i].a < n_particles && bonds[i].b < n_particles && bonds[i].a != bonds[i].b,
                  ExcMessage("Cannot save the packing '" + filename + "': bond " + std::to_string(i) +
                             " joins particles " + std::to_string(bonds[i].a) + " and " + std::to_string(bonds[i].b) +
                             ", but there are " + std::to_string(n_particles) +
                             " particles; remove or renumber bonds when removing particles."));

    for (const auto &attribute : info.attributes)
      AssertThrow(!attribute.first.empty() && attribute.first != ".",
                  ExcMessage("Cannot save the packing '" + filename +
                             "': PackingInfo::attributes has an entry without a name; name every attribute."));

    const SilenceHdf5Errors silence;
    Writer                  out(filename);

    out.write_attribute(out.root(), "format", std::string(format_name));
    out.write_attribute<std::int32_t>(out.root(), "version", format_version);
    out.write_attribute<std::int32_t>(out.root(), "dimension", dim);
    out.write_attribute(out.root(), "shape", info.shape);
    out.write_attribute(out.root(), "thickness", info.thickness);
    out.write_attribute(out.root(), "density", info.density);
    out.write_attribute(out.root(), "seed", info.seed);
    {
      Handle group(out.create_group("attributes"), H5Gclose);
      for (const auto &[name, value] : info.attributes)
        out.write_attribute(group.get(), name, value);
    }

    {
      Handle group(out.create_group("particles"), H5Gclose);
      out.write_rows(group.get(), "position", particles.position);
      out.write_rows(group.get(), "velocity", particles.velocity);
      out.write_rows(group.get(), "angular_velocity", particles.angular_velocity);
      out.write_rows(group.get(), "radius", particles.radius);
      out.write_rows(group.get(), "mass", particles.mass);
      out.write_rows(group.get(), "inertia", particles.inertia);
      out.write_rows(group.get(), "material", particles.material);
      out.write_rows(group.get(), "id", particles.id);
      out.write_rows(group.get(), "fixed", particles.fixed);
    }

    {
      const std::size_t               n_bonds = bonds.size();
      std::vector<std::uint32_t>      pairs(2 * n_bonds);
      std::vector<double>             opening(n_bonds), max_opening(n_bonds);
      std::vector<Vector<dim>>        shear_force(n_bonds);
      std::vector<AngularVector<dim>> moment(n_bonds);
      std::vector<std::uint8_t>       status(n_bonds);
      for (std::size_t i = 0; i < n_bonds; ++i)
        {
          pairs[2 * i]     = bonds[i].a;
          pairs[2 * i + 1] = bonds[i].b;
          opening[i]       = bonds[i].state.opening;
          max_opening[i]   = bonds[i].state.max_opening;
          shear_force[i]   = bonds[i].state.shear_force;
          moment[i]        = bonds[i].state.moment;
          status[i]        = static_cast<std::uint8_t>(bonds[i].state.status);
        }
      Handle group(out.create_group("bonds"), H5Gclose);
      out.write_dataset(group.get(), "pairs", {static_cast<hsize_t>(n_bonds), 2}, pairs);
      out.write_rows(group.get(), "opening", opening);
      out.write_rows(group.get(), "max_opening", max_opening);
      out.write_rows(group.get(), "shear_force", shear_force);
      out.write_rows(group.get(), "moment", moment);
      out.write_rows(group.get(), "status", status);
    }

    out.close();
  }



  template <int dim>
  void
  load_packing(const std::string &filename, ParticleStore<dim> &particles, BondStore<dim> &bonds, PackingInfo &info)
  {
    const SilenceHdf5Errors silence;
    const Reader            in(filename);
    const std::string       root_name = "the file root";

    // Identify the file before anything else so that a wrong file gives the
    // right message rather than "dataset missing".
    const std::string format = in.read_string_attribute(in.root(), root_name, "format");
    in.check_content(format == format_name, "its format is '" + format + "', not '" + format_name + "'");
    const int version = in.read_attribute<std::int32_t>(in.root(), root_name, "version");
    in.check_content(version >= 1 && version <= format_version,
                     "its format version is " + std::to_string(version) + ", but this program reads versions 1 to " +
                       std::to_string(format_version));
    const int file_dim = in.read_attribute<std::int32_t>(in.root(), root_name, "dimension");
    AssertThrow(file_dim == dim,
                ExcMessage("The packing file '" + filename + "' holds a " + std::to_string(file_dim) +
                           "D packing, but a " + std::to_string(dim) + "D packing was requested. Set Dimension = " +
                           std::to_string(file_dim) + " or generate a " + std::to_string(dim) + "D packing."));

    // Read into local objects: on failure the caller's objects stay untouched.
    PackingInfo new_info;
    new_info.shape     = in.read_string_attribute(in.root(), root_name, "shape");
    new_info.thickness = in.read_attribute<double>(in.root(), root_name, "thickness");
    new_info.density   = in.read_attribute<double>(in.root(), root_name, "density");
    new_info.seed      = in.read_attribute<std::uint64_t>(in.root(), root_name, "seed");
    {
      in.require("/attributes");
      Handle group(H5Gopen2(in.root(), "/attributes", H5P_DEFAULT), H5Gclose);
      in.check_content(group.valid(), "group /attributes cannot be opened");
      AttributeCollector collector;
      const herr_t       status =
        H5Aiterate2(group.get(), H5_INDEX_NAME, H5_ITER_INC, nullptr, collect_double_attribute, &collector);
      in.check_content(status >= 0, "attribute '" + collector.failed_name +
                                      "' of /attributes is not a floating-point number");
      new_info.attributes = std::move(collector.values);
    }

    ParticleStore<dim> p;
    {
      const std::vector<hsize_t> position_shape = in.shape("/particles/position");
      in.check_content(position_shape.size() == 2 && position_shape[1] == static_cast<hsize_t>(dim),
                       "dataset /particles/position has shape " + shape_to_string(position_shape) + " instead of N x " +
                         std::to_string(dim));
      const std::size_t n      = position_shape[0];
      const std::string source = "/particles/position (" + std::to_string(n) + " particles)";
      in.read_rows("/particles/position", n, source, p.position);
      in.read_rows("/particles/velocity", n, source, p.velocity);
      in.read_rows("/particles/angular_velocity", n, source, p.angular_velocity);
      in.read_rows("/particles/radius", n, source, p.radius);
      in.read_rows("/particles/mass", n, source, p.mass);
      in.read_rows("/particles/inertia", n, source, p.inertia);
      in.read_rows("/particles/material", n, source, p.material);
      in.read_rows("/particles/id", n, source, p.id);
      in.read_rows("/particles/fixed", n, source, p.fixed);
      p.force.assign(n, Vector<dim>());
      p.torque.assign(n, angular_zero<dim>());
    }

    BondStore<dim> b;
    {
      const std::vector<hsize_t> pairs_shape = in.shape("/bonds/pairs");
      in.check_content(pairs_shape.size() == 2 && pairs_shape[1] == 2,
                       "dataset /bonds/pairs has shape " + shape_to_string(pairs_shape) + " instead of M x 2");
      const std::size_t                m      = pairs_shape[0];
      const std::string                source = "/bonds/pairs (" + std::to_string(m) + " bonds)";
      const std::vector<std::uint32_t> pairs  = in.read_dataset<std::uint32_t>("/bonds/pairs", pairs_shape, source);
      std::vector<double>              opening, max_opening;
      std::vector<Vector<dim>>         shear_force;
      std::vector<AngularVector<dim>>  moment;
      std::vector<std::uint8_t>        status;
      in.read_rows("/bonds/opening", m, source, opening);
      in.read_rows("/bonds/max_opening", m, source, max_opening);
      in.read_rows("/bonds/shear_force", m, source, shear_force);
      in.read_rows("/bonds/moment", m, source, moment);
      in.read_rows("/bonds/status", m, source, status);

      b.resize(m);
      for (std::size_t i = 0; i < m; ++i)
        {
          b[i].a = pairs[2 * i];
          b[i].b = pairs[2 * i + 1];
          in.check_content(b[i].a < p.size() && b[i].b < p.size() && b[i].a != b[i].b,
                           "bond " + std::to_string(i) + " joins particles " + std::to_string(b[i].a) + " and " +
                             std::to_string(b[i].b) + ", but there are " + std::to_string(p.size()) +
                             " particles (indices 0.." + std::to_string(p.size()) + "-1, two different ones)");
          in.check_content(status[i] <= static_cast<std::uint8_t>(BondStatus::broken),
                           "bond " + std::to_string(i) + " has status " + std::to_string(status[i]) +
                             " (valid: 0 intact, 1 softening, 2 broken)");
          b[i].state.opening     = opening[i];
          b[i].state.max_opening = max_opening[i];
          b[i].state.shear_force = shear_force[i];
          b[i].state.moment      = moment[i];
          b[i].state.status      = static_cast<BondStatus>(status[i]);
        }
    }

    particles = std::move(p);
    bonds     = std::move(b);
    info      = std::move(new_info);
  }

  // --------------------------------------------------------------------------
  // Text
  // --------------------------------------------------------------------------

  namespace
  {
    /** Parse a whole token as a finite double (locale-independent, exact). */
    bool
    parse_double(const std::string &token, double &value)
    {
      const char *begin = token.data();
      const char *end   = token.data() + token.size();
      if (begin != end && *begin == '+') // from_chars does not accept a leading '+'
        ++begin;
      const auto result = std::from_chars(begin, end, value);
      return result.ec == std::errc() && result.ptr == end && std::isfinite(value);
    }

    /** The line as shown in error messages: without '\r', shortened if long. */
    std::string
    quote_line(std::string line)
    {
      constexpr std::size_t max_length = 200;
      line.erase(std::remove(line.begin(), line.end(), '\r'), line.end());
      if (line.size() > max_length)
        line = line.substr(0, max_length) + "...";
      return "'" + line + "'";
    }
  } // namespace

  template <int dim>
  void
  import_packing_text(const std::string & filename,
                      const double        density,
                      const double        thickness,
                      ParticleStore<dim> &particles)
  {
    AssertThrow(density > 0. && (dim == 3 || thickness > 0.),
                ExcMessage("import_packing_text('" + filename + "'): density (" + std::to_string(density) +
                           " kg/m^3) and, in 2D, thickness (" + std::to_string(thickness) +
                           " m) must be positive; check the material and disk parameters."));
    std::ifstream in(filename);
    AssertThrow(in.is_open(),
                ExcMessage("Cannot open the packing text file '" + filename +
                           "'; check the path (relative paths start in the working directory)."));

    const std::string columns = (dim == 2 ? "x y r" : "x y z r");
    ParticleStore<dim> p;
    std::string        line;
    unsigned int       line_number = 0;
    while (std::getline(in, line))
      {
        ++line_number;
        const std::string where = "Packing text file '" + filename + "', line " + std::to_string(line_number) + " " +
                                  quote_line(line) + ": ";

        std::istringstream       fields(line.substr(0, line.find('#')));
        std::vector<std::string> tokens;
        for (std::string token; fields >> token;)
          tokens.push_back(token);
        if (tokens.empty())
          continue; // blank or comment line

        AssertThrow(tokens.size() == dim + 1,
                    ExcMessage(where + "has " + std::to_string(tokens.size()) + " columns, but a " +
                               std::to_string(dim) + "D packing needs " + std::to_string(dim + 1) + " (" + columns +
                               ", in m, separated by blanks). Check the dimension of the file and its separators."));
        double values[dim + 1];
        for (unsigned int c = 0; c <= dim; ++c)
          AssertThrow(parse_double(tokens[c], values[c]),
                      ExcMessage(where + "column " + std::to_string(c + 1) + " ('" + tokens[c] +
                                 "') is not a finite number. Fix or comment out ('#') the line."));
        AssertThrow(values[dim] > 0.,
                    ExcMessage(where + "the radius " + tokens[dim] +
                               " m is not positive. Fix the line or remove the particle."));

        Vector<dim> x;
        for (unsigned int d = 0; d < dim; ++d)
          x[d] = values[d];
        p.add(x, values[dim], density, thickness);
      }
    AssertThrow(!in.bad(), ExcMessage("Reading the packing text file '" + filename + "' failed (I/O error)."));
    AssertThrow(p.size() > 0,
                ExcMessage("The packing text file '" + filename + "' contains no particles (expected lines '" +
                           columns + "'); check the file."));
    particles = std::move(p);
  }



  template <int dim>
  void
  export_packing_text(const std::string &filename, const ParticleStore<dim> &particles)
  {
    AssertThrow(particles.radius.size() == particles.size(),
                ExcMessage("Cannot export the packing '" + filename +
                           "': the particle arrays have different lengths; add particles only through "
                           "ParticleStore::add()."));
    std::ofstream out(filename);
    AssertThrow(out.is_open(),
                ExcMessage("Cannot create the packing text file '" + filename +
                           "'; check that its directory exists and is writable."));
    out << "# Carneiro packing, " << dim << "D, " << particles.size() << " particles\n"
        << "# " << (dim == 2 ? "x y r" : "x y z r") << " (m)\n";
    // 17 significant digits identify every double uniquely: re-import is exact.
    char buffer[32];
    for (std::size_t i = 0; i < particles.size(); ++i)
      {
        for (unsigned int d = 0; d < dim; ++d)
          {
            std::snprintf(buffer, sizeof(buffer), "%.17g ", particles.position[i][d]);
            out << buffer;
          }
        std::snprintf(buffer, sizeof(buffer), "%.17g\n", particles.radius[i]);
        out << buffer;
      }
    out.close();
    AssertThrow(!out.fail(),
                ExcMessage("Writing the packing text file '" + filename + "' failed; check free disk space."));
  }

  template void
  save_packing<2>(const std::string &, const ParticleStore<2> &, const BondStore<2> &, const PackingInfo &);
  template void
  save_packing<3>(const std::string &, const ParticleStore<3> &, const BondStore<3> &, const PackingInfo &);
  template void
  load_packing<2>(const std::string &, ParticleStore<2> &, BondStore<2> &, PackingInfo &);
  template void
  load_packing<3>(const std::string &, ParticleStore<3> &, BondStore<3> &, PackingInfo &);
  template void
  import_packing_text<2>(const std::string &, double, double, ParticleStore<2> &);
  template void
  import_packing_text<3>(const std::string &, double, double, ParticleStore<3> &);
  template void
  export_packing_text<2>(const std::string &, const ParticleStore<2> &);
  template void
  export_packing_text<3>(const std::string &, const ParticleStore<3> &);
} // namespace DEM
