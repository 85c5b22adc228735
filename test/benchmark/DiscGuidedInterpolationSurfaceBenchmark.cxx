// DiscGuidedInterpolationSurfaceBenchmark: the filter's surfaces (regularised and plain marching
// tetrahedra on its BCC lattice) against VTK's vtkDiscreteFlyingEdges3D on the filter's dense
// label map: size, volume, closedness, triangle quality and time, in one table; then, per case,
// the seconds of all the labels' surfaces beside those of the pipeline with which 3D Slicer shows
// a segmentation in 3-D, and their ratio.
//
//   DiscGuidedInterpolationSurfaceBenchmark [--phantoms sphere,..|none] [--sizes 128,256] [--every 8]
//                                           [--maps FILE,..] [--threads 2] [--tsv FILE]
//   DiscGuidedInterpolationSurfaceBenchmark --quick   (smoke run: the first phantom at 48^3)
//
// --maps adds label maps (8-bit labels), made sparse the same way; their direction matrix is
// set to the identity before the interpolation (the VTK bridge below needs it; the algorithm
// does not depend on it).
//
// The summary table (after the per-label one), one row per case:
//   labels             interpolated labels
//   ours_s             the surface filter's Update() with regularisation, all labels
//   vtk_fe_s           vtkDiscreteFlyingEdges3D, every label as a contour value, one Update()
//   vtk_fe_sinc_s      that, then vtkWindowedSincPolyDataFilter (20 iterations, pass band 0.1,
//                      non-manifold smoothing, normalised coordinates): Slicer's closed-surface
//                      display of a label map (its smoothing factor 0.5)
//   ratio              ours_s / vtk_fe_sinc_s
//   ours_triangles, vtk_triangles   all labels' triangles
//   labels_vs_union_pct   with several labels, 100 (sum of the labels' regularised mesh
//                      volumes / mesh volume of their union - 1); the union is the sparse map
//                      with every label set to 1, interpolated and meshed the same way. 0 when
//                      neighbouring labels' meshes meet without gaps or overlaps; "-" for one label
//
// Cases: each phantom of --phantoms (dgiPhantoms.h) at each of --sizes (1 mm voxels), made
// sparse by dgi::phantom::KeepEveryKthSlice along axis 2 (every --every-th slice kept from the
// first labelled one). For each case the interpolation filter (its default method unless
// --method) runs twice with the surface filter, on the same BCC lattice (the same
// SurfaceSpacing: --surface-spacing, default the voxel spacing): once regularised
// (MarchingTetrahedraParameters::Regularise on, the filter's default) and once with plain
// marching tetrahedra (Regularise off). Then vtkDiscreteFlyingEdges3D contours the dense label
// map of the first run at each interpolated label (contour value = the label; normals,
// gradients and scalars off). The dense maps of the two runs are checked to be identical.
//
// The itk::Image is handed to VTK without a copy: a vtkImageData with the image's dimensions,
// spacing and origin whose point scalars are a vtkUnsignedCharArray over the ITK buffer
// (SetArray(ptr, n, 1): VTK does not free it). The image's direction must be the identity (the
// phantoms' is; anything else is refused): vtkImageData's own direction matrix is not used, so
// ITK's physical (LPS) coordinates and VTK's coordinates then coincide and the three surfaces
// are in the same frame.
//
// Columns (one row per case, interpolated label and extractor):
//   case        phantom name
//   size        voxels along each axis
//   label       the interpolated label (the default phantoms have one, label 1)
//   extractor   regularised-mt, plain-mt (the filter's), vtk-discrete-flying-edges
//   triangles, vertices   of the mesh (VTK: its output points, all used)
//   volume_mm3  enclosed volume by the divergence theorem (dgi::TriangleMesh::Volume(); the
//               VTK output is converted to an dgi::TriangleMesh for this and what follows)
//   vol_vs_voxels_pct   100 (volume / (voxels of the label in the dense map x voxel volume) - 1)
//   closed      yes when ComputeTopology() finds no edge that is not shared by exactly two
//               triangles (BadEdges == 0), else no
//   min_angle_p5_deg, min_angle_p50_deg   5th and 50th percentiles (linear interpolation) of the
//               triangles' smallest angles, degrees
//   frac_min_angle_lt10   fraction of triangles whose smallest angle is below 10 degrees
//   seconds     filter rows: the surface filter's Update() of that run, which covers sampling the
//               interpolated distance on the lattice and the marching (and, for regularised-mt,
//               the regularisation), for all labels of the case together; VTK rows: wall time
//               of that label's vtkDiscreteFlyingEdges3D::Update() alone
//
// Timings are wall clock: on a machine shared with other work they are noisy. --threads sets
// ITK's threads (global default and the filter's work units) and VTK's SMP threads
// (vtkSMPTools::Initialize); the SMP backend is named on stderr.
//
// Exit status: 0 when every case ran; 2 when a case failed (its error on stderr, the other
// cases still run); 1 on bad options (one line on stderr, nothing run).
#include "dgiCommandLine.h"
#include "dgiToolSupport.h"
#include "dgiImageIO.h"
#include "dgiInterpolationRequest.h"
#include "dgiPhantoms.h"
#include "itkDiscGuidedInterpolationImageFilter.h"
#include "itkDiscGuidedInterpolationSurfaceFilter.h"
#include "itkMarchingTetrahedra.h"
#include "itkMultiThreaderBase.h"

#include <tclap/CmdLine.h>

#include <vtkCellArray.h>
#include <vtkCellArrayIterator.h>
#include <vtkDiscreteFlyingEdges3D.h>
#include <vtkImageData.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSMPTools.h>
#include <vtkSmartPointer.h>
#include <vtkUnsignedCharArray.h>
#include <vtkWindowedSincPolyDataFilter.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <functional>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

namespace
{
const char * const ToolName = "DiscGuidedInterpolationSurfaceBenchmark";

using LabelImage = dgi::phantom::LabelImage; // itk::Image<unsigned char, 3>
using Filter = itk::DiscGuidedInterpolationImageFilter<LabelImage>;
using SurfaceFilter = itk::DiscGuidedInterpolationSurfaceFilter<LabelImage>;

using dgi::tools::SplitList;

std::string
PhantomNames()
{
  std::string names;
  for (const auto & n : dgi::phantom::Names())
  {
    names += (names.empty() ? "" : ", ") + n.first;
  }
  return names;
}

std::string
Fixed(double value, int digits, bool sign = false)
{
  if (!std::isfinite(value))
  {
    return "-";
  }
  std::ostringstream out;
  out << std::fixed << std::setprecision(digits) << (sign ? std::showpos : std::noshowpos) << value;
  return out.str();
}

/** Percentile p (0..100) of sorted values, linear interpolation between ranks; NaN if empty. */
double
Percentile(const std::vector<double> & sorted, double p)
{
  if (sorted.empty())
  {
    return std::numeric_limits<double>::quiet_NaN();
  }
  const double      rank = p / 100.0 * static_cast<double>(sorted.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(rank));
  const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (rank - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
}

/** The label map as vtkImageData sharing its buffer (identity direction required). */
vtkSmartPointer<vtkImageData>
ShareAsVtkImage(const LabelImage * image)
{
  const auto & direction = image->GetDirection();
  for (unsigned int r = 0; r < 3; ++r)
  {
    for (unsigned int c = 0; c < 3; ++c)
    {
      if (std::abs(direction[r][c] - (r == c ? 1.0 : 0.0)) > 1e-12)
      {
        throw dgi::InputError("the VTK bridge of this benchmark assumes an identity direction matrix");
      }
    }
  }
  const auto            region = image->GetBufferedRegion();
  const auto            size = region.GetSize();
  const auto            spacing = image->GetSpacing();
  LabelImage::PointType origin;
  image->TransformIndexToPhysicalPoint(region.GetIndex(), origin); // the buffer's first voxel
  auto vtkImage = vtkSmartPointer<vtkImageData>::New();
  vtkImage->SetDimensions(static_cast<int>(size[0]), static_cast<int>(size[1]), static_cast<int>(size[2]));
  vtkImage->SetSpacing(spacing[0], spacing[1], spacing[2]);
  vtkImage->SetOrigin(origin[0], origin[1], origin[2]);
  auto scalars = vtkSmartPointer<vtkUnsignedCharArray>::New();
  scalars->SetNumberOfComponents(1);
  scalars->SetName("labels");
  scalars->SetArray(const_cast<unsigned char *>(image->GetBufferPointer()),
                    static_cast<vtkIdType>(region.GetNumberOfPixels()),
                    1 /* save: ITK owns the buffer */);
  vtkImage->GetPointData()->SetScalars(scalars);
  return vtkImage;
}

/** vtkPolyData triangles as an dgi::TriangleMesh (same point ids). Non-triangle cells are
 * rejected: vtkDiscreteFlyingEdges3D makes triangles only. */
dgi::TriangleMesh
ToTriangleMesh(vtkPolyData * polyData)
{
  dgi::TriangleMesh mesh;
  vtkPoints *       points = polyData->GetPoints();
  const vtkIdType   n = points ? points->GetNumberOfPoints() : 0;
  mesh.Points.resize(static_cast<std::size_t>(n));
  for (vtkIdType i = 0; i < n; ++i)
  {
    points->GetPoint(i, mesh.Points[static_cast<std::size_t>(i)].data());
  }
  vtkCellArray * polys = polyData->GetPolys();
  if (polys == nullptr)
  {
    return mesh;
  }
  mesh.Triangles.reserve(static_cast<std::size_t>(polys->GetNumberOfCells()));
  auto iterator = vtk::TakeSmartPointer(polys->NewIterator());
  for (iterator->GoToFirstCell(); !iterator->IsDoneWithTraversal(); iterator->GoToNextCell())
  {
    vtkIdType         count = 0;
    const vtkIdType * ids = nullptr;
    iterator->GetCurrentCell(count, ids);
    if (count != 3)
    {
      throw std::runtime_error("vtkDiscreteFlyingEdges3D gave a polygon of " + std::to_string(count) + " points");
    }
    mesh.Triangles.push_back(
      { static_cast<std::uint32_t>(ids[0]), static_cast<std::uint32_t>(ids[1]), static_cast<std::uint32_t>(ids[2]) });
  }
  return mesh;
}

struct Row
{
  std::string Case;
  int         Size{ 0 };
  int         Label{ 0 };
  std::string Extractor;
  std::size_t Triangles{ 0 };
  std::size_t Vertices{ 0 };
  double      Volume{ 0.0 };
  double      VolumeVsVoxelsPct{ 0.0 };
  bool        Closed{ false };
  double      AngleP5{ 0.0 };
  double      AngleP50{ 0.0 };
  double      FractionBelow10{ 0.0 };
  double      Seconds{ 0.0 };

  std::vector<std::string>
  Fields() const
  {
    return { Case,
             std::to_string(Size),
             std::to_string(Label),
             Extractor,
             std::to_string(Triangles),
             std::to_string(Vertices),
             Fixed(Volume, 1),
             Fixed(VolumeVsVoxelsPct, 2, true),
             Closed ? "yes" : "no",
             Fixed(AngleP5, 2),
             Fixed(AngleP50, 2),
             Fixed(FractionBelow10, 4),
             Fixed(Seconds, 3) };
  }
};

const std::vector<std::string> &
Header()
{
  static const std::vector<std::string> header = { "case",
                                                   "size",
                                                   "label",
                                                   "extractor",
                                                   "triangles",
                                                   "vertices",
                                                   "volume_mm3",
                                                   "vol_vs_voxels_pct",
                                                   "closed",
                                                   "min_angle_p5_deg",
                                                   "min_angle_p50_deg",
                                                   "frac_min_angle_lt10",
                                                   "seconds" };
  return header;
}

Row
Measure(const dgi::TriangleMesh & mesh, double voxelVolume, double seconds)
{
  Row r;
  r.Triangles = mesh.Triangles.size();
  r.Vertices = mesh.Points.size();
  r.Volume = mesh.Volume();
  r.VolumeVsVoxelsPct =
    voxelVolume > 0.0 ? 100.0 * (r.Volume / voxelVolume - 1.0) : std::numeric_limits<double>::quiet_NaN();
  r.Closed = !mesh.Triangles.empty() && mesh.ComputeTopology().BadEdges == 0;
  auto angles = mesh.MinimumAngles();
  std::sort(angles.begin(), angles.end());
  r.AngleP5 = Percentile(angles, 5.0);
  r.AngleP50 = Percentile(angles, 50.0);
  r.FractionBelow10 = angles.empty()
                        ? std::numeric_limits<double>::quiet_NaN()
                        : static_cast<double>(std::lower_bound(angles.begin(), angles.end(), 10.0) - angles.begin()) /
                            static_cast<double>(angles.size());
  r.Seconds = seconds;
  return r;
}

/** The interpolation and its surfaces, and the seconds of the surface filter's update. */
struct FilterRun
{
  Filter::Pointer        Dense;
  SurfaceFilter::Pointer Surfaces;
  double                 SurfaceSeconds = 0.0;
};

/** SharedSurfaces of the surface filter (--label-by-label turns it off). */
bool sharedSurfaces = true;

FilterRun
RunFilter(const LabelImage * sparse, Filter::MethodEnum method, double surfaceSpacing, bool regularise, int threads)
{
  FilterRun run;
  run.Dense = Filter::New();
  run.Dense->SetInput(sparse);
  run.Dense->SetMethod(method);
  run.Dense->SetSliceAxis(2);
  run.Dense->SetNumberOfWorkUnits(static_cast<itk::ThreadIdType>(threads));
  run.Dense->KeepDistanceFunctionOn();
  run.Dense->Update();
  run.Surfaces = SurfaceFilter::New();
  run.Surfaces->SetInput(run.Dense->GetOutput());
  run.Surfaces->SetDistance(run.Dense->GetDistanceOutput());
  run.Surfaces->SetNumberOfWorkUnits(static_cast<itk::ThreadIdType>(threads));
  run.Surfaces->SetSurfaceSpacing(surfaceSpacing);
  dgi::MarchingTetrahedraParameters parameters;
  parameters.Regularise = regularise;
  run.Surfaces->SetSurfaceParameters(parameters);
  run.Surfaces->SetSharedSurfaces(sharedSurfaces);
  const auto start = std::chrono::steady_clock::now();
  run.Surfaces->Update();
  run.SurfaceSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return run;
}

/** Per case: all labels' seconds, ours and VTK's (see the summary table). */
struct Summary
{
  std::string Case;
  int         Size = 0;
  std::size_t Labels = 0;
  double      Ours = 0.0;
  double      FlyingEdges = 0.0;
  double      FlyingEdgesSinc = 0.0;
  std::size_t OursTriangles = 0;
  std::size_t VtkTriangles = 0;
  // With several labels: the sum of the labels' mesh volumes and the mesh volume of their union
  // (the sparse map with every label as 1, interpolated and meshed the same way). Meshes that
  // meet without gaps or overlaps make the two equal.
  double LabelMeshes = 0.0;
  double UnionMesh = std::numeric_limits<double>::quiet_NaN();
};

/** VTK's display pipeline on the dense map, all labels at once: its seconds and triangles. */
void
RunVtkPipeline(vtkImageData * image, const std::vector<unsigned char> & labels, Summary & summary)
{
  auto flyingEdges = vtkSmartPointer<vtkDiscreteFlyingEdges3D>::New();
  flyingEdges->SetInputData(image);
  for (std::size_t l = 0; l < labels.size(); ++l)
  {
    flyingEdges->SetValue(static_cast<int>(l), static_cast<double>(labels[l]));
  }
  flyingEdges->ComputeNormalsOff();
  flyingEdges->ComputeGradientsOff();
  auto sinc = vtkSmartPointer<vtkWindowedSincPolyDataFilter>::New();
  sinc->SetInputConnection(flyingEdges->GetOutputPort());
  sinc->SetNumberOfIterations(20);
  sinc->SetPassBand(0.1);
  sinc->NonManifoldSmoothingOn();
  sinc->NormalizeCoordinatesOn();
  sinc->BoundarySmoothingOff();
  sinc->FeatureEdgeSmoothingOff();
  const auto start = std::chrono::steady_clock::now();
  flyingEdges->Update();
  const auto edges = std::chrono::steady_clock::now();
  sinc->Update();
  const auto end = std::chrono::steady_clock::now();
  summary.FlyingEdges = std::chrono::duration<double>(edges - start).count();
  summary.FlyingEdgesSinc = std::chrono::duration<double>(end - start).count();
  summary.VtkTriangles = static_cast<std::size_t>(sinc->GetOutput()->GetNumberOfPolys());
}

/** Runs one case (a sparse label map); appends its rows and its summary. */
void
RunCase(const std::string &    name,
        const LabelImage *     sparse,
        int                    size,
        Filter::MethodEnum     method,
        double                 surfaceSpacingOption,
        int                    threads,
        std::vector<Row> &     rows,
        std::vector<Summary> & summaries)
{
  const auto   voxelSpacings = sparse->GetSpacing();
  const double voxelSpacing = std::min({ voxelSpacings[0], voxelSpacings[1], voxelSpacings[2] });
  const double surfaceSpacing = surfaceSpacingOption > 0.0 ? surfaceSpacingOption : voxelSpacing;

  const auto         regularised = RunFilter(sparse, method, surfaceSpacing, true, threads);
  const auto         plain = RunFilter(sparse, method, surfaceSpacing, false, threads);
  const LabelImage * dense = regularised.Dense->GetOutput();
  const std::size_t  voxels = dense->GetBufferedRegion().GetNumberOfPixels();
  if (std::memcmp(dense->GetBufferPointer(), plain.Dense->GetOutput()->GetBufferPointer(), voxels) != 0)
  {
    std::cerr << ToolName << ": warning: " << name << " " << size
              << ": the dense maps of the regularised and plain runs differ" << std::endl;
  }
  const auto & labels = regularised.Dense->GetUsedLabels();
  const auto & regularisedSurfaces = regularised.Surfaces->GetSurfaces();
  const auto & plainSurfaces = plain.Surfaces->GetSurfaces();
  if (regularisedSurfaces.size() != labels.size() || plainSurfaces.size() != labels.size())
  {
    throw std::runtime_error("the filter gave " + std::to_string(regularisedSurfaces.size()) + " surfaces for " +
                             std::to_string(labels.size()) + " labels");
  }
  const auto   spacing = dense->GetSpacing();
  const double voxelVolume = spacing[0] * spacing[1] * spacing[2];

  const auto vtkImage = ShareAsVtkImage(dense);
  Summary    summary;
  summary.Case = name;
  summary.Size = size;
  summary.Labels = labels.size();
  summary.Ours = regularised.SurfaceSeconds;
  for (const auto & mesh : regularisedSurfaces)
  {
    summary.OursTriangles += mesh.Triangles.size();
    summary.LabelMeshes += mesh.Volume();
  }
  if (labels.size() > 1)
  {
    const auto unionRun = RunFilter(dgi::phantom::UnionOfLabels(sparse), method, surfaceSpacing, true, threads);
    summary.UnionMesh = unionRun.Surfaces->GetSurfaces().at(0).Volume();
  }
  RunVtkPipeline(vtkImage, std::vector<unsigned char>(labels.begin(), labels.end()), summary);
  summaries.push_back(summary);
  for (std::size_t l = 0; l < labels.size(); ++l)
  {
    const auto   label = labels[l];
    const auto   count = static_cast<std::size_t>(std::count(
      dense->GetBufferPointer(), dense->GetBufferPointer() + voxels, static_cast<LabelImage::PixelType>(label)));
    const double labelVolume = static_cast<double>(count) * voxelVolume;

    auto add = [&](Row row, const std::string & extractor) {
      row.Case = name;
      row.Size = size;
      row.Label = static_cast<int>(label);
      row.Extractor = extractor;
      rows.push_back(row);
    };
    add(Measure(regularisedSurfaces[l], labelVolume, regularised.SurfaceSeconds), "regularised-mt");
    add(Measure(plainSurfaces[l], labelVolume, plain.SurfaceSeconds), "plain-mt");

    auto flyingEdges = vtkSmartPointer<vtkDiscreteFlyingEdges3D>::New();
    flyingEdges->SetInputData(vtkImage);
    flyingEdges->SetValue(0, static_cast<double>(label));
    flyingEdges->ComputeNormalsOff();
    flyingEdges->ComputeGradientsOff();
    flyingEdges->ComputeScalarsOff();
    const auto start = std::chrono::steady_clock::now();
    flyingEdges->Update();
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    add(Measure(ToTriangleMesh(flyingEdges->GetOutput()), labelVolume, seconds), "vtk-discrete-flying-edges");
  }
}

void
PrintTable(std::ostream & out, const std::vector<Row> & rows)
{
  std::vector<std::vector<std::string>> cells{ Header() };
  for (const auto & r : rows)
  {
    cells.push_back(r.Fields());
  }
  std::vector<std::size_t> width(Header().size(), 0);
  for (const auto & line : cells)
  {
    for (std::size_t c = 0; c < line.size(); ++c)
    {
      width[c] = std::max(width[c], line[c].size());
    }
  }
  for (const auto & line : cells)
  {
    std::string text;
    for (std::size_t c = 0; c < line.size(); ++c)
    {
      // Text columns left-aligned, numbers right-aligned.
      const bool        left = c == 0 || c == 3 || c == 8;
      const std::string pad(width[c] - line[c].size(), ' ');
      text += (c ? "  " : "") + (left ? line[c] + pad : pad + line[c]);
    }
    const auto end = text.find_last_not_of(' ');
    out << text.substr(0, end + 1) << '\n';
  }
  out.flush();
}

void
PrintSummary(std::ostream & out, const std::vector<Summary> & summaries)
{
  out << "\ncase  size  labels  ours_s  vtk_fe_s  vtk_fe_sinc_s  ratio  ours_triangles  vtk_triangles  "
         "labels_vs_union_pct\n";
  for (const auto & s : summaries)
  {
    out << s.Case << "  " << s.Size << "  " << s.Labels << "  " << Fixed(s.Ours, 3) << "  " << Fixed(s.FlyingEdges, 3)
        << "  " << Fixed(s.FlyingEdgesSinc, 3) << "  "
        << Fixed(s.FlyingEdgesSinc > 0.0 ? s.Ours / s.FlyingEdgesSinc : std::numeric_limits<double>::quiet_NaN(), 2)
        << "  " << s.OursTriangles << "  " << s.VtkTriangles << "  "
        << (std::isnan(s.UnionMesh) ? std::string("-")
                                    : Fixed(100.0 * (s.LabelMeshes - s.UnionMesh) / s.UnionMesh, 3, true))
        << '\n';
  }
  out.flush();
}

void
WriteTsv(const std::string & path, const std::vector<Row> & rows)
{
  std::ofstream out(path);
  auto          line = [&out](const std::vector<std::string> & fields) {
    for (std::size_t c = 0; c < fields.size(); ++c)
    {
      out << (c ? "\t" : "") << fields[c];
    }
    out << '\n';
  };
  line(Header());
  for (const auto & r : rows)
  {
    line(r.Fields());
  }
  out.close();
  if (!out)
  {
    throw dgi::InputError("cannot write " + path);
  }
}

int
Run(int argc, char * argv[])
{
  TCLAP::CmdLine cmd("Surfaces of the interpolated phantoms: the filter's regularised and plain marching tetrahedra "
                     "against VTK's discrete flying edges on the dense label map.",
                     ' ',
                     "0.1.0");
  cmd.setExceptionHandling(false);
  TCLAP::ValueArg<std::string> phantomsArg("",
                                           "phantoms",
                                           "Phantoms, comma-separated (default sphere,torus-lying,torus-standing,"
                                           "y-branch,ellipsoid,tiled-ball). Known: " +
                                             PhantomNames() + ".",
                                           false,
                                           "sphere,torus-lying,torus-standing,y-branch,ellipsoid,tiled-ball",
                                           "LIST",
                                           cmd);
  TCLAP::ValueArg<std::string> mapsArg(
    "",
    "maps",
    "Label maps (8-bit labels), comma-separated, also made sparse along axis 2 (their direction set to the identity).",
    false,
    "",
    "LIST",
    cmd);
  TCLAP::ValueArg<std::string> sizesArg(
    "", "sizes", "Phantom sizes in voxels, comma-separated (default 128,256).", false, "128,256", "LIST", cmd);
  TCLAP::ValueArg<int> everyArg("", "every", "Keep every K-th slice along axis 2 (default 8).", false, 8, "K", cmd);
  TCLAP::ValueArg<std::string> methodArg(
    "", "method", "Interpolation method (default: the filter's default).", false, "", "NAME", cmd);
  TCLAP::ValueArg<double> spacingArg(
    "",
    "surface-spacing",
    "BCC lattice cell size in mm for both filter runs (default: the voxel spacing, 1).",
    false,
    0.0,
    "MM",
    cmd);
  TCLAP::ValueArg<int> threadsArg(
    "", "threads", "Threads of ITK and of VTK's SMP tools (default 2).", false, 2, "N", cmd);
  TCLAP::ValueArg<std::string> tsvArg(
    "", "tsv", "Also write the table as tab-separated values.", false, "", "FILE", cmd);
  TCLAP::SwitchArg quickArg("", "quick", "Smoke run: the first phantom of --phantoms only, at size 48.", cmd);
  TCLAP::SwitchArg labelByLabelArg(
    "",
    "label-by-label",
    "Make each label's surface on its own lattice (the surface filter's SharedSurfaces off), to compare with the "
    "default, all labels' surfaces together.",
    cmd);
  cmd.parse(argc, argv);
  sharedSurfaces = !labelByLabelArg.getValue();

  std::vector<std::pair<std::string, dgi::phantom::Shape>> phantoms;
  for (const auto & name : SplitList(phantomsArg.getValue() == "none" ? "" : phantomsArg.getValue()))
  {
    dgi::phantom::Shape shape;
    if (!dgi::phantom::FromName(name, shape))
    {
      throw dgi::InputError("unknown phantom '" + name + "' in --phantoms; known: " + PhantomNames());
    }
    phantoms.emplace_back(name, shape);
  }
  std::vector<std::pair<std::string, LabelImage::Pointer>> maps;
  for (const auto & path : SplitList(mapsArg.getValue()))
  {
    const auto header = dgi::ReadLabelMapHeader(path, "map");
    if (header.ComponentType != itk::IOComponentEnum::UCHAR)
    {
      throw dgi::InputError(path + " has " + dgi::ComponentName(header.ComponentType) +
                            " labels; this benchmark takes 8-bit label maps");
    }
    auto                      image = dgi::ReadImage<LabelImage>(header);
    LabelImage::DirectionType identity;
    identity.SetIdentity();
    image->SetDirection(identity);
    auto name = path.substr(path.find_last_of('/') + 1);
    maps.emplace_back(name.substr(0, name.find('.')), image);
  }
  if (phantoms.empty() && maps.empty())
  {
    throw dgi::InputError("no case: --phantoms is empty (or none) and no --maps");
  }
  std::vector<int> sizes;
  for (const auto & item : SplitList(sizesArg.getValue()))
  {
    char *     end = nullptr;
    const long value = std::strtol(item.c_str(), &end, 10);
    if (item.empty() || *end != '\0' || value < 8 || value > 1024)
    {
      throw dgi::InputError("--sizes: '" + item + "' is not a size between 8 and 1024");
    }
    sizes.push_back(static_cast<int>(value));
  }
  if (quickArg.getValue())
  {
    if (sizesArg.isSet())
    {
      throw dgi::InputError("--quick fixes the size (48); leave out --sizes");
    }
    phantoms.resize(std::min<std::size_t>(phantoms.size(), 1));
    sizes = { 48 };
  }
  if (sizes.empty())
  {
    throw dgi::InputError("--sizes is empty");
  }
  const int every = everyArg.getValue();
  if (every < 2)
  {
    throw dgi::InputError("--every must be at least 2; got " + std::to_string(every));
  }
  const int threads = threadsArg.getValue();
  if (threads < 1)
  {
    throw dgi::InputError("--threads must be at least 1; got " + std::to_string(threads));
  }
  const double surfaceSpacing = spacingArg.getValue();
  if (!std::isfinite(surfaceSpacing) || surfaceSpacing < 0.0)
  {
    throw dgi::InputError("--surface-spacing must be a positive number of mm (0: the voxel spacing)");
  }
  Filter::MethodEnum method = Filter::New()->GetMethod();
  if (methodArg.isSet() && !dgi::MethodFromName(methodArg.getValue(), method))
  {
    throw dgi::InputError("unknown --method '" + methodArg.getValue() + "'");
  }
  const std::string tsvPath = tsvArg.getValue();
  if (!tsvPath.empty())
  {
    std::ofstream probe(tsvPath, std::ios::app);
    if (!probe)
    {
      throw dgi::InputError("cannot write --tsv " + tsvPath);
    }
  }

  itk::MultiThreaderBase::SetGlobalDefaultNumberOfThreads(static_cast<itk::ThreadIdType>(threads));
  vtkSMPTools::Initialize(threads);
  std::cerr << ToolName << ": method " << dgi::MethodName(method) << ", every " << every
            << " slices along axis 2, lattice spacing "
            << (surfaceSpacing > 0.0 ? std::to_string(surfaceSpacing) + " mm" : std::string("= voxel spacing (1 mm)"))
            << ", threads " << threads << " (VTK SMP backend " << vtkSMPTools::GetBackend() << ", "
            << vtkSMPTools::GetEstimatedNumberOfThreads() << " threads)" << std::endl;

  std::vector<Row>     rows;
  std::vector<Summary> summaries;
  bool                 failed = false;
  auto run = [&](const std::string & name, int size, const std::function<LabelImage::Pointer()> & make) {
    std::cerr << ToolName << ": " << name << " " << size << " ..." << std::endl;
    try
    {
      const auto sparse = make();
      const auto kept = dgi::phantom::KeepEveryKthSlice(sparse.GetPointer(), 2, static_cast<unsigned int>(every));
      if (kept.size() < 2)
      {
        throw dgi::InputError("fewer than two kept slices hold a label");
      }
      RunCase(name, sparse, size, method, surfaceSpacing, threads, rows, summaries);
    }
    catch (const itk::ExceptionObject & e)
    {
      std::cerr << ToolName << ": " << name << " " << size << ": " << dgi::OneLine(e.GetDescription()) << std::endl;
      failed = true;
    }
    catch (const std::exception & e)
    {
      std::cerr << ToolName << ": " << name << " " << size << ": " << dgi::OneLine(e.what()) << std::endl;
      failed = true;
    }
  };
  for (const auto & phantom : phantoms)
  {
    for (const int size : sizes)
    {
      run(phantom.first, size, [&] {
        return dgi::phantom::Rasterise(phantom.second, static_cast<unsigned int>(size), 1.0);
      });
    }
  }
  for (const auto & map : maps)
  {
    // Each map is one case: it is made sparse in place.
    run(map.first, static_cast<int>(map.second->GetLargestPossibleRegion().GetSize()[2]), [&] { return map.second; });
  }
  PrintTable(std::cout, rows);
  PrintSummary(std::cout, summaries);
  if (!tsvPath.empty())
  {
    WriteTsv(tsvPath, rows);
  }
  return failed ? 2 : 0;
}
} // namespace

int
main(int argc, char * argv[])
{
  return dgi::RunCommandLineTool(ToolName, [&] { return Run(argc, argv); });
}
