/*=========================================================================
 *  DiscGuidedInterpolation: region-correspondence shape-based interpolation.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkMarchingTetrahedra_h
#define itkMarchingTetrahedra_h

#include "itkCrossSection.h"
#include "itkMesh.h"
#include "itkTriangleCell.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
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
    Topology                                                         topology;
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::array<int, 2>> edges; // count, orientation sum
    std::vector<char>                                                used(Points.size(), 0);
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
    topology.EulerCharacteristic =
      vertices - static_cast<long>(topology.Edges) + static_cast<long>(Triangles.size());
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
};

namespace marching_detail
{
/** Guarded vertex clustering on a closed triangle mesh (see MarchingTetrahedraParameters). */
class Regulariser
{
public:
  Regulariser(TriangleMesh & mesh, const std::vector<std::uint32_t> & owner, double maximumNormalChangeDegrees,
              double minimumArea)
    : m_Mesh(mesh)
    , m_Owner(owner)
    , m_CosLimit(std::cos(maximumNormalChangeDegrees * M_PI / 180.0))
    , m_MinimumArea(minimumArea)
  {
    m_Incident.resize(mesh.Points.size());
    for (std::uint32_t t = 0; t < mesh.Triangles.size(); ++t)
    {
      for (const auto v : mesh.Triangles[t])
      {
        m_Incident[v].push_back(t);
      }
    }
    m_Alive.assign(mesh.Triangles.size(), 1);
    m_Sum = mesh.Points;
    m_Count.assign(mesh.Points.size(), 1);
  }

  void
  Run()
  {
    // Crossings grouped by the lattice point they were assigned to, in lattice order.
    std::vector<std::uint32_t> order(m_Owner.size());
    for (std::uint32_t v = 0; v < order.size(); ++v)
    {
      order[v] = v;
    }
    std::stable_sort(order.begin(), order.end(),
                     [this](std::uint32_t a, std::uint32_t b) { return m_Owner[a] < m_Owner[b]; });
    std::vector<std::uint32_t> members;
    for (std::size_t first = 0; first < order.size();)
    {
      std::size_t last = first;
      while (last < order.size() && m_Owner[order[last]] == m_Owner[order[first]])
      {
        ++last;
      }
      members.assign(order.begin() + static_cast<std::ptrdiff_t>(first), order.begin() + static_cast<std::ptrdiff_t>(last));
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
            if (this->Collapse(members[b], members[a]))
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
    // Slivers left (crossings of different lattice points that nearly coincide): collapse
    // their shortest edge, under the same guard.
    for (bool changed = true; changed;)
    {
      changed = false;
      for (std::uint32_t t = 0; t < m_Mesh.Triangles.size(); ++t)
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
          const double d = std::pow(p[0] - q[0], 2) + std::pow(p[1] - q[1], 2) + std::pow(p[2] - q[2], 2);
          if (d < best)
          {
            best = d;
            shortest = e;
          }
        }
        for (int e = 0; e < 3 && m_Alive[t]; ++e)
        {
          const int k = (shortest + e) % 3;
          if (this->Collapse(tri[(k + 1) % 3], tri[k]))
          {
            changed = true;
          }
        }
      }
    }
    this->Compact();
  }

private:
  std::vector<std::uint32_t>
  Neighbours(std::uint32_t v) const
  {
    std::vector<std::uint32_t> n;
    for (const auto t : m_Incident[v])
    {
      if (!m_Alive[t])
      {
        continue;
      }
      for (const auto w : m_Mesh.Triangles[t])
      {
        if (w != v)
        {
          n.push_back(w);
        }
      }
    }
    std::sort(n.begin(), n.end());
    n.erase(std::unique(n.begin(), n.end()), n.end());
    return n;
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
  Collapse(std::uint32_t from, std::uint32_t into)
  {
    // Cheap test first: most pairs of a cluster share no edge.
    bool adjacent = false;
    for (const auto t : m_Incident[from])
    {
      const auto & tri = m_Mesh.Triangles[t];
      if (m_Alive[t] && (tri[0] == into || tri[1] == into || tri[2] == into))
      {
        adjacent = true;
        break;
      }
    }
    if (!adjacent)
    {
      return false;
    }
    const auto nf = this->Neighbours(from);
    const auto ni = this->Neighbours(into);
    if (!std::binary_search(nf.begin(), nf.end(), into))
    {
      return false;
    }
    std::vector<std::uint32_t> common;
    std::set_intersection(nf.begin(), nf.end(), ni.begin(), ni.end(), std::back_inserter(common));
    if (common.size() != 2 || nf.size() + ni.size() - 2 - common.size() < 3)
    {
      return false; // would pinch the surface, or collapse a tetrahedron-like piece
    }
    std::array<double, 3> sum;
    for (int r = 0; r < 3; ++r)
    {
      sum[r] = m_Sum[from][r] + m_Sum[into][r];
    }
    const double                count = static_cast<double>(m_Count[from] + m_Count[into]);
    const std::array<double, 3> position{ sum[0] / count, sum[1] / count, sum[2] / count };
    for (const std::uint32_t v : { from, into })
    {
      for (const auto t : m_Incident[v])
      {
        if (!m_Alive[t])
        {
          continue;
        }
        auto tri = m_Mesh.Triangles[t];
        const bool hasFrom = tri[0] == from || tri[1] == from || tri[2] == from;
        const bool hasInto = tri[0] == into || tri[1] == into || tri[2] == into;
        if (hasFrom && hasInto)
        {
          continue; // disappears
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
        if (l0 > 2.0 * m_MinimumArea && !(l1 > 2.0 * m_MinimumArea))
        {
          return false; // would flatten a triangle (slivers may stay slivers: the pass removes them)
        }
        // A sliver's own normal is noise: only well-shaped triangles are checked for turning.
        if (l0 > 2.0 * m_MinimumArea && (n0[0] * n1[0] + n0[1] * n1[1] + n0[2] * n1[2]) < m_CosLimit * l0 * l1)
        {
          return false;
        }
      }
    }
    // Apply: triangles of `from` now use `into`; those holding both die.
    for (const auto t : m_Incident[from])
    {
      if (!m_Alive[t])
      {
        continue;
      }
      auto &     tri = m_Mesh.Triangles[t];
      const bool hasInto = tri[0] == into || tri[1] == into || tri[2] == into;
      if (hasInto)
      {
        m_Alive[t] = 0;
        continue;
      }
      for (auto & v : tri)
      {
        if (v == from)
        {
          v = into;
        }
      }
      m_Incident[into].push_back(t);
    }
    m_Incident[from].clear();
    // Drop the triangles that died from `into`'s list, so that its neighbourhood stays cheap.
    auto & list = m_Incident[into];
    list.erase(std::remove_if(list.begin(), list.end(), [this](std::uint32_t t) { return !m_Alive[t]; }), list.end());
    m_Sum[into] = sum;
    m_Count[into] += m_Count[from];
    m_Mesh.Points[into] = position;
    return true;
  }

  void
  Compact()
  {
    std::vector<std::uint32_t> remap(m_Mesh.Points.size(), UINT32_MAX);
    TriangleMesh               out;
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
    m_Mesh = std::move(out);
  }

  TriangleMesh &                           m_Mesh;
  const std::vector<std::uint32_t> &       m_Owner;
  double                                   m_CosLimit;
  double                                   m_MinimumArea;
  std::vector<std::vector<std::uint32_t>>  m_Incident;
  std::vector<char>                        m_Alive;
  std::vector<std::array<double, 3>>       m_Sum;
  std::vector<std::size_t>                 m_Count;
};
} // namespace marching_detail

/** Marching tetrahedra on a BCC lattice: the zero level of `values` (one per lattice point,
 * corners then centres, inside > 0) as a closed, oriented triangle mesh in physical space.
 *
 * The lattice is tiled by congruent tetrahedra (four edges of sqrt(3)/2 and two of 1 cell):
 * for every face shared by two cells, the two cell centres and two consecutive corners of the
 * face. A tetrahedron with one or three points inside gives one triangle, with two inside a
 * quadrilateral (two triangles), vertices at the linear crossings of its edges; crossings are
 * shared between tetrahedra, so the mesh is watertight. Values of exactly 0 count as outside.
 * Points on the lattice's border must be outside for the mesh to be closed (the caller pads).
 * With Regularise on, the guarded merge of MarchingTetrahedraParameters follows. */
inline TriangleMesh
MarchingTetrahedra(const BCCLattice & lattice, const std::vector<float> & values,
                   const MarchingTetrahedraParameters & parameters = MarchingTetrahedraParameters())
{
  TriangleMesh                                   mesh;
  std::vector<std::uint32_t>                     owner; // lattice point each crossing is assigned to
  std::unordered_map<std::uint64_t, std::uint32_t> crossings;
  const auto &                                   size = lattice.Size;
  if (size[0] < 2 || size[1] < 2 || size[2] < 2)
  {
    return mesh;
  }
  // A value of exactly 0 counts as (just) outside: a tiny negative value keeps every crossing
  // strictly inside its edge, so no two crossings coincide.
  const double zero = -1e-4 * lattice.Spacing;
  auto         value = [&values, zero](std::uint32_t id) {
    const double v = static_cast<double>(values[id]);
    return v == 0.0 ? zero : v;
  };
  auto crossing = [&](std::uint32_t in, std::uint32_t out) {
    const std::uint64_t key = (static_cast<std::uint64_t>(std::min(in, out)) << 32) | std::max(in, out);
    const auto          found = crossings.find(key);
    if (found != crossings.end())
    {
      return found->second;
    }
    const double vi = value(in), vo = value(out);
    const double t = vi / (vi - vo); // in (0, 1]: vi > 0 >= vo
    const auto   pi = lattice.PointPosition(in);
    const auto   po = lattice.PointPosition(out);
    const auto   id = static_cast<std::uint32_t>(mesh.Points.size());
    mesh.Points.push_back({ pi[0] + t * (po[0] - pi[0]), pi[1] + t * (po[1] - pi[1]), pi[2] + t * (po[2] - pi[2]) });
    owner.push_back(t < 0.5 ? in : out);
    crossings.emplace(key, id);
    return id;
  };
  // Orientation from the tetrahedron itself (never degenerate, unlike a tiny triangle): with
  // the tetrahedron's points ordered (a, b, c, d) as inside points first, its orientation
  // det(b - a, c - a, d - a) decides whether the case's triangles, listed below, face outward.
  auto orientation = [&lattice](std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t d) {
    const auto pa = lattice.PointPosition(a);
    const auto u = section_math::Sub(lattice.PointPosition(b), pa);
    const auto v = section_math::Sub(lattice.PointPosition(c), pa);
    const auto w = section_math::Sub(lattice.PointPosition(d), pa);
    return u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) + u[2] * (v[0] * w[1] - v[1] * w[0]);
  };
  auto add = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c, bool positive) {
    if (positive)
    {
      mesh.Triangles.push_back({ a, b, c });
    }
    else
    {
      mesh.Triangles.push_back({ a, c, b });
    }
  };
  // `sign` is the orientation of the tetrahedron in the order given; the order (inside points,
  // then outside points) is a permutation of it, whose parity flips that sign.
  auto tetrahedron = [&](const std::array<std::uint32_t, 4> & id, bool sign) {
    std::array<std::uint32_t, 4> in, out;
    std::array<int, 4>           inPos, outPos;
    int                          ni = 0, no = 0;
    for (int k = 0; k < 4; ++k)
    {
      if (value(id[k]) > 0.0)
      {
        inPos[ni] = k;
        in[ni++] = id[k];
      }
      else
      {
        outPos[no] = k;
        out[no++] = id[k];
      }
    }
    if (ni == 0 || no == 0)
    {
      return;
    }
    std::array<int, 4> perm;
    for (int k = 0; k < ni; ++k)
    {
      perm[k] = inPos[k];
    }
    for (int k = 0; k < no; ++k)
    {
      perm[ni + k] = outPos[k];
    }
    int inversions = 0;
    for (int a = 0; a < 4; ++a)
    {
      for (int b = a + 1; b < 4; ++b)
      {
        inversions += perm[a] > perm[b];
      }
    }
    const bool positive = (inversions % 2 == 0) == sign;
    if (ni == 1)
    {
      // Normal away from the inside point a, through the face (b, c, d).
      add(crossing(in[0], out[0]), crossing(in[0], out[1]), crossing(in[0], out[2]), positive);
    }
    else if (ni == 3)
    {
      // Normal towards the outside point d.
      add(crossing(in[0], out[0]), crossing(in[1], out[0]), crossing(in[2], out[0]), positive);
    }
    else
    {
      // Inside a, b; outside c, d: the quadrilateral ac, ad, bd, bc.
      const auto ac = crossing(in[0], out[0]), ad = crossing(in[0], out[1]);
      const auto bd = crossing(in[1], out[1]), bc = crossing(in[1], out[0]);
      add(ac, ad, bd, positive);
      add(ac, bd, bc, positive);
    }
  };
  // Every face shared by two cells, along each axis: cell centres c0 (this cell) and c1 (the
  // next along the axis), and the face's four corners in cyclic order. Ids advance by fixed
  // strides, so the scan is a plain loop over the lattice.
  const std::size_t cornerStride[3] = { 1, size[0], size[0] * size[1] };
  const std::size_t centreStride[3] = { 1, size[0] - 1, (size[0] - 1) * (size[1] - 1) };
  const float *     v = values.data();
  for (unsigned int axis = 0; axis < 3; ++axis)
  {
    const unsigned int b = (axis + 1) % 3, c = (axis + 2) % 3;
    // Corner offsets of the face, relative to the corner at the next cell's origin.
    const std::size_t faceOffset[4] = { 0, cornerStride[b], cornerStride[b] + cornerStride[c], cornerStride[c] };
    std::size_t       limit[3] = { size[0] - 1, size[1] - 1, size[2] - 1 };
    limit[axis] -= 1; // the next cell along the axis must exist
    // The lattice is invariant under translation: the orientation of each of a face's four
    // tetrahedra, in the order (c0, c1, corner m, corner m + 1), is the same for every face.
    bool sign[4];
    {
      std::array<std::size_t, 3> cell{ { 0, 0, 0 } };
      std::array<std::size_t, 3> next = cell;
      ++next[axis];
      const auto c0 = lattice.CentreId(cell[0], cell[1], cell[2]);
      const auto c1 = lattice.CentreId(next[0], next[1], next[2]);
      const std::uint32_t origin = lattice.CornerId(next[0], next[1], next[2]);
      for (int m = 0; m < 4; ++m)
      {
        sign[m] = orientation(c0, c1, origin + static_cast<std::uint32_t>(faceOffset[m]),
                              origin + static_cast<std::uint32_t>(faceOffset[(m + 1) % 4])) > 0.0;
      }
    }
    for (std::size_t k = 0; k < limit[2]; ++k)
    {
      for (std::size_t j = 0; j < limit[1]; ++j)
      {
        std::uint32_t c0 = static_cast<std::uint32_t>(lattice.NumberOfCorners() + j * centreStride[1] + k * centreStride[2]);
        std::uint32_t origin = static_cast<std::uint32_t>(j * cornerStride[1] + k * cornerStride[2] + cornerStride[axis]);
        for (std::size_t i = 0; i < limit[0]; ++i, ++c0, ++origin)
        {
          const std::uint32_t c1 = c0 + static_cast<std::uint32_t>(centreStride[axis]);
          const std::uint32_t corner[4] = { origin + static_cast<std::uint32_t>(faceOffset[0]),
                                            origin + static_cast<std::uint32_t>(faceOffset[1]),
                                            origin + static_cast<std::uint32_t>(faceOffset[2]),
                                            origin + static_cast<std::uint32_t>(faceOffset[3]) };
          const int inside = (v[c0] > 0.0f) + (v[c1] > 0.0f) + (v[corner[0]] > 0.0f) + (v[corner[1]] > 0.0f) +
                             (v[corner[2]] > 0.0f) + (v[corner[3]] > 0.0f);
          if (inside == 0 || inside == 6)
          {
            continue; // the four tetrahedra of this face are all inside or all outside
          }
          for (int m = 0; m < 4; ++m)
          {
            tetrahedron({ c0, c1, corner[m], corner[(m + 1) % 4] }, sign[m]);
          }
        }
      }
    }
  }
  if (parameters.Regularise)
  {
    // Triangles below a millionth of a lattice cell's face are slivers.
    marching_detail::Regulariser(mesh, owner, parameters.MaximumNormalChangeDegrees,
                                 1e-6 * lattice.Spacing * lattice.Spacing)
      .Run();
  }
  return mesh;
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
