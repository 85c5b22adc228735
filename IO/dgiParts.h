// The two optional parts of the I/O library, loaded on first use: VTK (model files, .vtp contour
// files, contour tracing) and GDCM (DICOM image series and images). Both take about 80 ms and
// 30 MB of a process's start-up when linked (doc/performance.md, "Start-up"), and a run that
// reads and writes label maps needs neither. The tools load each part from a shared module
// beside them (dlopen or LoadLibrary); the Python module links both in and provides them.
//
// The functions of a part throw nothing: each returns an empty string on success and the
// message of the InputError it met otherwise, so that no exception crosses the module's border.
#ifndef dgiParts_h
#define dgiParts_h

#include "dgiDicomSeries.h"
#include "dgiLegacyPolyData.h"
#include "itkMarchingTetrahedra.h"

#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace dgi
{

/** What the contour reader takes from a VTK XML polydata file: its points, its line cells (the
 * first line is cell FirstLine of VTK's cell order: vertices, then lines) and its cell-data
 * arrays (component 0 of each tuple). */
struct XMLPolyLines
{
  std::vector<std::array<double, 3>> Points;
  LegacyCells                        Lines;
  std::size_t                        FirstLine = 0;
  std::vector<LegacyArray>           CellData;
};

/** A closed contour in a plane's pixel coordinates (i, j), the closing point not repeated. */
using PixelContour = std::vector<std::array<double, 2>>;

/** Raised when a part's layout changes; a module of another build is refused. */
constexpr unsigned PartsInterfaceVersion = 1;

/** The model file formats, by extension: .vtk (legacy, binary), .vtp (XML), .stl, .obj, .ply. */
enum class ModelFormat
{
  Legacy,
  XML,
  STL,
  OBJ,
  PLY
};

struct VtkPart
{
  unsigned Version;
  /** Writes the meshes to `file` in `format`, with point normals; with `labels` (one per
   * mesh), a cell array "Label". */
  std::string (*WriteModel)(const std::vector<const TriangleMesh *> & meshes,
                            const std::vector<long long> *            labels,
                            ModelFormat                               format,
                            const std::string &                       file);
  /** Reads a VTK XML polydata (.vtp) file's points, lines and label array. */
  std::string (*ReadXMLPolyLines)(const std::string & path, XMLPolyLines & lines);
  /** The closed contours of the zero level of `samples` (width x height, row by row, positive
   * inside; outside the grid counts as outside), with VTK's flying edges. */
  std::string (*TraceZeroLevel)(const std::vector<float> &  samples,
                                std::size_t                 width,
                                std::size_t                 height,
                                std::vector<PixelContour> & contours);
};

struct DicomPart
{
  unsigned Version;
  /** Reads the geometry of the series in `folder` (ReadDicomSeries). Loading the part also
   * registers ITK's GDCM image IO, so that single DICOM images can be read as images. */
  std::string (*ReadSeries)(const std::string & folder, const std::string & wanted, DicomSeries & series);
};

/** The VTK part, loaded on the first call; `purpose` ("writing the surface", ...) names what
 * needs it in the InputError thrown when it cannot be loaded. */
const VtkPart &
LoadVtkPart(const std::string & purpose);

/** The GDCM part, as LoadVtkPart. */
const DicomPart &
LoadDicomPart(const std::string & purpose);

/** Makes parts linked into the program the ones returned (the Python module); either may be
 * null. */
void
ProvideParts(const VtkPart * vtk, const DicomPart * dicom);

/** Throws InputError(message) unless it is empty: a part's result. */
void
ThrowPartError(const std::string & message);

} // namespace dgi

/** The parts' entry points, exported by their modules (and defined where a program links them
 * in). */
extern "C" const void *
dgiVtkPart();
extern "C" const void *
dgiDicomPart();

#endif
