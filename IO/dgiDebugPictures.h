// Pictures of what the disc-guided interpolation saw: a pair of neighbouring sections, their
// maximal discs, the disc correspondences and the point-correspondence field (like the paper's
// figures 3-6). Written by the command line's --debug-dir.
#ifndef dgiDebugPictures_h
#define dgiDebugPictures_h

#include "itkDiscCorrespondence.h"
#include "itkMarchingTetrahedra.h"

#include <string>
#include <vector>

namespace dgi
{

/** Writes `folder`/pair-NNN.png for each pair of neighbouring sections (at most `maximum`,
 * evenly spread), and returns the files written. Colours: section A inside blue, section B
 * (projected onto A) inside red, both purple; A's internal discs cyan, external green; B's
 * internal discs yellow, external orange; disc correspondences of A white (centre -> centre +
 * vector); the point-correspondence field of A magenta arrows on a coarse grid. */
std::vector<std::string>
WriteCorrespondencePictures(const std::string &                          folder,
                            const std::vector<dgi::CrossSection> &       sections,
                            const std::vector<dgi::PairCorrespondence> & pairs,
                            std::size_t                                  maximum = 12);

/** Writes a picture of the sections and the reconstructed surface seen together from an oblique
 * direction (orthographic, `size` pixels wide): the surface in grey, shaded by its normals with
 * a z-buffer, and each section's outline (its object's boundary pixels) in a colour that runs
 * from blue (first section) to red (last), drawn over the surface where it is in front of it or
 * within a pixel of it, and dimmed behind it. VTK's renderers need a display, which a build
 * machine lacks: this small rasteriser needs none. */
void
WriteSectionsAndSurfacePicture(const std::string &                    path,
                               const std::vector<dgi::CrossSection> & sections,
                               const dgi::TriangleMesh &              surface,
                               unsigned int                           size = 800);

} // namespace dgi

#endif
