// Synthetic phantoms with known truth, rasterised from analytic definitions at any size and
// spacing, and the sparse sampler that keeps every k-th slice. Used by the tests, the
// benchmarks and the phantom tool.
#ifndef dgiPhantoms_h
#define dgiPhantoms_h

#include "itkImage.h"
#include "itkImageDuplicator.h"
#include "itkImageRegionIteratorWithIndex.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

namespace dgi
{
namespace phantom
{
using LabelImage = itk::Image<unsigned char, 3>;
using Vec3 = std::array<double, 3>;

enum class Shape
{
  Sphere,
  Ellipsoid,
  TorusLying,         // axis along z: every axial slice an annulus
  TorusStanding,      // axis along x: axial slices go 1 -> 2 -> 1 regions
  YBranch,            // trunk along z splitting into two branches
  TwoBodies,          // two bodies overlapping in projection along z, a gap between them, one label
  TwoBodiesTwoLabels, // two touching bodies, labels 1 and 2
  ThinTiltedTube,     // tube of radius `TubeRadiusVoxels`, tilted `TiltDegrees` from z towards x
  ThinShell,          // spherical shell `ShellVoxels` thick
  ShiftedCylinder,    // circular axial sections whose centre moves linearly with z
  TwoLeaningTubes,    // two tubes side by side along x, `GapVoxels` apart, leaning along x
  ConvergingTubes,    // two tubes side by side along x leaning towards each other, `GapVoxels` apart at the top
  TiltedVessel,       // a tube tilted 60 degrees from z: a lumen (2) of half its radius inside a wall (1)
  ThinObliqueSheet,   // a round plate `SheetVoxels` thick, oblique to all three axes
  TiledBall           // a ball tiled by labels: a core (6) and five wedges (1-5) that twist along z
};

struct Parameters
{
  double TubeRadiusVoxels = 3.0;
  double TiltDegrees = 70.0;
  double ShellVoxels = 3.0;
  double GapVoxels = 4.0;
  double LeanVoxelsPerSlice = 5.0 / 8.0; // each tube moves 5 voxels every 8 slices
  double LeaningTubeRadiusVoxels = 6.0;
  double SheetVoxels = 1.0;
};

inline const std::vector<std::pair<std::string, Shape>> &
Names()
{
  static const std::vector<std::pair<std::string, Shape>> names = {
    { "sphere", Shape::Sphere },
    { "ellipsoid", Shape::Ellipsoid },
    { "torus-lying", Shape::TorusLying },
    { "torus-standing", Shape::TorusStanding },
    { "y-branch", Shape::YBranch },
    { "two-bodies", Shape::TwoBodies },
    { "two-bodies-two-labels", Shape::TwoBodiesTwoLabels },
    { "thin-tilted-tube", Shape::ThinTiltedTube },
    { "thin-shell", Shape::ThinShell },
    { "shifted-cylinder", Shape::ShiftedCylinder },
    { "two-leaning-tubes", Shape::TwoLeaningTubes },
    { "converging-tubes", Shape::ConvergingTubes },
    { "tilted-vessel", Shape::TiltedVessel },
    { "thin-oblique-sheet", Shape::ThinObliqueSheet },
    { "tiled-ball", Shape::TiledBall },
  };
  return names;
}

inline bool
FromName(const std::string & name, Shape & shape)
{
  for (const auto & n : Names())
  {
    if (n.first == name)
    {
      shape = n.second;
      return true;
    }
  }
  return false;
}

inline double
SegmentDistance(const Vec3 & p, const Vec3 & a, const Vec3 & b)
{
  Vec3   ab{ b[0] - a[0], b[1] - a[1], b[2] - a[2] };
  Vec3   ap{ p[0] - a[0], p[1] - a[1], p[2] - a[2] };
  double t = (ab[0] * ap[0] + ab[1] * ap[1] + ab[2] * ap[2]) / (ab[0] * ab[0] + ab[1] * ab[1] + ab[2] * ab[2]);
  t = std::min(1.0, std::max(0.0, t));
  const Vec3 q{ a[0] + t * ab[0] - p[0], a[1] + t * ab[1] - p[1], a[2] + t * ab[2] - p[2] };
  return std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]);
}

/** Distance from `u` to a segment through the centre, of half-length `halfLength`, tilted
 * `degrees` from z towards x: the axis of a capsule (rounded ends) that ends inside the grid. */
inline double
TiltedAxisDistance(const Vec3 & u, double degrees, double halfLength)
{
  const double t = degrees * M_PI / 180.0;
  const Vec3   axis{ halfLength * std::sin(t), 0.0, halfLength * std::cos(t) };
  return SegmentDistance(u, { -axis[0], -axis[1], -axis[2] }, axis);
}

/** The label of a point. `u` is in units of half the grid's smallest physical extent about
 * its centre (u in [-1, 1]^3 on a cube); `voxel` is the spacing in the same units. */
inline unsigned char
LabelAt(Shape shape, const Vec3 & u, double voxel, const Parameters & p)
{
  const double x = u[0], y = u[1], z = u[2];
  switch (shape)
  {
    case Shape::Sphere:
      return x * x + y * y + z * z <= 0.75 * 0.75;
    case Shape::Ellipsoid: {
      const double c = std::cos(M_PI / 6), s = std::sin(M_PI / 6);
      const double xr = c * x + s * y, yr = -s * x + c * y;
      return std::pow(xr / 0.8, 2) + std::pow(yr / 0.45, 2) + std::pow(z / 0.65, 2) <= 1.0;
    }
    case Shape::TorusLying:
      return std::pow(std::hypot(x, y) - 0.5, 2) + z * z <= 0.2 * 0.2;
    case Shape::TorusStanding:
      return std::pow(std::hypot(y, z) - 0.5, 2) + x * x <= 0.2 * 0.2;
    case Shape::YBranch:
      return SegmentDistance(u, { 0, 0, -0.8 }, { 0, 0, 0 }) <= 0.18 ||
             SegmentDistance(u, { 0, 0, 0 }, { 0.5, 0, 0.8 }) <= 0.15 ||
             SegmentDistance(u, { 0, 0, 0 }, { -0.5, 0, 0.8 }) <= 0.15;
    case Shape::TwoBodies:
      return (x * x + y * y + std::pow(z + 0.38, 2) <= 0.3 * 0.3) ||
             (std::pow((x - 0.1) / 0.45, 2) + std::pow(y / 0.35, 2) + std::pow((z - 0.38) / 0.3, 2) <= 1.0);
    case Shape::TwoBodiesTwoLabels:
      if (std::pow((x - 0.1) / 0.45, 2) + std::pow(y / 0.35, 2) + std::pow((z - 0.3) / 0.35, 2) <= 1.0)
      {
        return 2;
      }
      return x * x + y * y + std::pow(z + 0.3, 2) <= 0.35 * 0.35 ? 1 : 0;
    case Shape::ThinTiltedTube:
      return TiltedAxisDistance(u, p.TiltDegrees, 0.8) <= p.TubeRadiusVoxels * voxel;
    case Shape::TiltedVessel: {
      // Two labels that move with their object: every 8th axial section of the lumen lies
      // beside the one before (it moves 8 tan 60 = 14 voxels, across 12), the wall's overlap.
      const double d = TiltedAxisDistance(u, 60.0, 0.7);
      const double r = p.LeaningTubeRadiusVoxels * voxel;
      return d <= 0.5 * r ? 2 : d <= r ? 1 : 0;
    }
    case Shape::ThinShell: {
      const double r = std::sqrt(x * x + y * y + z * z);
      return r <= 0.7 && r >= 0.7 - p.ShellVoxels * voxel;
    }
    case Shape::ShiftedCylinder:
      return std::abs(z) <= 0.7 && std::pow(x - 0.4 * z, 2) + y * y <= 0.3 * 0.3;
    case Shape::TwoLeaningTubes: {
      if (std::abs(z) > 0.7)
      {
        return 0;
      }
      const double r = p.LeaningTubeRadiusVoxels * voxel;
      const double shift = p.LeanVoxelsPerSlice * z; // voxels per voxel along z
      const double half = r + 0.5 * p.GapVoxels * voxel;
      return std::pow(x - shift + half, 2) + y * y <= r * r || std::pow(x - shift - half, 2) + y * y <= r * r;
    }
    case Shape::ConvergingTubes: {
      // Each tube moves towards the other by half the lean, so their gap closes by
      // LeanVoxelsPerSlice voxels a slice, from the bottom (z = -0.7) to `GapVoxels` at the top.
      if (std::abs(z) > 0.7)
      {
        return 0;
      }
      const double r = p.LeaningTubeRadiusVoxels * voxel;
      const double half = r + 0.5 * p.GapVoxels * voxel + 0.5 * p.LeanVoxelsPerSlice * (0.7 - z);
      return std::pow(x + half, 2) + y * y <= r * r || std::pow(x - half, 2) + y * y <= r * r;
    }
    case Shape::ThinObliqueSheet: {
      // Normal (1, 1, 0.6): every axial section is a line at 45 degrees, a chain of diagonal
      // steps where the plate is a voxel thick (a thin skull cut across looks alike).
      const double n = std::sqrt(2.36);
      return std::abs(x + y + 0.6 * z) / n <= 0.5 * p.SheetVoxels * voxel && x * x + y * y + z * z <= 0.75 * 0.75;
    }
    case Shape::TiledBall: {
      // Every voxel of the ball belongs to a label, as in an atlas: labels meet labels inside
      // and the background along lines on the sphere. The wedges' borders turn by 0.8 rad per
      // unit of z, so they move between slices.
      const double r2 = x * x + y * y + z * z;
      if (r2 > 0.75 * 0.75)
      {
        return 0;
      }
      if (r2 <= 0.3 * 0.3)
      {
        return 6;
      }
      const double turn = std::atan2(y, x) + 0.8 * z + M_PI; // in [-0.6, 2 pi + 0.6]
      const int    wedge = static_cast<int>(std::floor(turn / (2.0 * M_PI) * 5.0));
      return static_cast<unsigned char>(1 + (wedge % 5 + 5) % 5);
    }
  }
  return 0;
}

/** Rasterises a phantom on a grid of `size` voxels of `spacing` mm (voxel centres sampled). */
inline LabelImage::Pointer
Rasterise(Shape                               shape,
          const std::array<unsigned int, 3> & size,
          const std::array<double, 3> &       spacing,
          const Parameters &                  parameters = Parameters())
{
  auto                    image = LabelImage::New();
  LabelImage::SizeType    s;
  LabelImage::SpacingType sp;
  double                  half = std::numeric_limits<double>::max();
  for (unsigned int d = 0; d < 3; ++d)
  {
    s[d] = size[d];
    sp[d] = spacing[d];
    half = std::min(half, 0.5 * size[d] * spacing[d]);
  }
  image->SetRegions(s);
  image->SetSpacing(sp);
  image->Allocate(true);
  const double                                  voxel = *std::min_element(spacing.begin(), spacing.end()) / half;
  itk::ImageRegionIteratorWithIndex<LabelImage> it(image, image->GetLargestPossibleRegion());
  for (; !it.IsAtEnd(); ++it)
  {
    const auto i = it.GetIndex();
    Vec3       u;
    for (unsigned int d = 0; d < 3; ++d)
    {
      u[d] = ((i[d] + 0.5) * spacing[d] - 0.5 * size[d] * spacing[d]) / half;
    }
    it.Set(LabelAt(shape, u, voxel, parameters));
  }
  return image;
}

inline LabelImage::Pointer
Rasterise(Shape shape, unsigned int n, double spacing = 1.0, const Parameters & parameters = Parameters())
{
  return Rasterise(shape, { n, n, n }, { spacing, spacing, spacing }, parameters);
}

/** A deep copy of an image (to sparsify a truth without touching it). */
template <typename TImage>
typename TImage::Pointer
DeepCopy(const TImage * image)
{
  auto duplicator = itk::ImageDuplicator<TImage>::New();
  duplicator->SetInputImage(image);
  duplicator->Update();
  return duplicator->GetOutput();
}

/** A copy of a label map with every label set to 1: the union of its labels. */
template <typename TImage>
typename TImage::Pointer
UnionOfLabels(const TImage * image)
{
  using Pixel = typename TImage::PixelType;
  typename TImage::Pointer result = DeepCopy(image);
  Pixel *                  p = result->GetBufferPointer();
  std::transform(p, p + result->GetBufferedRegion().GetNumberOfPixels(), p, [](Pixel v) {
    return static_cast<Pixel>(v != Pixel{});
  });
  return result;
}

/** Keeps every k-th slice along `axis`, starting at the first slice that holds a label (or
 * at `first` when >= 0), and zeroes the others. Returns the kept slices that hold a label. */
template <typename TImage>
std::vector<itk::IndexValueType>
KeepEveryKthSlice(TImage * image, unsigned int axis, unsigned int k, itk::IndexValueType first = -1)
{
  using PixelType = typename TImage::PixelType;
  const auto                                region = image->GetLargestPossibleRegion();
  const auto                                n = static_cast<itk::IndexValueType>(region.GetSize()[axis]);
  std::vector<char>                         occupied(n, 0);
  itk::ImageRegionIteratorWithIndex<TImage> it(image, region);
  for (; !it.IsAtEnd(); ++it)
  {
    if (it.Get() != PixelType{})
    {
      occupied[it.GetIndex()[axis] - region.GetIndex()[axis]] = 1;
    }
  }
  if (first < 0)
  {
    first = static_cast<itk::IndexValueType>(std::find(occupied.begin(), occupied.end(), 1) - occupied.begin());
  }
  std::vector<itk::IndexValueType> kept;
  for (it.GoToBegin(); !it.IsAtEnd(); ++it)
  {
    const auto s = it.GetIndex()[axis] - region.GetIndex()[axis];
    if (s < first || (s - first) % static_cast<itk::IndexValueType>(k) != 0)
    {
      it.Set(PixelType{});
    }
  }
  for (itk::IndexValueType s = first; s < n; s += k)
  {
    if (occupied[s])
    {
      kept.push_back(s + region.GetIndex()[axis]);
    }
  }
  return kept;
}

} // namespace phantom
} // namespace dgi

#endif
