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

namespace itk
{

/** \class TriangleMesh
 * \brief A triangle surface in physical (LPS, mm) coordinates, triangles oriented with their
 * normals outward (counter-clockwise seen from outside). */
struct TriangleMesh
{
  std::vector<std::array<double, 3>>        Points;
  std::vector<std::array<std::uint32_t, 3>> Triangles;

  /** Enclosed volume (mm^3) by the divergence theorem; positive for outward normals. */
  double
  Volume() const
  {
    double v = 0.0;
    for (const auto & t : Triangles)
    {
      const auto & a = Points[t[0]];
      const auto & b = Points[t[1]];
      const auto & c = Points[t[2]];
      v += a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) + a[2] * (b[0] * c[1] - b[1] * c[0]);
    }
    return v / 6.0;
  }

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

  Topology
  ComputeTopology(double minimumArea = 1e-12) const
  {
    Topology                                                              topology;
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::array<int, 2>> edges; // count, orientation sum
    std::vector<char>                                                     used(Points.size(), 0);
    for (const auto & t : Triangles)
    {
      for (int e = 0; e < 3; ++e)
      {
        const std::uint32_t a = t[e], b = t[(e + 1) % 3];
        auto &              entry = edges[{ std::min(a, b), std::max(a, b) }];
        entry[0] += 1;
        entry[1] += a < b ? 1 : -1;
        used[a] = 1;
      }
      if (TriangleArea(t) <= minimumArea)
      {
        ++topology.DegenerateTriangles;
      }
    }
    topology.Edges = edges.size();
    for (const auto & e : edges)
    {
      topology.BadEdges += e.second[0] != 2;
      topology.MisorientedEdges += e.second[0] == 2 && e.second[1] != 0;
    }
    const long vertices = static_cast<long>(std::count(used.begin(), used.end(), 1));
    topology.EulerCharacteristic = vertices - static_cast<long>(topology.Edges) + static_cast<long>(Triangles.size());
    return topology;
  }

  double
  TriangleArea(const std::array<std::uint32_t, 3> & t) const
  {
    const auto & a = Points[t[0]];
    const auto & b = Points[t[1]];
    const auto & c = Points[t[2]];
    const double u[3] = { b[0] - a[0], b[1] - a[1], b[2] - a[2] };
    const double v[3] = { c[0] - a[0], c[1] - a[1], c[2] - a[2] };
    const double n[3] = { u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0] };
    return 0.5 * std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  }

  /** Smallest angle (degrees) of every triangle. */
  std::vector<double>
  MinimumAngles() const
  {
    std::vector<double> angles;
    angles.reserve(Triangles.size());
    for (const auto & t : Triangles)
    {
      double smallest = 180.0;
      for (int k = 0; k < 3; ++k)
      {
        const auto & p = Points[t[k]];
        const auto & q = Points[t[(k + 1) % 3]];
        const auto & r = Points[t[(k + 2) % 3]];
        const double u[3] = { q[0] - p[0], q[1] - p[1], q[2] - p[2] };
        const double v[3] = { r[0] - p[0], r[1] - p[1], r[2] - p[2] };
        const double nu = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
        const double nv = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
        const double c = nu > 0 && nv > 0 ? (u[0] * v[0] + u[1] * v[1] + u[2] * v[2]) / (nu * nv) : 1.0;
        smallest = std::min(smallest, std::acos(std::max(-1.0, std::min(1.0, c))) * 180.0 / M_PI);
      }
      angles.push_back(smallest);
    }
    return angles;
  }
};

/** \class BCCLattice
 * \brief A body-centred cubic lattice: the corners of a cubic grid of cell size Spacing and the
 * centres of its cells, in physical space along three orthonormal axes. Each lattice point has
 * 14 neighbours (6 at distance Spacing, 8 at sqrt(3)/2 Spacing). Corner (i, j, k) lies at
 * Origin + Spacing (i Axes[0] + j Axes[1] + k Axes[2]); the centre of cell (i, j, k) half a cell
 * further along each axis. */
struct BCCLattice
{
  using Vec3 = section_math::Vec3;

  Vec3                       Origin{};
  std::array<Vec3, 3>        Axes{ { { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 } } };
  double                     Spacing{ 1.0 };
  std::array<std::size_t, 3> Size{ { 0, 0, 0 } }; // corners per axis (cells: Size - 1)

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
  Vec3
  Position(double i, double j, double k) const
  {
    Vec3 p = Origin;
    for (unsigned int r = 0; r < 3; ++r)
    {
      p[r] += Spacing * (i * Axes[0][r] + j * Axes[1][r] + k * Axes[2][r]);
    }
    return p;
  }
  /** Position of a lattice point by id (corners first, then centres). */
  Vec3
  PointPosition(std::uint32_t id) const
  {
    if (id < NumberOfCorners())
    {
      const std::size_t i = id % Size[0], j = (id / Size[0]) % Size[1], k = id / (Size[0] * Size[1]);
      return Position(static_cast<double>(i), static_cast<double>(j), static_cast<double>(k));
    }
    const std::size_t c = id - NumberOfCorners();
    const std::size_t nx = Size[0] - 1, ny = Size[1] - 1;
    const std::size_t i = c % nx, j = (c / nx) % ny, k = c / (nx * ny);
    return Position(i + 0.5, j + 0.5, k + 0.5);
  }
};

/** Parameters of the surface extraction. */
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
   * caller gives it (ours): the linear crossing of the two lattice values lies inside the zero
   * level wherever the distance is concave across it, as on any convex part, so the plain
   * crossings shrink a surface (measured on MRIcrop at every 4th slice: all labels' meshes 2.9%
   * below their voxels with linear crossings, 2.3% with the step). The step keeps the crossing
   * on its edge, so the mesh's topology is unchanged. */
  bool RefineCrossings{ true };
};

namespace marching_detail
{
/** Runs fn(job) for every job in [0, n): on the threader's work units when one is given, else
 * in order. Each job writes only results of its own, so the outcome does not depend on the
 * number of threads. */
template <typename TFunction>
void
ForEachJob(MultiThreaderBase * threader, std::size_t n, TFunction && fn)
{
  if (threader != nullptr && n > 1)
  {
    threader->ParallelizeArray(
      0, n, [&fn](SizeValueType job) { fn(static_cast<std::size_t>(job)); }, nullptr);
    return;
  }
  for (std::size_t job = 0; job < n; ++job)
  {
    fn(job);
  }
}

/** Lattice layer of a point: k of a corner (i, j, k), k of the centre of cell (i, j, k). */
inline std::size_t
LayerOf(const BCCLattice & lattice, std::uint32_t id)
{
  const std::size_t corners = lattice.NumberOfCorners();
  if (id < corners)
  {
    return id / (lattice.Size[0] * lattice.Size[1]);
  }
  return (id - corners) / ((lattice.Size[0] - 1) * (lattice.Size[1] - 1));
}

/** The edge crossings owned by one layer of lattice points of one kind (corners or centres).
 * A corner owns its edges to the corners after it along x, y, z (edges 0-2); a centre owns its
 * edges to the centres after it (0-2) and to the eight corners of its cell (3 + a + 2b + 4c
 * for corner (i + a, j + b, k + c)). Per row j of the layer: the points with at least one
 * crossing, in i order, with the mask of their crossing edges and the id of their first
 * crossing (crossings are numbered point by point, edge by edge, layer after layer). */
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

/** Guarded vertex clustering on a closed triangle mesh (see MarchingTetrahedraParameters).
 *
 * Clusters (the crossings assigned to one lattice point) are merged slab by slab: slabs of
 * SlabLayers lattice layers, the even slabs at the same time, then the odd ones. A triangle's
 * vertices belong to lattice points at most one layer apart, and a merge touches only the
 * triangles around its cluster, so slabs two apart never touch the same triangle or vertex:
 * the result is the same for any number of threads. */
class Regulariser
{
public:
  static constexpr std::size_t SlabLayers = 8;

  Regulariser(TriangleMesh &                     mesh,
              const std::vector<std::uint32_t> & owner,
              const BCCLattice &                 lattice,
              double                             maximumNormalChangeDegrees,
              double                             minimumArea,
              MultiThreaderBase *                threader)
    : m_Mesh(mesh)
    , m_Owner(owner)
    , m_Lattice(lattice)
    , m_CosLimit(std::cos(maximumNormalChangeDegrees * M_PI / 180.0))
    , m_MinimumArea(minimumArea)
    , m_Threader(threader)
  {
    // Incidence lists: each vertex's triangles in one flat array; a merge chains the list of
    // the vertex merged away behind the list of the one it goes into.
    const std::size_t nPoints = mesh.Points.size();
    m_Start.Assign(nPoints + 1, 0);
    for (const auto & t : mesh.Triangles)
    {
      ++m_Start[t[0] + 1];
      ++m_Start[t[1] + 1];
      ++m_Start[t[2] + 1];
    }
    for (std::size_t v = 0; v < nPoints; ++v)
    {
      m_Start[v + 1] += m_Start[v];
    }
    m_Flat.Allocate(m_Start[nPoints]);
    {
      LargeArray<std::uint32_t> fill(nPoints);
      std::copy(m_Start.begin(), m_Start.end() - 1, fill.begin());
      for (std::uint32_t t = 0; t < mesh.Triangles.size(); ++t)
      {
        for (const auto v : mesh.Triangles[t])
        {
          m_Flat[fill[v]++] = t;
        }
      }
    }
    m_Next.Assign(nPoints, None);
    m_Tail.Allocate(nPoints);
    for (std::uint32_t v = 0; v < nPoints; ++v)
    {
      m_Tail[v] = v;
    }
    m_Alive.Assign(mesh.Triangles.size(), 1);
    m_Count.Assign(nPoints, 1);
  }

  void
  Run()
  {
    // Crossings grouped by slab, then by the lattice point they were assigned to (in lattice
    // order), ties in crossing order.
    const std::size_t                       layers = m_Lattice.Size[2];
    const std::size_t                       nSlabs = (layers + SlabLayers - 1) / SlabLayers;
    std::vector<std::vector<std::uint32_t>> slabs(nSlabs);
    for (std::uint32_t v = 0; v < m_Owner.size(); ++v)
    {
      slabs[std::min(nSlabs - 1, LayerOf(m_Lattice, m_Owner[v]) / SlabLayers)].push_back(v);
    }
    for (std::size_t parity = 0; parity < 2; ++parity)
    {
      ForEachJob(m_Threader, (nSlabs + 1 - parity) / 2, [&](std::size_t job) {
        auto & slab = slabs[2 * job + parity];
        std::stable_sort(
          slab.begin(), slab.end(), [this](std::uint32_t a, std::uint32_t b) { return m_Owner[a] < m_Owner[b]; });
        this->MergeClusters(slab);
      });
    }
    // Slivers left (crossings of different lattice points that nearly coincide): collapse
    // their shortest edge, under the same guard; in triangle order, pass after pass.
    const std::size_t chunk = 65536;
    const std::size_t nTriangles = m_Mesh.Triangles.size();
    const std::size_t nChunks = (nTriangles + chunk - 1) / chunk;
    Scratch           scratch;
    for (bool changed = true; changed;)
    {
      changed = false;
      std::vector<std::vector<std::uint32_t>> found(nChunks);
      ForEachJob(m_Threader, nChunks, [&](std::size_t job) {
        const std::size_t end = std::min(nTriangles, (job + 1) * chunk);
        for (std::size_t t = job * chunk; t < end; ++t)
        {
          if (m_Alive[t] && !(m_Mesh.TriangleArea(m_Mesh.Triangles[t]) > m_MinimumArea))
          {
            found[job].push_back(static_cast<std::uint32_t>(t));
          }
        }
      });
      for (const auto & list : found)
      {
        for (const auto t : list)
        {
          if (!m_Alive[t] || m_Mesh.TriangleArea(m_Mesh.Triangles[t]) > m_MinimumArea)
          {
            continue;
          }
          const auto tri = m_Mesh.Triangles[t];
          int        shortest = 0;
          double     best = std::numeric_limits<double>::max();
          for (int e = 0; e < 3; ++e)
          {
            const auto & p = m_Mesh.Points[tri[e]];
            const auto & q = m_Mesh.Points[tri[(e + 1) % 3]];
            const double d =
              (p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) + (p[2] - q[2]) * (p[2] - q[2]);
            if (d < best)
            {
              best = d;
              shortest = e;
            }
          }
          for (int e = 0; e < 3 && m_Alive[t]; ++e)
          {
            const int k = (shortest + e) % 3;
            if (this->Collapse(tri[(k + 1) % 3], tri[k], scratch))
            {
              changed = true;
            }
          }
        }
      }
    }
    this->Compact();
  }

private:
  struct Scratch
  {
    std::vector<std::uint32_t> From, Into, Common, Members;
  };

  /** Merges the clusters of one slab (crossings sorted by lattice point). */
  void
  MergeClusters(const std::vector<std::uint32_t> & order)
  {
    Scratch scratch;
    auto &  members = scratch.Members;
    for (std::size_t first = 0; first < order.size();)
    {
      std::size_t last = first;
      while (last < order.size() && m_Owner[order[last]] == m_Owner[order[first]])
      {
        ++last;
      }
      members.assign(order.begin() + static_cast<std::ptrdiff_t>(first),
                     order.begin() + static_cast<std::ptrdiff_t>(last));
      first = last;
      if (members.size() < 2)
      {
        continue;
      }
      // Merge members connected by mesh edges, pass after pass, while merges succeed.
      for (bool merged = true; merged;)
      {
        merged = false;
        for (std::size_t a = 0; a < members.size(); ++a)
        {
          for (std::size_t b = a + 1; b < members.size(); ++b)
          {
            if (members[a] == members[b])
            {
              continue;
            }
            if (this->Collapse(members[b], members[a], scratch))
            {
              const std::uint32_t gone = members[b];
              for (auto & m : members)
              {
                if (m == gone)
                {
                  m = members[a];
                }
              }
              merged = true;
            }
          }
        }
        std::sort(members.begin(), members.end());
        members.erase(std::unique(members.begin(), members.end()), members.end());
      }
    }
  }

  static constexpr std::uint32_t None = std::numeric_limits<std::uint32_t>::max();

  /** Calls fn(t) for every triangle t on v's incidence list (dead ones included). */
  template <typename TFunction>
  void
  ForIncident(std::uint32_t v, TFunction && fn) const
  {
    for (std::uint32_t u = v; u != None; u = m_Next[u])
    {
      for (std::uint32_t p = m_Start[u]; p < m_Start[u + 1]; ++p)
      {
        fn(m_Flat[p]);
      }
    }
  }

  void
  Neighbours(std::uint32_t v, std::vector<std::uint32_t> & n) const
  {
    n.clear();
    this->ForIncident(v, [&](std::uint32_t t) {
      if (m_Alive[t])
      {
        for (const auto w : m_Mesh.Triangles[t])
        {
          if (w != v)
          {
            n.push_back(w);
          }
        }
      }
    });
    std::sort(n.begin(), n.end());
    n.erase(std::unique(n.begin(), n.end()), n.end());
  }

  static std::array<double, 3>
  Normal(const std::array<double, 3> & a, const std::array<double, 3> & b, const std::array<double, 3> & c)
  {
    const double u[3] = { b[0] - a[0], b[1] - a[1], b[2] - a[2] };
    const double v[3] = { c[0] - a[0], c[1] - a[1], c[2] - a[2] };
    return { u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0] };
  }

  /** Merges vertex `from` into `into` if they share an edge, the link condition holds (their
   * common neighbours are exactly the two vertices opposite the edge: the surface's topology is
   * kept) and no surviving triangle turns over or flattens at the merged position. */
  bool
  Collapse(std::uint32_t from, std::uint32_t into, Scratch & scratch)
  {
    // Cheap test first: most pairs of a cluster share no edge.
    bool adjacent = false;
    this->ForIncident(from, [&](std::uint32_t t) {
      const auto & tri = m_Mesh.Triangles[t];
      adjacent = adjacent || (m_Alive[t] && (tri[0] == into || tri[1] == into || tri[2] == into));
    });
    if (!adjacent)
    {
      return false;
    }
    auto & nf = scratch.From;
    auto & ni = scratch.Into;
    auto & common = scratch.Common;
    this->Neighbours(from, nf);
    this->Neighbours(into, ni);
    if (!std::binary_search(nf.begin(), nf.end(), into))
    {
      return false;
    }
    common.clear();
    std::set_intersection(nf.begin(), nf.end(), ni.begin(), ni.end(), std::back_inserter(common));
    if (common.size() != 2 || nf.size() + ni.size() - 2 - common.size() < 3)
    {
      return false; // would pinch the surface, or collapse a tetrahedron-like piece
    }
    // The merged vertex is the mean of the crossings merged into either.
    const double                cf = m_Count[from], ci = m_Count[into];
    const auto &                pf = m_Mesh.Points[from];
    const auto &                pi = m_Mesh.Points[into];
    const std::array<double, 3> position{ (cf * pf[0] + ci * pi[0]) / (cf + ci),
                                          (cf * pf[1] + ci * pi[1]) / (cf + ci),
                                          (cf * pf[2] + ci * pi[2]) / (cf + ci) };
    bool                        allowed = true;
    for (const std::uint32_t v : { from, into })
    {
      this->ForIncident(v, [&](std::uint32_t t) {
        if (!allowed || !m_Alive[t])
        {
          return;
        }
        const auto & tri = m_Mesh.Triangles[t];
        const bool   hasFrom = tri[0] == from || tri[1] == from || tri[2] == from;
        const bool   hasInto = tri[0] == into || tri[1] == into || tri[2] == into;
        if (hasFrom && hasInto)
        {
          return; // disappears
        }
        std::array<std::array<double, 3>, 3> before, after;
        for (int k = 0; k < 3; ++k)
        {
          before[k] = m_Mesh.Points[tri[k]];
          after[k] = (tri[k] == from || tri[k] == into) ? position : before[k];
        }
        const auto   n0 = Normal(before[0], before[1], before[2]);
        const auto   n1 = Normal(after[0], after[1], after[2]);
        const double l0 = std::sqrt(n0[0] * n0[0] + n0[1] * n0[1] + n0[2] * n0[2]);
        const double l1 = std::sqrt(n1[0] * n1[0] + n1[1] * n1[1] + n1[2] * n1[2]);
        // Not where it would flatten a triangle (slivers may stay slivers: the pass removes
        // them), nor turn one: a sliver's own normal is noise, so only well-shaped triangles
        // are checked for turning.
        if (l0 > 2.0 * m_MinimumArea &&
            (!(l1 > 2.0 * m_MinimumArea) || (n0[0] * n1[0] + n0[1] * n1[1] + n0[2] * n1[2]) < m_CosLimit * l0 * l1))
        {
          allowed = false;
        }
      });
    }
    if (!allowed)
    {
      return false;
    }
    // Apply: triangles of `from` now use `into`; those holding both die; `from`'s list joins
    // `into`'s.
    this->ForIncident(from, [&](std::uint32_t t) {
      if (!m_Alive[t])
      {
        return;
      }
      auto & tri = m_Mesh.Triangles[t];
      if (tri[0] == into || tri[1] == into || tri[2] == into)
      {
        m_Alive[t] = 0;
        return;
      }
      for (auto & w : tri)
      {
        if (w == from)
        {
          w = into;
        }
      }
    });
    m_Next[m_Tail[into]] = from;
    m_Tail[into] = m_Tail[from];
    m_Count[into] += m_Count[from];
    m_Mesh.Points[into] = position;
    return true;
  }

  void
  Compact()
  {
    std::vector<std::uint32_t> remap(m_Mesh.Points.size(), UINT32_MAX);
    TriangleMesh               out;
    out.Points.reserve(m_Mesh.Points.size());
    out.Triangles.reserve(m_Mesh.Triangles.size());
    for (std::uint32_t t = 0; t < m_Mesh.Triangles.size(); ++t)
    {
      if (!m_Alive[t])
      {
        continue;
      }
      std::array<std::uint32_t, 3> tri;
      for (int k = 0; k < 3; ++k)
      {
        const auto v = m_Mesh.Triangles[t][k];
        if (remap[v] == UINT32_MAX)
        {
          remap[v] = static_cast<std::uint32_t>(out.Points.size());
          out.Points.push_back(m_Mesh.Points[v]);
        }
        tri[k] = remap[v];
      }
      out.Triangles.push_back(tri);
    }
    out.Points.shrink_to_fit();
    out.Triangles.shrink_to_fit();
    m_Mesh = std::move(out);
  }

  TriangleMesh &                     m_Mesh;
  const std::vector<std::uint32_t> & m_Owner;
  const BCCLattice &                 m_Lattice;
  double                             m_CosLimit;
  double                             m_MinimumArea;
  MultiThreaderBase *                m_Threader;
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
 * Three passes, each parallel over lattice layers when a threader is given (the flying-edges
 * pattern): the crossings of the edges each layer owns are found and placed; they are numbered
 * layer after layer; the tetrahedra of each layer of faces make their triangles, which are
 * concatenated in layer order. The mesh does not depend on the number of threads. */
inline TriangleMesh
MarchingTetrahedra(const BCCLattice &                   lattice,
                   const float *                        values,
                   const MarchingTetrahedraParameters & parameters = MarchingTetrahedraParameters(),
                   MultiThreaderBase *                  threader = nullptr,
                   const std::function<double(const section_math::Vec3 &)> & function = {})
{
  using marching_detail::CrossingLayer;
  const bool   refine = parameters.RefineCrossings && static_cast<bool>(function);
  TriangleMesh mesh;
  const auto & size = lattice.Size;
  if (size[0] < 2 || size[1] < 2 || size[2] < 2)
  {
    return mesh;
  }
  const std::size_t n0 = size[0], n1 = size[1], n2 = size[2];
  const std::size_t cornerStride[3] = { 1, n0, n0 * n1 };
  const std::size_t centreStride[3] = { 1, n0 - 1, (n0 - 1) * (n1 - 1) };
  const std::size_t corners = lattice.NumberOfCorners();
  // A value of exactly 0 counts as (just) inside: a tiny positive value keeps every crossing
  // strictly inside its edge, so no two crossings coincide.
  const double  zero = 1e-4 * lattice.Spacing;
  const float * v = values;
  auto          value = [v, zero](std::size_t id) {
    const double x = static_cast<double>(v[id]);
    return x == 0.0 ? zero : x;
  };

  // Pass 0: the side of every lattice point as one bit, row by row (bit i of row (j, k): point
  // (i, j, k) is inside), so that the passes below find the few points and faces that the
  // surface crosses 64 at a time.
  const std::size_t         wc = (n0 + 63) / 64, wz = (n0 - 1 + 63) / 64; // words per row
  LargeArray<std::uint64_t> cornerBits(wc * n1 * n2), centreBits(wz * (n1 - 1) * (n2 - 1));
  marching_detail::ForEachJob(threader, 2 * n2 - 1, [&](std::size_t job) {
    const bool        centre = job >= n2;
    const std::size_t k = centre ? job - n2 : job;
    const std::size_t ni = centre ? n0 - 1 : n0, nj = centre ? n1 - 1 : n1, words = centre ? wz : wc;
    for (std::size_t j = 0; j < nj; ++j)
    {
      const float * row =
        v + (centre ? corners + centreStride[1] * j + centreStride[2] * k : cornerStride[1] * j + cornerStride[2] * k);
      std::uint64_t * bits = (centre ? centreBits.data() : cornerBits.data()) + words * (j + nj * k);
      for (std::size_t w = 0; w < words; ++w)
      {
        std::uint64_t word = 0;
        for (std::size_t i = 64 * w, end = std::min(ni, 64 * w + 64); i < end; ++i)
        {
          word |= static_cast<std::uint64_t>(row[i] >= 0.0f) << (i - 64 * w);
        }
        bits[w] = word;
      }
    }
  });
  auto cornerRow = [&](std::size_t j, std::size_t k) { return cornerBits.data() + wc * (j + n1 * k); };
  auto centreRow = [&](std::size_t j, std::size_t k) { return centreBits.data() + wz * (j + (n1 - 1) * k); };
  // Word w of a row's bits moved down by one point: bit i holds point i + 1.
  auto shifted = [](const std::uint64_t * row, std::size_t w, std::size_t words) {
    return (row[w] >> 1) | (w + 1 < words ? row[w + 1] << 63 : 0);
  };
  // The bits of word w that are points i < limit.
  auto below = [](std::size_t w, std::size_t limit) -> std::uint64_t {
    if (limit <= 64 * w)
    {
      return 0;
    }
    const std::size_t n = limit - 64 * w;
    return n >= 64 ? ~std::uint64_t{ 0 } : (std::uint64_t{ 1 } << n) - 1;
  };

  // Pass 1: per layer of corners (jobs 0 .. n2-1) and of centres (n2 .. 2 n2-2), the crossings
  // of the edges its points own.
  std::vector<CrossingLayer> cornerLayers(n2), centreLayers(n2 - 1);
  marching_detail::ForEachJob(threader, 2 * n2 - 1, [&](std::size_t job) {
    const bool        centre = job >= n2;
    const std::size_t k = centre ? job - n2 : job;
    const std::size_t ni = centre ? n0 - 1 : n0, nj = centre ? n1 - 1 : n1, nk = centre ? n2 - 1 : n2;
    const std::size_t words = centre ? wz : wc;
    const double      off = centre ? 0.5 : 0.0;
    CrossingLayer &   layer = centre ? centreLayers[k] : cornerLayers[k];
    layer.RowStart.assign(nj + 1, 0);
    auto place = [&](std::size_t p, const section_math::Vec3 & xp, std::size_t q, const section_math::Vec3 & xq) {
      const double vp = value(p), vq = value(q);
      const bool   pIn = vp > 0.0;
      const double vi = pIn ? vp : vq, vo = pIn ? vq : vp;
      const auto & xi = pIn ? xp : xq;
      const auto & xo = pIn ? xq : xp;
      double       t = vi / (vi - vo); // in (0, 1): vi > 0 > vo
      if (refine)
      {
        // One step of regula falsi: the function at the linear crossing decides which part of
        // the edge holds the zero, and the crossing of that part's chord replaces it.
        const double f =
          function({ xi[0] + t * (xo[0] - xi[0]), xi[1] + t * (xo[1] - xi[1]), xi[2] + t * (xo[2] - xi[2]) });
        if (f > 0.0)
        {
          t += (1.0 - t) * f / (f - vo);
        }
        else if (f < 0.0)
        {
          t *= vi / (vi - f);
        }
        t = std::min(1.0 - 1e-6, std::max(1e-6, t));
      }
      layer.Points.push_back({ xi[0] + t * (xo[0] - xi[0]), xi[1] + t * (xo[1] - xi[1]), xi[2] + t * (xo[2] - xi[2]) });
      const std::size_t in = pIn ? p : q, out = pIn ? q : p;
      layer.Owners.push_back(static_cast<std::uint32_t>(t < 0.5 ? in : out));
    };
    std::uint64_t edgeBits[11];
    for (std::size_t j = 0; j < nj; ++j)
    {
      layer.RowStart[j] = static_cast<std::uint32_t>(layer.Entries.size());
      const std::uint64_t * own = centre ? centreRow(j, k) : cornerRow(j, k);
      const std::uint64_t * alongY = j + 1 < nj ? (centre ? centreRow(j + 1, k) : cornerRow(j + 1, k)) : nullptr;
      const std::uint64_t * alongZ = k + 1 < nk ? (centre ? centreRow(j, k + 1) : cornerRow(j, k + 1)) : nullptr;
      for (std::size_t w = 0; w < words; ++w)
      {
        // Bit i of edgeBits[e]: edge e of point i joins points on different sides.
        const std::uint64_t s = own[w];
        const std::uint64_t valid = below(w, ni);
        edgeBits[0] = (s ^ shifted(own, w, words)) & below(w, ni - 1);
        edgeBits[1] = alongY ? (s ^ alongY[w]) & valid : 0;
        edgeBits[2] = alongZ ? (s ^ alongZ[w]) & valid : 0;
        std::uint64_t any = edgeBits[0] | edgeBits[1] | edgeBits[2];
        if (centre)
        {
          for (unsigned int e = 0; e < 8; ++e)
          {
            const std::uint64_t * c = cornerRow(j + ((e >> 1) & 1u), k + ((e >> 2) & 1u));
            edgeBits[3 + e] = (s ^ ((e & 1u) ? shifted(c, w, wc) : c[w])) & valid;
            any |= edgeBits[3 + e];
          }
        }
        const unsigned int nEdges = centre ? 11 : 3;
        while (any)
        {
          const unsigned int bit = static_cast<unsigned int>(__builtin_ctzll(any));
          any &= any - 1;
          const std::size_t i = 64 * w + bit;
          std::uint32_t     mask = 0;
          for (unsigned int e = 0; e < nEdges; ++e)
          {
            mask |= static_cast<std::uint32_t>((edgeBits[e] >> bit) & 1u) << e;
          }
          const std::size_t p = centre ? corners + i + centreStride[1] * j + centreStride[2] * k
                                       : i + cornerStride[1] * j + cornerStride[2] * k;
          layer.Entries.push_back(
            { static_cast<std::uint32_t>(i), mask, static_cast<std::uint32_t>(layer.Points.size()) });
          const auto xp = lattice.Position(i + off, j + off, k + off);
          for (unsigned int d = 0; d < 3; ++d)
          {
            if (mask & (1u << d))
            {
              const std::size_t step[3] = { d == 0, d == 1, d == 2 };
              place(p,
                    xp,
                    p + (centre ? centreStride[d] : cornerStride[d]),
                    lattice.Position(i + step[0] + off, j + step[1] + off, k + step[2] + off));
            }
          }
          if (centre)
          {
            const std::size_t c = i + cornerStride[1] * j + cornerStride[2] * k;
            for (unsigned int e = 0; e < 8; ++e)
            {
              if (mask & (1u << (3 + e)))
              {
                const std::size_t a = e & 1u, b = (e >> 1) & 1u, cc = (e >> 2) & 1u;
                place(p,
                      xp,
                      c + a * cornerStride[0] + b * cornerStride[1] + cc * cornerStride[2],
                      lattice.Position(
                        static_cast<double>(i + a), static_cast<double>(j + b), static_cast<double>(k + cc)));
              }
            }
          }
        }
      }
    }
    layer.RowStart[nj] = static_cast<std::uint32_t>(layer.Entries.size());
  });

  // Numbering: layer after layer (corner layers, then centre layers).
  std::vector<std::uint32_t> base(2 * n2 - 1);
  std::size_t                total = 0;
  for (std::size_t job = 0; job < base.size(); ++job)
  {
    base[job] = static_cast<std::uint32_t>(total);
    total += (job >= n2 ? centreLayers[job - n2] : cornerLayers[job]).Points.size();
  }
  if (total >= std::numeric_limits<std::uint32_t>::max())
  {
    itkGenericExceptionMacro("The surface has " << total
                                                << " vertices, more than a mesh can index; raise the surface spacing.");
  }
  mesh.Points.resize(total);
  std::vector<std::uint32_t> owner(total);
  marching_detail::ForEachJob(threader, base.size(), [&](std::size_t job) {
    CrossingLayer & layer = job >= n2 ? centreLayers[job - n2] : cornerLayers[job];
    for (auto & e : layer.Entries)
    {
      e.First += base[job];
    }
    std::copy(layer.Points.begin(), layer.Points.end(), mesh.Points.begin() + base[job]);
    std::copy(layer.Owners.begin(), layer.Owners.end(), owner.begin() + base[job]);
    std::vector<std::array<double, 3>>().swap(layer.Points);
    std::vector<std::uint32_t>().swap(layer.Owners);
  });

  // Orientation from the tetrahedron itself (never degenerate, unlike a tiny triangle): with
  // the tetrahedron's points ordered (a, b, c, d) as inside points first, its orientation
  // det(b - a, c - a, d - a) decides whether the case's triangles, listed below, face outward.
  auto orientation = [&lattice](std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t d) {
    const auto pa = lattice.PointPosition(a);
    const auto u = section_math::Sub(lattice.PointPosition(b), pa);
    const auto w1 = section_math::Sub(lattice.PointPosition(c), pa);
    const auto w = section_math::Sub(lattice.PointPosition(d), pa);
    return u[0] * (w1[1] * w[2] - w1[2] * w[1]) - u[1] * (w1[0] * w[2] - w1[2] * w[0]) +
           u[2] * (w1[0] * w[1] - w1[1] * w[0]);
  };

  // Pass 3: every face shared by two cells, along each axis, layer of cells by layer: cell
  // centres c0 (this cell) and c1 (the next along the axis), and the face's four corners in
  // cyclic order, corner 0 at the next cell's origin. Tetrahedron m is (c0, c1, corner m,
  // corner m + 1); its six edges are owned as the crossing tables say.
  struct EdgeRef
  {
    std::uint8_t Point; // which of the tetrahedron's four points owns the edge
    std::uint8_t Edge;  // the edge's number at that point
  };
  const std::size_t                                      nLayersOfFaces = n2 - 1;
  std::vector<std::vector<std::array<std::uint32_t, 3>>> triangles(3 * nLayersOfFaces);
  for (unsigned int axis = 0; axis < 3; ++axis)
  {
    const unsigned int b = (axis + 1) % 3, c = (axis + 2) % 3;
    // Face corner offsets (in cells) from the next cell's origin.
    std::array<std::array<std::size_t, 3>, 4> offset{};
    offset[1][b] = 1;
    offset[2][b] = 1;
    offset[2][c] = 1;
    offset[3][c] = 1;
    auto bits = [](const std::array<std::size_t, 3> & o) {
      return static_cast<std::uint8_t>(o[0] + 2 * o[1] + 4 * o[2]);
    };
    EdgeRef edge[4][4][4]; // [m][p][q], p < q
    bool    sign[4];
    {
      const auto                 c0 = lattice.CentreId(0, 0, 0);
      std::array<std::size_t, 3> next{ { 0, 0, 0 } };
      next[axis] = 1;
      const auto c1 = lattice.CentreId(next[0], next[1], next[2]);
      for (int m = 0; m < 4; ++m)
      {
        const int                  mm = (m + 1) % 4;
        std::array<std::size_t, 3> fromC0m = offset[m], fromC0mm = offset[mm];
        fromC0m[axis] += 1;
        fromC0mm[axis] += 1;
        edge[m][0][1] = { 0, static_cast<std::uint8_t>(axis) };
        edge[m][0][2] = { 0, static_cast<std::uint8_t>(3 + bits(fromC0m)) };
        edge[m][0][3] = { 0, static_cast<std::uint8_t>(3 + bits(fromC0mm)) };
        edge[m][1][2] = { 1, static_cast<std::uint8_t>(3 + bits(offset[m])) };
        edge[m][1][3] = { 1, static_cast<std::uint8_t>(3 + bits(offset[mm])) };
        // Corner m to corner m + 1: one step along b (m = 0, 2) or c (m = 1, 3), owned by the
        // lower of the two.
        static const std::uint8_t lower[4] = { 2, 2, 3, 3 };
        edge[m][2][3] = { lower[m], static_cast<std::uint8_t>(m % 2 == 0 ? b : c) };
        const auto cm = lattice.CornerId(next[0] + offset[m][0], next[1] + offset[m][1], next[2] + offset[m][2]);
        const auto cmm = lattice.CornerId(next[0] + offset[mm][0], next[1] + offset[mm][1], next[2] + offset[mm][2]);
        sign[m] = orientation(c0, c1, cm, cmm) > 0.0;
      }
    }
    std::size_t limit[3] = { n0 - 1, n1 - 1, n2 - 1 };
    limit[axis] -= 1; // the next cell along the axis must exist
    marching_detail::ForEachJob(threader, limit[2], [&](std::size_t k) {
      auto & out = triangles[axis * nLayersOfFaces + k];
      for (std::size_t j = 0; j < limit[1]; ++j)
      {
        // The bits of the six points of the row's faces: c0, c1 and the four corners, each
        // row taken at i or at i + 1. Only faces whose points are not all on one side count.
        const std::uint64_t *        rows[6];
        bool                         plus[6];
        const CrossingLayer::Entry * cursor[6];
        rows[0] = centreRow(j, k);
        plus[0] = false;
        rows[1] = centreRow(j + (axis == 1), k + (axis == 2));
        plus[1] = axis == 0;
        for (int m = 0; m < 4; ++m)
        {
          std::array<std::size_t, 3> at = offset[m];
          ++at[axis];
          rows[2 + m] = cornerRow(j + at[1], k + at[2]);
          plus[2 + m] = at[0] == 1;
          const CrossingLayer & layer = cornerLayers[k + at[2]];
          cursor[2 + m] = layer.Entries.data() + layer.RowStart[j + at[1]];
        }
        {
          const CrossingLayer & layer0 = centreLayers[k];
          cursor[0] = layer0.Entries.data() + layer0.RowStart[j];
          const CrossingLayer & layer1 = centreLayers[k + (axis == 2)];
          cursor[1] = layer1.Entries.data() + layer1.RowStart[j + (axis == 1)];
        }
        for (std::size_t w = 0; w < wz; ++w)
        {
          const std::uint64_t s0 = rows[0][w];
          std::uint64_t       mixed = 0;
          for (int q = 1; q < 6; ++q)
          {
            const std::size_t words = q == 1 ? wz : wc;
            mixed |= s0 ^ (plus[q] ? shifted(rows[q], w, words) : rows[q][w]);
          }
          mixed &= below(w, limit[0]);
          while (mixed)
          {
            const std::size_t i = 64 * w + static_cast<std::size_t>(__builtin_ctzll(mixed));
            mixed &= mixed - 1;
            // The crossing table entry of face point q, whose edge crosses (so it has one):
            // faces advance along i, so each row's cursor only moves on.
            auto entryOf = [&](int q) -> const CrossingLayer::Entry & {
              const std::size_t target = i + plus[q];
              while (cursor[q]->I < target)
              {
                ++cursor[q];
              }
              return *cursor[q];
            };
            // Sides of the face's six points (mixed: not all on one side).
            bool side[6];
            for (int q = 0; q < 6; ++q)
            {
              const std::size_t at = i + plus[q];
              side[q] = (rows[q][at >> 6] >> (at & 63)) & 1u;
            }
            for (int m = 0; m < 4; ++m)
            {
              const int  mm = (m + 1) % 4;
              const bool isIn[4] = { side[0], side[1], side[2 + m], side[2 + mm] };
              // The face's point (0, 1: the centres; 2 + m: corner m) of each tetrahedron point.
              const int point[4] = { 0, 1, 2 + m, 2 + mm };
              auto      crossing = [&](int p, int q) -> std::uint32_t {
                const EdgeRef & ref = p < q ? edge[m][p][q] : edge[m][q][p];
                const auto &    e = entryOf(point[ref.Point]);
                return e.First + static_cast<std::uint32_t>(__builtin_popcount(e.Mask & ((1u << ref.Edge) - 1u)));
              };
              int inPos[4], outPos[4], ni = 0, no = 0;
              for (int q = 0; q < 4; ++q)
              {
                if (isIn[q])
                {
                  inPos[ni++] = q;
                }
                else
                {
                  outPos[no++] = q;
                }
              }
              if (ni == 0 || no == 0)
              {
                continue;
              }
              // `sign` is the orientation of the tetrahedron in the order given; the order
              // (inside points, then outside points) is a permutation of it, whose parity flips
              // that sign.
              int perm[4];
              for (int q = 0; q < ni; ++q)
              {
                perm[q] = inPos[q];
              }
              for (int q = 0; q < no; ++q)
              {
                perm[ni + q] = outPos[q];
              }
              int inversions = 0;
              for (int a = 0; a < 4; ++a)
              {
                for (int bb = a + 1; bb < 4; ++bb)
                {
                  inversions += perm[a] > perm[bb];
                }
              }
              const bool positive = (inversions % 2 == 0) == sign[m];
              auto       add = [&](std::uint32_t x, std::uint32_t y, std::uint32_t z) {
                out.push_back(positive ? std::array<std::uint32_t, 3>{ { x, y, z } }
                                       : std::array<std::uint32_t, 3>{ { x, z, y } });
              };
              if (ni == 1)
              {
                // Normal away from the inside point, through the opposite face.
                add(crossing(inPos[0], outPos[0]), crossing(inPos[0], outPos[1]), crossing(inPos[0], outPos[2]));
              }
              else if (ni == 3)
              {
                // Normal towards the outside point.
                add(crossing(inPos[0], outPos[0]), crossing(inPos[1], outPos[0]), crossing(inPos[2], outPos[0]));
              }
              else
              {
                // Inside a, b; outside c, d: the quadrilateral ac, ad, bd, bc.
                const auto ac = crossing(inPos[0], outPos[0]), ad = crossing(inPos[0], outPos[1]);
                const auto bd = crossing(inPos[1], outPos[1]), bc = crossing(inPos[1], outPos[0]);
                add(ac, ad, bd);
                add(ac, bd, bc);
              }
            }
          }
        }
      }
    });
  }
  std::size_t nTriangles = 0;
  for (const auto & list : triangles)
  {
    nTriangles += list.size();
  }
  mesh.Triangles.reserve(nTriangles);
  for (auto & list : triangles)
  {
    mesh.Triangles.insert(mesh.Triangles.end(), list.begin(), list.end());
    std::vector<std::array<std::uint32_t, 3>>().swap(list);
  }
  if (parameters.Regularise)
  {
    // Triangles below a millionth of a lattice cell's face are slivers.
    marching_detail::Regulariser(
      mesh, owner, lattice, parameters.MaximumNormalChangeDegrees, 1e-6 * lattice.Spacing * lattice.Spacing, threader)
      .Run();
  }
  return mesh;
}

/** The same, from values held in a vector (one per lattice point, corners then centres). */
inline TriangleMesh
MarchingTetrahedra(const BCCLattice &                   lattice,
                   const std::vector<float> &           values,
                   const MarchingTetrahedraParameters & parameters = MarchingTetrahedraParameters(),
                   MultiThreaderBase *                  threader = nullptr,
                   const std::function<double(const section_math::Vec3 &)> & function = {})
{
  if (values.size() != static_cast<std::size_t>(lattice.NumberOfCorners()) + lattice.NumberOfCentres())
  {
    itkGenericExceptionMacro("MarchingTetrahedra: " << values.size() << " values for a lattice of "
                                                    << lattice.NumberOfCorners() + lattice.NumberOfCentres()
                                                    << " points");
  }
  return MarchingTetrahedra(lattice, values.data(), parameters, threader, function);
}

/** The mesh as an itk::Mesh of triangle cells (for ITK pipelines, itk::MeshFileWriter and
 * the like): points in physical LPS coordinates, cells in the mesh's outward orientation. */
template <typename TMesh = Mesh<double, 3>>
typename TMesh::Pointer
MakeITKMesh(const TriangleMesh & surface)
{
  using CellType = typename TMesh::CellType;
  using TriangleType = TriangleCell<CellType>;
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

} // namespace itk

#endif
