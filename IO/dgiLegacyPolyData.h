// A reader of legacy VTK (.vtk) POLYDATA files for what closed planar contours need: the points,
// the cells (VERTICES, LINES, POLYGONS, TRIANGLE_STRIPS) and the cell-data arrays. Written for
// dgi::ReadContourSections instead of VTK's vtkPolyDataReader, which crashes on malformed files.
#ifndef dgiLegacyPolyData_h
#define dgiLegacyPolyData_h

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace dgi
{

/** A cell block as offsets into a connectivity list (VTK 9's layout): cell c holds the point ids
 * Connectivity[Offsets[c]] .. Connectivity[Offsets[c + 1] - 1]. Offsets is empty or starts with 0
 * and ends with Connectivity.size(). */
struct LegacyCells
{
  std::vector<std::int64_t> Offsets;
  std::vector<std::int64_t> Connectivity;
  std::size_t
  Count() const
  {
    return Offsets.empty() ? 0 : Offsets.size() - 1;
  }
};

/** A cell-data array: its name, component count and component 0 of each tuple (all that the
 * contour reader uses). Numeric is false for string arrays (no values kept). */
struct LegacyArray
{
  std::string         Name;
  std::size_t         Components = 1;
  bool                Numeric = true;
  std::vector<double> Values;
};

struct LegacyPolyData
{
  std::vector<std::array<double, 3>> Points;
  LegacyCells                        Vertices, Lines, Polygons, Strips;
  /** The cell-data arrays as VTK's reader keeps them: the first array of each attribute kind
   * (SCALARS or COLOR_SCALARS, VECTORS, NORMALS, TEXTURE_COORDINATES, TENSORS, GLOBAL_IDS,
   * PEDIGREE_IDS, EDGE_FLAGS) and every FIELD array, an array replacing an earlier one of its
   * name. Point data and the dataset's field data are read and left out. */
  std::vector<LegacyArray> CellData;
};

/** Parses a legacy VTK file's text (`name` is used in messages): "# vtk DataFile Version n.m",
 * a title, ASCII or BINARY (big-endian), DATASET POLYDATA; then POINTS (any numeric type), the
 * four cell blocks in the layout before 5.0 ("n size" and per cell its point count and ids) or
 * that of 5.1 (OFFSETS and CONNECTIVITY arrays of any integer type), FIELD blocks, POINT_DATA
 * and CELL_DATA with their attributes, and METADATA after an array. Keywords and type names are
 * matched whole, ignoring case. Throws InputError, one line naming `name` and the problem, for
 * anything malformed: a count larger than the rest of the file can hold is refused before
 * anything is allocated for it. */
LegacyPolyData
ParseLegacyPolyData(const std::string & text, const std::string & name);

/** Reads the file at `path` and parses it (ParseLegacyPolyData); InputError if it cannot be read. */
LegacyPolyData
ReadLegacyPolyData(const std::string & path);

} // namespace dgi

#endif
