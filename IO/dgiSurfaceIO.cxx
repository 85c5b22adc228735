#include "dgiSurfaceIO.h"

#include "dgiImageIO.h"
#include "dgiParts.h"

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

/** Writes the meshes by the file's extension, atomically, with the VTK part. */
void
WriteModel(const std::vector<const TriangleMesh *> & meshes,
           const std::vector<long long> *            labels,
           const std::string &                       path)
{
  const std::string ext = Extension(path);
  const auto        format = ext == ".vtk"   ? ModelFormat::Legacy
                             : ext == ".vtp" ? ModelFormat::XML
                             : ext == ".stl" ? ModelFormat::STL
                             : ext == ".obj" ? ModelFormat::OBJ
                                             : ModelFormat::PLY;
  if (!IsModelFile(path))
  {
    throw InputError("surface " + path + " has an unsupported extension; use .vtk, .vtp, .stl, .obj or .ply");
  }
  const VtkPart & vtk = LoadVtkPart("writing the surface " + path);
  WriteAtomically(path, [&](const std::string & file) {
    ThrowPartError(vtk.WriteModel(meshes, labels, format, file));
    std::error_code ec;
    if (!std::filesystem::exists(file, ec))
    {
      throw InputError("VTK could not write the surface");
    }
  });
}
} // namespace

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

void
WriteSurface(const TriangleMesh & mesh, const std::string & path)
{
  WriteModel({ &mesh }, nullptr, path);
}

void
WriteLabelledSurfaces(const std::vector<TriangleMesh> & meshes,
                      const std::vector<long long> &    labels,
                      const std::string &               path)
{
  if (meshes.size() > 1 && !ModelFileHoldsLabels(path))
  {
    throw InputError("surface " + path + ": this format cannot tell the " + std::to_string(meshes.size()) +
                     " labels' surfaces apart (it has no cell data); use .vtk or .vtp, which hold them in one "
                     "file with a cell array Label, or --surface-per-label for one file per label");
  }
  if (meshes.size() != labels.size())
  {
    throw std::invalid_argument("WriteLabelledSurfaces: one label per mesh");
  }
  std::vector<const TriangleMesh *> each;
  for (const auto & m : meshes)
  {
    each.push_back(&m);
  }
  WriteModel(each, &labels, path);
}

} // namespace dgi
