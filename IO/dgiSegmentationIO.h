// 3D Slicer segmentations (.seg.nrrd): a NRRD label map (3-D, or 4-D with one layer a
// component where segments overlap) whose header names its segments in the keys
// Segment<N>_ID, _Name, _Color, _LabelValue, _Layer, _Extent, _Tags, ... (as
// Libs/MRML/Core/vtkMRMLSegmentationStorageNode.cxx of Slicer reads and writes them). Read into
// one label map per layer and the segments as named labels; written back with the same keys,
// the extents updated to the new labels.
#ifndef dgiSegmentationIO_h
#define dgiSegmentationIO_h

#include "dgiImageIO.h"
#include "dgiNamedLabels.h"

#include "itkImage.h"
#include "itkMetaDataDictionary.h"
#include "itkVectorImage.h"

#include <map>
#include <string>
#include <vector>

namespace dgi
{

/** True for Slicer segmentation files (.seg.nrrd). */
bool
IsSegmentationFile(const std::string & path);

/** The segments the header's keys describe (Value: _LabelValue, default 1; Layer: _Layer,
 * default 0; Name, Colour, Id: _Name, _Color, _ID; the other Segment<N>_ keys in Fields by their
 * suffix), and the Segmentation_ keys and others a written file keeps in `other`. Throws
 * InputError on a malformed value. */
NamedLabels
ReadSegments(const itk::MetaDataDictionary &      dictionary,
             const std::string &                  path,
             std::map<std::string, std::string> & other);

/** Checks the segments against the data: every layer index below `layers`, label values that
 * the pixel type holds, no two segments on one label of one layer, and every non-zero value of
 * each layer (`present`) claimed by a segment. Throws InputError naming the contradiction. */
void
CheckSegments(const NamedLabels &                         segments,
              unsigned int                                layers,
              const std::vector<std::vector<long long>> & present,
              unsigned long long                          highest,
              const std::string &                         path);

/** The segmentation-wide header keys of a segmentation made from scratch (not read): a binary
 * label map representation, its extent from the first voxel. */
inline std::map<std::string, std::string>
NewSegmentationFields()
{
  return { { "Segmentation_MasterRepresentation", "Binary labelmap" },
           { "Segmentation_ContainedRepresentationNames", "Binary labelmap|" },
           { "Segmentation_ReferenceImageExtentOffset", "0 0 0" } };
}

/** The header keys of a written segmentation: `other` as read, each segment's keys (its Fields
 * and Name, Color, LabelValue, Layer, ID) with its Extent "i0 i1 j0 j1 k0 k1" from `extents`
 * (per segment; i0 > i1 where it has no voxel). */
itk::MetaDataDictionary
SegmentationDictionary(const NamedLabels &                           segments,
                       const std::vector<std::array<long long, 6>> & extents,
                       const std::map<std::string, std::string> &    other);

/** A segmentation read: its layers' label maps and its segments. */
template <typename TPixel>
struct Segmentation
{
  std::vector<typename itk::Image<TPixel, 3>::Pointer> Layers;
  NamedLabels                                          Segments;
  std::map<std::string, std::string>                   Other;
};

/** Reads a .seg.nrrd of pixel type TPixel (the header `header`, read with components allowed). */
template <typename TPixel>
Segmentation<TPixel>
ReadSegmentation(const ImageHeader & header)
{
  using Vector = itk::VectorImage<TPixel, 3>;
  using Image = itk::Image<TPixel, 3>;
  // The layers as the voxels' components, read (completeness checked) as any image is.
  const auto                          image = ReadImage<Vector>(header);
  const Vector *                      all = image.GetPointer();
  Segmentation<TPixel>                seg;
  const unsigned int                  layers = all->GetNumberOfComponentsPerPixel();
  const std::size_t                   n = all->GetLargestPossibleRegion().GetNumberOfPixels();
  std::vector<std::vector<long long>> present(layers);
  for (unsigned int l = 0; l < layers; ++l)
  {
    auto layer = Image::New();
    layer->CopyInformation(all);
    layer->SetRegions(all->GetLargestPossibleRegion());
    layer->Allocate();
    const TPixel *            from = all->GetBufferPointer();
    TPixel *                  to = layer->GetBufferPointer();
    std::map<long long, bool> values;
    for (std::size_t i = 0; i < n; ++i)
    {
      to[i] = from[i * layers + l];
      if (to[i] != TPixel{})
      {
        values[static_cast<long long>(to[i])] = true;
      }
    }
    for (const auto & v : values)
    {
      present[l].push_back(v.first);
    }
    seg.Layers.push_back(layer);
  }
  seg.Segments = ReadSegments(all->GetMetaDataDictionary(), header.Path, seg.Other);
  CheckSegments(
    seg.Segments, layers, present, static_cast<unsigned long long>(std::numeric_limits<TPixel>::max()), header.Path);
  return seg;
}

/** Writes layers (one label map each, same grid) and their segments as a .seg.nrrd: 3-D for
 * one layer, else 4-D with the layers as components; the extents recomputed. */
template <typename TPixel>
void
WriteSegmentation(const std::vector<typename itk::Image<TPixel, 3>::Pointer> & layers,
                  const NamedLabels &                                          segments,
                  const std::map<std::string, std::string> &                   other,
                  const std::string &                                          path)
{
  using Vector = itk::VectorImage<TPixel, 3>;
  const auto &                          region = layers.front()->GetLargestPossibleRegion();
  const std::size_t                     n = region.GetNumberOfPixels();
  std::vector<std::array<long long, 6>> extents(segments.size(), { 0, -1, 0, -1, 0, -1 });
  const auto &                          size = region.GetSize();
  for (std::size_t s = 0; s < segments.size(); ++s)
  {
    if (segments[s].Layer >= layers.size())
    {
      continue;
    }
    const TPixel * p = layers[segments[s].Layer]->GetBufferPointer();
    const auto     value = static_cast<TPixel>(segments[s].Value);
    long long      lo[3] = { 0, 0, 0 }, hi[3] = { -1, -1, -1 };
    bool           any = false;
    for (std::size_t i = 0; i < n; ++i)
    {
      if (p[i] == value)
      {
        const long long index[3] = { static_cast<long long>(i % size[0]),
                                     static_cast<long long>((i / size[0]) % size[1]),
                                     static_cast<long long>(i / (size[0] * size[1])) };
        for (unsigned int d = 0; d < 3; ++d)
        {
          lo[d] = any ? std::min(lo[d], index[d]) : index[d];
          hi[d] = any ? std::max(hi[d], index[d]) : index[d];
        }
        any = true;
      }
    }
    extents[s] = { lo[0], hi[0], lo[1], hi[1], lo[2], hi[2] };
  }
  const itk::MetaDataDictionary dictionary = SegmentationDictionary(segments, extents, other);
  WriteAtomically(path, [&](const std::string & temporary) {
    if (layers.size() == 1)
    {
      auto copy = itk::Image<TPixel, 3>::New();
      copy->Graft(layers.front());
      copy->SetMetaDataDictionary(dictionary);
      auto writer = itk::ImageFileWriter<itk::Image<TPixel, 3>>::New();
      writer->SetFileName(temporary);
      writer->SetInput(copy);
      writer->UseCompressionOn();
      writer->Update();
      return;
    }
    auto all = Vector::New();
    all->CopyInformation(layers.front());
    all->SetRegions(region);
    all->SetNumberOfComponentsPerPixel(static_cast<unsigned int>(layers.size()));
    all->Allocate();
    TPixel * to = all->GetBufferPointer();
    for (std::size_t l = 0; l < layers.size(); ++l)
    {
      const TPixel * from = layers[l]->GetBufferPointer();
      for (std::size_t i = 0; i < n; ++i)
      {
        to[i * layers.size() + l] = from[i];
      }
    }
    all->SetMetaDataDictionary(dictionary);
    auto writer = itk::ImageFileWriter<Vector>::New();
    writer->SetFileName(temporary);
    writer->SetInput(all);
    writer->UseCompressionOn();
    writer->Update();
  });
}

} // namespace dgi

#endif
