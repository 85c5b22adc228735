// Oriented cross-sections from files: a text list of single-slice images, or a tracked 2-D
// sequence in the sequence-metafile convention of the PLUS toolkit and SlicerIGT.
#ifndef dgiSectionIO_h
#define dgiSectionIO_h

#include "dgiContourIO.h"
#include "dgiImageIO.h"

#include "itkImage.h"

#include <array>
#include <string>
#include <vector>

namespace dgi
{

/** One frame of a tracked sequence: its index in the file and its image-to-reference matrix
 * (row-major 4x4; pixel indices (i, j, 0, 1) to millimetres). */
struct TrackedFrame
{
  std::size_t            Index = 0;
  std::array<double, 16> Matrix{};
};

/** True for the names of tracked-sequence files (.seq.mha, .seq.mhd, .seq.nrrd). */
bool
IsTrackedSequenceFile(const std::string & path);

/** Reads the frames' transforms from a tracked sequence header: the fields
 * Seq_FrameNNNN_<Name>Transform (MetaImage "key = value", NRRD "key:=value") with 16 numbers,
 * of the transform named ImageToReference, else of the one transform name that every frame has.
 * Frames whose Seq_FrameNNNN_<Name>TransformStatus is not OK are left out. Throws InputError on
 * a malformed header. `frames` is the number of frames the image holds. */
std::vector<TrackedFrame>
ReadTrackedFrames(const std::string & path, std::size_t frames);

/** The paths named by a section list (one a line, relative to the list's folder; blank lines
 * and lines starting with # are skipped). Throws InputError if the list cannot be read, is
 * empty, or names a file that does not exist. */
std::vector<std::string>
ReadSectionList(const std::string & list);

/** Reads the oriented sections named by `source` (a list, a tracked sequence, or a VTK file of
 * closed planar contours rasterised at `contourSpacing` mm) as label images of type TImage, each
 * one pixel thick along one axis with its pose in its direction cosines. */
template <typename TImage>
std::vector<typename TImage::Pointer>
ReadSections(const std::string & source, std::vector<std::string> & names, double contourSpacing);

/** The component type the sections of `source` are stored in (the first file's; unsigned short
 * for contours); throws
 * InputError if the files disagree or are not label images. */
itk::IOComponentEnum
SectionComponentType(const std::string & source);

} // namespace dgi

#include "dgiSectionIO.hxx"

#endif
