// Surfaces for VTK and Slicer users: model files (.vtk, .vtp, .stl, .obj, .ply) written
// through VTK's writers (the VTK part, dgiParts.h) in LPS coordinates with the coordinate-system
// header Slicer reads ("SPACE=LPS"), with point normals.
#ifndef dgiSurfaceIO_h
#define dgiSurfaceIO_h

#include "itkMarchingTetrahedra.h"

#include <string>
#include <vector>

namespace dgi
{

/** True for the model extensions we write: .vtk, .vtp, .stl, .obj, .ply (any case). */
bool
IsModelFile(const std::string & path);

/** Writes the mesh by extension, atomically (no partial file on error). Throws InputError. */
void
WriteSurface(const dgi::TriangleMesh & mesh, const std::string & path);

/** True for the model formats that hold cell arrays, and so several labels in one file (.vtk,
 * .vtp). */
bool
ModelFileHoldsLabels(const std::string & path);

/** Writes every label's mesh into one model file, atomically: their triangles appended in
 * order, with the cell array "Label" (int, or long long for labels beyond int) giving each
 * triangle's label; each label's surface stays closed (the meshes share no points). Several
 * labels need a format with cell data (.vtk, .vtp): other formats throw InputError, as do
 * write errors. */
void
WriteLabelledSurfaces(const std::vector<dgi::TriangleMesh> & meshes,
                      const std::vector<long long> &         labels,
                      const std::string &                    path);

/** The file name for label `label` of a multi-label run: "name.ext" becomes
 * "name-label<label>.ext" (".vtk.gz"-style double extensions are not used by these formats). */
std::string
LabelSurfacePath(const std::string & path, long long label);

} // namespace dgi

#endif
