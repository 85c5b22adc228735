// The VTK part of the I/O library (dgiParts.h): model files written with VTK's writers, .vtp
// contour files read with VTK's XML reader, and contours traced with VTK's flying edges. Built
// as the module DiscGuidedInterpolationVTK that the tools load on first use, and linked into the
// Python module.
#include "dgiInputError.h"
#include "dgiParts.h"
#include "dgiPartExport.h"

#include <vtkAbstractArray.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkFloatArray.h>
#include <vtkFlyingEdges2D.h>
#include <vtkIdList.h>
#include <vtkImageData.h>
#include <vtkIntArray.h>
#include <vtkLongLongArray.h>
#include <vtkNew.h>
#include <vtkOBJWriter.h>
#include <vtkObject.h>
#include <vtkPLYWriter.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataNormals.h>
#include <vtkPolyDataWriter.h>
#include <vtkSTLWriter.h>
#include <vtkSmartPointer.h>
#include <vtkTypeInt32Array.h>
#include <vtkTypeInt64Array.h>
#include <vtkStripper.h>
#include <vtkXMLDataElement.h>
#include <vtkXMLDataParser.h>
#include <vtkXMLPolyDataReader.h>
#include <vtkXMLPolyDataWriter.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <set>
#include <stdexcept>

namespace dgi
{
namespace
{
/** The cell array of triangles, corner ids offset by each mesh's first point, in TArray's ids
 * (VTK's 32-bit cell storage where the ids fit: half the bytes to write and compress). */
template <typename TArray>
vtkSmartPointer<vtkCellArray>
TriangleCells(const std::vector<const TriangleMesh *> & meshes, std::size_t nTriangles)
{
  using Id = typename TArray::ValueType;
  auto offsets = vtkSmartPointer<TArray>::New();
  auto connectivity = vtkSmartPointer<TArray>::New();
  offsets->SetNumberOfValues(static_cast<vtkIdType>(nTriangles + 1));
  connectivity->SetNumberOfValues(static_cast<vtkIdType>(3 * nTriangles));
  Id *        offset = offsets->GetPointer(0);
  Id *        corner = connectivity->GetPointer(0);
  std::size_t firstPoint = 0, t = 0;
  for (const auto * mesh : meshes)
  {
    for (const auto & triangle : mesh->Triangles)
    {
      offset[t] = static_cast<Id>(3 * t);
      for (int q = 0; q < 3; ++q)
      {
        corner[3 * t + q] = static_cast<Id>(firstPoint + triangle[q]);
      }
      ++t;
    }
    firstPoint += mesh->Points.size();
  }
  offset[nTriangles] = static_cast<Id>(3 * nTriangles);
  auto cells = vtkSmartPointer<vtkCellArray>::New();
  cells->SetData(offsets, connectivity);
  return cells;
}

/** The meshes as one vtkPolyData: their points (physical LPS mm) and triangles one mesh after
 * the other, with point normals. */
vtkSmartPointer<vtkPolyData>
ToPolyData(const std::vector<const TriangleMesh *> & meshes)
{
  std::size_t nPoints = 0, nTriangles = 0;
  for (const auto * mesh : meshes)
  {
    nPoints += mesh->Points.size();
    nTriangles += mesh->Triangles.size();
  }
  auto coordinates = vtkSmartPointer<vtkDoubleArray>::New();
  coordinates->SetNumberOfComponents(3);
  coordinates->SetNumberOfTuples(static_cast<vtkIdType>(nPoints));
  double * xyz = coordinates->GetPointer(0);
  for (const auto * mesh : meshes)
  {
    for (const auto & p : mesh->Points)
    {
      xyz = std::copy(p.begin(), p.end(), xyz);
    }
  }
  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetData(coordinates);
  const bool small = nPoints < static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()) &&
                     3 * nTriangles < static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max());
  auto polyData = vtkSmartPointer<vtkPolyData>::New();
  polyData->SetPoints(points);
  polyData->SetPolys(small ? TriangleCells<vtkTypeInt32Array>(meshes, nTriangles)
                           : TriangleCells<vtkTypeInt64Array>(meshes, nTriangles));
  // Point normals for shading; the triangles are already oriented outwards. The meshes share no
  // points, so each point's normal is that of its own mesh.
  auto normals = vtkSmartPointer<vtkPolyDataNormals>::New();
  normals->SetInputData(polyData);
  normals->ComputePointNormalsOn();
  normals->ComputeCellNormalsOff();
  normals->SplittingOff();
  normals->ConsistencyOff();
  normals->AutoOrientNormalsOff();
  normals->Update();
  auto result = vtkSmartPointer<vtkPolyData>::New();
  result->ShallowCopy(normals->GetOutput());
  return result;
}

/** Each triangle's label, mesh after mesh, as a TArray. */
template <typename TArray>
vtkSmartPointer<vtkDataArray>
LabelArray(const std::vector<const TriangleMesh *> & meshes, const std::vector<long long> & labels)
{
  std::size_t nTriangles = 0;
  for (const auto * mesh : meshes)
  {
    nTriangles += mesh->Triangles.size();
  }
  auto array = vtkSmartPointer<TArray>::New();
  array->SetNumberOfValues(static_cast<vtkIdType>(nTriangles));
  auto * value = array->GetPointer(0);
  for (std::size_t m = 0; m < meshes.size(); ++m)
  {
    value = std::fill_n(value, meshes[m]->Triangles.size(), static_cast<typename TArray::ValueType>(labels[m]));
  }
  return array;
}

/** The meshes as one vtkPolyData (their triangles appended in order, point normals) with the
 * cell array "Label" (int, or long long for labels beyond int) giving each triangle's label.
 * Each label's surface stays closed: the meshes share no points. */
vtkSmartPointer<vtkPolyData>
ToLabelledPolyData(const std::vector<const TriangleMesh *> & meshes, const std::vector<long long> & labels)
{
  if (meshes.size() != labels.size())
  {
    throw std::invalid_argument("ToLabelledPolyData: one label per mesh");
  }
  if (meshes.empty())
  {
    return vtkSmartPointer<vtkPolyData>::New();
  }
  const bool                    fitsInt = std::all_of(labels.begin(), labels.end(), [](long long l) {
    return l >= std::numeric_limits<int>::min() && l <= std::numeric_limits<int>::max();
  });
  auto                          result = ToPolyData(meshes);
  vtkSmartPointer<vtkDataArray> label =
    fitsInt ? LabelArray<vtkIntArray>(meshes, labels) : LabelArray<vtkLongLongArray>(meshes, labels);
  label->SetName("Label");
  result->GetCellData()->AddArray(label);
  return result;
}

/** Writes polydata to `file` in `format`; InputError if VTK could not. */
void
WritePolyData(vtkPolyData * polyData, ModelFormat format, const std::string & file)
{
  int ok = 1;
  if (format == ModelFormat::Legacy)
  {
    auto w = vtkSmartPointer<vtkPolyDataWriter>::New();
    w->SetFileName(file.c_str());
    w->SetInputData(polyData);
    w->SetHeader("DiscGuidedInterpolation surface SPACE=LPS"); // Slicer reads the coordinate system here
    w->SetFileTypeToBinary();
    ok = w->Write();
  }
  else if (format == ModelFormat::XML)
  {
    auto w = vtkSmartPointer<vtkXMLPolyDataWriter>::New();
    w->SetFileName(file.c_str());
    w->SetInputData(polyData);
    // zlib's fastest level: a mesh of a 189-label atlas (55 MB) took a sixth of the whole run
    // at VTK's default level 5, for files about a tenth smaller.
    w->SetCompressionLevel(1);
    // The appended data raw, not in base64: a quarter smaller, and no encoding pass.
    w->EncodeAppendedDataOff();
    ok = w->Write();
  }
  else if (format == ModelFormat::STL)
  {
    auto w = vtkSmartPointer<vtkSTLWriter>::New();
    w->SetFileName(file.c_str());
    w->SetInputData(polyData);
    w->SetHeader("SPACE=LPS");
    w->SetFileTypeToBinary();
    ok = w->Write();
  }
  else if (format == ModelFormat::OBJ)
  {
    auto w = vtkSmartPointer<vtkOBJWriter>::New();
    w->SetFileName(file.c_str());
    w->SetInputData(polyData);
    ok = w->Write();
  }
  else
  {
    auto w = vtkSmartPointer<vtkPLYWriter>::New();
    w->SetFileName(file.c_str());
    w->SetInputData(polyData);
    w->AddComment("SPACE=LPS");
    w->SetFileTypeToBinary();
    ok = w->Write();
  }
  std::error_code ec;
  if (!ok || !std::filesystem::exists(file, ec))
  {
    throw InputError("VTK could not write the surface");
  }
}

/** VTK 9.1's XML reader crashes (a null dereference in vtkXMLPolyDataReader::ReadArrayForCells,
 * a fuzzing find) on a piece whose CellData or cell block (Lines, ...) holds two arrays of one
 * name. This parses the file's XML structure with VTK's parser (as the reader does first; the
 * array data are not decoded) and throws InputError on an element holding two DataArray (or
 * Array) elements of one Name. A file the parser refuses is left to the reader, which refuses it
 * too. */
void
CheckXMLArrayNames(const std::string & path)
{
  vtkNew<vtkXMLDataParser> parser;
  parser->SetFileName(path.c_str());
  if (!parser->Parse() || !parser->GetRootElement())
  {
    return;
  }
  std::vector<vtkXMLDataElement *> pending{ parser->GetRootElement() }; // no recursion: any depth
  while (!pending.empty())
  {
    vtkXMLDataElement * element = pending.back();
    pending.pop_back();
    std::set<std::string> names;
    for (int k = 0; k < element->GetNumberOfNestedElements(); ++k)
    {
      vtkXMLDataElement * child = element->GetNestedElement(k);
      if (!child)
      {
        continue;
      }
      pending.push_back(child);
      const char * kind = child->GetName();
      const char * name = child->GetAttribute("Name");
      if (kind && name && (std::string(kind) == "DataArray" || std::string(kind) == "Array") &&
          !names.insert(name).second)
      {
        std::string shown;
        for (const char * c = name; *c && shown.size() < 40; ++c)
        {
          shown += (*c >= 32 && *c < 127 && *c != '"') ? *c : '?';
        }
        throw InputError(path + ": its <" + std::string(element->GetName() ? element->GetName() : "?") +
                         "> element holds two arrays named \"" + shown + "\"");
      }
    }
  }
}

void
ReadXMLPolyLinesInto(const std::string & path, XMLPolyLines & lines)
{
  vtkSmartPointer<vtkPolyData> polydata;
  {
    // VTK reports a bad file through its own log, not std::cerr: silence it while reading
    // (the caller's error says what is wrong; the caller also captures the console).
    const int display = vtkObject::GetGlobalWarningDisplay();
    vtkObject::GlobalWarningDisplayOff();
    struct Restore
    {
      int Display;
      ~Restore() { vtkObject::SetGlobalWarningDisplay(Display); }
    } restore{ display };
    CheckXMLArrayNames(path); // before VTK's reader, which would crash on what it refuses
    vtkNew<vtkXMLPolyDataReader> reader;
    reader->SetFileName(path.c_str());
    reader->Update();
    if (reader->GetErrorCode() == 0)
    {
      polydata = reader->GetOutput();
    }
  }
  if (!polydata || !polydata->GetLines())
  {
    return;
  }
  for (vtkIdType k = 0; k < polydata->GetNumberOfPoints(); ++k)
  {
    double p[3];
    polydata->GetPoint(k, p);
    lines.Points.push_back({ p[0], p[1], p[2] });
  }
  vtkNew<vtkIdList> ids;
  vtkCellArray *    cells = polydata->GetLines();
  lines.Lines.Offsets.push_back(0);
  cells->InitTraversal();
  while (cells->GetNextCell(ids))
  {
    for (vtkIdType k = 0; k < ids->GetNumberOfIds(); ++k)
    {
      lines.Lines.Connectivity.push_back(ids->GetId(k));
    }
    lines.Lines.Offsets.push_back(static_cast<std::int64_t>(lines.Lines.Connectivity.size()));
  }
  lines.FirstLine = static_cast<std::size_t>(polydata->GetNumberOfVerts());
  vtkCellData * cellData = polydata->GetCellData();
  for (int k = 0; k < cellData->GetNumberOfArrays(); ++k)
  {
    vtkAbstractArray * abstract = cellData->GetAbstractArray(k);
    LegacyArray        a;
    a.Name = abstract && abstract->GetName() ? abstract->GetName() : "";
    vtkDataArray * array = cellData->GetArray(k);
    a.Numeric = array != nullptr;
    if (array)
    {
      a.Components = static_cast<std::size_t>(array->GetNumberOfComponents());
      for (vtkIdType t = 0; t < array->GetNumberOfTuples(); ++t)
      {
        a.Values.push_back(array->GetComponent(t, 0));
      }
    }
    lines.CellData.push_back(std::move(a));
  }
}

std::string
WriteModel(const std::vector<const TriangleMesh *> & meshes,
           const std::vector<long long> *            labels,
           ModelFormat                               format,
           const std::string &                       file)
{
  return PartError([&] {
    if (labels)
    {
      WritePolyData(ToLabelledPolyData(meshes, *labels), format, file);
    }
    else if (meshes.size() != 1)
    {
      throw std::invalid_argument("a surface file without labels holds one mesh");
    }
    else
    {
      WritePolyData(ToPolyData({ meshes[0] }), format, file);
    }
  });
}

std::string
ReadXMLPolyLines(const std::string & path, XMLPolyLines & lines)
{
  return PartError([&] {
    lines = XMLPolyLines();
    ReadXMLPolyLinesInto(path, lines);
  });
}

/** TraceZeroLevel's work (the caller skips a plane without inside samples). */
void
TraceInto(const std::vector<float> &  samples,
          std::size_t                 width,
          std::size_t                 height,
          std::vector<PixelContour> & contours)
{
  // The samples with a ring of outside around them, pixel (i, j) at (i - 1, j - 1).
  const std::size_t    w = width + 2, h = height + 2;
  vtkNew<vtkImageData> image;
  image->SetDimensions(static_cast<int>(w), static_cast<int>(h), 1);
  image->SetOrigin(-1.0, -1.0, 0.0);
  image->SetSpacing(1.0, 1.0, 1.0);
  vtkNew<vtkFloatArray> values;
  values->SetNumberOfTuples(static_cast<vtkIdType>(w * h));
  for (std::size_t j = 0; j < h; ++j)
  {
    for (std::size_t i = 0; i < w; ++i)
    {
      const bool inside = i > 0 && j > 0 && i <= width && j <= height;
      values->SetValue(static_cast<vtkIdType>(i + j * w), inside ? samples[(i - 1) + (j - 1) * width] : -1.0f);
    }
  }
  image->GetPointData()->SetScalars(values);
  vtkNew<vtkFlyingEdges2D> edges;
  edges->SetInputData(image);
  edges->SetValue(0, 0.0);
  vtkNew<vtkStripper> stripper;
  stripper->SetInputConnection(edges->GetOutputPort());
  stripper->JoinContiguousSegmentsOn();
  stripper->Update();
  vtkPolyData *     lines = stripper->GetOutput();
  vtkCellArray *    cells = lines->GetLines();
  vtkNew<vtkIdList> ids;
  cells->InitTraversal();
  while (cells->GetNextCell(ids))
  {
    vtkIdType n = ids->GetNumberOfIds();
    if (n > 1 && ids->GetId(0) == ids->GetId(n - 1))
    {
      --n; // the loop's closing point
    }
    if (n < 3)
    {
      continue;
    }
    PixelContour contour;
    for (vtkIdType p = 0; p < n; ++p)
    {
      double x[3];
      lines->GetPoint(ids->GetId(p), x);
      contour.push_back({ x[0], x[1] });
    }
    contours.push_back(std::move(contour));
  }
}

std::string
TraceZeroLevel(const std::vector<float> &  samples,
               std::size_t                 width,
               std::size_t                 height,
               std::vector<PixelContour> & contours)
{
  return PartError([&] {
    contours.clear();
    TraceInto(samples, width, height, contours);
  });
}

const VtkPart Part{ PartsInterfaceVersion, &WriteModel, &ReadXMLPolyLines, &TraceZeroLevel };
} // namespace
} // namespace dgi

extern "C" DGI_PART_EXPORT const void *
dgiVtkPart()
{
  return &dgi::Part;
}
