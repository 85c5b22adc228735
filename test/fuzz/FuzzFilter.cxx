// libFuzzer harness: itk::DiscGuidedInterpolationImageFilter (ITKModule/include) on small
// random inputs. The first byte picks the mode:
//  - a sparse label map: up to 12^3 voxels, random (also anisotropic) spacing, random labels
//    (0-4) on 0-5 random slices along a random axis, every method, axis auto or given, optional
//    label and slice lists, surfaces on or off;
//  - oriented sections: 2-5 single-slice images (up to 10 x 10, labels 0-3) with random poses
//    (rotation, origin, pixel spacing) and a reference image (up to 12^3) or an output spacing.
// Valid outcomes: an output on the expected grid, or an itk::ExceptionObject.
#include "itkDiscGuidedInterpolationImageFilter.h"
#include "itkDiscGuidedInterpolationSurfaceFilter.h"

#include <fuzzer/FuzzedDataProvider.h>

#include <algorithm>
#include <array>
#include <cmath>

namespace
{
using ImageType = itk::Image<unsigned char, 3>;
using FilterType = itk::DiscGuidedInterpolationImageFilter<ImageType>;

double
PickSpacing(FuzzedDataProvider & in)
{
  static const double values[8] = { 1.0, 0.5, 2.0, 0.3, 3.0, 1.25, 0.8, 5.0 };
  return values[in.ConsumeIntegralInRange<int>(0, 7)];
}

/** A random rotation matrix (Gram-Schmidt of three random vectors; identity when degenerate). */
ImageType::DirectionType
PickDirection(FuzzedDataProvider & in)
{
  ImageType::DirectionType d;
  d.SetIdentity();
  if (!in.ConsumeBool())
  {
    return d;
  }
  std::array<std::array<double, 3>, 3> v{};
  for (auto & c : v)
  {
    for (auto & x : c)
    {
      x = in.ConsumeIntegralInRange<int>(-8, 8) / 8.0;
    }
  }
  auto dot = [](const std::array<double, 3> & a, const std::array<double, 3> & b) {
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  };
  for (int c = 0; c < 2; ++c)
  {
    for (int p = 0; p < c; ++p)
    {
      const double k = dot(v[c], v[p]);
      for (int r = 0; r < 3; ++r)
      {
        v[c][r] -= k * v[p][r];
      }
    }
    const double n = std::sqrt(dot(v[c], v[c]));
    if (n < 1e-3)
    {
      return d;
    }
    for (auto & x : v[c])
    {
      x /= n;
    }
  }
  v[2] = { v[0][1] * v[1][2] - v[0][2] * v[1][1],
           v[0][2] * v[1][0] - v[0][0] * v[1][2],
           v[0][0] * v[1][1] - v[0][1] * v[1][0] };
  for (int c = 0; c < 3; ++c)
  {
    for (int r = 0; r < 3; ++r)
    {
      d[r][c] = v[c][r];
    }
  }
  return d;
}

void
FillSlice(FuzzedDataProvider & in, ImageType * image, const ImageType::RegionType & slice, unsigned char labels)
{
  // Either a random box of one label, or pixels from the input bytes.
  const bool box = in.ConsumeBool();
  if (box)
  {
    ImageType::RegionType r = slice;
    for (unsigned int d = 0; d < 3; ++d)
    {
      const auto n = static_cast<long>(slice.GetSize(d));
      const long a = in.ConsumeIntegralInRange<long>(0, n - 1);
      const long b = in.ConsumeIntegralInRange<long>(a, n - 1);
      r.SetIndex(d, slice.GetIndex(d) + a);
      r.SetSize(d, static_cast<itk::SizeValueType>(b - a + 1));
    }
    const unsigned char                 label = in.ConsumeIntegralInRange<unsigned char>(1, labels);
    itk::ImageRegionIterator<ImageType> it(image, r);
    for (; !it.IsAtEnd(); ++it)
    {
      it.Set(label);
    }
    return;
  }
  itk::ImageRegionIterator<ImageType> it(image, slice);
  for (; !it.IsAtEnd(); ++it)
  {
    const unsigned char v = in.ConsumeIntegral<unsigned char>();
    it.Set(v < 128 ? 0 : static_cast<unsigned char>(1 + v % labels));
  }
}

void
LabelMapMode(FuzzedDataProvider & in, FilterType * filter)
{
  auto                image = ImageType::New();
  ImageType::SizeType size;
  for (unsigned int d = 0; d < 3; ++d)
  {
    size[d] = in.ConsumeIntegralInRange<unsigned int>(1, 12);
  }
  image->SetRegions(size);
  ImageType::SpacingType spacing;
  for (unsigned int d = 0; d < 3; ++d)
  {
    spacing[d] = PickSpacing(in);
  }
  image->SetSpacing(spacing);
  image->SetDirection(PickDirection(in));
  image->Allocate(true);
  const int           axis = in.ConsumeIntegralInRange<int>(0, 2);
  const unsigned char labels = in.ConsumeIntegralInRange<unsigned char>(1, 4);
  const int           count = in.ConsumeIntegralInRange<int>(0, 5);
  std::vector<long>   slices;
  for (int k = 0; k < count; ++k)
  {
    const long            s = in.ConsumeIntegralInRange<long>(0, static_cast<long>(size[axis]) - 1);
    ImageType::RegionType slice(size);
    slice.SetIndex(axis, s);
    slice.SetSize(axis, 1);
    FillSlice(in, image, slice, labels);
    slices.push_back(s);
  }
  filter->SetInput(image);
  filter->SetSliceAxis(in.ConsumeBool() ? -1 : in.ConsumeIntegralInRange<int>(0, 2));
  if (in.ConsumeBool())
  {
    FilterType::SliceListType list;
    for (const long s : slices)
    {
      list.push_back(in.ConsumeBool() ? s : in.ConsumeIntegralInRange<long>(-2, 13));
    }
    filter->SetAnnotatedSlices(list);
  }
  if (in.ConsumeBool())
  {
    filter->SetLabels({ in.ConsumeIntegralInRange<unsigned char>(0, 5) });
  }
}

void
SectionMode(FuzzedDataProvider & in, FilterType * filter)
{
  const int n = in.ConsumeIntegralInRange<int>(2, 5);
  // The sweep: a common direction, or one of its own per section.
  const ImageType::DirectionType common = PickDirection(in);
  const bool                     own = in.ConsumeBool();
  for (int k = 0; k < n; ++k)
  {
    auto                section = ImageType::New();
    ImageType::SizeType size{
      { in.ConsumeIntegralInRange<unsigned int>(1, 10), in.ConsumeIntegralInRange<unsigned int>(1, 10), 1 }
    };
    section->SetRegions(size);
    ImageType::SpacingType spacing;
    spacing[0] = spacing[1] = PickSpacing(in);
    spacing[2] = PickSpacing(in);
    section->SetSpacing(spacing);
    section->SetDirection(own ? PickDirection(in) : common);
    ImageType::PointType origin;
    for (unsigned int d = 0; d < 3; ++d)
    {
      origin[d] = in.ConsumeIntegralInRange<int>(-40, 40) / 4.0;
    }
    section->SetOrigin(origin);
    section->Allocate(true);
    FillSlice(in, section, section->GetLargestPossibleRegion(), 3);
    filter->AddSection(section);
  }
  if (in.ConsumeBool())
  {
    auto                reference = ImageType::New();
    ImageType::SizeType size;
    for (unsigned int d = 0; d < 3; ++d)
    {
      size[d] = in.ConsumeIntegralInRange<unsigned int>(1, 12);
    }
    reference->SetRegions(size);
    ImageType::SpacingType spacing;
    for (unsigned int d = 0; d < 3; ++d)
    {
      spacing[d] = PickSpacing(in);
    }
    reference->SetSpacing(spacing);
    ImageType::PointType origin;
    for (unsigned int d = 0; d < 3; ++d)
    {
      origin[d] = in.ConsumeIntegralInRange<int>(-40, 40) / 4.0;
    }
    reference->SetOrigin(origin);
    reference->SetDirection(PickDirection(in));
    filter->SetReferenceImage(reference); // geometry only: no pixels needed
  }
  else
  {
    // The sections' bounding box at this spacing (at most ~12^3 voxels for their extent).
    filter->SetOutputSpacing(std::max(1.0, PickSpacing(in)));
  }
}
} // namespace

extern "C" int
LLVMFuzzerTestOneInput(const std::uint8_t * data, std::size_t size)
{
  if (size > 4096)
  {
    return -1;
  }
  FuzzedDataProvider in(data, size);
  auto               filter = FilterType::New();
  filter->SetNumberOfWorkUnits(1);
  const bool                          sections = in.ConsumeBool();
  static const FilterType::MethodEnum methods[5] = { FilterType::MethodEnum::ShapeBased,
                                                     FilterType::MethodEnum::CentroidGuided,
                                                     FilterType::MethodEnum::DiscGuided1999,
                                                     FilterType::MethodEnum::DiscGuided,
                                                     FilterType::MethodEnum::DiscGuidedAligned };
  filter->SetMethod(methods[in.ConsumeIntegralInRange<int>(0, 4)]);
  const bool surfaces = in.ConsumeIntegralInRange<int>(0, 3) == 0;
  filter->SetKeepDistanceFunction(surfaces);
  if (sections)
  {
    SectionMode(in, filter);
  }
  else
  {
    LabelMapMode(in, filter);
  }
  try
  {
    filter->Update();
    const ImageType * output = filter->GetOutput();
    if (!sections && output->GetLargestPossibleRegion() != filter->GetInput()->GetLargestPossibleRegion())
    {
      __builtin_trap(); // the output keeps the input's grid
    }
    if (output->GetBufferedRegion().GetNumberOfPixels() == 0)
    {
      __builtin_trap();
    }
    if (surfaces)
    {
      auto surfaceFilter = itk::DiscGuidedInterpolationSurfaceFilter<ImageType>::New();
      surfaceFilter->SetNumberOfWorkUnits(1);
      surfaceFilter->SetInput(output);
      surfaceFilter->SetDistance(filter->GetDistanceOutput());
      surfaceFilter->Update();
      if (surfaceFilter->GetSurfaces().size() != filter->GetUsedLabels().size())
      {
        __builtin_trap(); // one mesh per label
      }
    }
  }
  catch (const itk::ExceptionObject &)
  {}
  return 0;
}
