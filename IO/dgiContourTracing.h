// Closed planar contours traced from the interpolated signed distance, for RT structure sets
// out: on a stack of parallel planes, each label's zero level of DiscGuidedInterpolatedDistance
// sampled on the plane's pixel grid and contoured with VTK's flying edges (sub-pixel, linear
// between samples). A label's contours on a plane are its islands and holes (even-odd).
#ifndef dgiContourTracing_h
#define dgiContourTracing_h

#include "itkCrossSection.h"
#include "itkImageRegionConstIteratorWithIndex.h"
#include "itkMultiThreaderBase.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <mutex>
#include <vector>

namespace dgi
{

using Contour3D = std::vector<std::array<double, 3>>;

/** Parallel planes, each with a pixel grid: plane k's pixel (i, j) is at
 * Origin + k Step Normal + i PixelU U + j PixelV V, for k < Planes, i < Width, j < Height. */
struct PlaneStack
{
  std::array<double, 3> Origin{}, U{}, V{}, Normal{};
  double                PixelU = 1.0, PixelV = 1.0, Step = 1.0;
  std::size_t           Width = 0, Height = 0, Planes = 0;

  std::array<double, 3>
  Point(double k, double i, double j) const
  {
    std::array<double, 3> p;
    for (unsigned int r = 0; r < 3; ++r)
    {
      p[r] = Origin[r] + k * Step * Normal[r] + i * PixelU * U[r] + j * PixelV * V[r];
    }
    return p;
  }
};

/** The closed contours of the zero level of a plane's samples (Width x Height, row by row,
 * positive inside), in millimetres: plane `k` of the stack. Samples outside the grid count as
 * outside, so that every contour closes. */
std::vector<Contour3D>
ContoursOfSamples(const std::vector<float> & samples, const PlaneStack & stack, std::size_t k);

/** Every plane's contours of label `labelIndex` of `distance` (a DiscGuidedInterpolatedDistance),
 * the planes sampled in parallel. */
template <typename TDistance>
std::vector<Contour3D>
TraceContours(const TDistance & distance, std::size_t labelIndex, const PlaneStack & stack)
{
  std::vector<std::vector<Contour3D>> perPlane(stack.Planes);
  itk::MultiThreaderBase::New()->ParallelizeArray(
    0,
    static_cast<itk::SizeValueType>(stack.Planes),
    [&](itk::SizeValueType k) {
      std::vector<float> samples(stack.Width * stack.Height);
      for (std::size_t j = 0; j < stack.Height; ++j)
      {
        for (std::size_t i = 0; i < stack.Width; ++i)
        {
          const auto p = stack.Point(static_cast<double>(k), static_cast<double>(i), static_cast<double>(j));
          dgi::section_math::Vec3 x;
          for (unsigned int r = 0; r < 3; ++r)
          {
            x[r] = p[r];
          }
          samples[i + j * stack.Width] = static_cast<float>(distance.SurfaceDistance(x, labelIndex));
        }
      }
      // The sampling runs in parallel; VTK's contouring one plane at a time (its pipelines share
      // global state, and concurrent ones were seen to fail under AddressSanitizer).
      static std::mutex           vtkMutex;
      std::lock_guard<std::mutex> lock(vtkMutex);
      perPlane[k] = ContoursOfSamples(samples, stack, k);
    },
    nullptr);
  std::vector<Contour3D> contours;
  for (auto & plane : perPlane)
  {
    for (auto & c : plane)
    {
      contours.push_back(std::move(c));
    }
  }
  return contours;
}

/** The planes a label's contours are traced on: with the contours' normal along an axis of
 * the output grid (and no --contour-spacing), the grid's slices along it with its pixels; else
 * planes across the normal every --contour-spacing (or the finest spacing) mm, pixels of the
 * finest spacing. Only over the label's voxels in `dense`, two pixels beyond them in the plane. */
template <typename TImage>
PlaneStack
TracingPlanes(const TImage *                dense,
              typename TImage::PixelType    label,
              const std::array<double, 3> & normal,
              double                        contourSpacing)
{
  const auto &        region = dense->GetLargestPossibleRegion();
  const auto &        spacing = dense->GetSpacing();
  const auto &        direction = dense->GetDirection();
  itk::IndexValueType lo[3], hi[3];
  for (unsigned int d = 0; d < 3; ++d)
  {
    lo[d] = std::numeric_limits<itk::IndexValueType>::max();
    hi[d] = std::numeric_limits<itk::IndexValueType>::lowest();
  }
  itk::ImageRegionConstIteratorWithIndex<TImage> it(dense, region);
  for (; !it.IsAtEnd(); ++it)
  {
    if (it.Get() == label)
    {
      for (unsigned int d = 0; d < 3; ++d)
      {
        lo[d] = std::min(lo[d], it.GetIndex()[d]);
        hi[d] = std::max(hi[d], it.GetIndex()[d]);
      }
    }
  }
  PlaneStack stack;
  if (lo[0] > hi[0])
  {
    return stack; // no voxel: no plane
  }
  unsigned int axis = 0;
  double       best = 0.0;
  for (unsigned int d = 0; d < 3; ++d)
  {
    const double dot =
      std::abs(direction[0][d] * normal[0] + direction[1][d] * normal[1] + direction[2][d] * normal[2]);
    if (dot > best)
    {
      best = dot;
      axis = d;
    }
  }
  if (best > 1.0 - 1e-6 && contourSpacing == 0.0)
  {
    const unsigned int         b = (axis + 1) % 3, c = (axis + 2) % 3;
    const unsigned int         first = std::min(b, c), second = std::max(b, c);
    typename TImage::IndexType corner;
    corner[axis] = lo[axis];
    corner[first] = lo[first] - 2;
    corner[second] = lo[second] - 2;
    typename TImage::PointType origin;
    dense->TransformIndexToPhysicalPoint(corner, origin);
    for (unsigned int r = 0; r < 3; ++r)
    {
      stack.Origin[r] = origin[r];
      stack.Normal[r] = direction[r][axis];
      stack.U[r] = direction[r][first];
      stack.V[r] = direction[r][second];
    }
    stack.Step = spacing[axis];
    stack.PixelU = spacing[first];
    stack.PixelV = spacing[second];
    stack.Planes = static_cast<std::size_t>(hi[axis] - lo[axis] + 1);
    stack.Width = static_cast<std::size_t>(hi[first] - lo[first] + 5);
    stack.Height = static_cast<std::size_t>(hi[second] - lo[second] + 5);
    return stack;
  }
  // Oblique planes: axes U, V across the normal; the extent of the label's box along each.
  const double          finest = std::min({ spacing[0], spacing[1], spacing[2] });
  std::array<double, 3> n = normal, helper = std::abs(n[0]) < 0.9 ? std::array<double, 3>{ 1, 0, 0 }
                                                                  : std::array<double, 3>{ 0, 1, 0 };
  auto                  cross = [](const std::array<double, 3> & a, const std::array<double, 3> & b) {
    return std::array<double, 3>{ a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0] };
  };
  std::array<double, 3> u = cross(helper, n);
  const double          lu = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
  for (auto & x : u)
  {
    x /= lu;
  }
  const std::array<double, 3> v = cross(n, u);
  double                      min[3] = { 1e300, 1e300, 1e300 }, max[3] = { -1e300, -1e300, -1e300 };
  for (unsigned int k = 0; k < 8; ++k)
  {
    typename TImage::IndexType corner;
    for (unsigned int d = 0; d < 3; ++d)
    {
      corner[d] = (k >> d) & 1 ? hi[d] : lo[d];
    }
    typename TImage::PointType p;
    dense->TransformIndexToPhysicalPoint(corner, p);
    const std::array<double, 3> * axes[3] = { &u, &v, &n };
    for (unsigned int a = 0; a < 3; ++a)
    {
      const double t = p[0] * (*axes[a])[0] + p[1] * (*axes[a])[1] + p[2] * (*axes[a])[2];
      min[a] = std::min(min[a], t);
      max[a] = std::max(max[a], t);
    }
  }
  stack.U = u;
  stack.V = v;
  stack.Normal = n;
  stack.PixelU = stack.PixelV = finest;
  stack.Step = contourSpacing > 0.0 ? contourSpacing : finest;
  const double firstPlane = std::ceil(min[2] / stack.Step) * stack.Step;
  stack.Planes = static_cast<std::size_t>(std::max(0.0, std::floor((max[2] - firstPlane) / stack.Step) + 1.0));
  stack.Width = static_cast<std::size_t>(std::ceil((max[0] - min[0]) / finest)) + 5;
  stack.Height = static_cast<std::size_t>(std::ceil((max[1] - min[1]) / finest)) + 5;
  for (unsigned int r = 0; r < 3; ++r)
  {
    stack.Origin[r] = (min[0] - 2 * finest) * u[r] + (min[1] - 2 * finest) * v[r] + firstPlane * n[r];
  }
  return stack;
}

} // namespace dgi

#endif
