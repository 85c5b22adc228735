// Surfaces for VTK and Slicer users: an dgi::TriangleMesh as vtkPolyData, and model files
// (.vtk, .vtp, .stl, .obj, .ply) written through VTK's writers in LPS coordinates with the
// coordinate-system header Slicer reads ("SPACE=LPS").
#ifndef dgiSurfaceIO_h
#define dgiSurfaceIO_h

#include "itkMarchingTetrahedra.h"

#include <vtkSmartPointer.h>

#include <string>

class vtkPolyData;

namespace dgi
{

/** The mesh as vtkPolyData: points (physical LPS mm) and triangles, with point normals. */
vtkSmartPointer<vtkPolyData>
ToPolyData(const dgi::TriangleMesh & mesh);

/** True for the model extensions we write: .vtk, .vtp, .stl, .obj, .ply (any case). */
bool
IsModelFile(const std::string & path);

/** Writes the mesh by extension, atomically (no partial file on error). Throws InputError. */
void
WriteSurface(const dgi::TriangleMesh & mesh, const std::string & path);

/** The file name for label `label` of a multi-label run: "name.ext" becomes
 * "name-label<label>.ext" (".vtk.gz"-style double extensions are not used by these formats). */
std::string
LabelSurfacePath(const std::string & path, long long label);

} // namespace dgi

#endif
