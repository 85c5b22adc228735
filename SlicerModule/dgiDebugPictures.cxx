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
} // namespace

std::vector<std::string>
WriteCorrespondencePictures(const std::string & folder, const std::vector<itk::CrossSection> & sections,
                            const std::vector<itk::PairCorrespondence> & pairs, std::size_t maximum)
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
    const std::size_t k = count == pairs.size() ? n : n * (pairs.size() - 1) / std::max<std::size_t>(1, count - 1);
    const auto &      a = sections[k];
    const auto &      b = sections[k + 1];
    const auto &      pose = a.GetPose();
    const itk::SectionPairGeometry geometry(a.GetPose(), b.GetPose());
    Canvas                         canvas;
    canvas.scale = std::max(1.0, std::floor(640.0 / std::max(pose.Size[0], pose.Size[1])));
    canvas.width = static_cast<long>(pose.Size[0] * canvas.scale);
    canvas.height = static_cast<long>(pose.Size[1] * canvas.scale);
    canvas.image = Picture::New();
    canvas.image->SetRegions(Picture::SizeType{ { static_cast<itk::SizeValueType>(canvas.width),
                                                  static_cast<itk::SizeValueType>(canvas.height) } });
    canvas.image->Allocate();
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
    const auto & pair = pairs[k];
    // Point-correspondence field of A, on a coarse grid.
    const double grid = std::max(2.0, std::round(std::max(pose.Size[0], pose.Size[1]) / 40.0));
    if (!pair.OnA.IsEmpty())
    {
      for (double j = 0; j < pose.Size[1]; j += grid)
      {
        for (double i = 0; i < pose.Size[0]; i += grid)
        {
          const auto v = pair.OnA.Sample(i, j);
          double     di, dj;
          itk::SectionPairGeometry::ToPixelVector(pose, v, di, dj);
          if (std::hypot(di, dj) > 0.05)
          {
            canvas.Arrow(i, j, i + di, j + dj, Rgb(230, 60, 230));
          }
        }
      }
    }
    for (const auto & d : pair.DiscsB)
    {
      double ci, cj;
      geometry.BToA(d.Disc.Centre[0], d.Disc.Centre[1], ci, cj);
      canvas.Circle(ci, cj, d.Disc.Radius / pose.Spacing[0], d.Disc.Radius / pose.Spacing[1],
                    d.Disc.Internal ? Rgb(240, 220, 40) : Rgb(245, 140, 30));
    }
    for (const auto & d : pair.DiscsA)
    {
      canvas.Circle(d.Disc.Centre[0], d.Disc.Centre[1], d.Disc.Radius / pose.Spacing[0],
                    d.Disc.Radius / pose.Spacing[1], d.Disc.Internal ? Rgb(60, 230, 240) : Rgb(60, 220, 80));
      if (d.Corresponds)
      {
        double di, dj;
        itk::SectionPairGeometry::ToPixelVector(pose, d.Vector, di, dj);
        canvas.Arrow(d.Disc.Centre[0], d.Disc.Centre[1], d.Disc.Centre[0] + di, d.Disc.Centre[1] + dj,
                     Rgb(255, 255, 255));
      }
    }
    char name[64];
    std::snprintf(name, sizeof(name), "pair-%03zu.png", k);
    const std::string path = (std::filesystem::path(folder) / name).string();
    WriteAtomically(path, [&canvas](const std::string & p) {
      auto writer = itk::ImageFileWriter<Picture>::New();
      writer->SetFileName(p);
      writer->SetInput(canvas.image);
      writer->Update();
    });
    written.push_back(path);
  }
  return written;
}

} // namespace dgi
