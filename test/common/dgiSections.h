// Oriented cross-sections cut from a label map: a plane's grid sampled (nearest voxel) into a
// single-slice image with its pose in the direction cosines, as freehand 3-D ultrasound or an
// oblique annotation gives them; fans of planes about an axis and tilted parallel stacks. Used
// by the tests, the evaluation tool and the benchmarks.
#ifndef dgiSections_h
#define dgiSections_h

#include "dgiPhantoms.h"

#include "itkImage.h"
#include "itkImageRegionIteratorWithIndex.h"

#include <array>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <string>
#include <vector>

namespace dgi
{
namespace sections
{
using Vec3 = std::array<double, 3>;

/** A plane's pixel grid: pixel (i, j) at Origin + i Spacing U + j Spacing V (U, V orthonormal). */
struct PlaneGrid
{
  Vec3          Origin{};
  Vec3          U{ { 1, 0, 0 } };
  Vec3          V{ { 0, 1, 0 } };
  double        Spacing = 1.0;
  double        Thickness = 1.0;
  unsigned long SizeU = 1;
  unsigned long SizeV = 1;
};

inline Vec3
Cross(const Vec3 & a, const Vec3 & b)
{
  return { a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0] };
}

/** The single-slice image of `plane` with the labels of `map` at its pixel centres (nearest
 * voxel; 0 outside the map). */
template <typename TImage>
typename TImage::Pointer
CutSection(const TImage * map, const PlaneGrid & plane)
{
  auto                      section = TImage::New();
  typename TImage::SizeType size{ { plane.SizeU, plane.SizeV, 1 } };
  section->SetRegions(typename TImage::RegionType(size));
  typename TImage::SpacingType spacing;
  spacing[0] = plane.Spacing;
  spacing[1] = plane.Spacing;
  spacing[2] = plane.Thickness;
  section->SetSpacing(spacing);
  typename TImage::PointType     origin;
  typename TImage::DirectionType direction;
  const Vec3                     n = Cross(plane.U, plane.V);
  for (unsigned int r = 0; r < 3; ++r)
  {
    origin[r] = plane.Origin[r];
    direction[r][0] = plane.U[r];
    direction[r][1] = plane.V[r];
    direction[r][2] = n[r];
  }
  section->SetOrigin(origin);
  section->SetDirection(direction);
  section->Allocate(true);
  itk::ImageRegionIteratorWithIndex<TImage> it(section, section->GetLargestPossibleRegion());
  for (; !it.IsAtEnd(); ++it)
  {
    typename TImage::PointType x;
    section->TransformIndexToPhysicalPoint(it.GetIndex(), x);
    typename TImage::IndexType index;
    if (map->TransformPhysicalPointToIndex(x, index))
    {
      it.Set(map->GetPixel(index));
    }
  }
  return section;
}

/** The single-slice image of `plane` cut from the analytic phantom `shape` as Rasterise lays it
 * out on an n^3 grid of `voxelSize` mm (origin 0): the exact section, not a resampled one. */
inline phantom::LabelImage::Pointer
CutPhantom(phantom::Shape              shape,
           unsigned int                n,
           double                      voxelSize,
           const PlaneGrid &           plane,
           const phantom::Parameters & parameters = phantom::Parameters())
{
  auto         blank = phantom::LabelImage::New();
  auto         section = CutSection(blank.GetPointer(), plane); // geometry; all zero
  const double half = 0.5 * n * voxelSize;
  itk::ImageRegionIteratorWithIndex<phantom::LabelImage> it(section, section->GetLargestPossibleRegion());
  for (; !it.IsAtEnd(); ++it)
  {
    phantom::LabelImage::PointType x;
    section->TransformIndexToPhysicalPoint(it.GetIndex(), x);
    phantom::Vec3 u;
    for (unsigned int d = 0; d < 3; ++d)
    {
      u[d] = (x[d] + 0.5 * voxelSize - half) / half;
    }
    it.Set(phantom::LabelAt(shape, u, voxelSize / half, parameters));
  }
  return section;
}

/** A fan of `count` planes that all hold the line through `axisPoint` along `axis` (a unit
 * vector), as a probe rocked about that line gives: plane k leaves the axis along
 * V = cos(a) zeroDirection - sin(a) (axis x zeroDirection), a from `firstAngle` to `lastAngle`
 * (radians; zeroDirection a unit vector orthogonal to the axis). Each plane's grid runs along
 * the axis (U) over [-halfLength, halfLength] and away from it (V) over [near, far] mm. */
inline std::vector<PlaneGrid>
Fan(const Vec3 & axisPoint,
    const Vec3 & axis,
    const Vec3 & zeroDirection,
    double       firstAngle,
    double       lastAngle,
    unsigned int count,
    double       halfLength,
    double       nearDistance,
    double       farDistance,
    double       spacing)
{
  const Vec3             w = Cross(axis, zeroDirection);
  std::vector<PlaneGrid> planes;
  for (unsigned int k = 0; k < count; ++k)
  {
    const double a = count > 1 ? firstAngle + (lastAngle - firstAngle) * k / (count - 1) : firstAngle;
    PlaneGrid    p;
    p.U = axis;
    for (unsigned int r = 0; r < 3; ++r)
    {
      p.V[r] = std::cos(a) * zeroDirection[r] - std::sin(a) * w[r];
    }
    for (unsigned int r = 0; r < 3; ++r)
    {
      p.Origin[r] = axisPoint[r] - halfLength * p.U[r] + nearDistance * p.V[r];
    }
    p.Spacing = spacing;
    p.Thickness = spacing;
    p.SizeU = static_cast<unsigned long>(std::ceil(2.0 * halfLength / spacing)) + 1;
    p.SizeV = static_cast<unsigned long>(std::ceil((farDistance - nearDistance) / spacing)) + 1;
    planes.push_back(p);
  }
  return planes;
}

/** `count` parallel planes with unit normal `normal`, `gap` mm apart, the middle one through
 * `centre`, each a square grid of side `side` mm centred on the stack's axis. */
inline std::vector<PlaneGrid>
ParallelStack(const Vec3 & centre, const Vec3 & normal, double gap, unsigned int count, double side, double spacing)
{
  // In-plane axes: any orthonormal pair orthogonal to the normal.
  const Vec3   helper = std::abs(normal[0]) < 0.9 ? Vec3{ { 1, 0, 0 } } : Vec3{ { 0, 1, 0 } };
  Vec3         u = Cross(helper, normal);
  const double lu = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
  for (auto & c : u)
  {
    c /= lu;
  }
  Vec3                   v = Cross(normal, u);
  std::vector<PlaneGrid> planes;
  for (unsigned int k = 0; k < count; ++k)
  {
    const double offset = (static_cast<double>(k) - 0.5 * (count - 1)) * gap;
    PlaneGrid    p;
    p.U = u;
    p.V = v;
    for (unsigned int r = 0; r < 3; ++r)
    {
      p.Origin[r] = centre[r] + offset * normal[r] - 0.5 * side * (u[r] + v[r]);
    }
    p.Spacing = spacing;
    p.Thickness = spacing;
    p.SizeU = p.SizeV = static_cast<unsigned long>(std::ceil(side / spacing)) + 1;
    planes.push_back(p);
  }
  return planes;
}

/** Writes same-size unsigned-char sections as one tracked sequence (the PLUS sequence metafile:
 * frames on the third axis, Seq_FrameNNNN_ImageToReferenceTransform mapping pixel indices to
 * mm). `status` (if not empty) gives each frame's TransformStatus. False on a write error. */
inline bool
WriteTrackedSequence(const std::string &                               path,
                     const std::vector<phantom::LabelImage::Pointer> & frames,
                     const std::vector<std::string> &                  status = {})
{
  std::ofstream out(path, std::ios::binary);
  const auto &  size = frames.at(0)->GetLargestPossibleRegion().GetSize();
  out << "ObjectType = Image\nNDims = 3\nBinaryData = True\nBinaryDataByteOrderMSB = False\nCompressedData = False\n"
      << "DimSize = " << size[0] << " " << size[1] << " " << frames.size() << "\n"
      << "ElementSpacing = 1 1 1\nElementType = MET_UCHAR\n"
      << std::setprecision(17);
  for (std::size_t k = 0; k < frames.size(); ++k)
  {
    const auto &       f = frames[k];
    const auto &       d = f->GetDirection();
    const auto &       sp = f->GetSpacing();
    const auto &       o = f->GetOrigin();
    std::ostringstream name;
    name << "Seq_Frame" << std::setw(4) << std::setfill('0') << k << "_ImageToReferenceTransform";
    out << name.str() << " =";
    for (unsigned int r = 0; r < 3; ++r)
    {
      out << " " << d[r][0] * sp[0] << " " << d[r][1] * sp[1] << " " << d[r][2] * sp[2] << " " << o[r];
    }
    out << " 0 0 0 1\n" << name.str() << "Status = " << (status.empty() ? "OK" : status[k]) << "\n";
  }
  out << "ElementDataFile = LOCAL\n";
  for (const auto & f : frames)
  {
    out.write(reinterpret_cast<const char *>(f->GetBufferPointer()),
              static_cast<std::streamsize>(f->GetBufferedRegion().GetNumberOfPixels()));
  }
  return static_cast<bool>(out);
}

} // namespace sections
} // namespace dgi

#endif
