/*=========================================================================
 *  DiscGuidedInterpolation: region-correspondence shape-based interpolation.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkMarchingTetrahedra_h
#define itkMarchingTetrahedra_h

#include "itkCrossSection.h"
#include "itkLargeArray.h"
#include "itkMacro.h"
#include "itkMesh.h"
#include "itkMultiThreaderBase.h"
#include "itkTriangleCell.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <unordered_map>
#include <vector>

// The declarations of the surface extraction; the code that is not a template is compiled in
// ITKModule/src/itkMarchingTetrahedra.cxx (library DiscGuidedInterpolationFilters).

namespace dgi
{

/** \class TriangleMesh
 * \brief A triangle surface in physical (LPS, mm) coordinates, triangles oriented with their
 * normals outward (counter-clockwise seen from outside).
 * \ingroup DiscGuidedInterpolation */
struct TriangleMesh
{
  std::vector<std::array<double, 3>>        Points;
  std::vector<std::array<std::uint32_t, 3>> Triangles;

  /** Enclosed volume (mm^3) by the divergence theorem; positive for outward normals. */
  double
  Volume() const;

  /** Topology of the mesh: number of edges, edges not shared by exactly two triangles
   * (boundary or non-manifold), edges whose two triangles run them the same way (inconsistent
   * orientation), and the Euler characteristic V - E + F of the used vertices. */
  struct Topology
  {
    std::size_t Edges{ 0 };
    std::size_t BadEdges{ 0 };
    std::size_t MisorientedEdges{ 0 };
    long        EulerCharacteristic{ 0 };
    std::size_t DegenerateTriangles{ 0 };
  };

  /** The topology above; triangles of area at most minimumArea (mm^2) count as degenerate. */
  Topology
  ComputeTopology(double minimumArea = 1e-12) const;

  /** Area (mm^2) of a triangle of this mesh's points. */
  double
  TriangleArea(const std::array<std::uint32_t, 3> & t) const;

  /** Smallest angle (degrees) of every triangle. */
  std::vector<double>
  MinimumAngles() const;
};

/** \class BCCLattice
 * \brief A body-centred cubic lattice: the corners of a cubic grid of cell size Spacing and the
 * centres of its cells, in physical space along three orthonormal axes. Each lattice point has
 * 14 neighbours (6 at distance Spacing, 8 at sqrt(3)/2 Spacing). Corner (i, j, k) lies at
 * Origin + Spacing ((First[0] + i) Axes[0] + (First[1] + j) Axes[1] + (First[2] + k) Axes[2]);
 * the centre of cell (i, j, k) half a cell further along each axis. First places the lattice
 * in a larger one from the same Origin, whose points it then computes to the same bits.
 * \ingroup DiscGuidedInterpolation */
struct BCCLattice
{
  using Vec3 = section_math::Vec3;

  Vec3                       Origin{};
  std::array<Vec3, 3>        Axes{ { section_math::MakeVec3(1.0, 0.0, 0.0),
                                     section_math::MakeVec3(0.0, 1.0, 0.0),
                                     section_math::MakeVec3(0.0, 0.0, 1.0) } };
  double                     Spacing{ 1.0 };
  std::array<std::size_t, 3> Size{ { 0, 0, 0 } };  // corners per axis (cells: Size - 1)
  std::array<std::size_t, 3> First{ { 0, 0, 0 } }; // index of corner (0, 0, 0) from Origin

  std::size_t
  NumberOfCorners() const
  {
    return Size[0] * Size[1] * Size[2];
  }
  std::size_t
  NumberOfCentres() const
  {
    return Size[0] > 0 && Size[1] > 0 && Size[2] > 0 ? (Size[0] - 1) * (Size[1] - 1) * (Size[2] - 1) : 0;
  }
  std::uint32_t
  CornerId(std::size_t i, std::size_t j, std::size_t k) const
  {
    return static_cast<std::uint32_t>(i + Size[0] * (j + Size[1] * k));
  }
  std::uint32_t
  CentreId(std::size_t i, std::size_t j, std::size_t k) const
  {
    return static_cast<std::uint32_t>(NumberOfCorners() + i + (Size[0] - 1) * (j + (Size[1] - 1) * k));
  }
  /** Physical position of lattice coordinates (i, j, k) (in cells; centres at half cells). */
  Vec3
  Position(double i, double j, double k) const
  {
    Vec3         p = Origin;
    const double u = static_cast<double>(First[0]) + i, v = static_cast<double>(First[1]) + j,
                 w = static_cast<double>(First[2]) + k;
    for (unsigned int r = 0; r < 3; ++r)
    {
      p[r] += Spacing * (u * Axes[0][r] + v * Axes[1][r] + w * Axes[2][r]);
    }
    return p;
  }
  /** A lattice point's kind and integer coordinates (a centre's: those of its cell). */
  struct PointIndex
  {
    bool        Centre;
    std::size_t I, J, K;
  };
  /** The kind and coordinates of a lattice point by id (corners first, then centres). */
  PointIndex
  IndexOf(std::uint32_t id) const
  {
    if (id < NumberOfCorners())
    {
      return { false, id % Size[0], (id / Size[0]) % Size[1], id / (Size[0] * Size[1]) };
    }
    const std::size_t c = id - NumberOfCorners(), nx = Size[0] - 1, ny = Size[1] - 1;
    return { true, c % nx, (c / nx) % ny, c / (nx * ny) };
  }
  /** Position of a lattice point by id (corners first, then centres). */
  Vec3
  PointPosition(std::uint32_t id) const;
  /** Position of a lattice point by its kind and integer coordinates. */
  Vec3
  PointPosition(const PointIndex & p) const
  {
    const double off = p.Centre ? 0.5 : 0.0;
    return Position(static_cast<double>(p.I) + off, static_cast<double>(p.J) + off, static_cast<double>(p.K) + off);
  }
};

/** \class MarchingTetrahedraParameters
 * \brief Parameters of the surface extraction.
 * \ingroup DiscGuidedInterpolation */
struct MarchingTetrahedraParameters
{
  /** Regularise (paper 3.2.6, after Treece et al.): each edge crossing is assigned to the nearer
   * lattice point, and the crossings of one lattice point are merged into one vertex (their
   * mean) where the mesh stays manifold. Off: plain marching tetrahedra. */
  bool Regularise{ true };
  /** A merge is undone (not made) when it would turn a triangle by more than this angle
   * (degrees) or flatten it: no fold-over, no self-intersection made locally. */
  double MaximumNormalChangeDegrees{ 80.0 };
  /** Place each edge crossing by one step of regula falsi on the function itself, where the
   * caller gives it: the linear crossing of the two lattice values lies inside the zero
   * level wherever the distance is concave across it, as on any convex part, so the plain
   * crossings shrink a surface (doc/methods.md, "Surfaces"). The step keeps the crossing on its
   * edge, so the mesh's topology is unchanged. */
  bool RefineCrossings{ true };
};

/** Progress of a surface: called from the calling thread with increasing fractions from 0 to
 * 1, between the passes and between batches of a pass's jobs; it may throw to stop the
 * computation (no job is running then). */
using SurfaceProgress = std::function<void(double)>;

namespace marching_detail
{
/** The number of threads the threader may run at once (1 without a threader). */
inline std::size_t
ThreadCount(const itk::MultiThreaderBase * threader)
{
  return threader != nullptr ? std::max<std::size_t>(1, threader->GetMaximumNumberOfThreads()) : 1;
}

/** Runs fn(job) for every job in [0, n): on the threader's work units when one is given, else
 * in order. Each job writes only results of its own, so the outcome does not depend on the
 * number of threads. */
template <typename TFunction>
void
ForEachJob(itk::MultiThreaderBase * threader, std::size_t n, TFunction && fn)
{
  if (threader != nullptr && n > 1)
  {
    threader->ParallelizeArray(
      0, n, [&fn](itk::SizeValueType job) { fn(static_cast<std::size_t>(job)); }, nullptr);
    return;
  }
  for (std::size_t job = 0; job < n; ++job)
  {
    fn(job);
  }
}

/** ForEachJob in up to 16 batches of consecutive jobs, each parallel, with progress(from + (to -
 * from) * done) reported after each from the calling thread (see SurfaceProgress); without a
 * progress function, ForEachJob. */
template <typename TFunction>
void
ForEachJobReporting(itk::MultiThreaderBase * threader,
                    std::size_t              n,
                    TFunction &&             fn,
                    const SurfaceProgress &  progress,
                    double                   from,
                    double                   to)
{
  if (!progress)
  {
    ForEachJob(threader, n, fn);
    return;
  }
  // Each batch holds at least a job per thread: a batch is a barrier.
  const std::size_t threads = ThreadCount(threader);
  const std::size_t batches = std::max<std::size_t>(1, std::min<std::size_t>(n / threads, 16));
  for (std::size_t b = 0; b < batches; ++b)
  {
    const std::size_t begin = n * b / batches, end = n * (b + 1) / batches;
    ForEachJob(threader, end - begin, [&fn, begin](std::size_t job) { fn(begin + job); });
    progress(from + (to - from) * static_cast<double>(b + 1) / static_cast<double>(batches));
  }
}

/** Lattice layer of a point: k of a corner (i, j, k), k of the centre of cell (i, j, k). */
std::size_t
LayerOf(const BCCLattice & lattice, std::uint32_t id);

/** \class CrossingLayer
 * \brief The edge crossings owned by one layer of lattice points of one kind (corners or
 * centres): the crossing table of the layer.
 *
 * A corner owns its edges to the corners after it along x, y, z (edges 0-2); a centre owns its
 * edges to the centres after it (0-2) and to the eight corners of its cell (3 + a + 2b + 4c
 * for corner (i + a, j + b, k + c)). Per row j of the layer: the points with at least one
 * crossing, in i order, with the mask of their crossing edges and the id of their first
 * crossing (crossings are numbered point by point, edge by edge, layer after layer).
 * \ingroup DiscGuidedInterpolation */
struct CrossingLayer
{
  struct Entry
  {
    std::uint32_t I;
    std::uint32_t Mask;
    std::uint32_t First;
  };
  std::vector<Entry>                 Entries;
  std::vector<std::uint32_t>         RowStart; // one per row, and the end
  std::vector<std::array<double, 3>> Points;   // positions of the layer's crossings, in order
  std::vector<std::uint32_t>         Owners;   // the nearer lattice point of each
};

/** \class Regulariser
 * \brief Guarded vertex clustering on a closed triangle mesh (see MarchingTetrahedraParameters).
 *
 * Clusters (the crossings assigned to one lattice point) are merged slab by slab: slabs of
 * SlabLayers lattice layers, the even slabs at the same time, then the odd ones. A triangle's
 * vertices belong to lattice points at most one layer apart, and a merge touches only the
 * triangles around its cluster, so slabs two apart never touch the same triangle or vertex:
 * the result is the same for any number of threads.
 * \ingroup DiscGuidedInterpolation */
class Regulariser
{
public:
  static constexpr std::size_t SlabLayers = 8;

  /** Builds the incidence lists of `mesh` (changed in place by Run); owner[v] is the lattice
   * point crossing v is assigned to. Triangles of area at most minimumArea are slivers. For a
   * mesh of several interfaces (MultiMaterialMarchingTetrahedra): no merge joins two vertices
   * that are both marked in `junction` (where interfaces meet; a merged vertex is marked where
   * either was), and `tags`, one per triangle, follow their triangles through Compact. */
  Regulariser(TriangleMesh &                     mesh,
              const std::vector<std::uint32_t> & owner,
              const BCCLattice &                 lattice,
              double                             maximumNormalChangeDegrees,
              double                             minimumArea,
              itk::MultiThreaderBase *           threader,
              std::vector<char> *                junction = nullptr,
              std::vector<std::uint32_t> *       tags = nullptr);

  /** The passes: MergeSlabs, RemoveSlivers, Compact; progress (see SurfaceProgress) from 0 to 1
   * between them and between batches of slabs. */
  void
  Run(const SurfaceProgress & progress = {});

private:
  struct Scratch
  {
    std::vector<std::uint32_t>              From, Into, Common, Members, Table;
    std::vector<std::uint32_t>              TrianglesFrom, TrianglesInto; // live, of a collapse's two vertices
    const std::vector<std::uint32_t> *      LiveFrom = nullptr;           // those, or the lists given
    const std::vector<std::uint32_t> *      LiveInto = nullptr;
    std::vector<std::vector<std::uint32_t>> Live; // per member of the cluster being merged
    std::vector<std::size_t>                Local;
    std::vector<std::uint64_t>              Adjacent, Failed, Dirty;
  };

  /** Pass 1. In: the crossings' owners. Merges the clusters of the even slabs in parallel, then
   * those of the odd ones (MergeClusters on each). Out: the merged mesh, dead triangles marked. */
  void
  MergeSlabs(const SurfaceProgress & progress);

  /** Merges the clusters of one slab (crossings sorted by lattice point). */
  void
  MergeClusters(const std::vector<std::uint32_t> & order);

  /** Merges one cluster: its n crossings, ascending. */
  void
  MergeCluster(const std::uint32_t * cluster, std::size_t n, Scratch & scratch);

  /** Pass 2. Slivers left (crossings of different lattice points that nearly coincide): their
   * shortest edge is collapsed, under the same guard; in triangle order, pass after pass until
   * none collapses. The search is parallel (FindSlivers), the collapses in order. */
  void
  RemoveSlivers();

  /** The live triangles of area at most the minimum, per chunk of `chunk` triangles. */
  std::vector<std::vector<std::uint32_t>>
  FindSlivers(std::size_t chunk) const;

  /** Collapses the shortest edge of sliver t that may collapse, trying its edges in turn from the
   * shortest; true if one did. */
  bool
  CollapseSliver(std::uint32_t t, Scratch & scratch);

  static constexpr std::uint32_t None = std::numeric_limits<std::uint32_t>::max();

  /** Calls fn(t) for every triangle t on v's incidence list (dead ones included). */
  template <typename TFunction>
  void
  ForIncident(std::uint32_t v, TFunction && fn) const;

  /** The live triangles of v, in incidence order. */
  void
  LiveTriangles(std::uint32_t v, std::vector<std::uint32_t> & triangles) const;

  /** The vertices other than v of `triangles` (v's live ones), sorted, in n. */
  void
  Neighbours(std::uint32_t v, const std::vector<std::uint32_t> & triangles, std::vector<std::uint32_t> & n) const;

  /** Normal of triangle (a, b, c), of length twice its area. */
  static std::array<double, 3>
  Normal(const std::array<double, 3> & a, const std::array<double, 3> & b, const std::array<double, 3> & c);

  /** Merges vertex `from` into `into` if they share an edge, the link condition holds (their
   * common neighbours are exactly the two vertices opposite the edge: the surface's topology is
   * kept) and no surviving triangle turns over or flattens at the merged position. */
  bool
  Collapse(std::uint32_t                      from,
           std::uint32_t                      into,
           Scratch &                          scratch,
           const std::vector<std::uint32_t> * liveFrom = nullptr,
           const std::vector<std::uint32_t> * liveInto = nullptr);

  /** Whether `from` and `into` share an edge and its collapse keeps the surface's topology; finds
   * the live triangles of `from` (and of `into` if they share an edge) in the scratch. */
  bool
  KeepsTopology(std::uint32_t                      from,
                std::uint32_t                      into,
                Scratch &                          scratch,
                const std::vector<std::uint32_t> * liveFrom,
                const std::vector<std::uint32_t> * liveInto) const;

  /** Whether no surviving triangle of `from` or `into` (their live triangles in the scratch)
   * turns by more than the limit or flattens when both move to `position`. */
  bool
  KeepsTriangles(std::uint32_t                 from,
                 std::uint32_t                 into,
                 const std::array<double, 3> & position,
                 const Scratch &               scratch) const;

  /** Makes the collapse: triangles of `from` now use `into`; those holding both die; `from`'s
   * list joins `into`'s, and `into` moves to `position`. */
  void
  ApplyCollapse(std::uint32_t                 from,
                std::uint32_t                 into,
                const std::array<double, 3> & position,
                const Scratch &               scratch);

  /** Pass 3. The live triangles and their vertices, renumbered in order of first use. */
  void
  Compact();

  TriangleMesh &                     m_Mesh;
  const std::vector<std::uint32_t> & m_Owner;
  const BCCLattice &                 m_Lattice;
  double                             m_CosLimit;
  double                             m_MinimumArea;
  itk::MultiThreaderBase *           m_Threader;
  std::vector<char> *                m_Junction;
  std::vector<std::uint32_t> *       m_Tags;
  LargeArray<std::uint32_t>          m_Start; // each vertex's own triangles: m_Flat[m_Start[v] ..]
  LargeArray<std::uint32_t>          m_Flat;
  LargeArray<std::uint32_t>          m_Next; // the vertex whose list follows v's in its chain
  LargeArray<std::uint32_t>          m_Tail; // the last vertex of v's chain
  LargeArray<char>                   m_Alive;
  LargeArray<std::uint32_t>          m_Count; // crossings merged into each vertex
};
} // namespace marching_detail

/** Marching tetrahedra on a BCC lattice: the zero level of `values` (one per lattice point,
 * corners then centres, inside > 0) as a closed, oriented triangle mesh in physical space.
 *
 * The lattice is tiled by congruent tetrahedra (four edges of sqrt(3)/2 and two of 1 cell):
 * for every face shared by two cells, the two cell centres and two consecutive corners of the
 * face. A tetrahedron with one or three points inside gives one triangle, with two inside a
 * quadrilateral (two triangles), vertices at the linear crossings of its edges; crossings are
 * shared between tetrahedra, so the mesh is watertight. Values of exactly 0 count as inside (the
 * label map's rule: the zero level belongs to the object). Where `function` is given (the
 * values' function of physical position) and RefineCrossings is on, each linear crossing is
 * moved by one step of regula falsi on it (see MarchingTetrahedraParameters).
 * Points on the lattice's border must be outside for the mesh to be closed (the caller pads).
 * With Regularise on, the guarded merge of MarchingTetrahedraParameters follows.
 *
 * Named passes, each parallel over lattice layers when a threader is given (the flying-edges
 * pattern; see itkMarchingTetrahedra.cxx): the side of every lattice point is found as bits;
 * the crossings of the edges each layer owns are found and placed (and refined); they are
 * numbered layer after layer; the tetrahedra of each layer of faces make their triangles, which
 * are concatenated in layer order; the mesh is regularised. The mesh does not depend on the
 * number of threads.
 * \ingroup DiscGuidedInterpolation */
TriangleMesh
MarchingTetrahedra(const BCCLattice &                   lattice,
                   const float *                        values,
                   const MarchingTetrahedraParameters & parameters = MarchingTetrahedraParameters(),
                   itk::MultiThreaderBase *             threader = nullptr,
                   const std::function<double(const section_math::Vec3 &)> & function = {},
                   const SurfaceProgress &                                   progress = {});

/** The same, from values held in a vector (one per lattice point, corners then centres).
 * \ingroup DiscGuidedInterpolation */
TriangleMesh
MarchingTetrahedra(const BCCLattice &                   lattice,
                   const std::vector<float> &           values,
                   const MarchingTetrahedraParameters & parameters = MarchingTetrahedraParameters(),
                   itk::MultiThreaderBase *             threader = nullptr,
                   const std::function<double(const section_math::Vec3 &)> & function = {},
                   const SurfaceProgress &                                   progress = {});

/** The mesh as an itk::Mesh of triangle cells (for ITK pipelines, itk::MeshFileWriter and
 * the like): points in physical LPS coordinates, cells in the mesh's outward orientation.
 * \ingroup DiscGuidedInterpolation */
template <typename TMesh = itk::Mesh<double, 3>>
typename TMesh::Pointer
MakeITKMesh(const TriangleMesh & surface)
{
  using CellType = typename TMesh::CellType;
  using TriangleType = itk::TriangleCell<CellType>;
  auto mesh = TMesh::New();
  mesh->GetPoints()->Reserve(surface.Points.size());
  for (std::size_t i = 0; i < surface.Points.size(); ++i)
  {
    typename TMesh::PointType p;
    for (unsigned int d = 0; d < 3; ++d)
    {
      p[d] = surface.Points[i][d];
    }
    mesh->SetPoint(static_cast<typename TMesh::PointIdentifier>(i), p);
  }
  for (std::size_t t = 0; t < surface.Triangles.size(); ++t)
  {
    typename CellType::CellAutoPointer cell;
    cell.TakeOwnership(new TriangleType);
    for (unsigned int k = 0; k < 3; ++k)
    {
      cell->SetPointId(k, surface.Triangles[t][k]);
    }
    mesh->SetCell(static_cast<typename TMesh::CellIdentifier>(t), cell);
  }
  return mesh;
}

} // namespace dgi

#endif
