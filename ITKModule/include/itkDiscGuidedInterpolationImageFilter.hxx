/*=========================================================================
 *  DiscGuidedInterpolation: region-correspondence shape-based interpolation.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkDiscGuidedInterpolationImageFilter_hxx
#define itkDiscGuidedInterpolationImageFilter_hxx

#include "itkDiscGuidedInterpolationImageFilter.h"

#include "itkGridSampler.h"
#include "itkMultiThreaderBase.h"
#include "itkProgressTransformer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <set>
#include <sstream>

namespace itk
{

namespace interpolation_detail
{
/** Label value as a number for messages (char types print as numbers). */
template <typename T>
typename NumericTraits<T>::PrintType
Print(T v)
{
  return static_cast<typename NumericTraits<T>::PrintType>(v);
}

/** Occupancy of every slice along every axis, per label, from one pass over the buffer. */
template <typename TImage>
struct LabelOccupancy
{
  using LabelType = typename TImage::PixelType;
  std::vector<LabelType>                        Labels; // sorted, non-zero
  std::vector<std::array<std::vector<char>, 3>> Occupied;

  explicit LabelOccupancy(const TImage * image)
  {
    const auto &      size = image->GetBufferedRegion().GetSize();
    const LabelType * p = image->GetBufferPointer();
    std::map<LabelType, std::size_t> index;
    LabelType                        last{};
    std::size_t                      lastIndex = 0;
    bool                             haveLast = false;
    for (std::size_t k = 0; k < size[2]; ++k)
    {
      for (std::size_t j = 0; j < size[1]; ++j)
      {
        for (std::size_t i = 0; i < size[0]; ++i, ++p)
        {
          const LabelType v = *p;
          if (v == LabelType{})
          {
            continue;
          }
          if (!haveLast || v != last)
          {
            auto it = index.find(v);
            if (it == index.end())
            {
              it = index.emplace(v, Occupied.size()).first;
              Occupied.push_back({ std::vector<char>(size[0], 0), std::vector<char>(size[1], 0),
                                   std::vector<char>(size[2], 0) });
            }
            last = v;
            lastIndex = it->second;
            haveLast = true;
          }
          auto & o = Occupied[lastIndex];
          o[0][i] = 1;
          o[1][j] = 1;
          o[2][k] = 1;
        }
      }
    }
    // Reorder by label value.
    std::vector<std::array<std::vector<char>, 3>> sorted;
    for (const auto & e : index)
    {
      Labels.push_back(e.first);
      sorted.push_back(std::move(Occupied[e.second]));
    }
    Occupied = std::move(sorted);
  }

  int
  Find(LabelType label) const
  {
    const auto it = std::lower_bound(Labels.begin(), Labels.end(), label);
    return it != Labels.end() && *it == label ? static_cast<int>(it - Labels.begin()) : -1;
  }
};
} // namespace interpolation_detail

template <typename TLabelImage>
DiscGuidedInterpolationImageFilter<TLabelImage>::DiscGuidedInterpolationImageFilter()
{
  this->DynamicMultiThreadingOn();
}

template <typename TLabelImage>
bool
DiscGuidedInterpolationImageFilter<TLabelImage>::MethodFromString(const std::string & name, MethodEnum & method)
{
  if (name == "shape")
  {
    method = MethodEnum::ShapeBased;
  }
  else if (name == "centroid")
  {
    method = MethodEnum::CentroidGuided;
  }
  else if (name == "disc-1999")
  {
    method = MethodEnum::DiscGuided1999;
  }
  else if (name == "disc")
  {
    method = MethodEnum::DiscGuided;
  }
  else if (name == "disc-aligned")
  {
    method = MethodEnum::DiscGuidedAligned;
  }
  else
  {
    return false;
  }
  return true;
}

template <typename TLabelImage>
std::string
DiscGuidedInterpolationImageFilter<TLabelImage>::MethodToString(MethodEnum method)
{
  switch (method)
  {
    case MethodEnum::ShapeBased:
      return "shape";
    case MethodEnum::CentroidGuided:
      return "centroid";
    case MethodEnum::DiscGuided1999:
      return "disc-1999";
    case MethodEnum::DiscGuided:
      return "disc";
    case MethodEnum::DiscGuidedAligned:
      return "disc-aligned";
  }
  return "unknown";
}

template <typename TLabelImage>
void
DiscGuidedInterpolationImageFilter<TLabelImage>::VerifyPreconditions() ITKv5_CONST
{
  Superclass::VerifyPreconditions();
  if (!(m_DiscParameters.MinimumRadiusPixels >= 0.0) || !(m_DiscParameters.CoverageFactor > 0.0) ||
      !std::isfinite(m_DiscParameters.MinimumRadiusPixels) || !std::isfinite(m_DiscParameters.CoverageFactor))
  {
    itkExceptionMacro("Disc parameters must be finite, the minimum radius >= 0 and the coverage factor > 0.");
  }
  if (!(m_BandMarginPixels >= 0.0) || !std::isfinite(m_BandMarginPixels))
  {
    itkExceptionMacro("Band margin must be finite and >= 0; got " << m_BandMarginPixels << ".");
  }
  if (m_SliceAxis < -1 || m_SliceAxis > 2)
  {
    itkExceptionMacro("Slice axis must be 0, 1, 2 or -1 (detect); got " << m_SliceAxis << ".");
  }
  if (m_ChamferMask != ChamferMaskEnum::Chamfer34 && m_ChamferMask != ChamferMaskEnum::Chamfer5711)
  {
    itkExceptionMacro("Section distances need a 2-D chamfer mask (Chamfer34 or Chamfer5711); got " << m_ChamferMask
                                                                                                  << ".");
  }
  const LabelImageType * input = this->GetInput();
  const auto &           spacing = input->GetSpacing();
  for (unsigned int d = 0; d < ImageDimension; ++d)
  {
    if (!(spacing[d] > 0.0) || !std::isfinite(spacing[d]))
    {
      itkExceptionMacro("Image spacing must be positive and finite; axis " << d << " has " << spacing[d] << ".");
    }
    if (!std::isfinite(input->GetOrigin()[d]))
    {
      itkExceptionMacro("Image origin is not finite on axis " << d << ".");
    }
  }
  const auto & direction = input->GetDirection();
  for (unsigned int r = 0; r < ImageDimension; ++r)
  {
    for (unsigned int c = 0; c < ImageDimension; ++c)
    {
      double dot = 0.0;
      for (unsigned int k = 0; k < ImageDimension; ++k)
      {
        dot += direction[k][r] * direction[k][c];
      }
      if (!std::isfinite(dot) || std::abs(dot - (r == c ? 1.0 : 0.0)) > 1e-4)
      {
        itkExceptionMacro("Image direction matrix is not orthonormal (degenerate or sheared axes): "
                          << direction[0][0] << " " << direction[0][1] << " " << direction[0][2] << " / "
                          << direction[1][0] << " " << direction[1][1] << " " << direction[1][2] << " / "
                          << direction[2][0] << " " << direction[2][1] << " " << direction[2][2] << ".");
      }
    }
  }
  if (input->GetLargestPossibleRegion().GetNumberOfPixels() == 0)
  {
    itkExceptionMacro("The label map has no voxels.");
  }
}

template <typename TLabelImage>
void
DiscGuidedInterpolationImageFilter<TLabelImage>::GenerateInputRequestedRegion()
{
  Superclass::GenerateInputRequestedRegion();
  if (this->GetInput())
  {
    const_cast<LabelImageType *>(this->GetInput())->SetRequestedRegionToLargestPossibleRegion();
  }
}

template <typename TLabelImage>
void
DiscGuidedInterpolationImageFilter<TLabelImage>::EnlargeOutputRequestedRegion(DataObject * output)
{
  Superclass::EnlargeOutputRequestedRegion(output);
  output->SetRequestedRegionToLargestPossibleRegion();
}

namespace interpolation_detail
{
template <typename TImage>
unsigned int
DetectSliceAxis(const TImage * image, const LabelOccupancy<TImage> & occupancy,
                const std::vector<typename TImage::PixelType> & labels)
{
  // Our choice: the axis whose occupied slices fill the smallest fraction of their span
  // (annotations leave empty slices between them); ties go to the coarser spacing, then to
  // the higher axis (axial for the usual image orientation).
  const auto & spacing = image->GetSpacing();
  unsigned int best = 2;
  double       bestFraction = 2.0;
  for (int axis = 2; axis >= 0; --axis)
  {
    std::vector<char> any(image->GetLargestPossibleRegion().GetSize()[axis], 0);
    for (const auto label : labels)
    {
      const auto & o = occupancy.Occupied[occupancy.Find(label)][axis];
      for (std::size_t s = 0; s < any.size(); ++s)
      {
        any[s] = any[s] || o[s];
      }
    }
    const auto first = std::find(any.begin(), any.end(), 1);
    const auto last = std::find(any.rbegin(), any.rend(), 1);
    const double span = static_cast<double>((any.rend() - last) - (first - any.begin()));
    const double fraction = std::count(any.begin(), any.end(), 1) / span;
    if (fraction < bestFraction - 1e-12 ||
        (std::abs(fraction - bestFraction) <= 1e-12 && spacing[axis] > spacing[best] * (1.0 + 1e-9)))
    {
      best = static_cast<unsigned int>(axis);
      bestFraction = fraction;
    }
  }
  return best;
}

/** Per label, its annotated slices along `axis`: the label's own list, else the list for all
 * labels, else the slices that hold the label. */
template <typename TImage>
std::vector<std::vector<IndexValueType>>
AnnotatedSlicesPerLabel(const TImage *                                                 image,
                        const LabelOccupancy<TImage> &                                 occupancy,
                        const std::vector<typename TImage::PixelType> &                labels,
                        unsigned int                                                   axis,
                        const std::vector<IndexValueType> &                            allLabels,
                        const std::map<typename TImage::PixelType, std::vector<IndexValueType>> & perLabel)
{
  using SliceListType = std::vector<IndexValueType>;
  const auto &         region = image->GetLargestPossibleRegion();
  const IndexValueType begin = region.GetIndex()[axis];
  const IndexValueType end = begin + static_cast<IndexValueType>(region.GetSize()[axis]);
  auto                 check = [&](const SliceListType & list, const std::string & whose) {
    SliceListType sorted(list);
    std::sort(sorted.begin(), sorted.end());
    sorted.erase(std::unique(sorted.begin(), sorted.end()), sorted.end());
    for (const IndexValueType s : sorted)
    {
      if (s < begin || s >= end)
      {
        itkGenericExceptionMacro("Annotated slice " << s << whose << " is outside the image: slices along axis " << axis
                                             << " run from " << begin << " to " << end - 1 << ".");
      }
    }
    return sorted;
  };
  std::vector<SliceListType> result;
  for (const auto label : labels)
  {
    const auto it = perLabel.find(label);
    if (it != perLabel.end())
    {
      std::ostringstream whose;
      whose << " (given for label " << Print(label) << ")";
      result.push_back(check(it->second, whose.str()));
    }
    else if (!allLabels.empty())
    {
      result.push_back(check(allLabels, ""));
    }
    else
    {
      SliceListType detected;
      const auto &  o = occupancy.Occupied[occupancy.Find(label)][axis];
      for (std::size_t s = 0; s < o.size(); ++s)
      {
        if (o[s])
        {
          detected.push_back(begin + static_cast<IndexValueType>(s));
        }
      }
      result.push_back(detected);
    }
  }
  return result;
}
} // namespace interpolation_detail

template <typename TLabelImage>
void
DiscGuidedInterpolationImageFilter<TLabelImage>::GenerateData()
{
  const LabelImageType * input = this->GetInput();
  this->AllocateOutputs();
  LabelImageType * output = this->GetOutput();

  // Labels to interpolate.
  const interpolation_detail::LabelOccupancy<LabelImageType> occupancy(input);
  if (occupancy.Labels.empty())
  {
    itkExceptionMacro("The label map is empty: no voxel has a non-zero label, so there is nothing to interpolate.");
  }
  LabelListType labels = m_Labels;
  if (labels.empty())
  {
    labels = occupancy.Labels;
  }
  std::sort(labels.begin(), labels.end());
  labels.erase(std::unique(labels.begin(), labels.end()), labels.end());
  for (const LabelType label : labels)
  {
    if (label == LabelType{})
    {
      itkExceptionMacro("Label 0 is the background and cannot be interpolated.");
    }
    if (occupancy.Find(label) < 0)
    {
      itkExceptionMacro("Label " << interpolation_detail::Print(label) << " does not occur in the label map.");
    }
  }

  // Slice axis and annotated slices.
  const unsigned int axis = m_SliceAxis >= 0 ? static_cast<unsigned int>(m_SliceAxis)
                                             : interpolation_detail::DetectSliceAxis(input, occupancy, labels);
  m_UsedSliceAxis = static_cast<int>(axis);
  const std::vector<SliceListType> labelSlices = interpolation_detail::AnnotatedSlicesPerLabel(
    input, occupancy, labels, axis, m_AnnotatedSlices, m_LabelAnnotatedSlices);
  for (std::size_t l = 0; l < labels.size(); ++l)
  {
    const auto & o = occupancy.Occupied[occupancy.Find(labels[l])][axis];
    const auto   begin = input->GetLargestPossibleRegion().GetIndex()[axis];
    if (std::none_of(labelSlices[l].begin(), labelSlices[l].end(), [&](IndexValueType s) { return o[s - begin] != 0; }))
    {
      itkExceptionMacro("Label " << interpolation_detail::Print(labels[l])
                                 << " is absent from every annotated slice along axis " << axis << ".");
    }
  }
  SliceListType slices;
  for (const auto & list : labelSlices)
  {
    slices.insert(slices.end(), list.begin(), list.end());
  }
  std::sort(slices.begin(), slices.end());
  slices.erase(std::unique(slices.begin(), slices.end()), slices.end());
  if (slices.size() < 2)
  {
    if (slices.empty())
    {
      itkExceptionMacro("No annotated slice along axis " << axis << ": nothing to interpolate.");
    }
    itkExceptionMacro("Only one annotated slice (slice " << slices[0] << " along axis " << axis
                                                         << "); interpolation needs at least two.");
  }
  m_UsedSlices = slices;
  m_UsedLabels = labels;

  // Sections with poses.
  std::vector<SectionPose> poses;
  for (const IndexValueType s : slices)
  {
    poses.push_back(MakeSlicePose(input, axis, s));
  }
  const SectionSequence sequence(poses);
  const auto &          grid = poses[0].Size;
  const float           farValue = static_cast<float>(
    std::hypot(grid[0] * poses[0].Spacing[0], grid[1] * poses[0].Spacing[1]));

  auto inLabelList = [](const SliceListType & list, IndexValueType s) {
    return std::binary_search(list.begin(), list.end(), s);
  };
  auto abortCheck = [this]() { ThrowIfAborted(this); };

  const std::size_t                      nSections = slices.size();
  const bool                             multiLabel = labels.size() > 1;
  std::vector<CrossSection>              unionSections(nSections);
  std::vector<std::vector<CrossSection>> labelSections(multiLabel ? labels.size()
                                                                  : 0,
                                                       std::vector<CrossSection>(nSections));
  // Each label's box: its bounding box over all its sections plus the margin.
  std::vector<std::array<std::size_t, 2>> boxLo(labels.size(), { grid[0], grid[1] });
  std::vector<std::array<std::size_t, 2>> boxHi(labels.size(), { 0, 0 });

  this->GetMultiThreader()->SetNumberOfWorkUnits(this->GetNumberOfWorkUnits());
  {
    ProgressTransformer progress(0.0f, multiLabel ? 0.15f : 0.3f, this);
    this->GetMultiThreader()->ParallelizeArray(
      0,
      nSections,
      [&](SizeValueType k) {
        abortCheck();
        const IndexValueType s = slices[k];
        const auto           mask = ExtractSliceMask(input, axis, s, [&](LabelType v) {
          const auto it = std::lower_bound(labels.begin(), labels.end(), v);
          return v != LabelType{} && it != labels.end() && *it == v &&
                 inLabelList(labelSlices[static_cast<std::size_t>(it - labels.begin())], s);
        });
        unionSections[k] = CrossSection(poses[k], mask, { 0, 0 }, grid, m_ChamferMask, farValue);
      },
      progress.GetProcessObject());
  }
  if (multiLabel)
  {
    // Each label's box from its occupancy of the in-plane axes (all its voxels: a superset of
    // its pixels on the annotated slices, which is all the box must hold).
    for (std::size_t l = 0; l < labels.size(); ++l)
    {
      const auto & occupied = occupancy.Occupied[occupancy.Find(labels[l])];
      for (unsigned int d = 0, k = 0; d < ImageDimension; ++d)
      {
        if (d == axis)
        {
          continue;
        }
        const auto & o = occupied[d];
        const auto   first = static_cast<std::size_t>(std::find(o.begin(), o.end(), 1) - o.begin());
        const auto   last = static_cast<std::size_t>(o.rend() - std::find(o.rbegin(), o.rend(), 1));
        boxLo[l][k] = first > m_SectionMargin ? first - m_SectionMargin : 0;
        boxHi[l][k] = std::min<std::size_t>(grid[k], last + m_SectionMargin);
        ++k;
      }
    }
    ProgressTransformer progress(0.15f, 0.3f, this);
    this->GetMultiThreader()->ParallelizeArray(
      0,
      labels.size() * nSections,
      [&](SizeValueType job) {
        abortCheck();
        const std::size_t l = job / nSections;
        const std::size_t k = job % nSections;
        if (!inLabelList(labelSlices[l], slices[k]) || boxHi[l][0] <= boxLo[l][0])
        {
          labelSections[l][k] = CrossSection::Empty(poses[k], farValue);
          return;
        }
        const auto mask = ExtractSliceMask(input, axis, slices[k], [&](LabelType v) { return v == labels[l]; });
        labelSections[l][k] = CrossSection(poses[k], mask, boxLo[l],
                                           { boxHi[l][0] - boxLo[l][0], boxHi[l][1] - boxLo[l][1] },
                                           m_ChamferMask, farValue);
      },
      progress.GetProcessObject());
  }

  // Guidance between each pair of neighbouring sections: maximal discs of every section, then
  // the disc and point correspondences of each pair (or the centroid-guided contour pairs).
  std::vector<PairCorrespondence> correspondences;
  std::vector<CentroidGuidedPair> centroidPairs;
  InterpolationGuidance           guidance;
  m_DiscCounts.clear();
  if (m_Method == MethodEnum::CentroidGuided)
  {
    centroidPairs.resize(nSections - 1);
    this->GetMultiThreader()->ParallelizeArray(
      0,
      nSections - 1,
      [&](SizeValueType k) {
        abortCheck();
        centroidPairs[k] = CentroidGuidedPair(unionSections[k], unionSections[k + 1], m_ChamferMask);
      },
      nullptr);
    guidance.Centroid = &centroidPairs;
  }
  else if (m_Method != MethodEnum::ShapeBased)
  {
    MaximalDiscParameters discParameters = m_DiscParameters;
    if (m_Method == MethodEnum::DiscGuided1999)
    {
      discParameters.External = false; // the earlier method has internal discs only
    }
    std::vector<std::vector<CorrespondingDisc>> discs(nSections);
    std::vector<SectionRegions>                 regions(m_Method == MethodEnum::DiscGuidedAligned ? nSections : 0);
    this->GetMultiThreader()->ParallelizeArray(
      0,
      nSections,
      [&](SizeValueType k) {
        abortCheck();
        for (const auto & d : ExtractMaximalDiscs(unionSections[k], discParameters))
        {
          CorrespondingDisc c;
          c.Disc = d;
          discs[k].push_back(c);
        }
        if (!regions.empty())
        {
          regions[k] = FindSectionRegions(unionSections[k]);
        }
      },
      nullptr);
    for (const auto & list : discs)
    {
      std::array<std::size_t, 2> count{ { 0, 0 } };
      for (const auto & d : list)
      {
        ++count[d.Disc.Internal ? 0 : 1];
      }
      m_DiscCounts.push_back(count);
    }
    const auto kind = m_Method == MethodEnum::DiscGuided1999 ? CorrespondenceFieldKind::LocalCentroids
                                                             : CorrespondenceFieldKind::PointCorrespondence;
    correspondences.resize(nSections - 1);
    this->GetMultiThreader()->ParallelizeArray(
      0,
      nSections - 1,
      [&](SizeValueType k) {
        abortCheck();
        std::vector<CorrespondingDisc> discsA = discs[k];
        std::vector<CorrespondingDisc> discsB = discs[k + 1];
        if (!regions.empty())
        {
          const auto matches =
            MatchRegions(unionSections[k], regions[k], unionSections[k + 1], regions[k + 1], m_AlignmentParameters);
          SetAlignmentPriors(discsA, regions[k], matches, poses[k].Spacing, true);
          SetAlignmentPriors(discsB, regions[k + 1], matches, poses[k + 1].Spacing, false);
        }
        correspondences[k] = BuildPairCorrespondence(unionSections[k], unionSections[k + 1], std::move(discsA),
                                                     std::move(discsB), kind, m_BandMarginPixels);
      },
      nullptr);
    guidance.Correspondence = &correspondences;
  }
  this->UpdateProgress(0.4f);
  abortCheck();

  // Sample the interpolated labels onto the output grid, in blocks of slices so that progress
  // advances steadily and an abort is honoured promptly. Voxels of labels that are not
  // interpolated keep their value.
  const InterpolatedLabelFunction<LabelType> function(&sequence, &unionSections, labels, &labelSections, guidance);
  auto sample = [&](const RegionType & region) {
    SampleRowsOnImageGrid(
      output,
      region,
      [&](const section_math::Vec3 &                 x0,
          const section_math::Vec3 &                 dx,
          const typename LabelImageType::IndexType & index,
          SizeValueType                              n,
          LabelType *                                out) {
        const LabelType * original = input->GetBufferPointer() + input->ComputeOffset(index);
        function.EvaluateRow(x0, dx, n, out, [&](std::size_t s) {
          const LabelType v = original[s];
          if (v != LabelType{} && !std::binary_search(labels.begin(), labels.end(), v))
          {
            out[s] = v;
            return true;
          }
          return false;
        });
      },
      this);
  };
  const RegionType    requested = output->GetRequestedRegion();
  const SizeValueType depth = requested.GetSize(ImageDimension - 1);
  const SizeValueType blocks = std::min<SizeValueType>(depth, 20);
  for (SizeValueType b = 0; b < blocks; ++b)
  {
    RegionType          block = requested;
    const SizeValueType begin = b * depth / blocks;
    const SizeValueType end = (b + 1) * depth / blocks;
    block.SetIndex(ImageDimension - 1, requested.GetIndex(ImageDimension - 1) + static_cast<IndexValueType>(begin));
    block.SetSize(ImageDimension - 1, end - begin);
    this->GetMultiThreader()->template ParallelizeImageRegion<ImageDimension>(block, sample, nullptr);
    // With surfaces, the dense map takes progress to 0.7 and the surfaces the rest.
    const float share = m_ComputeSurfaces ? 0.3f : 0.6f;
    this->UpdateProgress(0.4f + share * static_cast<float>(b + 1) / static_cast<float>(blocks));
    abortCheck();
  }
  // Surfaces: the interpolated signed distance sampled on a BCC lattice aligned with the image
  // axes, over the span of the sections (half a slice beyond the end slices, where their voxels
  // end) and the objects' in-plane extent grown by the largest correspondence.
  m_Surfaces.clear();
  m_SurfaceSeconds = 0.0;
  if (m_ComputeSurfaces)
  {
    const auto   start = std::chrono::steady_clock::now();
    const auto & spacing = input->GetSpacing();
    const auto & size = input->GetLargestPossibleRegion().GetSize();
    const auto & begin = input->GetLargestPossibleRegion().GetIndex();
    const double h = m_SurfaceSpacing > 0.0 ? m_SurfaceSpacing : std::min({ spacing[0], spacing[1], spacing[2] });
    const double cap = 0.5 * spacing[axis];
    double       reach = 0.0;
    for (const auto & pair : correspondences)
    {
      for (const auto * list : { &pair.DiscsA, &pair.DiscsB })
      {
        for (const auto & d : *list)
        {
          reach = std::max(reach, std::sqrt(section_math::Dot(d.Vector, d.Vector)));
        }
      }
    }
    unsigned int inPlane[2];
    for (unsigned int d = 0, k = 0; d < 3; ++d)
    {
      if (d != axis)
      {
        inPlane[k++] = d;
      }
    }
    const auto & direction = input->GetDirection();
    typename LabelImageType::PointType origin;
    input->TransformIndexToPhysicalPoint(begin, origin);
    for (std::size_t l = 0; l < labels.size(); ++l)
    {
      // The lattice covers this label's sections (and their neighbours, where it fades out),
      // in mm along the image axes (u = (index - begin) * spacing).
      const std::vector<CrossSection> & own = multiLabel ? labelSections[l] : unionSections;
      std::size_t                       firstSection = nSections, lastSection = 0;
      std::array<double, 3>             lo, hi;
      for (unsigned int d = 0; d < 3; ++d)
      {
        lo[d] = std::numeric_limits<double>::max();
        hi[d] = std::numeric_limits<double>::lowest();
      }
      for (std::size_t k = 0; k < nSections; ++k)
      {
        const auto & section = own[k];
        bool         any = false;
        for (std::size_t j = 0; j < section.GetBoxSize()[1] && !section.IsEmpty(); ++j)
        {
          for (std::size_t i = 0; i < section.GetBoxSize()[0]; ++i)
          {
            if (section.GetBoxValue(i, j) > 0.0f)
            {
              any = true;
              const double ui = static_cast<double>(i + section.GetBoxIndex()[0]) * spacing[inPlane[0]];
              const double uj = static_cast<double>(j + section.GetBoxIndex()[1]) * spacing[inPlane[1]];
              lo[inPlane[0]] = std::min(lo[inPlane[0]], ui);
              hi[inPlane[0]] = std::max(hi[inPlane[0]], ui);
              lo[inPlane[1]] = std::min(lo[inPlane[1]], uj);
              hi[inPlane[1]] = std::max(hi[inPlane[1]], uj);
            }
          }
        }
        if (any)
        {
          firstSection = std::min(firstSection, k);
          lastSection = std::max(lastSection, k);
        }
      }
      if (firstSection > lastSection)
      {
        m_Surfaces.emplace_back(); // the label is on no section: no surface
        continue;
      }
      firstSection = firstSection > 0 ? firstSection - 1 : 0;
      lastSection = std::min(nSections - 1, lastSection + 1);
      lo[axis] = static_cast<double>(slices[firstSection] - begin[axis]) * spacing[axis] - cap;
      hi[axis] = static_cast<double>(slices[lastSection] - begin[axis]) * spacing[axis] + cap;
      BCCLattice lattice;
      lattice.Spacing = h;
      for (unsigned int d = 0; d < 3; ++d)
      {
        const double margin = (d == axis ? 0.0 : reach + 0.5 * spacing[d]) + 3.0 * h;
        lo[d] = std::max(lo[d] - margin, -0.5 * spacing[d] - 3.0 * h);
        hi[d] = std::min(hi[d] + margin, (static_cast<double>(size[d]) - 0.5) * spacing[d] + 3.0 * h);
        lattice.Size[d] = static_cast<std::size_t>(std::ceil((hi[d] - lo[d]) / h)) + 1;
        for (unsigned int r = 0; r < 3; ++r)
        {
          lattice.Axes[d][r] = direction[r][d];
        }
      }
      for (unsigned int r = 0; r < 3; ++r)
      {
        lattice.Origin[r] =
          origin[r] + lo[0] * lattice.Axes[0][r] + lo[1] * lattice.Axes[1][r] + lo[2] * lattice.Axes[2][r];
      }
      // Lattice point ids are 32-bit, and each point holds a float: refuse what cannot be held.
      const double points = 2.0 * static_cast<double>(lattice.Size[0]) * static_cast<double>(lattice.Size[1]) *
                            static_cast<double>(lattice.Size[2]);
      if (points > 1.5e9)
      {
        itkExceptionMacro("The surface lattice would have " << points << " points (cell " << h
                                                            << " mm); raise the surface spacing.");
      }
      std::vector<float> values(lattice.NumberOfCorners() + lattice.NumberOfCentres());
      const auto &       n = lattice.Size;
      // Corners and centres, one lattice slice per job; the lattice's outer layer is forced
      // outside so that every surface closes (objects touching the image border included).
      this->GetMultiThreader()->ParallelizeArray(
        0,
        2 * n[2],
        [&](SizeValueType job) {
          abortCheck();
          const bool        centre = job >= n[2];
          const std::size_t k = centre ? job - n[2] : job;
          if (centre && k + 1 >= n[2])
          {
            return;
          }
          const std::size_t ni = centre ? n[0] - 1 : n[0], nj = centre ? n[1] - 1 : n[1];
          const double      off = centre ? 0.5 : 0.0;
          const auto        dx = section_math::Scale(lattice.Axes[0], lattice.Spacing);
          std::vector<float> row(ni);
          for (std::size_t j = 0; j < nj; ++j)
          {
            function.SurfaceDistanceRow(lattice.Position(off, j + off, k + off), dx, ni, l, cap, row.data());
            for (std::size_t i = 0; i < ni; ++i)
            {
              float v = row[i];
              // The image's border closes objects that touch it half a voxel beyond the last
              // voxels, where their voxels end (the far-point rule would extend them): the
              // field is capped by the signed distance to the image's box.
              const double u[3] = { lo[0] + (i + off) * h, lo[1] + (j + off) * h, lo[2] + (k + off) * h };
              double       box = std::numeric_limits<double>::max();
              for (unsigned int d = 0; d < 3; ++d)
              {
                box = std::min({ box, u[d] + 0.5 * spacing[d], (static_cast<double>(size[d]) - 0.5) * spacing[d] - u[d] });
              }
              v = std::min(v, static_cast<float>(box));
              // Two layers of corners and of centres: the tetrahedra end at the outer cells'
              // centres, whose faces reach the second layer of corners.
              const bool border = i < 2 || j < 2 || k < 2 || i + 2 >= ni || j + 2 >= nj || k + 2 >= (centre ? n[2] - 1 : n[2]);
              if (border || !std::isfinite(v))
              {
                v = std::min(std::isfinite(v) ? v : -static_cast<float>(h), -static_cast<float>(h));
              }
              values[centre ? lattice.CentreId(i, j, k) : lattice.CornerId(i, j, k)] = v;
            }
          }
        },
        nullptr);
      this->UpdateProgress(0.7f + 0.3f * (static_cast<float>(l) + 0.6f) / static_cast<float>(labels.size()));
      abortCheck();
      m_Surfaces.push_back(MarchingTetrahedra(lattice, values, m_SurfaceParameters));
      this->UpdateProgress(0.7f + 0.3f * static_cast<float>(l + 1) / static_cast<float>(labels.size()));
    }
    m_SurfaceSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  m_KeptSections.clear();
  m_KeptCorrespondences.clear();
  if (m_KeepIntermediates)
  {
    m_KeptSections = std::move(unionSections);
    m_KeptCorrespondences = std::move(correspondences);
  }
}

template <typename TLabelImage>
void
DiscGuidedInterpolationImageFilter<TLabelImage>::PrintSelf(std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "Method: " << m_Method << std::endl;
  os << indent << "SliceAxis: " << m_SliceAxis << std::endl;
  os << indent << "UsedSliceAxis: " << m_UsedSliceAxis << std::endl;
  os << indent << "Labels:";
  for (const auto l : m_Labels)
  {
    os << ' ' << interpolation_detail::Print(l);
  }
  os << std::endl;
  os << indent << "AnnotatedSlices: " << m_AnnotatedSlices.size() << " given" << std::endl;
  os << indent << "LabelAnnotatedSlices: " << m_LabelAnnotatedSlices.size() << " labels" << std::endl;
  os << indent << "ChamferMask: " << m_ChamferMask << std::endl;
  os << indent << "SectionMargin: " << m_SectionMargin << std::endl;
  os << indent << "DiscParameters: minimum radius " << m_DiscParameters.MinimumRadiusPixels << " px, coverage "
     << m_DiscParameters.CoverageFactor << ", external " << m_DiscParameters.External << std::endl;
  os << indent << "AlignmentParameters: area ratio " << m_AlignmentParameters.MaximumAreaRatio << ", overlap "
     << m_AlignmentParameters.MinimumAlignedOverlap << ", ambiguity " << m_AlignmentParameters.AmbiguityRatio
     << std::endl;
  os << indent << "BandMarginPixels: " << m_BandMarginPixels << std::endl;
  os << indent << "KeepIntermediates: " << m_KeepIntermediates << std::endl;
}

} // namespace itk

#endif
