#include <deal.II/base/exceptions.h>

#include <dem/vtu_writer.h>

#include <zlib.h>

#include <algorithm>
#include <charconv>
#include <cstring>
#include <filesystem>
#include <fstream>

namespace DEM
{
  using dealii::ExcMessage;

  namespace internal
  {
    std::string
    base64_encode(const void *data, const std::size_t n_bytes)
    {
      static constexpr char alphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
      const auto *          bytes      = static_cast<const unsigned char *>(data);

      std::string out;
      out.reserve(4 * ((n_bytes + 2) / 3));
      // Every 3 input bytes (24 bits) become 4 characters of 6 bits each.
      std::size_t i = 0;
      for (; i + 3 <= n_bytes; i += 3)
        {
          const std::uint32_t triple = (std::uint32_t(bytes[i]) << 16) | (std::uint32_t(bytes[i + 1]) << 8) | bytes[i + 2];
          out += alphabet[(triple >> 18) & 0x3F];
          out += alphabet[(triple >> 12) & 0x3F];
          out += alphabet[(triple >> 6) & 0x3F];
          out += alphabet[triple & 0x3F];
        }
      // The last 1 or 2 bytes are padded with zero bits and '=' characters.
      const std::size_t rest = n_bytes - i;
      if (rest > 0)
        {
          std::uint32_t triple = std::uint32_t(bytes[i]) << 16;
          if (rest == 2)
            triple |= std::uint32_t(bytes[i + 1]) << 8;
          out += alphabet[(triple >> 18) & 0x3F];
          out += alphabet[(triple >> 12) & 0x3F];
          out += (rest == 2 ? alphabet[(triple >> 6) & 0x3F] : '=');
          out += '=';
        }
      return out;
    }
  } // namespace internal

  namespace
  {
    bool
    little_endian()
    {
      const std::uint16_t one = 1;
      unsigned char       first_byte;
      std::memcpy(&first_byte, &one, 1);
      return first_byte == 1;
    }

    /** Escape the characters that cannot appear inside an XML attribute value. */
    std::string
    xml_escape(const std::string &text)
    {
      std::string out;
      for (const char c : text)
        switch (c)
          {
            case '&':
              out += "&amp;";
              break;
            case '<':
              out += "&lt;";
              break;
            case '>':
              out += "&gt;";
              break;
            case '"':
              out += "&quot;";
              break;
            default:
              out += c;
          }
      return out;
    }

    template <typename T>
    const char *
    vtk_type_name();
    template <>
    const char *
    vtk_type_name<double>()
    {
      return "Float64";
    }
    template <>
    const char *
    vtk_type_name<std::int64_t>()
    {
      return "Int64";
    }
    template <>
    const char *
    vtk_type_name<std::uint8_t>()
    {
      return "UInt8";
    }

    /** Uncompressed size of the blocks of a compressed array (VTK's default). */
    constexpr std::size_t compression_block_size = 1u << 15;

    /**
     * The base64 text of one inline binary DataArray of @p n_bytes bytes.
     * Uncompressed: base64 of [UInt64 byte count][raw bytes], one stream (VTK's
     * layout for uncompressed data).  zlib: the data cut into blocks of
     * compression_block_size bytes (the last one shorter), each compressed
     * with zlib's compress2(); the header [n_blocks, block size, size of the
     * last block, compressed size of each block] (UInt64) is encoded as one
     * base64 stream and the concatenated compressed blocks as a second one,
     * written one after the other (VTK's vtkZLibDataCompressor layout).
     */
    std::string
    encoded_array(const void *data, const std::uint64_t n_bytes, const VtuCompression compression,
                  const std::string &filename)
    {
      if (compression == VtuCompression::none)
        {
          std::vector<char> block(sizeof(n_bytes) + n_bytes);
          std::memcpy(block.data(), &n_bytes, sizeof(n_bytes));
          if (n_bytes > 0)
            std::memcpy(block.data() + sizeof(n_bytes), data, n_bytes);
          return internal::base64_encode(block.data(), block.size());
        }
      const std::uint64_t n_blocks = (n_bytes + compression_block_size - 1) / compression_block_size;
      std::vector<std::uint64_t> header(3 + n_blocks, 0);
      header[0] = n_blocks;
      header[1] = compression_block_size;
      header[2] = n_blocks == 0 ? 0 : n_bytes - (n_blocks - 1) * compression_block_size;
      std::vector<unsigned char> compressed(n_blocks == 0 ? 0 : n_blocks * compressBound(compression_block_size));
      std::size_t                used  = 0;
      const auto *               bytes = static_cast<const unsigned char *>(data);
      for (std::uint64_t b = 0; b < n_blocks; ++b)
        {
          const std::size_t size = b + 1 < n_blocks ? compression_block_size : header[2];
          uLongf            out  = compressBound(size);
          const int         code = compress2(compressed.data() + used, &out, bytes + b * compression_block_size, size,
                                             Z_BEST_SPEED);
          AssertThrow(code == Z_OK,
                      ExcMessage("VTU file '" + filename + "': zlib failed to compress a data block (code " +
                                 std::to_string(code) + "); set the output uncompressed."));
          header[3 + b] = out;
          used += out;
        }
      return internal::base64_encode(header.data(), header.size() * sizeof(std::uint64_t)) +
             internal::base64_encode(compressed.data(), used);
    }

    /** One inline binary DataArray (see encoded_array()). */
    template <typename T>
    void
    write_data_array(std::ostream &        out,
                     const std::string &   name,
                     const unsigned int    n_components,
                     const std::vector<T> &values,
                     const std::string &   indent,
                     const VtuCompression  compression,
                     const std::string &   filename)
    {
      out << indent << "<DataArray type=\"" << vtk_type_name<T>() << "\" Name=\"" << xml_escape(name)
          << "\" NumberOfComponents=\"" << n_components << "\" format=\"binary\">\n"
          << indent << "  " << encoded_array(values.data(), values.size() * sizeof(T), compression, filename) << '\n'
          << indent << "</DataArray>\n";
    }

    void
    write_field(std::ostream &out, const VtuField &field, const std::string &indent, const VtuCompression compression,
                const std::string &filename)
    {
      std::visit(
        [&](const auto &values) {
          write_data_array(out, field.name, field.n_components, values, indent, compression, filename);
        },
        field.values);
    }

    std::size_t
    n_values(const VtuField &field)
    {
      return std::visit([](const auto &values) { return values.size(); }, field.values);
    }

    void
    check_fields(const std::vector<VtuField> &fields,
                 const std::size_t            n_tuples,
                 const std::string &          kind,
                 const std::string &          filename)
    {
      for (const VtuField &field : fields)
        {
          AssertThrow(!field.name.empty() && field.n_components >= 1,
                      ExcMessage("VTU file '" + filename + "': a " + kind +
                                 " field has no name or zero components; give every field a name and "
                                 "n_components >= 1."));
          AssertThrow(n_values(field) == n_tuples * field.n_components,
                      ExcMessage("VTU file '" + filename + "': " + kind + " field '" + field.name + "' has " +
                                 std::to_string(n_values(field)) + " values, but " + std::to_string(n_tuples) +
                                 " " + kind + "s x " + std::to_string(field.n_components) +
                                 " components are needed; fill one tuple per " + kind + "."));
        }
    }

    /** Number of points a cell of type @p type may have. */
    bool
    valid_point_count(const std::uint8_t type, const std::int64_t n)
    {
      switch (static_cast<VtkCellType>(type))
        {
          case VtkCellType::vertex:
            return n == 1;
          case VtkCellType::line:
            return n == 2;
          case VtkCellType::polygon:
            return n >= 3;
        }
      return n >= 1; // another VTK type: the caller knows what it does
    }

    void
    check_grid(const VtuGrid &grid, const std::string &filename)
    {
      const std::string in_file = "VTU file '" + filename + "': ";
      AssertThrow(grid.points.size() % 3 == 0,
                  ExcMessage(in_file + "the point array has " + std::to_string(grid.points.size()) +
                             " coordinates, not a multiple of 3; pad 2D points with z = 0."));
      AssertThrow(grid.offsets.size() == grid.types.size(),
                  ExcMessage(in_file + std::to_string(grid.offsets.size()) + " cell offsets but " +
                             std::to_string(grid.types.size()) + " cell types; add cells with VtuGrid::add_cell()."));
      const auto   n_points = static_cast<std::int64_t>(grid.n_points());
      std::int64_t begin    = 0;
      for (std::size_t c = 0; c < grid.n_cells(); ++c)
        {
          const std::int64_t end = grid.offsets[c];
          AssertThrow(end >= begin && end <= static_cast<std::int64_t>(grid.connectivity.size()) &&
                        valid_point_count(grid.types[c], end - begin),
                      ExcMessage(in_file + "cell " + std::to_string(c) + " (VTK type " +
                                 std::to_string(grid.types[c]) + ") has offsets " + std::to_string(begin) + ".." +
                                 std::to_string(end) + ", which do not fit its type or the connectivity of size " +
                                 std::to_string(grid.connectivity.size()) +
                                 "; add cells with VtuGrid::add_cell()."));
          begin = end;
        }
      AssertThrow(begin == static_cast<std::int64_t>(grid.connectivity.size()),
                  ExcMessage(in_file + "the last cell ends at " + std::to_string(begin) + ", but the connectivity has " +
                             std::to_string(grid.connectivity.size()) + " entries; add cells with VtuGrid::add_cell()."));
      for (const std::int64_t index : grid.connectivity)
        AssertThrow(index >= 0 && index < n_points,
                    ExcMessage(in_file + "a cell refers to point " + std::to_string(index) + ", but there are " +
                               std::to_string(n_points) + " points."));
      check_fields(grid.point_data, grid.n_points(), "point", filename);
      check_fields(grid.cell_data, grid.n_cells(), "cell", filename);
    }

    /** Shortest text that reads back as the same double. */
    std::string
    to_exact_string(const double value)
    {
      char       buffer[32];
      const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
      return std::string(buffer, result.ptr);
    }
  } // namespace

  std::size_t
  VtuField::n_tuples() const
  {
    return n_components == 0 ? 0 : n_values(*this) / n_components;
  }

  std::int64_t
  VtuGrid::add_point(const double x, const double y, const double z)
  {
    points.push_back(x);
    points.push_back(y);
    points.push_back(z);
    return static_cast<std::int64_t>(n_points()) - 1;
  }

  void
  VtuGrid::add_cell(const VtkCellType type, const std::vector<std::int64_t> &point_indices)
  {
    connectivity.insert(connectivity.end(), point_indices.begin(), point_indices.end());
    offsets.push_back(static_cast<std::int64_t>(connectivity.size()));
    types.push_back(static_cast<std::uint8_t>(type));
  }

  void
  write_vtu(const std::string &filename, const VtuGrid &grid, const VtuCompression compression)
  {
    check_grid(grid, filename);

    std::ofstream out(filename, std::ios::binary);
    AssertThrow(out.is_open(),
                ExcMessage("Cannot create the VTU file '" + filename +
                           "'; check that the output directory exists and is writable."));

    out << "<?xml version=\"1.0\"?>\n"
        << "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\""
        << (little_endian() ? "LittleEndian" : "BigEndian") << "\" header_type=\"UInt64\""
        << (compression == VtuCompression::zlib ? " compressor=\"vtkZLibDataCompressor\"" : "") << ">\n"
        << "  <UnstructuredGrid>\n"
        << "    <Piece NumberOfPoints=\"" << grid.n_points() << "\" NumberOfCells=\"" << grid.n_cells() << "\">\n";

    const std::string indent = "        ";
    out << "      <PointData>\n";
    for (const VtuField &field : grid.point_data)
      write_field(out, field, indent, compression, filename);
    out << "      </PointData>\n";
    out << "      <CellData>\n";
    for (const VtuField &field : grid.cell_data)
      write_field(out, field, indent, compression, filename);
    out << "      </CellData>\n";

    out << "      <Points>\n";
    write_data_array(out, "Points", 3, grid.points, indent, compression, filename);
    out << "      </Points>\n";
    out << "      <Cells>\n";
    write_data_array(out, "connectivity", 1, grid.connectivity, indent, compression, filename);
    write_data_array(out, "offsets", 1, grid.offsets, indent, compression, filename);
    write_data_array(out, "types", 1, grid.types, indent, compression, filename);
    out << "      </Cells>\n";
    out << "    </Piece>\n"
        << "  </UnstructuredGrid>\n"
        << "</VTKFile>\n";

    out.close();
    AssertThrow(!out.fail(), ExcMessage("Writing the VTU file '" + filename + "' failed; check free disk space."));
  }

  PvdCollection::PvdCollection(const std::string &pvd_filename)
    : pvd_filename(pvd_filename)
  {}

  void
  PvdCollection::add(const double time, const std::string &data_file)
  {
    datasets.emplace_back(time, data_file);
    write();
  }

  void
  PvdCollection::set(const double time, const std::string &data_file)
  {
    datasets.erase(std::remove_if(datasets.begin(), datasets.end(),
                                  [&](const auto &entry) { return entry.second == data_file; }),
                   datasets.end());
    const auto at = std::upper_bound(datasets.begin(), datasets.end(), time,
                                     [](const double t, const auto &entry) { return t < entry.first; });
    datasets.emplace(at, time, data_file);
    write();
  }

  void
  PvdCollection::write() const
  {
    // Write beside the target and rename: the rename replaces the old
    // collection in one step, so a crash never leaves a truncated .pvd.
    const std::string temporary = pvd_filename + ".tmp";
    {
      std::ofstream out(temporary);
      AssertThrow(out.is_open(),
                  ExcMessage("Cannot create the ParaView collection '" + temporary +
                             "'; check that the output directory exists and is writable."));
      out << "<?xml version=\"1.0\"?>\n"
          << "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\""
          << (little_endian() ? "LittleEndian" : "BigEndian") << "\">\n"
          << "  <Collection>\n";
      for (const auto &[time, file] : datasets)
        out << "    <DataSet timestep=\"" << to_exact_string(time) << "\" group=\"\" part=\"0\" file=\""
            << xml_escape(file) << "\"/>\n";
      out << "  </Collection>\n"
          << "</VTKFile>\n";
      out.close();
      AssertThrow(!out.fail(),
                  ExcMessage("Writing the ParaView collection '" + temporary + "' failed; check free disk space."));
    }
    std::error_code error;
    std::filesystem::rename(temporary, pvd_filename, error);
    AssertThrow(!error,
                ExcMessage("Cannot replace the ParaView collection '" + pvd_filename + "' by '" + temporary +
                           "': " + error.message() + "; check the permissions of the output directory."));
  }
} // namespace DEM
