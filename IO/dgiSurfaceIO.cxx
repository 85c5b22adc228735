#include "dgiSurfaceIO.h"

#include "dgiImageIO.h"

#include <vtkCellArray.h>
#include <vtkFloatArray.h>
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

void
WriteSurface(const dgi::TriangleMesh & mesh, const std::string & path)
{
  if (!IsModelFile(path))
  {
    throw InputError("surface " + path + " has an unsupported extension; use .vtk, .vtp, .stl, .obj or .ply");
  }
  const auto        polyData = ToPolyData(mesh);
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

} // namespace dgi
