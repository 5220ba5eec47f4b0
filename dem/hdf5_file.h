/**
 * @file hdf5_file.h
 * Small RAII layer over the HDF5 C API used by the particle I/O and the
 * checkpoints (internal: no part of the engine's interface).  Errors throw
 * dealii::ExcMessage naming the file and what is wrong.
 */
#pragma once

#include <dem/types.h>

#include <deal.II/base/exceptions.h>

#include <hdf5.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

namespace DEM
{
  namespace internal
  {
    namespace hdf5
    {
      using dealii::ExcMessage;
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

    inline std::string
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
                    const std::vector<Scalar> & data,
                    const std::string &         units = "") const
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
        if (!units.empty())
          write_attribute(dataset.get(), "units", units);
      }

      /** One row per item of @p values (scalars: 1-D dataset, tensors: N x d); @p units, if
       *  given, as the dataset's string attribute "units" (SI; "1": a number without unit). */
      template <typename T>
      void
      write_rows(const hid_t group, const std::string &name, const std::vector<T> &values,
                 const std::string &units = "") const
      {
        using Scalar = typename Row<T>::Scalar;
        std::vector<Scalar> buffer(values.size() * Row<T>::n_columns);
        for (std::size_t i = 0; i < values.size(); ++i)
          Row<T>::to_buffer(values[i], &buffer[i * Row<T>::n_columns]);
        write_dataset(group, name, shape_of_rows<T>(values.size()), buffer, units);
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
    } // namespace hdf5
  } // namespace internal
} // namespace DEM
