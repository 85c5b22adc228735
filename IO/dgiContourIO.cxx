#include "dgiContourIO.h"

#include "dgiImageIO.h"
#include "dgiLegacyPolyData.h"
#include "dgiParts.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <map>
#include <set>

namespace dgi
{
namespace
{
using Vec3 = std::array<double, 3>;

double
Dot(const Vec3 & a, const Vec3 & b)
{
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
Vec3
Cross(const Vec3 & a, const Vec3 & b)
{
  return { a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0] };
}
Vec3
Sub(const Vec3 & a, const Vec3 & b)
{
  return { a[0] - b[0], a[1] - b[1], a[2] - b[2] };
}

/** Proper crossing of segments ab and cd in 2-D (touching at a shared end does not count). */
bool
SegmentsCross(const std::array<double, 2> & a,
              const std::array<double, 2> & b,
              const std::array<double, 2> & c,
              const std::array<double, 2> & d)
{
  auto orient = [](const std::array<double, 2> & p, const std::array<double, 2> & q, const std::array<double, 2> & r) {
    return (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0]);
  };
  const double o1 = orient(a, b, c), o2 = orient(a, b, d), o3 = orient(c, d, a), o4 = orient(c, d, b);
  return ((o1 > 0) != (o2 > 0)) && ((o3 > 0) != (o4 > 0)) && o1 != 0 && o2 != 0 && o3 != 0 && o4 != 0;
}

/** What the contour reader takes from a polydata file: its points, its line cells and the
 * per-cell labels (component 0 of the label array, indexed by VTK's cell order: vertices,
 * then lines). */
struct PolyLines
{
  std::vector<Vec3>   Points;
  LegacyCells         Lines;
  std::vector<double> Labels;
  std::size_t         FirstLine = 0;
};

/** The label array's index among `names` (numeric[k]: a data array, not strings): "Label", else
 * "label", else the only array; -1 if none (as vtkFieldData::GetArray finds them). */
int
LabelArray(const std::vector<std::string> & names, const std::vector<bool> & numeric)
{
  for (const char * wanted : { "Label", "label" })
  {
    for (std::size_t k = 0; k < names.size(); ++k)
    {
      if (names[k] == wanted)
      {
        if (numeric[k])
        {
          return static_cast<int>(k);
        }
        break; // a string array of that name: not a data array
      }
    }
  }
  return names.size() == 1 && numeric[0] ? 0 : -1;
}

/** A file's points, lines (the first being cell `firstLine` of VTK's order) and the values of
 * its label array among the cell-data arrays (LabelArray), if any. */
PolyLines
PolyLinesOf(std::vector<Vec3> &&       points,
            LegacyCells &&             cells,
            std::size_t                firstLine,
            std::vector<LegacyArray> & cellData)
{
  PolyLines lines;
  lines.Points = std::move(points);
  lines.Lines = std::move(cells);
  lines.FirstLine = firstLine;
  std::vector<std::string> names;
  std::vector<bool>        numeric;
  for (const auto & a : cellData)
  {
    names.push_back(a.Name);
    numeric.push_back(a.Numeric);
  }
  const int label = LabelArray(names, numeric);
  if (label >= 0)
  {
    lines.Labels = std::move(cellData[static_cast<std::size_t>(label)].Values);
  }
  return lines;
}

PolyLines
ReadLegacyPolyLines(const std::string & path)
{
  LegacyPolyData data = ReadLegacyPolyData(path);
  return PolyLinesOf(std::move(data.Points), std::move(data.Lines), data.Vertices.Count(), data.CellData);
}

PolyLines
ReadXMLPolyLines(const std::string & path)
{
  const VtkPart & vtk = LoadVtkPart("reading the contour file " + path);
  XMLPolyLines    xml;
  std::string     error;
  {
    CaptureConsole console; // VTK's messages on a bad file (the error below says what is wrong)
    error = vtk.ReadXMLPolyLines(path, xml);
  }
  ThrowPartError(error);
  return PolyLinesOf(std::move(xml.Points), std::move(xml.Lines), xml.FirstLine, xml.CellData);
}

/** The points of line cell c, the closing point (a repeat of the first) dropped; it must be
 * closed within closeTolerance and hold three distinct points. */
std::vector<Vec3>
ContourPoints(const PolyLines & input, std::size_t c, double closeTolerance, const std::string & name)
{
  const std::size_t pointCount = input.Points.size();
  std::vector<Vec3> points;
  for (auto k = input.Lines.Offsets[c]; k < input.Lines.Offsets[c + 1]; ++k)
  {
    const std::int64_t id = input.Lines.Connectivity[static_cast<std::size_t>(k)];
    if (id < 0 || static_cast<std::uint64_t>(id) >= pointCount)
    {
      throw InputError(name + " refers to point " + std::to_string(id) + " of " + std::to_string(pointCount));
    }
    const Vec3 & p = input.Points[static_cast<std::size_t>(id)];
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
    {
      throw InputError(name + " has a point that is not finite");
    }
    points.push_back(p);
  }
  if (points.size() >= 2)
  {
    const Vec3   d = Sub(points.front(), points.back());
    const double gap = std::sqrt(Dot(d, d));
    if (gap > closeTolerance)
    {
      throw InputError(name + " is not closed: its ends are " + std::to_string(gap) + " mm apart");
    }
    if (gap <= 1e-9 * (1.0 + std::sqrt(Dot(points.front(), points.front()))))
    {
      points.pop_back();
    }
  }
  if (points.size() < 3)
  {
    throw InputError(name + " has fewer than three distinct points");
  }
  return points;
}

/** A contour's plane: its unit normal and its centre (the mean of its points). */
struct Plane
{
  Vec3 Normal{ 0, 0, 0 }, Centre{ 0, 0, 0 };
};

/** The normal of a contour whose loops cancel in Newell's sum (a figure eight): the plane from
 * the farthest point from the first and the farthest from their line. */
Vec3
WidestNormal(const std::vector<Vec3> & points)
{
  std::size_t far = 0, wide = 0;
  for (std::size_t k = 0; k < points.size(); ++k)
  {
    const Vec3 r = Sub(points[k], points[0]);
    if (Dot(r, r) > Dot(Sub(points[far], points[0]), Sub(points[far], points[0])))
    {
      far = k;
    }
  }
  const Vec3 axis = Sub(points[far], points[0]);
  double     best = 0.0;
  for (std::size_t k = 0; k < points.size(); ++k)
  {
    const Vec3   c = Cross(axis, Sub(points[k], points[0]));
    const double area = Dot(c, c);
    if (area > best)
    {
      best = area;
      wide = k;
    }
  }
  return Cross(axis, Sub(points[wide], points[0]));
}

/** The contour's plane by Newell's method (WidestNormal where it cancels); throws on collinear
 * points. */
Plane
ContourPlane(const std::vector<Vec3> & points, const std::string & name)
{
  Plane  plane;
  Vec3 & normal = plane.Normal;
  Vec3 & centre = plane.Centre;
  for (std::size_t k = 0; k < points.size(); ++k)
  {
    const Vec3 & a = points[k];
    const Vec3 & b = points[(k + 1) % points.size()];
    normal[0] += (a[1] - b[1]) * (a[2] + b[2]);
    normal[1] += (a[2] - b[2]) * (a[0] + b[0]);
    normal[2] += (a[0] - b[0]) * (a[1] + b[1]);
    for (unsigned int r = 0; r < 3; ++r)
    {
      centre[r] += a[r] / static_cast<double>(points.size());
    }
  }
  double length = std::sqrt(Dot(normal, normal));
  double extent = 0.0;
  for (const auto & p : points)
  {
    const Vec3 r = Sub(p, points[0]);
    extent = std::max(extent, Dot(r, r));
  }
  if (!(length > 1e-9 * extent))
  {
    normal = WidestNormal(points);
    length = std::sqrt(Dot(normal, normal));
    if (!(length > 1e-9 * extent))
    {
      throw InputError(name + " encloses no area (its points are collinear)");
    }
  }
  for (auto & v : normal)
  {
    v /= length;
  }
  return plane;
}

/** Throws if a point lies farther than planeTolerance from the contour's plane. */
void
CheckPlanar(const std::vector<Vec3> & points, const Plane & plane, double planeTolerance, const std::string & name)
{
  double off = 0.0;
  for (const auto & p : points)
  {
    off = std::max(off, std::abs(Dot(Sub(p, plane.Centre), plane.Normal)));
  }
  if (off > planeTolerance)
  {
    throw InputError(name + " is not planar: a point lies " + std::to_string(off) + " mm off its plane");
  }
}

/** Line cell c's label (1 without a label array); an integer from 1 to 65535. */
double
ContourLabel(const PolyLines & input, std::size_t c, const std::string & name)
{
  double label = 1.0;
  if (input.FirstLine + c < input.Labels.size())
  {
    label = input.Labels[input.FirstLine + c];
  }
  if (!(label >= 1.0) || label > 65535.0 || label != std::round(label))
  {
    throw InputError(name + " has label " + std::to_string(label) + "; labels must be integers from 1 to 65535");
  }
  return label;
}

/** A new section on the plane: origin at the centre, in-plane axes U and V. */
ContourSection
SectionOnPlane(const Plane & plane)
{
  ContourSection s;
  const Vec3 &   normal = plane.Normal;
  const Vec3     helper = std::abs(normal[0]) < 0.9 ? Vec3{ 1, 0, 0 } : Vec3{ 0, 1, 0 };
  Vec3           u = Cross(helper, normal);
  const double   lu = std::sqrt(Dot(u, u));
  for (auto & v : u)
  {
    v /= lu;
  }
  s.U = u;
  s.V = Cross(normal, u);
  for (unsigned int r = 0; r < 3; ++r)
  {
    s.Origin[r] = plane.Centre[r];
  }
  return s;
}

/** The points in the section's plane coordinates; throws if the polygon intersects itself. */
std::vector<std::array<double, 2>>
FlatSimpleContour(const std::vector<Vec3> & points, const ContourSection & s, const std::string & name)
{
  std::vector<std::array<double, 2>> flat;
  for (const auto & p : points)
  {
    const Vec3 r = Sub(p, s.Origin);
    flat.push_back({ Dot(r, s.U), Dot(r, s.V) });
  }
  const std::size_t n = flat.size();
  for (std::size_t a = 0; a < n; ++a)
  {
    for (std::size_t b = a + 2; b < n; ++b)
    {
      if (a == 0 && b == n - 1)
      {
        continue; // neighbours through the closing segment
      }
      if (SegmentsCross(flat[a], flat[(a + 1) % n], flat[b], flat[(b + 1) % n]))
      {
        throw InputError(name + " intersects itself (segments " + std::to_string(a) + " and " + std::to_string(b) +
                         ")");
      }
    }
  }
  return flat;
}
} // namespace

bool
IsContourFile(const std::string & path)
{
  return EndsWithIgnoringCase(path, ".vtk") || EndsWithIgnoringCase(path, ".vtp");
}

std::vector<ContourSection>
ReadContourSections(const std::string & path, double spacing)
{
  const double    closeTolerance = 2.0 * spacing;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
  {
    throw InputError("contour file does not exist: " + path + (ec ? " (" + ec.message() + ")" : ""));
  }
  const PolyLines input = EndsWithIgnoringCase(path, ".vtp") ? ReadXMLPolyLines(path) : ReadLegacyPolyLines(path);
  if (input.Lines.Count() == 0)
  {
    throw InputError("contour file " + path + " holds no polylines (expected VTK polydata with closed planar lines)");
  }
  std::vector<PlanarContour> contours;
  for (std::size_t c = 0; c < input.Lines.Count(); ++c)
  {
    PlanarContour contour;
    contour.Name = path + ": contour " + std::to_string(c);
    contour.Points = ContourPoints(input, c, closeTolerance, contour.Name);
    contour.Label = static_cast<unsigned long>(ContourLabel(input, c, contour.Name));
    contours.push_back(std::move(contour));
  }
  return GroupContoursIntoSections(contours, spacing);
}

std::vector<ContourSection>
GroupContoursIntoSections(const std::vector<PlanarContour> & contours,
                          double                             spacing,
                          std::vector<std::string> *         skipped)
{
  const double planeTolerance = 0.5 * spacing;
  // Contours are grouped by plane wherever they come: a structure set lists all contours of
  // one structure, then the next, on the same planes.
  std::vector<ContourSection> sections;
  std::vector<Plane>          planes; // each section's plane, as its first contour gave it
  for (const PlanarContour & contour : contours)
  {
    try
    {
      if (contour.Points.size() < 3)
      {
        throw InputError(contour.Name + " has fewer than three distinct points");
      }
      const Plane plane = ContourPlane(contour.Points, contour.Name);
      CheckPlanar(contour.Points, plane, planeTolerance, contour.Name);
      std::size_t s = 0;
      while (s < planes.size() &&
             !(std::abs(std::abs(Dot(plane.Normal, planes[s].Normal)) - 1.0) < 1e-6 &&
               std::abs(Dot(planes[s].Normal, Sub(plane.Centre, planes[s].Centre))) <= planeTolerance))
      {
        ++s;
      }
      const ContourSection candidate = s == planes.size() ? SectionOnPlane(plane) : ContourSection{};
      auto flat = FlatSimpleContour(contour.Points, s == planes.size() ? candidate : sections[s], contour.Name);
      if (s == planes.size())
      {
        sections.push_back(candidate);
        planes.push_back(plane);
      }
      sections[s].Labels.push_back(contour.Label);
      sections[s].Contours.push_back(std::move(flat));
    }
    catch (const InputError & e)
    {
      if (!skipped)
      {
        throw;
      }
      skipped->push_back(e.what());
    }
  }
  return sections;
}

namespace
{
/** The pixel grid a section is rasterised on: its first pixel centre in plane coordinates and
 * its size; throws if it would be wider than 65536 pixels. */
struct SectionGrid
{
  double                     Start[2];
  std::array<std::size_t, 2> Size;
};

SectionGrid
GridOfSection(const ContourSection & section, double spacing)
{
  SectionGrid grid;
  double      lo[2] = { std::numeric_limits<double>::max(), std::numeric_limits<double>::max() };
  double      hi[2] = { std::numeric_limits<double>::lowest(), std::numeric_limits<double>::lowest() };
  for (const auto & contour : section.Contours)
  {
    for (const auto & p : contour)
    {
      for (unsigned int d = 0; d < 2; ++d)
      {
        lo[d] = std::min(lo[d], p[d]);
        hi[d] = std::max(hi[d], p[d]);
      }
    }
  }
  for (unsigned int d = 0; d < 2; ++d)
  {
    grid.Start[d] = lo[d] - 2.0 * spacing;
    const double n = std::ceil((hi[d] + 2.0 * spacing - grid.Start[d]) / spacing) + 1.0;
    if (n > 65536.0)
    {
      throw InputError("a contour section would be " + std::to_string(n) + " pixels wide at " +
                       std::to_string(spacing) + " mm; raise the spacing");
    }
    grid.Size[d] = static_cast<std::size_t>(n);
  }
  return grid;
}

/** Each label's contours of the section in their order of first appearance. */
std::vector<std::pair<unsigned long, std::vector<std::size_t>>>
ContoursByLabel(const ContourSection & section)
{
  std::vector<std::pair<unsigned long, std::vector<std::size_t>>> byLabel;
  for (std::size_t c = 0; c < section.Contours.size(); ++c)
  {
    auto it = std::find_if(
      byLabel.begin(), byLabel.end(), [&](const auto & entry) { return entry.first == section.Labels[c]; });
    if (it == byLabel.end())
    {
      byLabel.push_back({ section.Labels[c], {} });
      it = byLabel.end() - 1;
    }
    it->second.push_back(c);
  }
  return byLabel;
}

/** Calls inside(i, j) for each grid pixel whose centre lies inside the contours `which` by the
 * even-odd rule (holes and islands of one label). */
template <typename TInside>
void
ForEachPixelInside(const ContourSection &           section,
                   const std::vector<std::size_t> & which,
                   const SectionGrid &              grid,
                   double                           spacing,
                   TInside &&                       inside)
{
  for (std::size_t j = 0; j < grid.Size[1]; ++j)
  {
    const double y = grid.Start[1] + static_cast<double>(j) * spacing;
    for (std::size_t i = 0; i < grid.Size[0]; ++i)
    {
      const double x = grid.Start[0] + static_cast<double>(i) * spacing;
      bool         in = false;
      for (const std::size_t c : which)
      {
        const auto & poly = section.Contours[c];
        for (std::size_t a = 0, b = poly.size() - 1; a < poly.size(); b = a++)
        {
          if ((poly[a][1] > y) != (poly[b][1] > y) &&
              x < (poly[b][0] - poly[a][0]) * (y - poly[a][1]) / (poly[b][1] - poly[a][1]) + poly[a][0])
          {
            in = !in;
          }
        }
      }
      if (in)
      {
        inside(i, j);
      }
    }
  }
}
} // namespace

std::vector<std::pair<unsigned long, unsigned long>>
OverlappingLabels(const ContourSection & section, double spacing)
{
  const SectionGrid                                    grid = GridOfSection(section, spacing);
  const auto                                           byLabel = ContoursByLabel(section);
  std::vector<std::pair<unsigned long, unsigned long>> pairs;
  std::vector<std::size_t>                             owner(grid.Size[0] * grid.Size[1], 0); // 1 + label index
  for (std::size_t l = 0; l < byLabel.size(); ++l)
  {
    std::set<std::size_t> met;
    ForEachPixelInside(section, byLabel[l].second, grid, spacing, [&](std::size_t i, std::size_t j) {
      std::size_t & o = owner[i + j * grid.Size[0]];
      if (o != 0)
      {
        met.insert(o - 1);
      }
      o = l + 1;
    });
    for (const std::size_t m : met)
    {
      pairs.push_back({ byLabel[m].first, byLabel[l].first });
    }
  }
  return pairs;
}

itk::Image<unsigned short, 3>::Pointer
RasteriseContourSection(const ContourSection & section, double spacing)
{
  using Image = itk::Image<unsigned short, 3>;
  const SectionGrid grid = GridOfSection(section, spacing);
  const double *    start = grid.Start;
  Image::SizeType   size;
  size[0] = grid.Size[0];
  size[1] = grid.Size[1];
  size[2] = 1;
  auto image = Image::New();
  image->SetRegions(Image::RegionType(size));
  Image::SpacingType   sp;
  Image::PointType     origin;
  Image::DirectionType direction;
  sp.Fill(spacing);
  const Vec3 normal = Cross(section.U, section.V);
  for (unsigned int r = 0; r < 3; ++r)
  {
    origin[r] = section.Origin[r] + start[0] * section.U[r] + start[1] * section.V[r];
    direction[r][0] = section.U[r];
    direction[r][1] = section.V[r];
    direction[r][2] = normal[r];
  }
  image->SetSpacing(sp);
  image->SetOrigin(origin);
  image->SetDirection(direction);
  image->Allocate(true);
  // Per label, the even-odd rule over all that label's contours (holes included); where labels
  // overlap, the later label's.
  unsigned short * buffer = image->GetBufferPointer();
  for (const auto & entry : ContoursByLabel(section))
  {
    const auto label = static_cast<unsigned short>(entry.first);
    ForEachPixelInside(
      section, entry.second, grid, spacing, [&](std::size_t i, std::size_t j) { buffer[i + j * size[0]] = label; });
  }
  return image;
}

} // namespace dgi
