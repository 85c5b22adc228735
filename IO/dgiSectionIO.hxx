// Template bodies of dgiSectionIO.h.
#ifndef dgiSectionIO_hxx
#define dgiSectionIO_hxx

#include "itkImageRegionConstIterator.h"
#include "itkImageRegionIterator.h"

#include <algorithm>
#include <cmath>

namespace dgi
{

namespace section_io_detail
{
/** The sections of a contour file: each rasterised at contourSpacing, as TImage. */
template <typename TImage>
std::vector<typename TImage::Pointer>
ContourSectionImages(const std::string & source, std::vector<std::string> & names, double contourSpacing)
{
  std::vector<typename TImage::Pointer> sections;
  const auto                            contours = ReadContourSections(source, contourSpacing);
  for (std::size_t k = 0; k < contours.size(); ++k)
  {
    const auto raster = RasteriseContourSection(contours[k], contourSpacing);
    auto       section = TImage::New();
    section->CopyInformation(raster);
    section->SetRegions(raster->GetLargestPossibleRegion());
    section->Allocate();
    std::copy(raster->GetBufferPointer(),
              raster->GetBufferPointer() + raster->GetBufferedRegion().GetNumberOfPixels(),
              section->GetBufferPointer());
    sections.push_back(section);
    names.push_back(source + " section " + std::to_string(k));
  }
  return sections;
}

/** The single-slice images a section list names, in its order. */
template <typename TImage>
std::vector<typename TImage::Pointer>
ListedSectionImages(const std::string & source, std::vector<std::string> & names)
{
  std::vector<typename TImage::Pointer> sections;
  for (const std::string & path : ReadSectionList(source))
  {
    const ImageHeader header = ReadLabelMapHeader(path, "section");
    sections.push_back(ReadImage<TImage>(header));
    names.push_back(path);
  }
  return sections;
}

/** One frame of a tracked sequence's volume as a single-slice image placed by the frame's
 * transform (its first two columns: the pixel axes and spacing; the last: the origin). */
template <typename TImage>
typename TImage::Pointer
FrameSection(const TImage * volume, const TrackedFrame & frame, const std::string & source)
{
  const auto & size = volume->GetLargestPossibleRegion().GetSize();
  const auto & m = frame.Matrix;
  double       column[2][3], length[2];
  for (unsigned int c = 0; c < 2; ++c)
  {
    length[c] = 0.0;
    for (unsigned int r = 0; r < 3; ++r)
    {
      column[c][r] = m[4 * r + c];
      length[c] += column[c][r] * column[c][r];
    }
    length[c] = std::sqrt(length[c]);
  }
  const double cosine =
    (column[0][0] * column[1][0] + column[0][1] * column[1][1] + column[0][2] * column[1][2]) / (length[0] * length[1]);
  if (!(length[0] > 0.0) || !(length[1] > 0.0) || !std::isfinite(cosine) || std::abs(cosine) > 1e-3)
  {
    throw InputError(source + ": the transform of frame " + std::to_string(frame.Index) +
                     " is degenerate or shears the image (its pixel axes must be orthogonal)");
  }
  auto                      section = TImage::New();
  typename TImage::SizeType sectionSize{ { size[0], size[1], 1 } };
  section->SetRegions(typename TImage::RegionType(sectionSize));
  typename TImage::SpacingType   spacing;
  typename TImage::DirectionType direction;
  typename TImage::PointType     origin;
  spacing[0] = length[0];
  spacing[1] = length[1];
  spacing[2] = std::min(length[0], length[1]);
  double u[3], v[3];
  for (unsigned int r = 0; r < 3; ++r)
  {
    u[r] = column[0][r] / length[0];
    v[r] = column[1][r] / length[1];
    origin[r] = m[4 * r + 3];
  }
  const double n[3] = { u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0] };
  for (unsigned int r = 0; r < 3; ++r)
  {
    direction[r][0] = u[r];
    direction[r][1] = v[r];
    direction[r][2] = n[r];
  }
  section->SetSpacing(spacing);
  section->SetOrigin(origin);
  section->SetDirection(direction);
  section->Allocate();
  typename TImage::RegionType frameRegion = volume->GetLargestPossibleRegion();
  frameRegion.SetIndex(2, frameRegion.GetIndex(2) + static_cast<itk::IndexValueType>(frame.Index));
  frameRegion.SetSize(2, 1);
  itk::ImageRegionConstIterator<TImage> from(volume, frameRegion);
  itk::ImageRegionIterator<TImage>      to(section, section->GetLargestPossibleRegion());
  for (; !from.IsAtEnd(); ++from, ++to)
  {
    to.Set(from.Get());
  }
  return section;
}

/** A tracked sequence: frames stacked on the third axis, one transform per frame. */
template <typename TImage>
std::vector<typename TImage::Pointer>
TrackedSectionImages(const std::string & source, std::vector<std::string> & names)
{
  std::vector<typename TImage::Pointer> sections;
  const ImageHeader                     header = ReadLabelMapHeader(source, "sequence");
  const auto                            volume = ReadImage<TImage>(header);
  const auto &                          size = volume->GetLargestPossibleRegion().GetSize();
  for (const TrackedFrame & frame : ReadTrackedFrames(source, size[2]))
  {
    sections.push_back(FrameSection<TImage>(volume, frame, source));
    names.push_back(source + " frame " + std::to_string(frame.Index));
  }
  return sections;
}
} // namespace section_io_detail

template <typename TImage>
std::vector<typename TImage::Pointer>
ReadSections(const std::string & source, std::vector<std::string> & names, double contourSpacing)
{
  names.clear();
  if (IsContourFile(source))
  {
    return section_io_detail::ContourSectionImages<TImage>(source, names, contourSpacing);
  }
  if (!IsTrackedSequenceFile(source))
  {
    return section_io_detail::ListedSectionImages<TImage>(source, names);
  }
  return section_io_detail::TrackedSectionImages<TImage>(source, names);
}

} // namespace dgi

#endif
