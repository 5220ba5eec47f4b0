#include <deal.II/base/exceptions.h>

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

    // ------------------------------------------------------------------------
    // HDF5 plumbing
    // ------------------------------------------------------------------------

    /** Owns one HDF5 identifier and closes it with the matching H5?close. */
    class Handle
    {
    public:
      using Closer = herr_t (*)(hid_t);

      Handle(const hid_t id, const Closer closer)
        : id(id)
        , closer(closer)
      {}
      Handle(const Handle &) = delete;
      Handle &
      operator=(const Handle &) = delete;
      ~Handle()
      {
        close();
      }

      bool
      valid() const
      {
        return id >= 0;
      }
      hid_t
      get() const
      {
        return id;
      }
      /** Close now; returns the status of the close call (>= 0 on success). */
      herr_t
      close()
      {
        herr_t status = 0;
        if (id >= 0)
          status = closer(id);
        id = -1;
        return status;
      }

    private:
      hid_t  id;
      Closer closer;
    };

    /**
     * Switches HDF5's automatic error printing off for its lifetime: every
     * failure is reported by our own exception, so the library's error stack
     * on stderr would only be noise.  The previous handler is restored.
     */
    class SilenceHdf5Errors
    {
    public:
      SilenceHdf5Errors()
      {
        H5Eget_auto2(H5E_DEFAULT, &old_function, &old_data);
        H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
      }
      SilenceHdf5Errors(const SilenceHdf5Errors &) = delete;
      SilenceHdf5Errors &
      operator=(const SilenceHdf5Errors &) = delete;
      ~SilenceHdf5Errors()
      {
        H5Eset_auto2(H5E_DEFAULT, old_function, old_data);
      }

    private:
      H5E_auto2_t old_function = nullptr;
      void *      old_data     = nullptr;
    };

    /** In-memory and on-disk HDF5 types of the scalars we store. */
    template <typename Scalar>
    struct Hdf5Type;
    template <>
    struct Hdf5Type<double>
    {
      static hid_t
      memory()
      {
        return H5T_NATIVE_DOUBLE;
      }
      static hid_t
      file()
      {
        return H5T_IEEE_F64LE;
      }
      static constexpr H5T_class_t type_class = H5T_FLOAT;
    };
    template <>
    struct Hdf5Type<std::int32_t>
    {
      static hid_t
      memory()
      {
        return H5T_NATIVE_INT32;
      }
      static hid_t
      file()
      {
        return H5T_STD_I32LE;
      }
      static constexpr H5T_class_t type_class = H5T_INTEGER;
    };
    template <>
    struct Hdf5Type<std::uint8_t>
    {
      static hid_t
      memory()
      {
        return H5T_NATIVE_UINT8;
      }
      static hid_t
      file()
      {
        return H5T_STD_U8LE;
      }
      static constexpr H5T_class_t type_class = H5T_INTEGER;
    };
    template <>
    struct Hdf5Type<std::uint32_t>
    {
      static hid_t
      memory()
      {
        return H5T_NATIVE_UINT32;
      }
      static hid_t
      file()
      {
        return H5T_STD_U32LE;
      }
      static constexpr H5T_class_t type_class = H5T_INTEGER;
    };
    template <>
    struct Hdf5Type<std::uint64_t>
    {
      static hid_t
      memory()
      {
        return H5T_NATIVE_UINT64;
      }
      static hid_t
      file()
      {
        return H5T_STD_U64LE;
      }
      static constexpr H5T_class_t type_class = H5T_INTEGER;
    };

    /**
     * How a per-item value maps to a row of a dataset: scalars give a 1-D
     * dataset, tensors (positions, 3D angular velocities) one column per
     * component.
     */
    template <typename T>
    struct Row
    {
      using Scalar                              = T;
      static constexpr unsigned int n_columns  = 1;
      static constexpr bool         is_tensor  = false;
      static void
      to_buffer(const T &value, Scalar *out)
      {
        out[0] = value;
      }
      static void
      from_buffer(const Scalar *in, T &value)
      {
        value = in[0];
      }
    };
    template <int d>
    struct Row<dealii::Tensor<1, d, double>>
    {
      using Scalar                              = double;
      static constexpr unsigned int n_columns  = d;
      static constexpr bool         is_tensor  = true;
      static void
      to_buffer(const dealii::Tensor<1, d, double> &value, double *out)
      {
        for (unsigned int c = 0; c < d; ++c)
          out[c] = value[c];
      }
      static void
      from_buffer(const double *in, dealii::Tensor<1, d, double> &value)
      {
        for (unsigned int c = 0; c < d; ++c)
          value[c] = in[c];
      }
    };

    template <typename T>
    std::vector<hsize_t>
    shape_of_rows(const std::size_t n_rows)
    {
      if (Row<T>::is_tensor)
        return {static_cast<hsize_t>(n_rows), static_cast<hsize_t>(Row<T>::n_columns)};
      return {static_cast<hsize_t>(n_rows)};
    }

    std::string
    shape_to_string(const std::vector<hsize_t> &shape)
    {
      std::string s;
      for (std::size_t i = 0; i < shape.size(); ++i)
        s += (i > 0 ? " x " : "") + std::to_string(shape[i]);
      return s.empty() ? "scalar" : s;
    }

    /** Writes the HDF5 parts of a packing file; every failure names the file. */
    class Writer
    {
    public:
      explicit Writer(const std::string &filename)
        : filename(filename)
        , file(H5Fcreate(filename.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose)
      {
        AssertThrow(file.valid(),
                    ExcMessage("Cannot create the packing file '" + filename +
                               "'; check that its directory exists and is writable."));
      }

      hid_t
      root() const
      {
        return file.get();
      }

      /** Create a group below the root; the caller owns the returned handle. */
      hid_t
      create_group(const std::string &name) const
      {
        const hid_t group = H5Gcreate2(file.get(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
        check(group, "group " + name);
        return group;
      }

      template <typename Scalar>
      void
      write_dataset(const hid_t                 group,
                    const std::string &         name,
                    const std::vector<hsize_t> &shape,
                    const std::vector<Scalar> & data) const
      {
        Handle space(H5Screate_simple(static_cast<int>(shape.size()), shape.data(), nullptr), H5Sclose);
        check(space.get(), "the dataspace of " + name);
        Handle dataset(H5Dcreate2(group,
                                  name.c_str(),
                                  Hdf5Type<Scalar>::file(),
                                  space.get(),
                                  H5P_DEFAULT,
                                  H5P_DEFAULT,
                                  H5P_DEFAULT),
                       H5Dclose);
        check(dataset.get(), "dataset " + name);
        // H5Dwrite refuses a null buffer even for zero elements.
        if (!data.empty())
          check(H5Dwrite(dataset.get(), Hdf5Type<Scalar>::memory(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()),
                "dataset " + name);
      }

      /** One row per item of @p values (scalars: 1-D dataset, tensors: N x d). */
      template <typename T>
      void
      write_rows(const hid_t group, const std::string &name, const std::vector<T> &values) const
      {
        using Scalar = typename Row<T>::Scalar;
        std::vector<Scalar> buffer(values.size() * Row<T>::n_columns);
        for (std::size_t i = 0; i < values.size(); ++i)
          Row<T>::to_buffer(values[i], &buffer[i * Row<T>::n_columns]);
        write_dataset(group, name, shape_of_rows<T>(values.size()), buffer);
      }

      template <typename Scalar>
      void
      write_attribute(const hid_t location, const std::string &name, const Scalar value) const
      {
        Handle space(H5Screate(H5S_SCALAR), H5Sclose);
        check(space.get(), "the dataspace of attribute " + name);
        Handle attribute(H5Acreate2(location, name.c_str(), Hdf5Type<Scalar>::file(), space.get(), H5P_DEFAULT, H5P_DEFAULT),
                         H5Aclose);
        check(attribute.get(), "attribute " + name);
        check(H5Awrite(attribute.get(), Hdf5Type<Scalar>::memory(), &value), "attribute " + name);
      }

      /** A fixed-length, null-padded string attribute. */
      void
      write_attribute(const hid_t location, const std::string &name, const std::string &value) const
      {
        // HDF5 strings cannot have length 0; an empty string is stored as one '\0'.
        const std::string stored = value.empty() ? std::string(1, '\0') : value;
        Handle            type(H5Tcopy(H5T_C_S1), H5Tclose);
        check(type.get(), "the string type of attribute " + name);
        check(H5Tset_size(type.get(), stored.size()), "the string type of attribute " + name);
        check(H5Tset_strpad(type.get(), H5T_STR_NULLPAD), "the string type of attribute " + name);
        Handle space(H5Screate(H5S_SCALAR), H5Sclose);
        check(space.get(), "the dataspace of attribute " + name);
        Handle attribute(H5Acreate2(location, name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
        check(attribute.get(), "attribute " + name);
        check(H5Awrite(attribute.get(), type.get(), stored.data()), "attribute " + name);
      }

      /** Flush and close; a failure here means the data did not reach the disk. */
      void
      close()
      {
        check(file.close(), "the end of the file (flush)");
      }

    private:
      void
      check(const hid_t status, const std::string &what) const
      {
        AssertThrow(status >= 0,
                    ExcMessage("HDF5 failed to write " + what + " to the packing file '" + filename +
                               "'; check free disk space and permissions."));
      }

      const std::string filename;
      Handle            file;
    };

    /** Reads and checks the HDF5 parts of a packing file; every failure names the file. */
    class Reader
    {
    public:
      explicit Reader(const std::string &filename)
        : filename(filename)
        , file(open(filename), H5Fclose)
      {}

      hid_t
      root() const
      {
        return file.get();
      }

      /** Whether the object at the absolute @p path (e.g. "/particles/radius") exists. */
      bool
      exists(const std::string &path) const
      {
        // Check each level: H5Lexists on "/a/b" fails if "/a" is missing.
        std::size_t end = 0;
        while (end != std::string::npos)
          {
            end                     = path.find('/', end + 1);
            const std::string level = path.substr(0, end);
            if (H5Lexists(file.get(), level.c_str(), H5P_DEFAULT) <= 0)
              return false;
          }
        return true;
      }

      std::vector<hsize_t>
      shape(const std::string &path) const
      {
        require(path);
        Handle dataset(H5Dopen2(file.get(), path.c_str(), H5P_DEFAULT), H5Dclose);
        check(dataset.get(), "open dataset " + path);
        Handle space(H5Dget_space(dataset.get()), H5Sclose);
        check(space.get(), "read the shape of dataset " + path);
        const int rank = H5Sget_simple_extent_ndims(space.get());
        check(rank, "read the shape of dataset " + path);
        std::vector<hsize_t> dims(rank);
        check(H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr), "read the shape of dataset " + path);
        return dims;
      }

      /** Read a dataset that must have exactly the shape @p expected_shape. */
      template <typename Scalar>
      std::vector<Scalar>
      read_dataset(const std::string &path, const std::vector<hsize_t> &expected_shape, const std::string &size_source) const
      {
        const std::vector<hsize_t> dims = shape(path);
        AssertThrow(dims == expected_shape,
                    ExcMessage("The packing file '" + filename + "' is inconsistent: dataset " + path + " has shape " +
                               shape_to_string(dims) + ", but " + shape_to_string(expected_shape) +
                               " is expected from " + size_source +
                               ". The file was modified or truncated; regenerate it with save_packing()."));
        Handle dataset(H5Dopen2(file.get(), path.c_str(), H5P_DEFAULT), H5Dclose);
        check(dataset.get(), "open dataset " + path);
        Handle type(H5Dget_type(dataset.get()), H5Tclose);
        check(type.get(), "read the type of dataset " + path);
        AssertThrow(H5Tget_class(type.get()) == Hdf5Type<Scalar>::type_class,
                    ExcMessage("Dataset " + path + " in the packing file '" + filename + "' has the wrong type (" +
                               (Hdf5Type<Scalar>::type_class == H5T_FLOAT ? "floating-point" : "integer") +
                               " numbers expected); regenerate the file with save_packing()."));

        std::size_t n = 1;
        for (const hsize_t d : dims)
          n *= d;
        std::vector<Scalar> data(n);
        if (n > 0)
          check(H5Dread(dataset.get(), Hdf5Type<Scalar>::memory(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()),
                "read dataset " + path);
        return data;
      }

      /** Read @p n_rows rows written by Writer::write_rows() into @p values. */
      template <typename T>
      void
      read_rows(const std::string &path, const std::size_t n_rows, const std::string &size_source, std::vector<T> &values) const
      {
        using Scalar                      = typename Row<T>::Scalar;
        const std::vector<Scalar> buffer = read_dataset<Scalar>(path, shape_of_rows<T>(n_rows), size_source);
        values.resize(n_rows);
        for (std::size_t i = 0; i < n_rows; ++i)
          Row<T>::from_buffer(&buffer[i * Row<T>::n_columns], values[i]);
      }

      template <typename Scalar>
      Scalar
      read_attribute(const hid_t location, const std::string &location_name, const std::string &name) const
      {
        const hid_t attribute_id = open_attribute(location, location_name, name);
        Handle      attribute(attribute_id, H5Aclose);
        Handle      type(H5Aget_type(attribute.get()), H5Tclose);
        check(type.get(), "read the type of attribute " + name);
        AssertThrow(H5Tget_class(type.get()) == Hdf5Type<Scalar>::type_class,
                    ExcMessage("Attribute '" + name + "' of " + location_name + " in the packing file '" + filename +
                               "' has the wrong type (" +
                               (Hdf5Type<Scalar>::type_class == H5T_FLOAT ? "floating-point" : "integer") +
                               " number expected); regenerate the file with save_packing()."));
        Scalar value{};
        check(H5Aread(attribute.get(), Hdf5Type<Scalar>::memory(), &value), "read attribute " + name);
        return value;
      }

      std::string
      read_string_attribute(const hid_t location, const std::string &location_name, const std::string &name) const
      {
        const hid_t attribute_id = open_attribute(location, location_name, name);
        Handle      attribute(attribute_id, H5Aclose);
        Handle      file_type(H5Aget_type(attribute.get()), H5Tclose);
        check(file_type.get(), "read the type of attribute " + name);
        AssertThrow(H5Tget_class(file_type.get()) == H5T_STRING && H5Tis_variable_str(file_type.get()) == 0,
                    ExcMessage("Attribute '" + name + "' of " + location_name + " in the packing file '" + filename +
                               "' is not a fixed-length string; regenerate the file with save_packing()."));
        const std::size_t size = H5Tget_size(file_type.get());
        Handle            memory_type(H5Tcopy(H5T_C_S1), H5Tclose);
        check(memory_type.get(), "read attribute " + name);
        check(H5Tset_size(memory_type.get(), size), "read attribute " + name);
        check(H5Tset_strpad(memory_type.get(), H5T_STR_NULLPAD), "read attribute " + name);
        std::vector<char> buffer(size + 1, '\0');
        check(H5Aread(attribute.get(), memory_type.get(), buffer.data()), "read attribute " + name);
        return std::string(buffer.data()); // stops at the padding
      }

      /** Throw if @p path does not exist. */
      void
      require(const std::string &path) const
      {
        AssertThrow(exists(path),
                    ExcMessage("The packing file '" + filename + "' has no " + path +
                               "; it is not a Carneiro packing or was truncated. Regenerate it with save_packing()."));
      }

      /** Throw unless @p condition, with a message about the file's contents. */
      void
      check_content(const bool condition, const std::string &problem) const
      {
        AssertThrow(condition,
                    ExcMessage("The packing file '" + filename + "' is invalid: " + problem +
                               ". Regenerate it with save_packing()."));
      }

      const std::string filename;

    private:
      static hid_t
      open(const std::string &filename)
      {
        AssertThrow(std::filesystem::exists(filename),
                    ExcMessage("The packing file '" + filename +
                               "' does not exist; check the path (relative paths start in the working directory) "
                               "or generate the packing first."));
        const hid_t id = H5Fopen(filename.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
        AssertThrow(id >= 0,
                    ExcMessage("Cannot open the packing file '" + filename +
                               "' with HDF5: it is not an HDF5 file, is damaged or is not readable. "
                               "Check the path and permissions, or regenerate it with save_packing()."));
        return id;
      }

      hid_t
      open_attribute(const hid_t location, const std::string &location_name, const std::string &name) const
      {
        AssertThrow(H5Aexists(location, name.c_str()) > 0,
                    ExcMessage("The packing file '" + filename + "' has no attribute '" + name + "' on " +
                               location_name +
                               "; it is not a Carneiro packing or is damaged. Regenerate it with save_packing()."));
        const hid_t attribute = H5Aopen(location, name.c_str(), H5P_DEFAULT);
        check(attribute, "open attribute " + name);
        return attribute;
      }

      void
      check(const hid_t status, const std::string &what) const
      {
        AssertThrow(status >= 0,
                    ExcMessage("HDF5 could not " + what + " in the packing file '" + filename +
                               "'; the file is damaged or unreadable. Regenerate it with save_packing()."));
      }

      Handle file;
    };

    /** Collects the double attributes of a group for H5Aiterate2. */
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
