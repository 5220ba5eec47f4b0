/**
 * @file vtu_writer.h
 * A small writer of VTK XML UnstructuredGrid files (.vtu) and ParaView
 * collections (.pvd), without any external library.
 *
 * Data arrays are written "binary" inline (`header_type="UInt64"`), zlib-compressed
 * by default in VTK's vtkZLibDataCompressor layout (blocks of 32 KiB, zlib level 1:
 * a 2D particle frame shrinks to about half), or uncompressed: the base64 encoding
 * of a UInt64 byte count followed by the raw little/big-endian bytes (the file's
 * byte_order).  ParaView and VTK >= 6 read both.
 */
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace DEM
{
  /** VTK cell types used by the particle, bond and crack output. */
  enum class VtkCellType : std::uint8_t
  {
    vertex  = 1, ///< VTK_VERTEX, one point
    line    = 3, ///< VTK_LINE, two points
    polygon = 7  ///< VTK_POLYGON, n points in order around the boundary
  };

  /**
   * One point-data or cell-data array: @p n_components values per point (or
   * cell), stored tuple after tuple.  Float64 for physical quantities, Int64
   * for ids, indices and status flags.
   */
  struct VtuField
  {
    std::string  name;             ///< array name shown in ParaView
    unsigned int n_components = 1; ///< 1 scalar, 3 vector, 9 tensor (row-major)
    std::variant<std::vector<double>, std::vector<std::int64_t>> values;

    /** Number of values divided by the number of components. */
    std::size_t
    n_tuples() const;
  };

  /**
   * An unstructured grid in VTK's own layout: points (always 3 coordinates),
   * cells as connectivity plus end offsets plus cell types, and data fields.
   */
  struct VtuGrid
  {
    std::vector<double>       points;       ///< x0 y0 z0 x1 y1 z1 ..., m
    std::vector<std::int64_t> connectivity; ///< point indices of all cells, cell after cell
    std::vector<std::int64_t> offsets;      ///< end of each cell in connectivity
    std::vector<std::uint8_t> types;        ///< VtkCellType of each cell
    std::vector<VtuField>     point_data;   ///< each with n_points() tuples
    std::vector<VtuField>     cell_data;    ///< each with n_cells() tuples

    std::size_t
    n_points() const
    {
      return points.size() / 3;
    }
    std::size_t
    n_cells() const
    {
      return types.size();
    }

    /** Append a point; returns its index. */
    std::int64_t
    add_point(const double x, const double y, const double z);

    /** Append a cell made of the given point indices. */
    void
    add_cell(const VtkCellType type, const std::vector<std::int64_t> &point_indices);
  };

  /** How write_vtu() stores the data arrays. */
  enum class VtuCompression
  {
    none, ///< raw bytes, base64
    zlib  ///< vtkZLibDataCompressor blocks, base64
  };

  /**
   * Write @p grid to @p filename (.vtu).  Throws dealii::ExcMessage if the
   * grid is inconsistent (a field of the wrong length, a cell referring to a
   * missing point) or the file cannot be written.
   */
  void
  write_vtu(const std::string &filename, const VtuGrid &grid, const VtuCompression compression = VtuCompression::zlib);

  /**
   * A ParaView collection (.pvd) listing one data file per output time.  The
   * .pvd is rewritten completely (to a temporary file, then renamed) each time
   * an entry is added, so an interrupted run leaves a valid collection of the
   * steps written so far.
   */
  class PvdCollection
  {
  public:
    /** @param[in] pvd_filename path of the .pvd file; nothing is written yet. */
    explicit PvdCollection(const std::string &pvd_filename);

    /**
     * Add a data file and rewrite the .pvd.
     * @param[in] time      simulation time of the data, s
     * @param[in] data_file path of the data file relative to the .pvd's directory
     */
    void
    add(const double time, const std::string &data_file);
    /** Add @p data_file at @p time in time order (after entries of the same time),
     *  replacing an entry of the same file, and rewrite the .pvd. */
    void
    set(const double time, const std::string &data_file);

    const std::string &
    filename() const
    {
      return pvd_filename;
    }

    /** (time, data file) in the order added. */
    const std::vector<std::pair<double, std::string>> &
    entries() const
    {
      return datasets;
    }

  private:
    void
    write() const;

    std::string                                 pvd_filename;
    std::vector<std::pair<double, std::string>> datasets;
  };

  namespace internal
  {
    /** Standard base64 (RFC 4648, with '=' padding) of @p n_bytes bytes. */
    std::string
    base64_encode(const void *data, const std::size_t n_bytes);
  } // namespace internal
} // namespace DEM
