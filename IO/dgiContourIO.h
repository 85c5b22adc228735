// Closed planar contours (VTK polydata polylines, SlicerRT's planar-contour representation)
// rasterised into oriented sections.
#ifndef dgiContourIO_h
#define dgiContourIO_h

#include "itkImage.h"

#include <array>
#include <string>
#include <utility>
#include <vector>

namespace dgi
{

/** True for the names of contour files (.vtk, .vtp). */
bool
IsContourFile(const std::string & path);

/** One planar section made of closed contours: its plane (origin, in-plane unit axes U and V,
 * normal U x V) and, per contour, its label and its points in the plane's (u, v) mm. */
struct ContourSection
{
  std::array<double, 3>                           Origin{};
  std::array<double, 3>                           U{};
  std::array<double, 3>                           V{};
  std::vector<unsigned long>                      Labels;
  std::vector<std::vector<std::array<double, 2>>> Contours;
};

/** One closed planar contour before it is placed in a section: its points in millimetres (the
 * closing segment from the last to the first implied), its label, and its name in messages. */
struct PlanarContour
{
  std::vector<std::array<double, 3>> Points;
  unsigned long                      Label = 1;
  std::string                        Name;
};

/** Groups contours into sections, one per plane (within half a pixel, `spacing` mm), in the
 * order their planes first appear; within a plane each contour keeps its label (several of one
 * label: its islands and holes, by the even-odd rule). Throws InputError naming a contour that
 * is not planar, self-intersecting or degenerate; with `skipped`, leaves such contours out and
 * appends the messages there instead. */
std::vector<ContourSection>
GroupContoursIntoSections(const std::vector<PlanarContour> & contours,
                          double                             spacing,
                          std::vector<std::string> *         skipped = nullptr);

/** Reads the closed planar polylines of a VTK polydata file (.vtk legacy, by
 * dgi::ReadLegacyPolyData; .vtp XML, by VTK's reader) and groups the contours that lie in one
 * plane into one section, whatever their order in the file (sections in the order their planes
 * first appear; GroupContoursIntoSections). Several contours of one label in a plane are its islands and holes. A
 * contour's label is its cell value in the cell-data array "Label" (or "label", or the only cell-data array), else 1. A
 * contour whose ends are apart closes implicitly if they are within two pixels
 * (`spacing` mm, the rasterisation's). Throws InputError naming the contour that is open (ends
 * further apart), not planar (a point off its plane by more than half a pixel),
 * self-intersecting, degenerate, or has a label that is not an integer from 1 to 65535. */
std::vector<ContourSection>
ReadContourSections(const std::string & path, double spacing);

/** A section's contours rasterised at `spacing` mm (pixel centres inside by the even-odd rule,
 * per label; where labels overlap, the later contour's), one pixel thick, with a margin of two
 * pixels around the contours. */
itk::Image<unsigned short, 3>::Pointer
RasteriseContourSection(const ContourSection & section, double spacing);

/** The pairs of labels whose contours overlap in the section: some pixel centre (of the grid
 * RasteriseContourSection uses) lies inside both. */
std::vector<std::pair<unsigned long, unsigned long>>
OverlappingLabels(const ContourSection & section, double spacing);

} // namespace dgi

#endif
