#include "dgiSurfaceIO.h"

#include "dgiImageIO.h"

#include <vtkAppendPolyData.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkFloatArray.h>
#include <vtkIntArray.h>
#include <vtkLongLongArray.h>
#include <vtkOBJWriter.h>
#include <vtkPLYWriter.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataNormals.h>
#include <vtkPolyDataWriter.h>
#include <vtkSTLWriter.h>
#include <vtkXMLPolyDataWriter.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <limits>
#include <stdexcept>

namespace dgi
{
namespace
{
std::string
Extension(const std::string & path)
{
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(
    ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}
} // namespace

vtkSmartPointer<vtkPolyData>
ToPolyData(const dgi::TriangleMesh & mesh)
{
  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(static_cast<vtkIdType>(mesh.Points.size()));
  for (std::size_t i = 0; i < mesh.Points.size(); ++i)
  {
    points->SetPoint(static_cast<vtkIdType>(i), mesh.Points[i].data());
  }
  auto polys = vtkSmartPointer<vtkCellArray>::New();
  polys->AllocateExact(static_cast<vtkIdType>(mesh.Triangles.size()),
                       static_cast<vtkIdType>(3 * mesh.Triangles.size()));
  for (const auto & t : mesh.Triangles)
  {
    const vtkIdType ids[3] = { t[0], t[1], t[2] };
    polys->InsertNextCell(3, ids);
  }
  auto polyData = vtkSmartPointer<vtkPolyData>::New();
  polyData->SetPoints(points);
  polyData->SetPolys(polys);
  // Point normals for shading; the triangles are already oriented outwards.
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

bool
IsModelFile(const std::string & path)
{
  const std::string ext = Extension(path);
  return ext == ".vtk" || ext == ".vtp" || ext == ".stl" || ext == ".obj" || ext == ".ply";
}

std::string
LabelSurfacePath(const std::string & path, long long label)
{
  const std::filesystem::path p(path);
  return (p.parent_path() / (p.stem().string() + "-label" + std::to_string(label) + p.extension().string())).string();
}

bool
ModelFileHoldsLabels(const std::string & path)
{
  const std::string ext = Extension(path);
  return ext == ".vtk" || ext == ".vtp";
}

vtkSmartPointer<vtkPolyData>
ToLabelledPolyData(const std::vector<dgi::TriangleMesh> & meshes, const std::vector<long long> & labels)
{
  if (meshes.size() != labels.size())
  {
    throw std::invalid_argument("ToLabelledPolyData: one label per mesh");
  }
  const bool fitsInt = std::all_of(labels.begin(), labels.end(), [](long long l) {
    return l >= std::numeric_limits<int>::min() && l <= std::numeric_limits<int>::max();
  });
  auto       append = vtkSmartPointer<vtkAppendPolyData>::New();
  for (std::size_t m = 0; m < meshes.size(); ++m)
  {
    auto                          piece = ToPolyData(meshes[m]);
    const vtkIdType               cells = piece->GetNumberOfCells();
    vtkSmartPointer<vtkDataArray> label;
    if (fitsInt)
    {
      auto a = vtkSmartPointer<vtkIntArray>::New();
      a->SetNumberOfValues(cells);
      a->Fill(static_cast<double>(labels[m]));
      label = a;
    }
    else
    {
      auto a = vtkSmartPointer<vtkLongLongArray>::New();
      a->SetNumberOfValues(cells);
      for (vtkIdType c = 0; c < cells; ++c)
      {
        a->SetValue(c, labels[m]);
      }
      label = a;
    }
    label->SetName("Label");
    piece->GetCellData()->AddArray(label);
    append->AddInputData(piece);
  }
  auto result = vtkSmartPointer<vtkPolyData>::New();
  if (!meshes.empty())
  {
    append->Update();
    result->ShallowCopy(append->GetOutput());
  }
  return result;
}

namespace
{
/** Writes polydata by the file's extension, atomically. */
void
WritePolyData(vtkPolyData * polyData, const std::string & path)
{
  if (!IsModelFile(path))
  {
    throw InputError("surface " + path + " has an unsupported extension; use .vtk, .vtp, .stl, .obj or .ply");
  }
  const std::string ext = Extension(path);
  WriteAtomically(path, [&](const std::string & file) {
    int ok = 1;
    if (ext == ".vtk")
    {
      auto w = vtkSmartPointer<vtkPolyDataWriter>::New();
      w->SetFileName(file.c_str());
      w->SetInputData(polyData);
      w->SetHeader("DiscGuidedInterpolation surface SPACE=LPS"); // Slicer reads the coordinate system here
      w->SetFileTypeToBinary();
      ok = w->Write();
    }
    else if (ext == ".vtp")
    {
      auto w = vtkSmartPointer<vtkXMLPolyDataWriter>::New();
      w->SetFileName(file.c_str());
      w->SetInputData(polyData);
      // zlib's fastest level: a mesh of a 189-label atlas (55 MB) took a sixth of the whole run
      // at VTK's default level 5, for files about a tenth smaller.
      w->SetCompressionLevel(1);
      ok = w->Write();
    }
    else if (ext == ".stl")
    {
      auto w = vtkSmartPointer<vtkSTLWriter>::New();
      w->SetFileName(file.c_str());
      w->SetInputData(polyData);
      w->SetHeader("SPACE=LPS");
      w->SetFileTypeToBinary();
      ok = w->Write();
    }
    else if (ext == ".obj")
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
  });
}
} // namespace

void
WriteSurface(const dgi::TriangleMesh & mesh, const std::string & path)
{
  WritePolyData(ToPolyData(mesh), path);
}

void
WriteLabelledSurfaces(const std::vector<dgi::TriangleMesh> & meshes,
                      const std::vector<long long> &         labels,
                      const std::string &                    path)
{
  if (meshes.size() > 1 && !ModelFileHoldsLabels(path))
  {
    throw InputError("surface " + path + ": this format cannot tell the " + std::to_string(meshes.size()) +
                     " labels' surfaces apart (it has no cell data); use .vtk or .vtp, which hold them in one "
                     "file with a cell array Label, or --surface-per-label for one file per label");
  }
  WritePolyData(ToLabelledPolyData(meshes, labels), path);
}

} // namespace dgi
