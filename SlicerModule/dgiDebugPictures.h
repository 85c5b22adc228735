// Pictures of what the disc-guided interpolation saw: a pair of neighbouring sections, their
// maximal discs, the disc correspondences and the point-correspondence field (like the paper's
// figures 3-6). Written by the command line's --debug-dir.
#ifndef dgiDebugPictures_h
#define dgiDebugPictures_h

#include "itkDiscCorrespondence.h"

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
WriteCorrespondencePictures(const std::string & folder, const std::vector<itk::CrossSection> & sections,
                            const std::vector<itk::PairCorrespondence> & pairs, std::size_t maximum = 12);

} // namespace dgi

#endif
