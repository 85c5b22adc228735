#include "dgiContourTracing.h"

#include "dgiParts.h"

namespace dgi
{

std::vector<Contour3D>
ContoursOfSamples(const std::vector<float> & samples, const PlaneStack & stack, std::size_t k)
{
  std::vector<Contour3D> contours;
  if (std::none_of(samples.begin(), samples.end(), [](float s) { return s > 0.0f; }))
  {
    return contours;
  }
  std::vector<PixelContour> traced;
  ThrowPartError(LoadVtkPart("tracing contours").TraceZeroLevel(samples, stack.Width, stack.Height, traced));
  for (const auto & pixels : traced)
  {
    Contour3D contour;
    for (const auto & x : pixels)
    {
      contour.push_back(stack.Point(static_cast<double>(k), x[0], x[1]));
    }
    contours.push_back(std::move(contour));
  }
  return contours;
}

} // namespace dgi
