// Closed planar contours traced from the interpolated signed distance, for RT structure sets
// out: on a stack of parallel planes, each label's zero level of DiscGuidedInterpolatedDistance
// sampled on the plane's pixel grid and contoured with VTK's flying edges (sub-pixel, linear
// between samples). A label's contours on a plane are its islands and holes (even-odd).
#ifndef dgiContourTracing_h
#define dgiContourTracing_h

#include "itkCrossSection.h"
#include "itkMultiThreaderBase.h"

#include <array>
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

} // namespace dgi

#endif
