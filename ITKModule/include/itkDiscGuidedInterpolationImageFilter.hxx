/*=========================================================================
 *  DiscGuidedInterpolation: region-correspondence shape-based interpolation.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkDiscGuidedInterpolationImageFilter_hxx
#define itkDiscGuidedInterpolationImageFilter_hxx

#include "itkDiscGuidedInterpolationImageFilter.h"

#include "itkContinuousIndex.h"
#include "itkGridSampler.h"
#include "itkLargeArray.h"
#include "itkImageRegionConstIterator.h"
#include "itkImageRegionIterator.h"
#include "itkMultiThreaderBase.h"
#include "itkProgressTransformer.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <set>
#include <sstream>
#include <type_traits>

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

/** The first index from `i` on of row[0, n) that holds a non-zero value, or n: runs of zeros
 * (most of a large sparse map) are passed 32 values at a time. */
template <typename T>
std::size_t
NextNonZero(const T * row, std::size_t i, std::size_t n)
{
  constexpr std::size_t chunk = 32;
  for (; i + chunk <= n; i += chunk)
  {
    bool any = false;
    for (std::size_t t = 0; t < chunk; ++t)
    {
      any |= row[i + t] != T{};
    }
    if (any)
    {
      break;
    }
  }
  while (i < n && row[i] == T{})
  {
    ++i;
  }
  return i;
}

/** Membership in a sorted list of labels, asked once or more per voxel by the whole-map passes:
 * a table over every value for 8- and 16-bit labels, a binary search for wider ones. */
template <typename T>
class LabelSet
{
public:
  explicit LabelSet(const std::vector<T> & sorted)
  {
    if constexpr (Tabled)
    {
      m_Table.assign(std::size_t{ 1 } << (8 * sizeof(T)), 0);
      for (const T v : sorted)
      {
        m_Table[static_cast<std::make_unsigned_t<T>>(v)] = 1;
      }
    }
    else
    {
      m_Sorted = sorted;
    }
  }
  bool
  Contains(T v) const
  {
    if constexpr (Tabled)
    {
      return m_Table[static_cast<std::make_unsigned_t<T>>(v)] != 0;
    }
    else
    {
      return std::binary_search(m_Sorted.begin(), m_Sorted.end(), v);
    }
  }

private:
  static constexpr bool Tabled = std::is_integral<T>::value && !std::is_same<T, bool>::value && sizeof(T) <= 2;
  std::vector<char>     m_Table;
  std::vector<T>        m_Sorted;
};

/** Occupancy of every slice along every axis, per label, from one pass over the buffer. */
template <typename TImage>
struct LabelOccupancy
{
  using LabelType = typename TImage::PixelType;
  std::vector<LabelType>                        Labels; // sorted, non-zero
  std::vector<std::array<std::vector<char>, 3>> Occupied;

  explicit LabelOccupancy(const TImage * image)
  {
    const auto &                     size = image->GetBufferedRegion().GetSize();
    const LabelType *                p = image->GetBufferPointer();
    std::map<LabelType, std::size_t> index;
    LabelType                        last{};
    std::size_t                      lastIndex = 0;
    bool                             haveLast = false;
    for (std::size_t k = 0; k < size[2]; ++k)
    {
      for (std::size_t j = 0; j < size[1]; ++j, p += size[0])
      {
        for (std::size_t i = NextNonZero(p, 0, size[0]); i < size[0]; i = NextNonZero(p, i + 1, size[0]))
        {
          const LabelType v = p[i];
          if (!haveLast || v != last)
          {
            auto it = index.find(v);
            if (it == index.end())
            {
              it = index.emplace(v, Occupied.size()).first;
              Occupied.push_back(
                { std::vector<char>(size[0], 0), std::vector<char>(size[1], 0), std::vector<char>(size[2], 0) });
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

namespace interpolation_detail
{
/** The label values of a slice on the section grid of MakeSlicePose. */
template <typename TImage>
std::vector<typename TImage::PixelType>
ExtractSliceValues(const TImage * image, unsigned int axis, IndexValueType slice)
{
  return dgi::ExtractSlice(image, axis, slice, [](typename TImage::PixelType v) { return v; });
}

/** The slice `slice` across `axis` of an image as a section: its pose, its labels, its thickness. */
template <typename TImage>
dgi::AnnotatedSection<typename TImage::PixelType>
SliceSection(const TImage * image, unsigned int axis, IndexValueType slice)
{
  dgi::AnnotatedSection<typename TImage::PixelType> section;
  section.Pose = dgi::MakeSlicePose(image, axis, slice);
  section.Pixels = ExtractSliceValues(image, axis, slice);
  section.Thickness = image->GetSpacing()[axis];
  return section;
}

/** Checks the geometry of an image: positive finite spacing, finite origin, orthonormal
 * direction. `what` names the image in messages. */
template <typename TImage>
void
CheckGeometry(const TImage * image, const std::string & what)
{
  const auto & spacing = image->GetSpacing();
  for (unsigned int d = 0; d < 3; ++d)
  {
    if (!(spacing[d] > 0.0) || !std::isfinite(spacing[d]))
    {
      itkGenericExceptionMacro(<< what << " spacing must be positive and finite; axis " << d << " has " << spacing[d]
                               << ".");
    }
    if (!std::isfinite(image->GetOrigin()[d]))
    {
      itkGenericExceptionMacro(<< what << " origin is not finite on axis " << d << ".");
    }
  }
  const auto & direction = image->GetDirection();
  for (unsigned int r = 0; r < 3; ++r)
  {
    for (unsigned int c = 0; c < 3; ++c)
    {
      double dot = 0.0;
      for (unsigned int k = 0; k < 3; ++k)
      {
        dot += direction[k][r] * direction[k][c];
      }
      if (!std::isfinite(dot) || std::abs(dot - (r == c ? 1.0 : 0.0)) > 1e-4)
      {
        itkGenericExceptionMacro(<< what << " direction matrix is not orthonormal (degenerate or sheared axes): "
                                 << direction[0][0] << " " << direction[0][1] << " " << direction[0][2] << " / "
                                 << direction[1][0] << " " << direction[1][1] << " " << direction[1][2] << " / "
                                 << direction[2][0] << " " << direction[2][1] << " " << direction[2][2] << ".");
      }
    }
  }
}

/** The axis along which an oriented section is one pixel thick. */
template <typename TImage>
unsigned int
SectionThinAxis(const TImage * image, unsigned int k)
{
  const auto & size = image->GetLargestPossibleRegion().GetSize();
  int          thin = -1;
  unsigned int thinCount = 0;
  for (unsigned int d = 0; d < 3; ++d)
  {
    if (size[d] == 1)
    {
      thin = static_cast<int>(d);
      ++thinCount;
    }
  }
  if (thinCount != 1 || size[0] * size[1] * size[2] == 0)
  {
    itkGenericExceptionMacro("Section " << k << " has size " << size[0] << " x " << size[1] << " x " << size[2]
                                        << "; an oriented section is a plane: one pixel thick along exactly one axis.");
  }
  return static_cast<unsigned int>(thin);
}

/** Annotated slices along each axis of a map annotated on slices of more than one orientation:
 * along axis a, the slices holding at least `minimumVoxels` voxels of the labels most of which
 * have no labelled voxel on the neighbouring slices along a. Counted twice: the second time
 * without the voxels that lie on a slice of another axis found the first time, which that slice
 * explains (a thick-sliced map whose object changes much from one axial slice to the next has
 * the sagittal lines of an unannotated axial slice half isolated along z, and it was taken for an
 * axial annotation). */
template <typename TImage>
std::array<std::vector<IndexValueType>, 3>
DetectSlicesPerAxis(const TImage *                                  image,
                    const std::vector<typename TImage::PixelType> & labels,
                    const LabelOccupancy<TImage> &                  occupancy,
                    std::size_t                                     minimumVoxels = 4)
{
  using LabelType = typename TImage::PixelType;
  const auto &              region = image->GetBufferedRegion();
  const auto &              size = region.GetSize();
  const LabelType *         p = image->GetBufferPointer();
  const std::size_t         stride[3] = { 1, size[0], size[0] * size[1] };
  const LabelSet<LabelType> set(labels);
  auto                      labelled = [&](std::size_t offset) {
    const LabelType v = p[offset];
    return v != LabelType{} && set.Contains(v);
  };
  // The slices along the last index axis that hold one of the labels (LabelOccupancy): the
  // counts skip the others, which hold no voxel to count (most of a sparse map's memory).
  std::vector<std::size_t> occupiedK;
  for (std::size_t k = 0; k < size[2]; ++k)
  {
    bool any = false;
    for (const LabelType label : labels)
    {
      const int l = occupancy.Find(label);
      any = any || (l >= 0 && occupancy.Occupied[static_cast<std::size_t>(l)][2][k]);
    }
    if (any)
    {
      occupiedK.push_back(k);
    }
  }
  // found[a][s]: slice s along a was found by the first count (empty: the first count).
  auto count = [&](const std::array<std::vector<char>, 3> & found) {
    std::array<std::vector<std::size_t>, 3> total, isolated;
    for (unsigned int a = 0; a < 3; ++a)
    {
      total[a].assign(size[a], 0);
      isolated[a].assign(size[a], 0);
    }
    for (const std::size_t k : occupiedK)
    {
      for (std::size_t j = 0; j < size[1]; ++j)
      {
        const std::size_t row = (k * size[1] + j) * size[0];
        for (std::size_t i = NextNonZero(p + row, 0, size[0]); i < size[0]; i = NextNonZero(p + row, i + 1, size[0]))
        {
          const std::size_t offset = row + i;
          if (!labelled(offset))
          {
            continue;
          }
          const std::size_t at[3] = { i, j, k };
          for (unsigned int a = 0; a < 3; ++a)
          {
            bool explained = false;
            for (unsigned int b = 0; b < 3 && !found[0].empty(); ++b)
            {
              explained = explained || (b != a && found[b][at[b]]);
            }
            if (explained)
            {
              continue;
            }
            ++total[a][at[a]];
            const bool below = at[a] > 0 && labelled(offset - stride[a]);
            const bool above = at[a] + 1 < size[a] && labelled(offset + stride[a]);
            isolated[a][at[a]] += !below && !above;
          }
        }
      }
    }
    std::array<std::vector<char>, 3> slices;
    for (unsigned int a = 0; a < 3; ++a)
    {
      slices[a].assign(size[a], 0);
      for (std::size_t s = 0; s < size[a]; ++s)
      {
        slices[a][s] = total[a][s] >= minimumVoxels && 2 * isolated[a][s] >= total[a][s];
      }
    }
    return slices;
  };
  const auto                                 first = count({});
  const auto                                 second = count(first);
  std::array<std::vector<IndexValueType>, 3> slices;
  for (unsigned int a = 0; a < 3; ++a)
  {
    for (std::size_t s = 0; s < size[a]; ++s)
    {
      if (second[a][s])
      {
        slices[a].push_back(region.GetIndex()[a] + static_cast<IndexValueType>(s));
      }
    }
  }
  return slices;
}
} // namespace interpolation_detail

template <typename TLabelImage>
DiscGuidedInterpolationImageFilter<TLabelImage>::DiscGuidedInterpolationImageFilter()
{
  this->DynamicMultiThreadingOn();
  // The label map is optional: oriented sections may be given instead.
  this->RemoveRequiredInputName("Primary");
  // Output 1: the interpolated distance, for the surface filter.
  this->SetNumberOfRequiredOutputs(2);
  this->SetNthOutput(1, this->MakeOutput(1));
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
  if (m_NumberOfSections > 0)
  {
    if (input)
    {
      itkExceptionMacro("Give either a label map or oriented sections, not both.");
    }
    for (unsigned int k = 0; k < m_NumberOfSections; ++k)
    {
      if (!this->GetSection(k))
      {
        itkExceptionMacro("Section " << k << " is missing.");
      }
    }
    return;
  }
  if (!input)
  {
    itkExceptionMacro("No input: give a label map (SetInput) or oriented sections (AddSection).");
  }
  interpolation_detail::CheckGeometry(input, "Image");
  if (input->GetLargestPossibleRegion().GetNumberOfPixels() == 0)
  {
    itkExceptionMacro("The label map has no voxels.");
  }
}

template <typename TLabelImage>
void
DiscGuidedInterpolationImageFilter<TLabelImage>::GenerateInputRequestedRegion()
{
  // Every input whole: the label map, the sections and the reference (whose grid alone is used).
  for (auto & name : this->GetInputNames())
  {
    if (DataObject * object = this->ProcessObject::GetInput(name))
    {
      object->SetRequestedRegionToLargestPossibleRegion();
    }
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
DetectSliceAxis(const TImage *                                  image,
                const LabelOccupancy<TImage> &                  occupancy,
                const std::vector<typename TImage::PixelType> & labels)
{
  // The axis whose occupied slices fill the smallest fraction of their span
  // (annotations leave empty slices between them); ties go to the coarser spacing, then to
  // the higher axis (axial for the usual image orientation). Labelled voxels on one slice only
  // along an axis are one annotated slice across that axis, however they lie within it (an
  // outline with gaps in-plane would otherwise make an in-plane axis look sparse).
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
    const auto occupied = std::count(any.begin(), any.end(), 1);
    if (occupied == 1)
    {
      return static_cast<unsigned int>(axis);
    }
    const auto   first = std::find(any.begin(), any.end(), 1);
    const auto   last = std::find(any.rbegin(), any.rend(), 1);
    const double span = static_cast<double>((any.rend() - last) - (first - any.begin()));
    const double fraction = static_cast<double>(occupied) / span;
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
AnnotatedSlicesPerLabel(const TImage *                                                            image,
                        const LabelOccupancy<TImage> &                                            occupancy,
                        const std::vector<typename TImage::PixelType> &                           labels,
                        unsigned int                                                              axis,
                        const std::vector<IndexValueType> &                                       allLabels,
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
/** Shared or per-label slices (see the class documentation). `labelSlices`: each label's own
 * annotated slices, `slices`: their union. Auto is per-label where per-label lists were given
 * and differ, or where the labels' own slices interleave: summed over the labels, more than a
 * fifth of the annotated slices within the span of a label's own slices lack it. Tiled atlases
 * kept every k-th slice stay far below (our development atlases: at most 2.2%; the frog's
 * tissues, which end and resume, 11.5%), a liver drawn on slices 10, 20, 30 and a kidney on 15
 * and 25 are at 3/8. */
inline DiscGuidedInterpolationImageFilterEnums::LabelSlices
ChooseLabelSlices(DiscGuidedInterpolationImageFilterEnums::LabelSlices rule,
                  const std::vector<std::vector<IndexValueType>> &     labelSlices,
                  const std::vector<IndexValueType> &                  slices,
                  bool                                                 perLabelListsGiven)
{
  using LabelSlicesEnum = DiscGuidedInterpolationImageFilterEnums::LabelSlices;
  if (rule != LabelSlicesEnum::Auto)
  {
    return rule;
  }
  if (std::all_of(labelSlices.begin(), labelSlices.end(), [&](const auto & l) { return l == labelSlices[0]; }))
  {
    return LabelSlicesEnum::Shared; // the same slices for every label: both rules agree
  }
  if (perLabelListsGiven)
  {
    return LabelSlicesEnum::PerLabel;
  }
  std::size_t inSpan = 0, lacking = 0;
  for (const auto & own : labelSlices)
  {
    const auto first = std::lower_bound(slices.begin(), slices.end(), own.front());
    const auto last = std::upper_bound(slices.begin(), slices.end(), own.back());
    const auto n = static_cast<std::size_t>(last - first);
    inSpan += n;
    lacking += n - own.size();
  }
  return 5 * lacking > inSpan ? LabelSlicesEnum::PerLabel : LabelSlicesEnum::Shared;
}
} // namespace interpolation_detail


template <typename TLabelImage>
void
DiscGuidedInterpolationImageFilter<TLabelImage>::GenerateOutputInformation()
{
  if (m_NumberOfSections == 0)
  {
    Superclass::GenerateOutputInformation();
    return;
  }
  LabelImageType * output = this->GetOutput();
  if (const auto * reference = this->GetReferenceImage())
  {
    interpolation_detail::CheckGeometry(reference, "Reference image");
    output->SetOrigin(reference->GetOrigin());
    output->SetSpacing(reference->GetSpacing());
    output->SetDirection(reference->GetDirection());
    output->SetLargestPossibleRegion(reference->GetLargestPossibleRegion());
    if (reference->GetLargestPossibleRegion().GetNumberOfPixels() == 0)
    {
      itkExceptionMacro("The reference image has no voxels.");
    }
    return;
  }
  if (!(m_OutputSpacing > 0.0) || !std::isfinite(m_OutputSpacing))
  {
    itkExceptionMacro("Oriented sections need an output grid: a reference image or a positive output spacing (got "
                      << m_OutputSpacing << " mm).");
  }
  // The sections' bounding box in LPS: every pixel's extent in its plane and half the
  // section's thickness across it.
  dgi::section_math::Vec3 lo, hi;
  lo.Fill(std::numeric_limits<double>::max());
  hi.Fill(std::numeric_limits<double>::lowest());
  for (unsigned int k = 0; k < m_NumberOfSections; ++k)
  {
    const LabelImageType * section = this->GetSection(k);
    if (!section)
    {
      itkExceptionMacro("Section " << k << " is missing.");
    }
    interpolation_detail::CheckGeometry(section, "Section " + std::to_string(k));
    const unsigned int thin = interpolation_detail::SectionThinAxis(section, k);
    const auto &       region = section->GetLargestPossibleRegion();
    for (unsigned int corner = 0; corner < 8; ++corner)
    {
      ContinuousIndex<double, 3> index;
      for (unsigned int d = 0; d < 3; ++d)
      {
        const double first = static_cast<double>(region.GetIndex()[d]);
        const double half = d == thin ? 0.5 : 0.5;
        index[d] = (corner >> d) & 1 ? first + static_cast<double>(region.GetSize()[d]) - 1.0 + half : first - half;
      }
      typename LabelImageType::PointType x;
      section->TransformContinuousIndexToPhysicalPoint(index, x);
      for (unsigned int d = 0; d < 3; ++d)
      {
        lo[d] = std::min(lo[d], x[d]);
        hi[d] = std::max(hi[d], x[d]);
      }
    }
  }
  typename LabelImageType::PointType   origin;
  typename LabelImageType::SpacingType spacing;
  typename LabelImageType::SizeType    size;
  double                               voxels = 1.0;
  for (unsigned int d = 0; d < 3; ++d)
  {
    spacing[d] = m_OutputSpacing;
    const double n = std::ceil((hi[d] - lo[d]) / m_OutputSpacing - 1e-9);
    size[d] = static_cast<SizeValueType>(std::max(1.0, n));
    voxels *= static_cast<double>(size[d]);
    origin[d] = lo[d] + 0.5 * m_OutputSpacing;
  }
  if (voxels > 4.0e9)
  {
    itkExceptionMacro("The output grid over the sections' bounding box would have "
                      << voxels << " voxels at " << m_OutputSpacing << " mm; raise the output spacing.");
  }
  typename LabelImageType::DirectionType direction;
  direction.SetIdentity();
  output->SetOrigin(origin);
  output->SetSpacing(spacing);
  output->SetDirection(direction);
  output->SetLargestPossibleRegion(RegionType(size));
}

template <typename TLabelImage>
void
DiscGuidedInterpolationImageFilter<TLabelImage>::GenerateData()
{
  const LabelImageType * input = m_NumberOfSections == 0 ? this->GetInput() : nullptr;
  this->GetDistanceOutput()->Initialize(); // the last update's distance, if kept, is freed
  m_EstimatedMemory = 0;
  m_MemoryEstimate = {};
  m_RunMemory = 0.0;
  m_UsedAxisSlices = {};
  m_UsedSectionOrder.clear();
  m_UsedSlices.clear();
  m_UsedLabelSlices = LabelSlicesEnum::Shared;
  m_LabelGroups.clear();

  // Sections with poses: the annotated slices of the label map (one sequence, or one per axis
  // for slices along several axes), or the oriented sections.
  LabelListType                    labels = this->RequestedLabels();
  std::vector<SectionSequenceType> sequences;
  if (input)
  {
    sequences = this->LabelMapSequences(input, labels);
  }
  else
  {
    sequences.push_back(this->OrientedSections(labels));
  }
  m_UsedLabels = labels;
  if (input && this->NothingToInterpolate())
  {
    // Every slice between the first and the last annotated one is annotated: the interpolation
    // would give back the input (each section thresholds to what was drawn), after computing
    // every section's distances, discs and correspondences for nothing (1.7 GB and 6 s on a
    // fully labelled 512^3 map). The caller warns (the used slices say why).
    this->AllocateOutputs();
    const auto n = input->GetBufferedRegion().GetNumberOfPixels();
    std::copy(input->GetBufferPointer(), input->GetBufferPointer() + n, this->GetOutput()->GetBufferPointer());
    m_DiscCounts.clear();
    m_KeptSections.clear();
    m_KeptCorrespondences.clear();
    return;
  }
  // Nothing large is allocated yet: the sections' pixels only. Estimate the run, then allocate.
  this->CheckMemoryOfRun(sequences, labels);
  this->AllocateOutputs();
  {
    // Every voxel is written below; a large map faults in 2 MB pages where the system allows.
    LabelImageType * output = this->GetOutput();
    dgi::AdviseHugePages(output->GetBufferPointer(),
                         output->GetBufferedRegion().GetNumberOfPixels() * sizeof(LabelType));
  }

  // The interpolation of each sequence: distances, discs, correspondences, label function.
  auto interpolators = this->InterpolateSequences(sequences, labels, input != nullptr);
  m_DiscCounts = interpolators[0]->GetDiscCounts();
  std::vector<const InterpolatorType *> sequenceList;
  for (const auto & interpolator : interpolators)
  {
    sequenceList.push_back(interpolator.get());
  }
  dgi::ThrowIfAborted(this);

  this->SampleDenseMap(sequenceList, input, labels);
  if (input && m_UsedSectionLayout == SectionLayoutEnum::SlicesAlongSeveralAxes)
  {
    this->RestoreAnnotatedSlices(input, labels);
  }
  if (input && !m_LabelGroups.empty())
  {
    this->RestoreGroupSlices(input);
  }
  if (!input)
  {
    this->CheckOutputHoldsTheObject();
  }
  m_KeptSections.clear();
  m_KeptCorrespondences.clear();
  if (m_KeepIntermediates)
  {
    // Copied where the distance function, which reads them, is kept too.
    if (m_KeepDistanceFunction)
    {
      m_KeptSections = interpolators[0]->GetUnionSections();
      m_KeptCorrespondences = interpolators[0]->GetCorrespondences();
    }
    else
    {
      m_KeptSections = std::move(interpolators[0]->GetUnionSections());
      m_KeptCorrespondences = std::move(interpolators[0]->GetCorrespondences());
    }
  }
  if (m_KeepDistanceFunction)
  {
    this->GetDistanceOutput()->SetSequences(std::move(interpolators), labels, this->Combination(), m_RunMemory);
  }
}

template <typename TLabelImage>
bool
DiscGuidedInterpolationImageFilter<TLabelImage>::NothingToInterpolate() const
{
  // Slices found in the map itself hold every voxel of the labels (listed slices may leave
  // some out, which the interpolation then overwrites); the kept distance function and the
  // intermediates need the whole computation.
  if (m_UsedSectionLayout != SectionLayoutEnum::SlicesAlongOneAxis || m_KeepDistanceFunction || m_KeepIntermediates ||
      !m_AnnotatedSlices.empty() || !m_LabelAnnotatedSlices.empty())
  {
    return false;
  }
  auto consecutive = [](const SliceListType & slices) {
    return std::adjacent_find(slices.begin(), slices.end(), [](IndexValueType a, IndexValueType b) {
             return b != a + 1;
           }) == slices.end();
  };
  if (m_LabelGroups.empty())
  {
    return consecutive(m_UsedSlices);
  }
  return std::all_of(
    m_LabelGroups.begin(), m_LabelGroups.end(), [&](const auto & group) { return consecutive(group.second); });
}

template <typename TLabelImage>
DataObject::Pointer
DiscGuidedInterpolationImageFilter<TLabelImage>::MakeOutput(ProcessObject::DataObjectPointerArraySizeType index)
{
  if (index == 1)
  {
    return DistanceType::New().GetPointer();
  }
  return Superclass::MakeOutput(index);
}

template <typename TLabelImage>
auto
DiscGuidedInterpolationImageFilter<TLabelImage>::RequestedLabels() const -> LabelListType
{
  LabelListType labels = m_Labels;
  std::sort(labels.begin(), labels.end());
  labels.erase(std::unique(labels.begin(), labels.end()), labels.end());
  for (const LabelType label : labels)
  {
    if (label == LabelType{})
    {
      itkExceptionMacro("Label 0 is the background and cannot be interpolated.");
    }
  }
  return labels;
}

template <typename TLabelImage>
auto
DiscGuidedInterpolationImageFilter<TLabelImage>::LabelMapSequences(const LabelImageType * input, LabelListType & labels)
  -> std::vector<SectionSequenceType>
{
  const interpolation_detail::LabelOccupancy<LabelImageType> occupancy(input);
  if (occupancy.Labels.empty())
  {
    itkExceptionMacro("The label map is empty: no voxel has a non-zero label, so there is nothing to interpolate.");
  }
  if (labels.empty())
  {
    labels = occupancy.Labels;
  }
  for (const LabelType label : labels)
  {
    if (occupancy.Find(label) < 0)
    {
      itkExceptionMacro("Label " << interpolation_detail::Print(label) << " does not occur in the label map.");
    }
  }
  // Slices along several axes?
  std::array<SliceListType, 3> axisSlices;
  unsigned int                 annotatedAxes = 0;
  if (m_SliceAxis < 0 && m_AnnotatedSlices.empty() && m_LabelAnnotatedSlices.empty())
  {
    axisSlices = interpolation_detail::DetectSlicesPerAxis(input, labels, occupancy);
    for (const auto & list : axisSlices)
    {
      annotatedAxes += list.size() >= 2;
    }
  }
  if (annotatedAxes < 2)
  {
    return this->OneAxisSequences(input, occupancy, labels);
  }
  m_UsedSliceAxis = -1;
  m_UsedSectionLayout = SectionLayoutEnum::SlicesAlongSeveralAxes;
  m_UsedAxisSlices = axisSlices;
  std::vector<SectionSequenceType> sequences;
  for (unsigned int a = 0; a < ImageDimension; ++a)
  {
    if (axisSlices[a].size() < 2)
    {
      continue;
    }
    SectionSequenceType sections;
    for (const IndexValueType s : axisSlices[a])
    {
      sections.push_back(interpolation_detail::SliceSection(input, a, s));
    }
    sequences.push_back(std::move(sections));
  }
  return sequences;
}

template <typename TLabelImage>
auto
DiscGuidedInterpolationImageFilter<TLabelImage>::OneAxisSequences(
  const LabelImageType *                                       input,
  const interpolation_detail::LabelOccupancy<LabelImageType> & occupancy,
  const LabelListType &                                        labels) -> std::vector<SectionSequenceType>
{
  const unsigned int axis = m_SliceAxis >= 0 ? static_cast<unsigned int>(m_SliceAxis)
                                             : interpolation_detail::DetectSliceAxis(input, occupancy, labels);
  m_UsedSliceAxis = static_cast<int>(axis);
  m_UsedSectionLayout = SectionLayoutEnum::SlicesAlongOneAxis;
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
  m_UsedAxisSlices[axis] = slices;
  m_UsedLabelSlices =
    interpolation_detail::ChooseLabelSlices(m_LabelSlices, labelSlices, slices, !m_LabelAnnotatedSlices.empty());
  // The groups of labels with the same annotated slices: one group of every label on every
  // annotated slice where the slices are shared.
  m_LabelGroups.clear();
  for (std::size_t l = 0; l < labels.size(); ++l)
  {
    const SliceListType & own = m_UsedLabelSlices == LabelSlicesEnum::Shared ? slices : labelSlices[l];
    const auto            group =
      std::find_if(m_LabelGroups.begin(), m_LabelGroups.end(), [&](const auto & g) { return g.second == own; });
    if (group == m_LabelGroups.end())
    {
      m_LabelGroups.push_back({ { labels[l] }, own });
    }
    else
    {
      group->first.push_back(labels[l]);
    }
  }
  if (std::none_of(m_LabelGroups.begin(), m_LabelGroups.end(), [](const auto & g) { return g.second.size() >= 2; }))
  {
    itkExceptionMacro("Per-label slices: every label is annotated on one slice only along axis "
                      << axis << ", so no label can be interpolated (set the label slices to shared to interpolate "
                      << "between the slices of different labels).");
  }
  const bool                       nothing = this->NothingToInterpolate();
  std::vector<SectionSequenceType> sequences;
  for (const auto & group : m_LabelGroups)
  {
    if (group.second.size() < 2 || nothing)
    {
      continue; // one slice: kept as drawn (RestoreGroupSlices); nothing to interpolate: no sections
    }
    SectionSequenceType sections;
    for (const IndexValueType s : group.second)
    {
      sections.push_back(interpolation_detail::SliceSection(input, axis, s));
    }
    sequences.push_back(std::move(sections));
  }
  if (m_LabelGroups.size() == 1)
  {
    m_LabelGroups.clear(); // one sequence of every label: nothing to combine or restore
  }
  return sequences;
}

template <typename TLabelImage>
auto
DiscGuidedInterpolationImageFilter<TLabelImage>::InterpolateSequences(std::vector<SectionSequenceType> & sequences,
                                                                      const LabelListType &              labels,
                                                                      bool                               fromLabelMap)
  -> std::vector<std::unique_ptr<InterpolatorType>>
{
  dgi::SectionInterpolationParameters parameters;
  parameters.Method = m_Method;
  parameters.ChamferMask = m_ChamferMask;
  parameters.SectionMargin = m_SectionMargin;
  parameters.Disc = m_DiscParameters;
  parameters.Alignment = m_AlignmentParameters;
  // Where only the dense map of the input's own slices is sampled (no kept distance function,
  // no kept intermediates), every read of a correspondence field falls on one of its pixels: parallel
  // slices of one grid project pixel onto pixel, and the grid's voxels lie on the slices'
  // pixels. The band's margin, which covers the bilinear cells of reads between pixels, is then
  // not needed: a smaller band, the same labels.
  // The curvature term reads the fields of the neighbouring pairs at moved points, between
  // pixels: it needs the margin.
  const bool curved = m_Curvature && DiscGuidedInterpolationImageFilterEnums::MovesAlongCorrespondence(m_Method);
  const bool readsOnPixels = fromLabelMap && !m_KeepDistanceFunction && !m_KeepIntermediates && !curved;
  parameters.BandMarginPixels = readsOnPixels ? 0.0 : m_BandMarginPixels;
  parameters.MaximumDirectionAngle = m_MaximumDirectionAngle;
  parameters.KeepIntersection = m_KeepIntersection;
  parameters.Curvature = m_Curvature;
  this->GetMultiThreader()->SetNumberOfWorkUnits(this->GetNumberOfWorkUnits());
  // The labels of each sequence: those of its group (per-label slices), else every label.
  std::vector<LabelListType> sequenceLabels;
  for (const auto & group : m_LabelGroups)
  {
    if (group.second.size() >= 2)
    {
      sequenceLabels.push_back(group.first);
    }
  }
  std::vector<std::unique_ptr<InterpolatorType>> interpolators;
  for (std::size_t q = 0; q < sequences.size(); ++q)
  {
    // The sequences take progress from 0 to 0.4.
    const float share = 0.4f / static_cast<float>(sequences.size());
    interpolators.push_back(std::make_unique<InterpolatorType>(std::move(sequences[q]),
                                                               sequenceLabels.empty() ? labels : sequenceLabels[q],
                                                               parameters,
                                                               this,
                                                               share * static_cast<float>(q),
                                                               share * static_cast<float>(q + 1)));
    sequences[q] = {}; // the interpolator took the sections and freed their pixels
  }
  return interpolators;
}

template <typename TLabelImage>
void
DiscGuidedInterpolationImageFilter<TLabelImage>::SampleDenseMap(
  const std::vector<const InterpolatorType *> & interpolators,
  const LabelImageType *                        input,
  const LabelListType &                         labels)
{
  LabelImageType * output = this->GetOutput();
  // Sample the interpolated labels onto the output grid, in blocks of slices so that progress
  // advances steadily and an abort is honoured promptly. Voxels of labels that are not
  // interpolated keep their value. Several sequences are combined by EvaluateSequences (one
  // per orientation) or EvaluateLabelGroups (one per group of labels).
  const interpolation_detail::LabelSet<LabelType> interpolated(labels);
  auto keepOriginal = [&](const typename LabelImageType::IndexType & index, LabelType * out) {
    const LabelType * original = input ? input->GetBufferPointer() + input->ComputeOffset(index) : nullptr;
    return [original, out, &interpolated](std::size_t s) {
      if (!original)
      {
        return false;
      }
      const LabelType v = original[s];
      if (v != LabelType{} && !interpolated.Contains(v))
      {
        out[s] = v;
        return true;
      }
      return false;
    };
  };
  auto sample = [&](const RegionType & region) {
    dgi::SampleRowsOnImageGrid(
      output,
      region,
      [&](const dgi::section_math::Vec3 &            x0,
          const dgi::section_math::Vec3 &            dx,
          const typename LabelImageType::IndexType & index,
          SizeValueType                              n,
          LabelType *                                out) {
        auto keep = keepOriginal(index, out);
        if (interpolators.size() == 1)
        {
          interpolators[0]->GetFunction().EvaluateRow(x0, dx, n, out, keep);
          return;
        }
        const bool groups = this->Combination() == dgi::SequenceCombination::LabelGroups;
        for (SizeValueType s = 0; s < n; ++s)
        {
          if (!keep(s))
          {
            const auto x = x0 + (dx * (static_cast<double>(s)));
            double     d;
            out[s] =
              groups ? dgi::EvaluateLabelGroups(interpolators, x, d) : dgi::EvaluateSequences(interpolators, x, d);
          }
        }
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
    this->UpdateProgress(0.4f + 0.6f * static_cast<float>(b + 1) / static_cast<float>(blocks));
    dgi::ThrowIfAborted(this);
  }
}

template <typename TLabelImage>
template <typename TCopy>
void
DiscGuidedInterpolationImageFilter<TLabelImage>::CopySliceVoxels(const LabelImageType * input,
                                                                 unsigned int           axis,
                                                                 IndexValueType         index,
                                                                 TCopy                  copy)
{
  RegionType slice = input->GetLargestPossibleRegion();
  slice.SetIndex(axis, index);
  slice.SetSize(axis, 1);
  ImageRegionConstIterator<LabelImageType> from(input, slice);
  ImageRegionIterator<LabelImageType>      to(this->GetOutput(), slice);
  for (; !from.IsAtEnd(); ++from, ++to)
  {
    if (copy(from.Get()))
    {
      to.Set(from.Get());
    }
  }
}

template <typename TLabelImage>
void
DiscGuidedInterpolationImageFilter<TLabelImage>::RestoreAnnotatedSlices(const LabelImageType * input,
                                                                        const LabelListType &  labels)
{
  // Slices along several axes: each sequence interpolates between its own slices only, so the
  // annotated slices of the other axes get their voxels back.
  const interpolation_detail::LabelSet<LabelType> set(labels);
  for (unsigned int a = 0; a < ImageDimension; ++a)
  {
    for (const IndexValueType s : m_UsedAxisSlices[a])
    {
      this->CopySliceVoxels(input, a, s, [&set](LabelType v) { return v == LabelType{} || set.Contains(v); });
    }
  }
}

template <typename TLabelImage>
void
DiscGuidedInterpolationImageFilter<TLabelImage>::RestoreGroupSlices(const LabelImageType * input)
{
  const unsigned int axis = static_cast<unsigned int>(m_UsedSliceAxis);
  for (const auto & group : m_LabelGroups)
  {
    const interpolation_detail::LabelSet<LabelType> set(group.first);
    for (const IndexValueType s : group.second)
    {
      this->CopySliceVoxels(input, axis, s, [&set](LabelType v) { return v != LabelType{} && set.Contains(v); });
    }
  }
}

template <typename TLabelImage>
void
DiscGuidedInterpolationImageFilter<TLabelImage>::CheckOutputHoldsTheObject() const
{
  const LabelImageType * output = this->GetOutput();
  const LabelType *      p = output->GetBufferPointer();
  const auto             n = output->GetBufferedRegion().GetNumberOfPixels();
  if (std::all_of(p, p + n, [](LabelType v) { return v == LabelType{}; }))
  {
    itkExceptionMacro("No voxel of the output grid lies inside the interpolated object: the oriented sections "
                      "do not overlap the output grid (check the reference image, or the sections' poses).");
  }
}

template <typename TLabelImage>
auto
DiscGuidedInterpolationImageFilter<TLabelImage>::OrientedSections(LabelListType & labels)
  -> std::vector<dgi::AnnotatedSection<LabelType>>
{
  using Section = dgi::AnnotatedSection<LabelType>;
  std::vector<Section> sections;
  std::set<LabelType>  present;
  for (unsigned int k = 0; k < m_NumberOfSections; ++k)
  {
    const LabelImageType * image = this->GetSection(k);
    interpolation_detail::CheckGeometry(image, "Section " + std::to_string(k));
    const unsigned int thin = interpolation_detail::SectionThinAxis(image, k);
    Section            section =
      interpolation_detail::SliceSection(image, thin, image->GetLargestPossibleRegion().GetIndex()[thin]);
    for (const LabelType v : section.Pixels)
    {
      if (v != LabelType{})
      {
        present.insert(v);
      }
    }
    sections.push_back(std::move(section));
  }
  if (sections.size() < 2)
  {
    itkExceptionMacro("Interpolation needs at least two oriented sections; got " << sections.size() << ".");
  }
  if (present.empty())
  {
    itkExceptionMacro("Every oriented section is empty: no pixel has a non-zero label, so there is nothing to "
                      "interpolate.");
  }
  if (labels.empty())
  {
    labels.assign(present.begin(), present.end());
  }
  for (const LabelType label : labels)
  {
    if (!present.count(label))
    {
      itkExceptionMacro("Label " << interpolation_detail::Print(label) << " is absent from every oriented section.");
    }
  }
  const std::vector<std::size_t> order = this->SweepOrder(sections);
  std::vector<Section>           sorted;
  for (const std::size_t k : order)
  {
    sorted.push_back(std::move(sections[k]));
    m_UsedSectionOrder.push_back(static_cast<IndexValueType>(k));
  }
  m_UsedSliceAxis = -1;
  m_UsedSectionLayout = SectionLayoutEnum::OrientedSections;
  return sorted;
}

template <typename TLabelImage>
std::vector<std::size_t>
DiscGuidedInterpolationImageFilter<TLabelImage>::SweepOrder(
  std::vector<dgi::AnnotatedSection<LabelType>> & sections) const
{
  // Consistent normals along the sweep. All parallel: sorted by position along the first
  // normal (stable), every normal that one. Otherwise: each normal agrees with the previous one,
  // and all flip together so that the sweep advances along them.
  const auto & n0 = sections[0].Pose.Normal;
  bool         parallel = true;
  for (const auto & s : sections)
  {
    parallel = parallel && std::abs(std::abs(s.Pose.Normal * n0) - 1.0) <= 1e-9;
  }
  std::vector<std::size_t> order(sections.size());
  for (std::size_t k = 0; k < order.size(); ++k)
  {
    order[k] = k;
  }
  auto centre = [](const dgi::SectionPose & pose) {
    return pose.ToPhysical(0.5 * (static_cast<double>(pose.Size[0]) - 1.0),
                           0.5 * (static_cast<double>(pose.Size[1]) - 1.0));
  };
  if (parallel)
  {
    const dgi::section_math::Vec3 n = n0;
    std::vector<double>           height(sections.size());
    for (std::size_t k = 0; k < sections.size(); ++k)
    {
      sections[k].Pose.Normal = n;
      height[k] = n * sections[k].Pose.Origin;
    }
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return height[a] < height[b]; });
    for (std::size_t k = 1; k < order.size(); ++k)
    {
      const double gap = height[order[k]] - height[order[k - 1]];
      if (!(gap > 1e-6 * std::min(sections[order[k]].Thickness, sections[order[k - 1]].Thickness)))
      {
        itkExceptionMacro("Sections " << order[k - 1] << " and " << order[k]
                                      << " lie in the same plane; give each plane once.");
      }
    }
  }
  else
  {
    double advance = 0.0;
    for (std::size_t k = 1; k < sections.size(); ++k)
    {
      auto &       n = sections[k].Pose.Normal;
      const auto & previous = sections[k - 1].Pose.Normal;
      if ((n * previous) < 0.0)
      {
        n = n * -1.0;
      }
      const double c = n * previous;
      if (c < 0.5)
      {
        itkExceptionMacro("Sections " << k - 1 << " and " << k << " are "
                                      << std::acos(std::min(1.0, c)) * 180.0 / 3.14159265358979323846
                                      << " degrees apart; neighbouring oriented sections must be within 60 degrees "
                                         "of each other (a sweep).");
      }
      if (c > 1.0 - 1e-9 && std::abs(sections[k - 1].Pose.Height(sections[k].Pose.Origin)) <=
                              1e-6 * std::min(sections[k].Thickness, sections[k - 1].Thickness))
      {
        itkExceptionMacro("Sections " << k - 1 << " and " << k << " lie in the same plane; give each plane once.");
      }
      advance += sections[k - 1].Pose.Height(centre(sections[k].Pose));
    }
    if (advance < 0.0)
    {
      for (auto & s : sections)
      {
        s.Pose.Normal = s.Pose.Normal * -1.0;
      }
    }
  }
  return order;
}

template <typename TLabelImage>
void
DiscGuidedInterpolationImageFilter<TLabelImage>::CheckMemoryOfRun(
  const std::vector<std::vector<dgi::AnnotatedSection<LabelType>>> & sequences,
  const LabelListType &                                              labels)
{
  const double label = sizeof(LabelType);
  // The inputs (held by the caller throughout) and the output image.
  double inputs = 0.0;
  if (const LabelImageType * input = this->GetInput())
  {
    inputs += label * static_cast<double>(input->GetBufferedRegion().GetNumberOfPixels());
  }
  for (unsigned int k = 0; k < m_NumberOfSections; ++k)
  {
    inputs += label * static_cast<double>(this->GetSection(k)->GetBufferedRegion().GetNumberOfPixels());
  }
  const double output = label * static_cast<double>(this->GetOutput()->GetRequestedRegion().GetNumberOfPixels());
  // The sections: their pixels, the union's distance field (a float per pixel), each label's
  // distance field over its box (with several labels), the temporary masks of each worker.
  const bool disc = DiscGuidedInterpolationImageFilterEnums::MovesAlongCorrespondence(m_Method);
  double     sectionBytes = 0.0, fieldBytes = 0.0, largest = 0.0;
  for (const auto & sequence : sequences)
  {
    std::map<std::array<std::size_t, 2>, std::vector<std::array<std::size_t, 4>>> boxes; // per grid size, per label
    for (const auto & s : sequence)
    {
      const double pixels = static_cast<double>(s.Pixels.size());
      largest = std::max(largest, pixels);
      sectionBytes += pixels * (label + 4.0);
      // Correspondence fields: three floats per pixel on a band of each section of a pair
      // (at most the section), towards both neighbours.
      fieldBytes += disc ? 2.0 * 12.0 * pixels : 0.0;
      if (labels.size() > 1)
      {
        auto & b =
          boxes
            .emplace(s.Pose.Size,
                     std::vector<std::array<std::size_t, 4>>(labels.size(), { s.Pose.Size[0], s.Pose.Size[1], 0, 0 }))
            .first->second;
        for (std::size_t j = 0, p = 0; j < s.Pose.Size[1]; ++j)
        {
          for (std::size_t i = 0; i < s.Pose.Size[0]; ++i, ++p)
          {
            const auto it = std::lower_bound(labels.begin(), labels.end(), s.Pixels[p]);
            if (s.Pixels[p] != LabelType{} && it != labels.end() && *it == s.Pixels[p])
            {
              auto & box = b[static_cast<std::size_t>(it - labels.begin())];
              box = { std::min(box[0], i), std::min(box[1], j), std::max(box[2], i + 1), std::max(box[3], j + 1) };
            }
          }
        }
      }
    }
    for (const auto & s : sequence)
    {
      const auto found = boxes.find(s.Pose.Size);
      if (found == boxes.end())
      {
        continue;
      }
      for (const auto & box : found->second)
      {
        if (box[2] > box[0])
        {
          const double m = m_SectionMargin;
          sectionBytes += 4.0 * std::min<double>(static_cast<double>(s.Pose.Size[0]), box[2] - box[0] + 2.0 * m) *
                          std::min<double>(static_cast<double>(s.Pose.Size[1]), box[3] - box[1] + 2.0 * m);
        }
      }
    }
  }
  const double workers = std::max<double>(1.0, this->GetNumberOfWorkUnits());
  // Each worker's masks and rows, and about 1 MB of its own (stack, allocator arena).
  const double temporaries = workers * (largest * (disc ? 16.0 : 4.0) + 1048576.0);
  // And 10% for the allocator's overhead and the small vectors not counted: measured peaks
  // stay below the estimate (doc/reliability.md, "Memory limits").
  m_RunMemory = 1.1 * (inputs + output + sectionBytes + fieldBytes + temporaries);
  MemoryEstimate estimate;
  estimate.Bytes = m_RunMemory;
  estimate.Parts = { { "inputs", inputs },
                     { "output image", output },
                     { "sections and their distance fields", sectionBytes + temporaries } };
  if (disc)
  {
    estimate.Parts.push_back({ "correspondence fields", fieldBytes });
  }
  interpolation_detail::CheckMemoryBudget(estimate, m_MemoryBudget, m_EstimatedMemory, m_MemoryEstimate);
}

template <typename TLabelImage>
void
DiscGuidedInterpolationImageFilter<TLabelImage>::PrintSelf(std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "Method: " << m_Method << std::endl;
  os << indent << "SliceAxis: " << m_SliceAxis << std::endl;
  os << indent << "UsedSliceAxis: " << m_UsedSliceAxis << std::endl;
  os << indent << "UsedSectionLayout: " << m_UsedSectionLayout << std::endl;
  os << indent << "Labels:";
  for (const auto l : m_Labels)
  {
    os << ' ' << interpolation_detail::Print(l);
  }
  os << std::endl;
  os << indent << "AnnotatedSlices: " << m_AnnotatedSlices.size() << " given" << std::endl;
  os << indent << "LabelAnnotatedSlices: " << m_LabelAnnotatedSlices.size() << " labels" << std::endl;
  os << indent << "LabelSlices: " << m_LabelSlices << std::endl;
  os << indent << "UsedLabelSlices: " << m_UsedLabelSlices << std::endl;
  os << indent << "ChamferMask: " << m_ChamferMask << std::endl;
  os << indent << "SectionMargin: " << m_SectionMargin << std::endl;
  os << indent << "DiscParameters: minimum radius " << m_DiscParameters.MinimumRadiusPixels << " px, coverage "
     << m_DiscParameters.CoverageFactor << ", external " << m_DiscParameters.External << std::endl;
  os << indent << "AlignmentParameters: area ratio " << m_AlignmentParameters.MaximumAreaRatio << ", overlap "
     << m_AlignmentParameters.MinimumAlignedOverlap << ", ambiguity " << m_AlignmentParameters.AmbiguityRatio
     << std::endl;
  os << indent << "MaximumDirectionAngle: " << m_MaximumDirectionAngle << std::endl;
  os << indent << "KeepIntersection: " << m_KeepIntersection << std::endl;
  os << indent << "Curvature: " << m_Curvature << std::endl;
  os << indent << "BandMarginPixels: " << m_BandMarginPixels << std::endl;
  os << indent << "KeepIntermediates: " << m_KeepIntermediates << std::endl;
  os << indent << "KeepDistanceFunction: " << m_KeepDistanceFunction << std::endl;
}

} // namespace itk

#endif
