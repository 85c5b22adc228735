#include "dgiDebugPictures.h"

#include "dgiImageIO.h"

#include "itkImage.h"
#include "itkImageFileWriter.h"
#include "itkRGBPixel.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

namespace dgi
{
namespace
{
using Pixel = itk::RGBPixel<unsigned char>;
using Picture = itk::Image<Pixel, 2>;

struct Canvas
{
  Picture::Pointer image;
  double           scale = 1.0;
  long             width = 0, height = 0;

  void
  Plot(double x, double y, const Pixel & c)
  {
    // Section pixel (0, 0) is at the top-left; image rows go down with j.
    const long px = std::lround((x + 0.5) * scale - 0.5), py = std::lround((y + 0.5) * scale - 0.5);
    if (px >= 0 && py >= 0 && px < width && py < height)
    {
      image->SetPixel({ { px, py } }, c);
    }
  }
  void
  Line(double x0, double y0, double x1, double y1, const Pixel & c)
  {
    const double length = std::hypot(x1 - x0, y1 - y0) * scale;
    const int    steps = std::max(1, static_cast<int>(std::ceil(length * 2)));
    for (int s = 0; s <= steps; ++s)
    {
      const double t = static_cast<double>(s) / steps;
      Plot(x0 + t * (x1 - x0), y0 + t * (y1 - y0), c);
    }
  }
  void
  Arrow(double x0, double y0, double x1, double y1, const Pixel & c)
  {
    Line(x0, y0, x1, y1, c);
    const double a = std::atan2(y1 - y0, x1 - x0);
    const double l = std::min(3.0, 0.35 * std::hypot(x1 - x0, y1 - y0));
    for (const double da : { 2.6, -2.6 })
    {
      Line(x1, y1, x1 + l * std::cos(a + da), y1 + l * std::sin(a + da), c);
    }
  }
  void
  Circle(double x, double y, double rx, double ry, const Pixel & c)
  {
    const int steps = std::max(16, static_cast<int>(std::ceil(2 * M_PI * std::max(rx, ry) * scale * 1.5)));
    for (int s = 0; s < steps; ++s)
    {
      const double a = 2 * M_PI * s / steps;
      Plot(x + rx * std::cos(a), y + ry * std::sin(a), c);
    }
  }
};

Pixel
Rgb(unsigned char r, unsigned char g, unsigned char b)
{
  Pixel p;
  p[0] = r;
  p[1] = g;
  p[2] = b;
  return p;
}

/** Writes a picture as PNG (through a temporary file, as every output). */
void
WritePicture(const std::string & path, const Picture * picture)
{
  WriteAtomically(path, [picture](const std::string & file) {
    auto writer = itk::ImageFileWriter<Picture>::New();
    writer->SetFileName(file);
    writer->SetInput(picture);
    writer->Update();
  });
}

/** A canvas for section A of a pair: about 640 pixels wide, a whole number of pixels per
 * section pixel. */
Canvas
PairCanvas(const dgi::SectionPose & pose)
{
  Canvas canvas;
  canvas.scale = std::max(1.0, std::floor(640.0 / std::max(pose.Size[0], pose.Size[1])));
  canvas.width = static_cast<long>(pose.Size[0] * canvas.scale);
  canvas.height = static_cast<long>(pose.Size[1] * canvas.scale);
  canvas.image = Picture::New();
  canvas.image->SetRegions(Picture::SizeType{
    { static_cast<itk::SizeValueType>(canvas.width), static_cast<itk::SizeValueType>(canvas.height) } });
  canvas.image->Allocate();
  return canvas;
}

/** The two sections' objects on A's plane: A blue, B (mapped onto A) red, both magenta. */
void
DrawOverlap(Canvas &                         canvas,
            const dgi::CrossSection &        a,
            const dgi::CrossSection &        b,
            const dgi::SectionPairGeometry & geometry)
{
  for (long y = 0; y < canvas.height; ++y)
  {
    for (long x = 0; x < canvas.width; ++x)
    {
      const double i = (x + 0.5) / canvas.scale - 0.5, j = (y + 0.5) / canvas.scale - 0.5;
      double       bi, bj;
      geometry.AToB(i, j, bi, bj);
      const bool inA = a.Sample(std::round(i), std::round(j)) > 0.0;
      const bool inB = b.Sample(std::round(bi), std::round(bj)) > 0.0;
      canvas.image->SetPixel({ { x, y } }, Rgb(inB ? 170 : 35, 35, inA ? 190 : 35));
    }
  }
}

/** The point-correspondence field of A, as arrows on a coarse grid. */
void
DrawField(Canvas & canvas, const dgi::PairCorrespondence & pair, const dgi::SectionPose & pose)
{
  const double grid = std::max(2.0, std::round(std::max(pose.Size[0], pose.Size[1]) / 40.0));
  if (pair.OnA.IsEmpty())
  {
    return;
  }
  for (double j = 0; j < pose.Size[1]; j += grid)
  {
    for (double i = 0; i < pose.Size[0]; i += grid)
    {
      const auto v = pair.OnA.Sample(i, j);
      double     di, dj;
      dgi::SectionPairGeometry::ToPixelVector(pose, v, di, dj);
      if (std::hypot(di, dj) > 0.05)
      {
        canvas.Arrow(i, j, i + di, j + dj, Rgb(230, 60, 230));
      }
    }
  }
}

/** The maximal discs of B (mapped onto A) and of A, and the correspondence vector of each of A's
 * corresponding discs. */
void
DrawDiscs(Canvas &                         canvas,
          const dgi::PairCorrespondence &  pair,
          const dgi::SectionPose &         pose,
          const dgi::SectionPairGeometry & geometry)
{
  for (const auto & d : pair.DiscsB)
  {
    double ci, cj;
    geometry.BToA(d.Disc.Centre[0], d.Disc.Centre[1], ci, cj);
    canvas.Circle(ci,
                  cj,
                  d.Disc.Radius / pose.Spacing[0],
                  d.Disc.Radius / pose.Spacing[1],
                  d.Disc.Internal ? Rgb(240, 220, 40) : Rgb(245, 140, 30));
  }
  for (const auto & d : pair.DiscsA)
  {
    canvas.Circle(d.Disc.Centre[0],
                  d.Disc.Centre[1],
                  d.Disc.Radius / pose.Spacing[0],
                  d.Disc.Radius / pose.Spacing[1],
                  d.Disc.Internal ? Rgb(60, 230, 240) : Rgb(60, 220, 80));
    if (d.Corresponds)
    {
      double di, dj;
      dgi::SectionPairGeometry::ToPixelVector(pose, d.Vector, di, dj);
      canvas.Arrow(
        d.Disc.Centre[0], d.Disc.Centre[1], d.Disc.Centre[0] + di, d.Disc.Centre[1] + dj, Rgb(255, 255, 255));
    }
  }
}

using Vec3 = dgi::section_math::Vec3;

Vec3
Normalised(Vec3 v)
{
  const double l = std::sqrt(v * v);
  return section_math::MakeVec3(v[0] / l, v[1] / l, v[2] / l);
}

/** Outline points of every section (object pixels with a background 4-neighbour), physical. */
std::vector<std::vector<Vec3>>
SectionOutlines(const std::vector<dgi::CrossSection> & sections)
{
  std::vector<std::vector<Vec3>> outlines(sections.size());
  for (std::size_t k = 0; k < sections.size(); ++k)
  {
    const auto & s = sections[k];
    if (s.IsEmpty())
    {
      continue;
    }
    const auto & box = s.GetBoxSize();
    auto         inside = [&](long i, long j) {
      return i >= 0 && j >= 0 && i < static_cast<long>(box[0]) && j < static_cast<long>(box[1]) &&
             s.GetBoxValue(static_cast<std::size_t>(i), static_cast<std::size_t>(j)) > 0.0f;
    };
    for (long j = 0; j < static_cast<long>(box[1]); ++j)
    {
      for (long i = 0; i < static_cast<long>(box[0]); ++i)
      {
        if (inside(i, j) && (!inside(i - 1, j) || !inside(i + 1, j) || !inside(i, j - 1) || !inside(i, j + 1)))
        {
          outlines[k].push_back(s.GetPose().ToPhysical(static_cast<double>(i + s.GetBoxIndex()[0]),
                                                       static_cast<double>(j + s.GetBoxIndex()[1])));
        }
      }
    }
  }
  return outlines;
}

/** The view: looking along -View, with screen axes Right and Up. */
struct ViewAxes
{
  Vec3 Normal, View, Right, Up;
};

/** The view direction: oblique to the sweep (the mean section normal) so that the planes are
 * seen at an angle; LPS: up is +S. */
ViewAxes
ObliqueView(const std::vector<dgi::CrossSection> & sections)
{
  Vec3 normal = section_math::MakeVec3(0, 0, 0);
  for (const auto & s : sections)
  {
    normal = normal + s.GetPose().Normal;
  }
  if (!((normal * normal) > 0.0))
  {
    normal = section_math::MakeVec3(0, 0, 1);
  }
  normal = Normalised(normal);
  const Vec3 helper = std::abs(normal[0]) < 0.9 ? section_math::MakeVec3(1, 0, 0) : section_math::MakeVec3(0, 1, 0);
  const Vec3 side = Normalised(itk::CrossProduct(normal, helper));
  const Vec3 view = Normalised((normal * 0.5) + side); // towards the viewer
  const Vec3 right = Normalised(itk::CrossProduct(normal, view));
  const Vec3 up = itk::CrossProduct(view, right);
  return { normal, view, right, up };
}

/** Where the view puts a point on the picture: its extent fits the surface and the outlines. */
struct Screen
{
  ViewAxes Of;
  double   Lo[2] = { 1e300, 1e300 }, Hi[2] = { -1e300, -1e300 };
  double   Margin = 0.0, Scale = 1.0;
  long     Width = 0, Height = 0;

  void
  Grow(const Vec3 & x)
  {
    const double u = x * Of.Right, v = x * Of.Up;
    Lo[0] = std::min(Lo[0], u);
    Hi[0] = std::max(Hi[0], u);
    Lo[1] = std::min(Lo[1], v);
    Hi[1] = std::max(Hi[1], v);
  }
  void
  Project(const Vec3 & x, double & px, double & py, double & depth) const
  {
    px = ((x * Of.Right) - Lo[0] + Margin) * Scale;
    py = (Hi[1] + Margin - (x * Of.Up)) * Scale;
    depth = x * Of.View; // larger: nearer the viewer
  }
};

/** The screen `size` pixels wide that shows the surface and the outlines, with a margin. */
Screen
FitScreen(const ViewAxes &                       view,
          const dgi::TriangleMesh &              surface,
          const std::vector<std::vector<Vec3>> & outlines,
          unsigned int                           size,
          const std::string &                    path)
{
  Screen screen;
  screen.Of = view;
  for (const auto & p : surface.Points)
  {
    screen.Grow(Vec3(p.data()));
  }
  for (const auto & o : outlines)
  {
    for (const auto & p : o)
    {
      screen.Grow(p);
    }
  }
  const double * lo = screen.Lo;
  const double * hi = screen.Hi;
  if (!(hi[0] > lo[0]) || !(hi[1] > lo[1]))
  {
    throw InputError("nothing to draw in " + path + ": no surface and no section outline");
  }
  screen.Margin = 0.04 * std::max(hi[0] - lo[0], hi[1] - lo[1]);
  screen.Scale = (size - 1) / (hi[0] - lo[0] + 2 * screen.Margin);
  screen.Width = static_cast<long>(size);
  screen.Height = static_cast<long>(std::ceil((hi[1] - lo[1] + 2 * screen.Margin) * screen.Scale)) + 1;
  return screen;
}

/** The surface: flat-shaded triangles, a light from the viewer's upper left, depth-buffered. */
void
DrawSurface(Picture * picture, std::vector<double> & zbuffer, const Screen & screen, const dgi::TriangleMesh & surface)
{
  const ViewAxes & v = screen.Of;
  const Vec3       light = Normalised(v.View + ((v.Up * 0.5) + (v.Right * -0.3)));
  const long       width = screen.Width, height = screen.Height;
  for (const auto & t : surface.Triangles)
  {
    const Vec3 a(surface.Points[t[0]].data());
    const Vec3 b(surface.Points[t[1]].data());
    const Vec3 c(surface.Points[t[2]].data());
    Vec3       n = itk::CrossProduct(b - a, c - a);
    if (!((n * n) > 0.0))
    {
      continue;
    }
    n = Normalised(n);
    const double shade = 0.25 + 0.7 * std::max(0.0, n * light);
    double       x[3], y[3], z[3];
    screen.Project(a, x[0], y[0], z[0]);
    screen.Project(b, x[1], y[1], z[1]);
    screen.Project(c, x[2], y[2], z[2]);
    const double area = (x[1] - x[0]) * (y[2] - y[0]) - (x[2] - x[0]) * (y[1] - y[0]);
    if (std::abs(area) < 1e-12)
    {
      continue;
    }
    const long x0 = std::max(0L, static_cast<long>(std::floor(std::min({ x[0], x[1], x[2] }))));
    const long x1 = std::min(width - 1, static_cast<long>(std::ceil(std::max({ x[0], x[1], x[2] }))));
    const long y0 = std::max(0L, static_cast<long>(std::floor(std::min({ y[0], y[1], y[2] }))));
    const long y1 = std::min(height - 1, static_cast<long>(std::ceil(std::max({ y[0], y[1], y[2] }))));
    for (long py = y0; py <= y1; ++py)
    {
      for (long px = x0; px <= x1; ++px)
      {
        const double cx = px + 0.5, cy = py + 0.5;
        const double w0 = ((x[1] - cx) * (y[2] - cy) - (x[2] - cx) * (y[1] - cy)) / area;
        const double w1 = ((x[2] - cx) * (y[0] - cy) - (x[0] - cx) * (y[2] - cy)) / area;
        const double w2 = 1.0 - w0 - w1;
        if (w0 < 0 || w1 < 0 || w2 < 0)
        {
          continue;
        }
        const double depth = w0 * z[0] + w1 * z[1] + w2 * z[2];
        auto &       zb = zbuffer[static_cast<std::size_t>(px + py * width)];
        if (depth > zb)
        {
          zb = depth;
          Pixel      p;
          const auto g = static_cast<unsigned char>(std::lround(255.0 * shade));
          p.Set(g, g, g);
          picture->SetPixel({ { px, py } }, p);
        }
      }
    }
  }
}

/** The outlines over the surface: full colour in front of (or on) it, dimmed behind it; blue
 * to red along the sweep.
 * An outline point lies on the surface up to the sections' pixel size: within two pixels it
 * counts as in front; dots of about a section pixel so that an outline reads as a line. */
void
DrawOutlines(Picture *                              picture,
             const std::vector<double> &            zbuffer,
             const Screen &                         screen,
             const std::vector<dgi::CrossSection> & sections,
             const std::vector<std::vector<Vec3>> & outlines)
{
  const long width = screen.Width, height = screen.Height;
  double     sectionPixel = 0.0;
  for (const auto & sec : sections)
  {
    sectionPixel = std::max({ sectionPixel, sec.GetPose().Spacing[0], sec.GetPose().Spacing[1] });
  }
  const double pixelDepth = 2.0 * sectionPixel;
  const long   dot = std::max(2L, std::lround(0.7 * sectionPixel * screen.Scale));
  for (std::size_t k = 0; k < outlines.size(); ++k)
  {
    const double f = outlines.size() > 1 ? static_cast<double>(k) / static_cast<double>(outlines.size() - 1) : 0.0;
    for (const auto & x : outlines[k])
    {
      double px, py, depth;
      screen.Project(x, px, py, depth);
      const long ix = static_cast<long>(px), iy = static_cast<long>(py);
      if (ix < 0 || iy < 0 || ix >= width || iy >= height)
      {
        continue;
      }
      const bool   front = depth >= zbuffer[static_cast<std::size_t>(ix + iy * width)] - pixelDepth;
      const double strength = front ? 1.0 : 0.35;
      Pixel        under = picture->GetPixel({ { ix, iy } });
      Pixel        p;
      const double r = 255.0 * f, b = 255.0 * (1.0 - f), g = 40.0;
      p.Set(static_cast<unsigned char>(std::lround(strength * r + (1 - strength) * under[0])),
            static_cast<unsigned char>(std::lround(strength * g + (1 - strength) * under[1])),
            static_cast<unsigned char>(std::lround(strength * b + (1 - strength) * under[2])));
      for (long dy = -dot / 2; dy <= dot / 2; ++dy)
      {
        for (long dx = -dot / 2; dx <= dot / 2; ++dx)
        {
          if (ix + dx >= 0 && iy + dy >= 0 && ix + dx < width && iy + dy < height)
          {
            picture->SetPixel({ { ix + dx, iy + dy } }, p);
          }
        }
      }
    }
  }
}
} // namespace

std::vector<std::string>
WriteCorrespondencePictures(const std::string &                          folder,
                            const std::vector<dgi::CrossSection> &       sections,
                            const std::vector<dgi::PairCorrespondence> & pairs,
                            std::size_t                                  maximum)
{
  std::vector<std::string> written;
  if (pairs.empty() || sections.size() != pairs.size() + 1)
  {
    return written;
  }
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (!std::filesystem::is_directory(folder, ec))
  {
    throw InputError("cannot create the debug folder " + folder);
  }
  const std::size_t count = std::min(maximum, pairs.size());
  for (std::size_t n = 0; n < count; ++n)
  {
    // At most `maximum` pairs, spread evenly along the sweep.
    const std::size_t k = count == pairs.size() ? n : n * (pairs.size() - 1) / std::max<std::size_t>(1, count - 1);
    const auto &      a = sections[k];
    const auto &      b = sections[k + 1];
    const auto &      pose = a.GetPose();
    const dgi::SectionPairGeometry geometry(a.GetPose(), b.GetPose());
    Canvas                         canvas = PairCanvas(pose);
    DrawOverlap(canvas, a, b, geometry);
    DrawField(canvas, pairs[k], pose);
    DrawDiscs(canvas, pairs[k], pose, geometry);
    char name[64];
    std::snprintf(name, sizeof(name), "pair-%03zu.png", k);
    const std::string path = (std::filesystem::path(folder) / name).string();
    WritePicture(path, canvas.image);
    written.push_back(path);
  }
  return written;
}

void
WriteSectionsAndSurfacePicture(const std::string &                    path,
                               const std::vector<dgi::CrossSection> & sections,
                               const dgi::TriangleMesh &              surface,
                               unsigned int                           size)
{
  const auto          outlines = SectionOutlines(sections);
  const Screen        screen = FitScreen(ObliqueView(sections), surface, outlines, size, path);
  std::vector<double> zbuffer(static_cast<std::size_t>(screen.Width * screen.Height), -1e300);
  auto                picture = Picture::New();
  Picture::RegionType region;
  region.SetSize({ { static_cast<itk::SizeValueType>(screen.Width), static_cast<itk::SizeValueType>(screen.Height) } });
  picture->SetRegions(region);
  picture->Allocate();
  Pixel background;
  background.Set(255, 255, 255);
  picture->FillBuffer(background);
  DrawSurface(picture, zbuffer, screen, surface);
  DrawOutlines(picture, zbuffer, screen, sections, outlines);
  WritePicture(path, picture);
}

} // namespace dgi
