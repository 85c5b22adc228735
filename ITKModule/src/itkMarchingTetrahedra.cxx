/*=========================================================================
 *  DiscGuidedInterpolation: region-correspondence shape-based interpolation.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#include "itkMarchingTetrahedra.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <map>
#include <utility>

namespace dgi
{

double
TriangleMesh::Volume() const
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

TriangleMesh::Topology
TriangleMesh::ComputeTopology(double minimumArea) const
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
TriangleMesh::TriangleArea(const std::array<std::uint32_t, 3> & t) const
{
  const auto & a = Points[t[0]];
  const auto & b = Points[t[1]];
  const auto & c = Points[t[2]];
  const double u[3] = { b[0] - a[0], b[1] - a[1], b[2] - a[2] };
  const double v[3] = { c[0] - a[0], c[1] - a[1], c[2] - a[2] };
  const double n[3] = { u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0] };
  return 0.5 * std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
}

std::vector<double>
TriangleMesh::MinimumAngles() const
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

BCCLattice::Vec3
BCCLattice::PointPosition(std::uint32_t id) const
{
  return PointPosition(IndexOf(id));
}

namespace marching_detail
{
std::size_t
LayerOf(const BCCLattice & lattice, std::uint32_t id)
{
  const std::size_t corners = lattice.NumberOfCorners();
  if (id < corners)
  {
    return id / (lattice.Size[0] * lattice.Size[1]);
  }
  return (id - corners) / ((lattice.Size[0] - 1) * (lattice.Size[1] - 1));
}

// ---------------------------------------------------------------------------------------------
// Regulariser: incidence lists, then MergeSlabs -> RemoveSlivers -> Compact.

Regulariser::Regulariser(TriangleMesh &                     mesh,
                         const std::vector<std::uint32_t> & owner,
                         const BCCLattice &                 lattice,
                         double                             maximumNormalChangeDegrees,
                         double                             minimumArea,
                         itk::MultiThreaderBase *           threader,
                         std::vector<char> *                junction,
                         std::vector<std::uint32_t> *       tags)
  : m_Mesh(mesh)
  , m_Owner(owner)
  , m_Lattice(lattice)
  , m_CosLimit(std::cos(maximumNormalChangeDegrees * M_PI / 180.0))
  , m_MinimumArea(minimumArea)
  , m_Threader(threader)
  , m_Junction(junction)
  , m_Tags(tags)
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
Regulariser::Run(const SurfaceProgress & progress)
{
  const auto report = [&progress](double f) {
    if (progress)
    {
      progress(f);
    }
  };
  this->MergeSlabs(progress ? SurfaceProgress([&progress](double f) { progress(0.7 * f); }) : SurfaceProgress());
  this->RemoveSlivers();
  report(0.85);
  this->Compact();
  report(1.0);
}

void
Regulariser::MergeSlabs(const SurfaceProgress & progress)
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
    ForEachJobReporting(
      m_Threader,
      (nSlabs + 1 - parity) / 2,
      [&](std::size_t job) {
        auto & slab = slabs[2 * job + parity];
        std::stable_sort(
          slab.begin(), slab.end(), [this](std::uint32_t a, std::uint32_t b) { return m_Owner[a] < m_Owner[b]; });
        this->MergeClusters(slab);
      },
      progress,
      0.5 * static_cast<double>(parity),
      0.5 * static_cast<double>(parity + 1));
  }
}

void
Regulariser::MergeClusters(const std::vector<std::uint32_t> & order)
{
  Scratch scratch;
  for (std::size_t first = 0; first < order.size();)
  {
    std::size_t last = first;
    while (last < order.size() && m_Owner[order[last]] == m_Owner[order[first]])
    {
      ++last;
    }
    if (last - first >= 2)
    {
      this->MergeCluster(order.data() + first, last - first, scratch);
    }
    first = last;
  }
}

void
Regulariser::MergeCluster(const std::uint32_t * cluster, std::size_t n, Scratch & scratch)
{
  // Members connected by mesh edges are merged, pair after pair in member order, pass after pass
  // while merges succeed; a pass ends by sorting the members left. Two tables over the cluster's
  // crossings (in ascending order, as they come) spare the pairs whose test cannot succeed:
  // `adjacent` (which members share a live edge) and `failed` (pairs whose collapse was refused
  // and whose neighbourhoods have not changed since, so that it would be refused again). A
  // collapse of g into k changes only the triangles around g and k and k's position, so it
  // makes dirty exactly the members then adjacent to g or k, and k. The merges are those of
  // trying every pair.
  auto &              members = scratch.Members;
  const std::uint32_t owner = m_Owner[cluster[0]];
  const std::size_t   words = (n + 63) / 64;
  scratch.Table.assign(cluster, cluster + n);
  scratch.Adjacent.assign(n * words, 0);
  scratch.Failed.assign(n * words, 0);
  scratch.Dirty.resize(words);
  const auto & table = scratch.Table;
  auto *       adjacent = scratch.Adjacent.data();
  auto *       failed = scratch.Failed.data();
  auto *       dirty = scratch.Dirty.data();
  const auto   index = [&table](std::uint32_t v) {
    return static_cast<std::size_t>(std::lower_bound(table.begin(), table.end(), v) - table.begin());
  };
  const auto test = [words](const std::uint64_t * bits, std::size_t i, std::size_t j) {
    return (bits[i * words + j / 64] >> (j % 64)) & 1u;
  };
  const auto set = [words](std::uint64_t * bits, std::size_t i, std::size_t j) {
    bits[i * words + j / 64] |= std::uint64_t{ 1 } << (j % 64);
  };
  // The live triangles of each member (kept up to date through the merges), and the members
  // sharing one with member i as its row of `adjacent`.
  auto & live = scratch.Live;
  if (live.size() < n)
  {
    live.resize(n);
  }
  const auto findAdjacent = [&](std::size_t i) {
    std::fill_n(adjacent + i * words, words, 0);
    for (const auto t : live[i])
    {
      for (const auto w : m_Mesh.Triangles[t])
      {
        if (w != table[i] && m_Owner[w] == owner)
        {
          set(adjacent, i, index(w));
        }
      }
    }
  };
  for (std::size_t i = 0; i < n; ++i)
  {
    this->LiveTriangles(table[i], live[i]);
    findAdjacent(i);
  }
  members.assign(cluster, cluster + n);
  auto & local = scratch.Local; // members[s] is table[local[s]]
  local.resize(n);
  for (std::size_t s = 0; s < n; ++s)
  {
    local[s] = s;
  }
  for (bool merged = true; merged;)
  {
    merged = false;
    for (std::size_t a = 0; a < members.size(); ++a)
    {
      for (std::size_t b = a + 1; b < members.size(); ++b)
      {
        const std::size_t k = local[a], g = local[b];
        if (k == g || !test(adjacent, k, g) || test(failed, k, g))
        {
          continue;
        }
        if (!this->Collapse(members[b], members[a], scratch, &live[g], &live[k]))
        {
          set(failed, k, g);
          set(failed, g, k);
          continue;
        }
        merged = true;
        for (std::size_t w = 0; w < words; ++w)
        {
          dirty[w] = adjacent[k * words + w] | adjacent[g * words + w];
        }
        dirty[k / 64] |= std::uint64_t{ 1 } << (k % 64);
        dirty[g / 64] |= std::uint64_t{ 1 } << (g % 64);
        // g is gone: its row and column are cleared; k's triangles are those of both left alive.
        std::fill_n(adjacent + g * words, words, 0);
        // The triangles that died held g and k: they leave the lists of k and of the members
        // next to either.
        live[k].insert(live[k].end(), live[g].begin(), live[g].end());
        live[g].clear();
        for (std::size_t i = 0; i < n; ++i)
        {
          if ((dirty[i / 64] >> (i % 64)) & 1u)
          {
            live[i].erase(
              std::remove_if(live[i].begin(), live[i].end(), [this](std::uint32_t t) { return !m_Alive[t]; }),
              live[i].end());
          }
        }
        findAdjacent(k);
        for (std::size_t i = 0; i < n; ++i)
        {
          auto * row = adjacent + i * words;
          row[g / 64] &= ~(std::uint64_t{ 1 } << (g % 64));
          if (i != k)
          {
            row[k / 64] &= ~(std::uint64_t{ 1 } << (k % 64));
            row[k / 64] |= static_cast<std::uint64_t>(test(adjacent, k, i)) << (k % 64);
          }
          auto *     f = failed + i * words;
          const bool clean = !((dirty[i / 64] >> (i % 64)) & 1u);
          for (std::size_t w = 0; w < words; ++w)
          {
            f[w] = clean ? (f[w] & ~dirty[w]) : 0;
          }
        }
        const std::uint32_t gone = members[b];
        for (std::size_t s = 0; s < members.size(); ++s)
        {
          if (members[s] == gone)
          {
            members[s] = members[a];
            local[s] = k;
          }
        }
      }
    }
    std::sort(members.begin(), members.end());
    members.erase(std::unique(members.begin(), members.end()), members.end());
    local.resize(members.size());
    for (std::size_t s = 0; s < members.size(); ++s)
    {
      local[s] = index(members[s]);
    }
  }
}

void
Regulariser::RemoveSlivers()
{
  const std::size_t chunk = 65536;
  Scratch           scratch;
  for (bool changed = true; changed;)
  {
    changed = false;
    for (const auto & list : this->FindSlivers(chunk))
    {
      for (const auto t : list)
      {
        if (this->CollapseSliver(t, scratch))
        {
          changed = true;
        }
      }
    }
  }
}

std::vector<std::vector<std::uint32_t>>
Regulariser::FindSlivers(std::size_t chunk) const
{
  const std::size_t                       nTriangles = m_Mesh.Triangles.size();
  const std::size_t                       nChunks = (nTriangles + chunk - 1) / chunk;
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
  return found;
}

bool
Regulariser::CollapseSliver(std::uint32_t t, Scratch & scratch)
{
  // A sliver found may have gone (or grown) through the collapses before it.
  if (!m_Alive[t] || m_Mesh.TriangleArea(m_Mesh.Triangles[t]) > m_MinimumArea)
  {
    return false;
  }
  const auto tri = m_Mesh.Triangles[t];
  int        shortest = 0;
  double     best = std::numeric_limits<double>::max();
  for (int e = 0; e < 3; ++e)
  {
    const auto & p = m_Mesh.Points[tri[e]];
    const auto & q = m_Mesh.Points[tri[(e + 1) % 3]];
    const double d = (p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) + (p[2] - q[2]) * (p[2] - q[2]);
    if (d < best)
    {
      best = d;
      shortest = e;
    }
  }
  bool changed = false;
  for (int e = 0; e < 3 && m_Alive[t]; ++e)
  {
    const int k = (shortest + e) % 3;
    if (this->Collapse(tri[(k + 1) % 3], tri[k], scratch))
    {
      changed = true;
    }
  }
  return changed;
}

template <typename TFunction>
void
Regulariser::ForIncident(std::uint32_t v, TFunction && fn) const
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
Regulariser::LiveTriangles(std::uint32_t v, std::vector<std::uint32_t> & triangles) const
{
  triangles.clear();
  this->ForIncident(v, [&](std::uint32_t t) {
    if (m_Alive[t])
    {
      triangles.push_back(t);
    }
  });
}

void
Regulariser::Neighbours(std::uint32_t                      v,
                        const std::vector<std::uint32_t> & triangles,
                        std::vector<std::uint32_t> &       n) const
{
  n.clear();
  for (const auto t : triangles)
  {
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
}

std::array<double, 3>
Regulariser::Normal(const std::array<double, 3> & a, const std::array<double, 3> & b, const std::array<double, 3> & c)
{
  const double u[3] = { b[0] - a[0], b[1] - a[1], b[2] - a[2] };
  const double v[3] = { c[0] - a[0], c[1] - a[1], c[2] - a[2] };
  return { u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0] };
}

bool
Regulariser::Collapse(std::uint32_t                      from,
                      std::uint32_t                      into,
                      Scratch &                          scratch,
                      const std::vector<std::uint32_t> * liveFrom,
                      const std::vector<std::uint32_t> * liveInto)
{
  if (!this->KeepsTopology(from, into, scratch, liveFrom, liveInto))
  {
    return false;
  }
  // The merged vertex is the mean of the crossings merged into either.
  const double                cf = m_Count[from], ci = m_Count[into];
  const auto &                pf = m_Mesh.Points[from];
  const auto &                pi = m_Mesh.Points[into];
  const std::array<double, 3> position{ (cf * pf[0] + ci * pi[0]) / (cf + ci),
                                        (cf * pf[1] + ci * pi[1]) / (cf + ci),
                                        (cf * pf[2] + ci * pi[2]) / (cf + ci) };
  if (!this->KeepsTriangles(from, into, position, scratch))
  {
    return false;
  }
  this->ApplyCollapse(from, into, position, scratch);
  return true;
}

bool
Regulariser::KeepsTopology(std::uint32_t                      from,
                           std::uint32_t                      into,
                           Scratch &                          scratch,
                           const std::vector<std::uint32_t> * liveFrom,
                           const std::vector<std::uint32_t> * liveInto) const
{
  // Two vertices where interfaces meet may lie on different labels' surfaces without an edge of
  // theirs between them: merging them could pinch one of those surfaces.
  if (m_Junction && (*m_Junction)[from] && (*m_Junction)[into])
  {
    return false;
  }
  // The live triangles of both, found once (or given) for all the tests and the collapse.
  if (liveFrom == nullptr)
  {
    this->LiveTriangles(from, scratch.TrianglesFrom);
    liveFrom = &scratch.TrianglesFrom;
  }
  scratch.LiveFrom = liveFrom;
  // Cheap test first: most pairs of a cluster share no edge.
  bool adjacent = false;
  for (const auto t : *liveFrom)
  {
    const auto & tri = m_Mesh.Triangles[t];
    adjacent = adjacent || tri[0] == into || tri[1] == into || tri[2] == into;
  }
  if (!adjacent)
  {
    return false;
  }
  if (liveInto == nullptr)
  {
    this->LiveTriangles(into, scratch.TrianglesInto);
    liveInto = &scratch.TrianglesInto;
  }
  scratch.LiveInto = liveInto;
  auto & nf = scratch.From;
  auto & ni = scratch.Into;
  auto & common = scratch.Common;
  this->Neighbours(from, *liveFrom, nf);
  this->Neighbours(into, *liveInto, ni);
  common.clear();
  std::set_intersection(nf.begin(), nf.end(), ni.begin(), ni.end(), std::back_inserter(common));
  // Otherwise it would pinch the surface, or collapse a tetrahedron-like piece.
  return common.size() == 2 && nf.size() + ni.size() - 2 - common.size() >= 3;
}

bool
Regulariser::KeepsTriangles(std::uint32_t                 from,
                            std::uint32_t                 into,
                            const std::array<double, 3> & position,
                            const Scratch &               scratch) const
{
  for (const auto * triangles : { scratch.LiveFrom, scratch.LiveInto })
  {
    for (const auto t : *triangles)
    {
      const auto & tri = m_Mesh.Triangles[t];
      const bool   hasFrom = tri[0] == from || tri[1] == from || tri[2] == from;
      const bool   hasInto = tri[0] == into || tri[1] == into || tri[2] == into;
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
      // Not where it would flatten a triangle (slivers may stay slivers: the pass removes
      // them), nor turn one: a sliver's own normal is noise, so only well-shaped triangles
      // are checked for turning.
      if (l0 > 2.0 * m_MinimumArea &&
          (!(l1 > 2.0 * m_MinimumArea) || (n0[0] * n1[0] + n0[1] * n1[1] + n0[2] * n1[2]) < m_CosLimit * l0 * l1))
      {
        return false;
      }
    }
  }
  return true;
}

void
Regulariser::ApplyCollapse(std::uint32_t                 from,
                           std::uint32_t                 into,
                           const std::array<double, 3> & position,
                           const Scratch &               scratch)
{
  for (const auto t : *scratch.LiveFrom)
  {
    auto & tri = m_Mesh.Triangles[t];
    if (tri[0] == into || tri[1] == into || tri[2] == into)
    {
      m_Alive[t] = 0;
      continue;
    }
    for (auto & w : tri)
    {
      if (w == from)
      {
        w = into;
      }
    }
  }
  m_Next[m_Tail[into]] = from;
  m_Tail[into] = m_Tail[from];
  if (m_Junction && (*m_Junction)[from])
  {
    (*m_Junction)[into] = 1; // the merged vertex lies where the interfaces meet
  }
  m_Count[into] += m_Count[from];
  m_Mesh.Points[into] = position;
}

void
Regulariser::Compact()
{
  std::vector<std::uint32_t> remap(m_Mesh.Points.size(), UINT32_MAX);
  TriangleMesh               out;
  out.Points.reserve(m_Mesh.Points.size());
  out.Triangles.reserve(m_Mesh.Triangles.size());
  std::size_t kept = 0;
  for (std::uint32_t t = 0; t < m_Mesh.Triangles.size(); ++t)
  {
    if (!m_Alive[t])
    {
      continue;
    }
    if (m_Tags)
    {
      (*m_Tags)[kept++] = (*m_Tags)[t];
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
  if (m_Tags)
  {
    m_Tags->resize(kept);
  }
  m_Mesh = std::move(out);
}
} // namespace marching_detail

// ---------------------------------------------------------------------------------------------
// Marching tetrahedra: the passes.

namespace
{
using marching_detail::CrossingLayer;
using marching_detail::ForEachJob;
using marching_detail::ForEachJobReporting;
using section_math::Vec3;

/** Word w of a row's bits moved down by one point: bit i holds point i + 1. */
inline std::uint64_t
Shifted(const std::uint64_t * row, std::size_t w, std::size_t words)
{
  return (row[w] >> 1) | (w + 1 < words ? row[w + 1] << 63 : 0);
}

/** The bits of word w that are points i < limit. */
inline std::uint64_t
Below(std::size_t w, std::size_t limit)
{
  if (limit <= 64 * w)
  {
    return 0;
  }
  const std::size_t n = limit - 64 * w;
  return n >= 64 ? ~std::uint64_t{ 0 } : (std::uint64_t{ 1 } << n) - 1;
}

/** The point a fraction t along the edge from xi to xo. */
inline Vec3
PointOnEdge(const Vec3 & xi, const Vec3 & xo, double t)
{
  return section_math::MakeVec3(xi[0] + t * (xo[0] - xi[0]), xi[1] + t * (xo[1] - xi[1]), xi[2] + t * (xo[2] - xi[2]));
}

/** Orientation det(b - a, c - a, d - a) of the tetrahedron of lattice points (a, b, c, d). */
double
TetrahedronOrientation(const BCCLattice & lattice, std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t d)
{
  const auto pa = lattice.PointPosition(a);
  const auto u = lattice.PointPosition(b) - pa;
  const auto w1 = lattice.PointPosition(c) - pa;
  const auto w = lattice.PointPosition(d) - pa;
  return u[0] * (w1[1] * w[2] - w1[2] * w[1]) - u[1] * (w1[0] * w[2] - w1[2] * w[0]) +
         u[2] * (w1[0] * w[1] - w1[1] * w[0]);
}

/** Whether the tetrahedron with its points reordered as inside points first (inPos[0 .. ni)),
 * then outside points (outPos[0 .. no)) is positively oriented, `sign` being the orientation of
 * the tetrahedron in its own order: the permutation's parity flips that sign. */
bool
ReorderedOrientation(bool sign, const int * inPos, int ni, const int * outPos, int no)
{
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
  return (inversions % 2 == 0) == sign;
}

/** An edge of a tetrahedron as the crossing tables hold it. */
struct EdgeRef
{
  std::uint8_t Point; // which of the tetrahedron's four points owns the edge
  std::uint8_t Edge;  // the edge's number at that point
};

/** The tetrahedra of the faces normal to one axis: cell centres c0 (this cell) and c1 (the next
 * along the axis), and the face's four corners in cyclic order, corner 0 at the next cell's
 * origin. Tetrahedron m is (c0, c1, corner m, corner m + 1); its six edges are owned as the
 * crossing tables say. The same for every face of the axis. */
struct FaceTables
{
  unsigned int                              Axis;
  std::array<std::array<std::size_t, 3>, 4> Offset{};        // face corner offsets (cells) from the next cell
  EdgeRef                                   Edge[4][4][4]{}; // [m][p][q], p < q
  bool                                      Sign[4]{};       // orientation of tetrahedron m, in its order
  std::size_t                               Limit[3];        // faces per axis (the next cell must exist)
};

/** A row of faces being made: per face point q (0, 1: the centres; 2 + m: corner m) the side
 * bits of its row, whether the row is taken at i + 1 (Plus) or at i, and the cursor into its
 * crossing table. */
struct FaceRow
{
  const std::uint64_t *        Rows[6];
  bool                         Plus[6];
  const CrossingLayer::Entry * Cursor[6];

  /** The crossing table entry of face point q of face i, whose edge crosses (so it has one):
   * faces advance along i, so each row's cursor only moves on. */
  const CrossingLayer::Entry &
  EntryOf(int q, std::size_t i)
  {
    const std::size_t target = i + Plus[q];
    while (Cursor[q]->I < target)
    {
      ++Cursor[q];
    }
    return *Cursor[q];
  }
};

/** Which lattice points a layer job covers: corners (jobs 0 .. n2-1, layer K = job) or centres
 * (jobs n2 .. 2 n2-2, layer K = job - n2), with the layer's points per axis, its words per row of
 * side bits and the lattice offset of its points (0, or 0.5 for centres). */
struct LayerShape
{
  bool        Centre;
  std::size_t K, NI, NJ, NK, Words;
  double      Off;
};

/** The side bits of the rows a point's edges reach along y and z (null past the layer's end). */
struct EdgeRows
{
  const std::uint64_t * Own;
  const std::uint64_t * AlongY;
  const std::uint64_t * AlongZ;
};

/** \class MarchingTetrahedraAlgorithm
 * \brief The state and passes of MarchingTetrahedra (the way vtkFlyingEdges3D's algorithm class
 * holds its own), for a lattice of at least 2 points per axis. Run calls, in order:
 *
 * ClassifyPoints: values -> the side bits of every row of corners and of centres.
 * FindCrossings: side bits and values -> per layer, the crossing table (CrossingLayer: its
 *   points' crossing masks) and the placed crossings (PlaceCrossing, RefineCrossing).
 * NumberCrossings: crossing tables -> global crossing ids, the mesh's points and their owners.
 * MakeTriangles: side bits and crossing tables -> per layer of faces, its triangles.
 * ConcatenateTriangles: those lists, in layer order -> the mesh's triangles.
 * Regularise (marching_detail::Regulariser): mesh and owners -> the regularised mesh, where
 *   MarchingTetrahedraParameters::Regularise is on. */
class MarchingTetrahedraAlgorithm
{
public:
  MarchingTetrahedraAlgorithm(const BCCLattice &                                        lattice,
                              const float *                                             values,
                              const MarchingTetrahedraParameters &                      parameters,
                              itk::MultiThreaderBase *                                  threader,
                              const std::function<double(const section_math::Vec3 &)> & function,
                              const SurfaceProgress &                                   progress)
    : m_Lattice(lattice)
    , m_Values(values)
    , m_Parameters(parameters)
    , m_Threader(threader)
    , m_Function(function)
    , m_Progress(progress)
    , m_Refine(parameters.RefineCrossings && static_cast<bool>(function))
    , m_N0(lattice.Size[0])
    , m_N1(lattice.Size[1])
    , m_N2(lattice.Size[2])
    , m_CornerStride{ 1, m_N0, m_N0 * m_N1 }
    , m_CentreStride{ 1, m_N0 - 1, (m_N0 - 1) * (m_N1 - 1) }
    , m_Corners(lattice.NumberOfCorners())
    , m_Zero(1e-4 * lattice.Spacing)
    , m_WC((m_N0 + 63) / 64)
    , m_WZ((m_N0 - 1 + 63) / 64)
  {}

  /** The passes, in order (see the class); the mesh. */
  TriangleMesh
  Run()
  {
    // Progress: the passes' shares of a typical surface's time (refined crossings and the
    // regularisation dominate).
    TriangleMesh mesh;
    this->ClassifyPoints();
    this->Report(0.05);
    this->FindCrossings(0.05, 0.45);
    const std::vector<std::uint32_t> owner = this->NumberCrossings(mesh);
    this->Report(0.5);
    this->MakeTriangles(0.5, 0.65);
    this->ConcatenateTriangles(mesh);
    this->Report(m_Parameters.Regularise ? 0.7 : 1.0);
    if (m_Parameters.Regularise)
    {
      this->Regularise(mesh, owner);
    }
    return mesh;
  }

private:
  void
  Report(double fraction) const
  {
    if (m_Progress)
    {
      m_Progress(fraction);
    }
  }

  /** The value of lattice point id. A value of exactly 0 counts as (just) inside: a tiny positive
   * value keeps every crossing strictly inside its edge, so no two crossings coincide. */
  double
  Value(std::size_t id) const
  {
    const double x = static_cast<double>(m_Values[id]);
    return x == 0.0 ? m_Zero : x;
  }

  LayerShape
  ShapeOf(std::size_t job) const
  {
    const bool        centre = job >= m_N2;
    const std::size_t k = centre ? job - m_N2 : job;
    return { centre,
             k,
             centre ? m_N0 - 1 : m_N0,
             centre ? m_N1 - 1 : m_N1,
             centre ? m_N2 - 1 : m_N2,
             centre ? m_WZ : m_WC,
             centre ? 0.5 : 0.0 };
  }

  const std::uint64_t *
  CornerRow(std::size_t j, std::size_t k) const
  {
    return m_CornerBits.data() + m_WC * (j + m_N1 * k);
  }
  const std::uint64_t *
  CentreRow(std::size_t j, std::size_t k) const
  {
    return m_CentreBits.data() + m_WZ * (j + (m_N1 - 1) * k);
  }

  /** Pass 0. In: the values. Out: the side of every lattice point as one bit, row by row (bit i
   * of row (j, k): point (i, j, k) is inside), so that the passes below find the few points and
   * faces that the surface crosses 64 at a time. Parallel over layers of corners and centres. */
  void
  ClassifyPoints()
  {
    m_CornerBits.Allocate(m_WC * m_N1 * m_N2);
    m_CentreBits.Allocate(m_WZ * (m_N1 - 1) * (m_N2 - 1));
    ForEachJob(m_Threader, 2 * m_N2 - 1, [&](std::size_t job) {
      const LayerShape s = this->ShapeOf(job);
      for (std::size_t j = 0; j < s.NJ; ++j)
      {
        const float *   row = m_Values + (s.Centre ? m_Corners + m_CentreStride[1] * j + m_CentreStride[2] * s.K
                                                   : m_CornerStride[1] * j + m_CornerStride[2] * s.K);
        std::uint64_t * bits = (s.Centre ? m_CentreBits.data() : m_CornerBits.data()) + s.Words * (j + s.NJ * s.K);
        for (std::size_t w = 0; w < s.Words; ++w)
        {
          std::uint64_t word = 0;
          for (std::size_t i = 64 * w, end = std::min(s.NI, 64 * w + 64); i < end; ++i)
          {
            word |= static_cast<std::uint64_t>(row[i] >= 0.0f) << (i - 64 * w);
          }
          bits[w] = word;
        }
      }
    });
  }

  /** Pass 1. In: the side bits and the values. Out: per layer of corners (jobs 0 .. n2-1) and of
   * centres (n2 .. 2 n2-2), the crossings of the edges its points own (FindLayerCrossings). */
  void
  FindCrossings(double from, double to)
  {
    m_CornerLayers.resize(m_N2);
    m_CentreLayers.resize(m_N2 - 1);
    ForEachJobReporting(
      m_Threader, 2 * m_N2 - 1, [this](std::size_t job) { this->FindLayerCrossings(job); }, m_Progress, from, to);
  }

  /** One layer of pass 1: row by row, 64 points at a time, the points with crossing edges get
   * their table entry and their crossings (PlacePointCrossings). */
  void
  FindLayerCrossings(std::size_t job)
  {
    const LayerShape s = this->ShapeOf(job);
    CrossingLayer &  layer = s.Centre ? m_CentreLayers[s.K] : m_CornerLayers[s.K];
    layer.RowStart.assign(s.NJ + 1, 0);
    std::uint64_t edgeBits[11];
    for (std::size_t j = 0; j < s.NJ; ++j)
    {
      layer.RowStart[j] = static_cast<std::uint32_t>(layer.Entries.size());
      const std::size_t k = s.K;
      const EdgeRows    rows{ s.Centre ? this->CentreRow(j, k) : this->CornerRow(j, k),
                           j + 1 < s.NJ ? (s.Centre ? this->CentreRow(j + 1, k) : this->CornerRow(j + 1, k)) : nullptr,
                           k + 1 < s.NK ? (s.Centre ? this->CentreRow(j, k + 1) : this->CornerRow(j, k + 1))
                                        : nullptr };
      for (std::size_t w = 0; w < s.Words; ++w)
      {
        std::uint64_t      any = this->CrossingEdges(s, rows, j, w, edgeBits);
        const unsigned int nEdges = s.Centre ? 11 : 3;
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
          this->PlacePointCrossings(layer, s, i, j, mask);
        }
      }
    }
    layer.RowStart[s.NJ] = static_cast<std::uint32_t>(layer.Entries.size());
  }

  /** Bit i of edgeBits[e], for the points of word w of row j: edge e of point i joins points on
   * different sides (edges 0-2, and 3-10 for centres). Returns the union of the bits. */
  std::uint64_t
  CrossingEdges(const LayerShape & s, const EdgeRows & rows, std::size_t j, std::size_t w, std::uint64_t * edgeBits)
    const
  {
    const std::uint64_t s0 = rows.Own[w];
    const std::uint64_t valid = Below(w, s.NI);
    edgeBits[0] = (s0 ^ Shifted(rows.Own, w, s.Words)) & Below(w, s.NI - 1);
    edgeBits[1] = rows.AlongY ? (s0 ^ rows.AlongY[w]) & valid : 0;
    edgeBits[2] = rows.AlongZ ? (s0 ^ rows.AlongZ[w]) & valid : 0;
    std::uint64_t any = edgeBits[0] | edgeBits[1] | edgeBits[2];
    if (s.Centre)
    {
      for (unsigned int e = 0; e < 8; ++e)
      {
        const std::uint64_t * c = this->CornerRow(j + ((e >> 1) & 1u), s.K + ((e >> 2) & 1u));
        edgeBits[3 + e] = (s0 ^ ((e & 1u) ? Shifted(c, w, m_WC) : c[w])) & valid;
        any |= edgeBits[3 + e];
      }
    }
    return any;
  }

  /** The table entry of point (i, j) of the layer, and the crossings of its edges in `mask`, in
   * edge order. */
  void
  PlacePointCrossings(CrossingLayer & layer, const LayerShape & s, std::size_t i, std::size_t j, std::uint32_t mask)
  {
    const std::size_t k = s.K;
    const bool        centre = s.Centre;
    const double      off = s.Off;
    const std::size_t p = centre ? m_Corners + i + m_CentreStride[1] * j + m_CentreStride[2] * k
                                 : i + m_CornerStride[1] * j + m_CornerStride[2] * k;
    layer.Entries.push_back({ static_cast<std::uint32_t>(i), mask, static_cast<std::uint32_t>(layer.Points.size()) });
    const auto xp = m_Lattice.Position(i + off, j + off, k + off);
    for (unsigned int d = 0; d < 3; ++d)
    {
      if (mask & (1u << d))
      {
        const std::size_t step[3] = { d == 0, d == 1, d == 2 };
        this->PlaceCrossing(layer,
                            p,
                            xp,
                            p + (centre ? m_CentreStride[d] : m_CornerStride[d]),
                            m_Lattice.Position(i + step[0] + off, j + step[1] + off, k + step[2] + off));
      }
    }
    if (centre)
    {
      const std::size_t c = i + m_CornerStride[1] * j + m_CornerStride[2] * k;
      for (unsigned int e = 0; e < 8; ++e)
      {
        if (mask & (1u << (3 + e)))
        {
          const std::size_t a = e & 1u, b = (e >> 1) & 1u, cc = (e >> 2) & 1u;
          this->PlaceCrossing(
            layer,
            p,
            xp,
            c + a * m_CornerStride[0] + b * m_CornerStride[1] + cc * m_CornerStride[2],
            m_Lattice.Position(static_cast<double>(i + a), static_cast<double>(j + b), static_cast<double>(k + cc)));
        }
      }
    }
  }

  /** The crossing of the edge from lattice point p (at xp) to q (at xq), on different sides:
   * linear in their values, refined where a function is given; appended to the layer with the
   * nearer of the two points as its owner. */
  void
  PlaceCrossing(CrossingLayer & layer, std::size_t p, const Vec3 & xp, std::size_t q, const Vec3 & xq) const
  {
    const double vp = this->Value(p), vq = this->Value(q);
    const bool   pIn = vp > 0.0;
    const double vi = pIn ? vp : vq, vo = pIn ? vq : vp;
    const auto & xi = pIn ? xp : xq;
    const auto & xo = pIn ? xq : xp;
    double       t = vi / (vi - vo); // in (0, 1): vi > 0 > vo
    if (m_Refine)
    {
      t = this->RefineCrossing(t, xi, xo, vi, vo);
    }
    const Vec3 x = PointOnEdge(xi, xo, t);
    layer.Points.push_back({ x[0], x[1], x[2] });
    const std::size_t in = pIn ? p : q, out = pIn ? q : p;
    layer.Owners.push_back(static_cast<std::uint32_t>(t < 0.5 ? in : out));
  }

  /** One step of regula falsi from the linear crossing t of the edge from xi (value vi > 0) to xo
   * (vo < 0): the function at the linear crossing decides which part of the edge holds the
   * zero, and the crossing of that part's chord replaces it (kept strictly inside the edge). */
  double
  RefineCrossing(double t, const Vec3 & xi, const Vec3 & xo, double vi, double vo) const
  {
    const double f = m_Function(PointOnEdge(xi, xo, t));
    if (f > 0.0)
    {
      t += (1.0 - t) * f / (f - vo);
    }
    else if (f < 0.0)
    {
      t *= vi / (vi - f);
    }
    return std::min(1.0 - 1e-6, std::max(1e-6, t));
  }

  /** Pass 2. In: the layers' crossings. Numbering layer after layer (corner layers, then centre
   * layers): each table entry's first crossing becomes a mesh point id. Out: the mesh's points,
   * and the owner (nearer lattice point) of each, returned; the layers' points are freed. */
  std::vector<std::uint32_t>
  NumberCrossings(TriangleMesh & mesh)
  {
    const std::size_t          n2 = m_N2;
    std::vector<std::uint32_t> base(2 * n2 - 1);
    std::size_t                total = 0;
    for (std::size_t job = 0; job < base.size(); ++job)
    {
      base[job] = static_cast<std::uint32_t>(total);
      total += (job >= n2 ? m_CentreLayers[job - n2] : m_CornerLayers[job]).Points.size();
    }
    if (total >= std::numeric_limits<std::uint32_t>::max())
    {
      itkGenericExceptionMacro("The surface has "
                               << total << " vertices, more than a mesh can index; raise the surface spacing.");
    }
    mesh.Points.resize(total);
    std::vector<std::uint32_t> owner(total);
    ForEachJob(m_Threader, base.size(), [&](std::size_t job) {
      CrossingLayer & layer = job >= n2 ? m_CentreLayers[job - n2] : m_CornerLayers[job];
      for (auto & e : layer.Entries)
      {
        e.First += base[job];
      }
      std::copy(layer.Points.begin(), layer.Points.end(), mesh.Points.begin() + base[job]);
      std::copy(layer.Owners.begin(), layer.Owners.end(), owner.begin() + base[job]);
      std::vector<std::array<double, 3>>().swap(layer.Points);
      std::vector<std::uint32_t>().swap(layer.Owners);
    });
    return owner;
  }

  /** Pass 3. In: the side bits and the numbered crossing tables. Out: per axis and layer of
   * cells k, the triangles of the tetrahedra of the faces normal to the axis between layer k's
   * cells and the next ones (MakeLayerTriangles), each layer on its own list. */
  void
  MakeTriangles(double from, double to)
  {
    m_Triangles.resize(3 * (m_N2 - 1));
    for (unsigned int axis = 0; axis < 3; ++axis)
    {
      const FaceTables tables = this->MakeFaceTables(axis);
      ForEachJob(m_Threader, tables.Limit[2], [&](std::size_t k) {
        this->MakeLayerTriangles(tables, k, m_Triangles[axis * (m_N2 - 1) + k]);
      });
      this->Report(from + (to - from) * (axis + 1) / 3.0);
    }
  }

  /** The face tables of an axis (see FaceTables). Orientation from the tetrahedron itself (never
   * degenerate, unlike a tiny triangle): with the tetrahedron's points ordered (a, b, c, d) as
   * inside points first, its orientation det(b - a, c - a, d - a) decides whether the case's
   * triangles, listed in MakeFaceTriangles, face outward. */
  FaceTables
  MakeFaceTables(unsigned int axis) const
  {
    FaceTables         tables;
    const unsigned int b = (axis + 1) % 3, c = (axis + 2) % 3;
    auto &             offset = tables.Offset;
    tables.Axis = axis;
    offset[1][b] = 1;
    offset[2][b] = 1;
    offset[2][c] = 1;
    offset[3][c] = 1;
    auto bits = [](const std::array<std::size_t, 3> & o) {
      return static_cast<std::uint8_t>(o[0] + 2 * o[1] + 4 * o[2]);
    };
    const auto                 c0 = m_Lattice.CentreId(0, 0, 0);
    std::array<std::size_t, 3> next{ { 0, 0, 0 } };
    next[axis] = 1;
    const auto c1 = m_Lattice.CentreId(next[0], next[1], next[2]);
    for (int m = 0; m < 4; ++m)
    {
      const int                  mm = (m + 1) % 4;
      std::array<std::size_t, 3> fromC0m = offset[m], fromC0mm = offset[mm];
      fromC0m[axis] += 1;
      fromC0mm[axis] += 1;
      auto & edge = tables.Edge[m];
      edge[0][1] = { 0, static_cast<std::uint8_t>(axis) };
      edge[0][2] = { 0, static_cast<std::uint8_t>(3 + bits(fromC0m)) };
      edge[0][3] = { 0, static_cast<std::uint8_t>(3 + bits(fromC0mm)) };
      edge[1][2] = { 1, static_cast<std::uint8_t>(3 + bits(offset[m])) };
      edge[1][3] = { 1, static_cast<std::uint8_t>(3 + bits(offset[mm])) };
      // Corner m to corner m + 1: one step along b (m = 0, 2) or c (m = 1, 3), owned by the
      // lower of the two.
      static const std::uint8_t lower[4] = { 2, 2, 3, 3 };
      edge[2][3] = { lower[m], static_cast<std::uint8_t>(m % 2 == 0 ? b : c) };
      const auto cm = m_Lattice.CornerId(next[0] + offset[m][0], next[1] + offset[m][1], next[2] + offset[m][2]);
      const auto cmm = m_Lattice.CornerId(next[0] + offset[mm][0], next[1] + offset[mm][1], next[2] + offset[mm][2]);
      tables.Sign[m] = TetrahedronOrientation(m_Lattice, c0, c1, cm, cmm) > 0.0;
    }
    tables.Limit[0] = m_N0 - 1;
    tables.Limit[1] = m_N1 - 1;
    tables.Limit[2] = m_N2 - 1;
    tables.Limit[axis] -= 1; // the next cell along the axis must exist
    return tables;
  }

  /** One layer of pass 3: row by row, 64 faces at a time, the faces whose six points are not all
   * on one side make their triangles (MakeFaceTriangles), appended to `out` in face order. */
  void
  MakeLayerTriangles(const FaceTables & tables, std::size_t k, std::vector<std::array<std::uint32_t, 3>> & out) const
  {
    for (std::size_t j = 0; j < tables.Limit[1]; ++j)
    {
      FaceRow row = this->StartFaceRow(tables, j, k);
      for (std::size_t w = 0; w < m_WZ; ++w)
      {
        const std::uint64_t s0 = row.Rows[0][w];
        std::uint64_t       mixed = 0;
        for (int q = 1; q < 6; ++q)
        {
          const std::size_t words = q == 1 ? m_WZ : m_WC;
          mixed |= s0 ^ (row.Plus[q] ? Shifted(row.Rows[q], w, words) : row.Rows[q][w]);
        }
        mixed &= Below(w, tables.Limit[0]);
        while (mixed)
        {
          const std::size_t i = 64 * w + static_cast<std::size_t>(__builtin_ctzll(mixed));
          mixed &= mixed - 1;
          this->MakeFaceTriangles(tables, row, i, out);
        }
      }
    }
  }

  /** The bits of the six points of row (j, k)'s faces: c0, c1 and the four corners, each row
   * taken at i or at i + 1, and the cursors into their crossing tables. */
  FaceRow
  StartFaceRow(const FaceTables & tables, std::size_t j, std::size_t k) const
  {
    const unsigned int axis = tables.Axis;
    FaceRow            row;
    row.Rows[0] = this->CentreRow(j, k);
    row.Plus[0] = false;
    row.Rows[1] = this->CentreRow(j + (axis == 1), k + (axis == 2));
    row.Plus[1] = axis == 0;
    for (int m = 0; m < 4; ++m)
    {
      std::array<std::size_t, 3> at = tables.Offset[m];
      ++at[axis];
      row.Rows[2 + m] = this->CornerRow(j + at[1], k + at[2]);
      row.Plus[2 + m] = at[0] == 1;
      const CrossingLayer & layer = m_CornerLayers[k + at[2]];
      row.Cursor[2 + m] = layer.Entries.data() + layer.RowStart[j + at[1]];
    }
    const CrossingLayer & layer0 = m_CentreLayers[k];
    row.Cursor[0] = layer0.Entries.data() + layer0.RowStart[j];
    const CrossingLayer & layer1 = m_CentreLayers[k + (axis == 2)];
    row.Cursor[1] = layer1.Entries.data() + layer1.RowStart[j + (axis == 1)];
    return row;
  }

  /** The triangles of the four tetrahedra of face i of the row (its points not all on one side),
   * tetrahedron after tetrahedron: one or three points inside give one triangle, two inside a
   * quadrilateral (two triangles), oriented outward. */
  static void
  MakeFaceTriangles(const FaceTables &                          tables,
                    FaceRow &                                   row,
                    std::size_t                                 i,
                    std::vector<std::array<std::uint32_t, 3>> & out)
  {
    // Sides of the face's six points (mixed: not all on one side).
    bool side[6];
    for (int q = 0; q < 6; ++q)
    {
      const std::size_t at = i + row.Plus[q];
      side[q] = (row.Rows[q][at >> 6] >> (at & 63)) & 1u;
    }
    for (int m = 0; m < 4; ++m)
    {
      const int  mm = (m + 1) % 4;
      const bool isIn[4] = { side[0], side[1], side[2 + m], side[2 + mm] };
      // The face's point (0, 1: the centres; 2 + m: corner m) of each tetrahedron point.
      const int point[4] = { 0, 1, 2 + m, 2 + mm };
      auto      crossing = [&](int p, int q) -> std::uint32_t {
        const EdgeRef & ref = p < q ? tables.Edge[m][p][q] : tables.Edge[m][q][p];
        const auto &    e = row.EntryOf(point[ref.Point], i);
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
      const bool positive = ReorderedOrientation(tables.Sign[m], inPos, ni, outPos, no);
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

  /** Pass 4. In: the triangle lists of pass 3. Out: the mesh's triangles, the lists concatenated
   * in their order (axis, then layer) and freed. */
  void
  ConcatenateTriangles(TriangleMesh & mesh)
  {
    std::size_t nTriangles = 0;
    for (const auto & list : m_Triangles)
    {
      nTriangles += list.size();
    }
    mesh.Triangles.reserve(nTriangles);
    for (auto & list : m_Triangles)
    {
      mesh.Triangles.insert(mesh.Triangles.end(), list.begin(), list.end());
      std::vector<std::array<std::uint32_t, 3>>().swap(list);
    }
  }

  /** Pass 5. In: the mesh and its crossings' owners. Out: the mesh regularised in place
   * (marching_detail::Regulariser). Triangles below a millionth of a lattice cell's face are
   * slivers. */
  void
  Regularise(TriangleMesh & mesh, const std::vector<std::uint32_t> & owner) const
  {
    marching_detail::Regulariser(mesh,
                                 owner,
                                 m_Lattice,
                                 m_Parameters.MaximumNormalChangeDegrees,
                                 1e-6 * m_Lattice.Spacing * m_Lattice.Spacing,
                                 m_Threader)
      .Run(m_Progress ? SurfaceProgress([this](double f) { m_Progress(0.7 + 0.3 * f); }) : SurfaceProgress());
  }

  const BCCLattice &                                        m_Lattice;
  const float *                                             m_Values;
  const MarchingTetrahedraParameters &                      m_Parameters;
  itk::MultiThreaderBase *                                  m_Threader;
  const std::function<double(const section_math::Vec3 &)> & m_Function;
  const SurfaceProgress &                                   m_Progress;
  const bool                                                m_Refine;
  const std::size_t                                         m_N0, m_N1, m_N2; // corners per axis
  const std::size_t                                         m_CornerStride[3];
  const std::size_t                                         m_CentreStride[3];
  const std::size_t                                         m_Corners;
  const double                                              m_Zero;     // the value that 0 counts as
  const std::size_t                                         m_WC, m_WZ; // words per row of corners, of centres
  LargeArray<std::uint64_t>                                 m_CornerBits, m_CentreBits;
  std::vector<CrossingLayer>                                m_CornerLayers, m_CentreLayers;
  std::vector<std::vector<std::array<std::uint32_t, 3>>>    m_Triangles; // per axis and layer of faces
};
} // namespace

TriangleMesh
MarchingTetrahedra(const BCCLattice &                                        lattice,
                   const float *                                             values,
                   const MarchingTetrahedraParameters &                      parameters,
                   itk::MultiThreaderBase *                                  threader,
                   const std::function<double(const section_math::Vec3 &)> & function,
                   const SurfaceProgress &                                   progress)
{
  const auto & size = lattice.Size;
  if (size[0] < 2 || size[1] < 2 || size[2] < 2)
  {
    return TriangleMesh();
  }
  return MarchingTetrahedraAlgorithm(lattice, values, parameters, threader, function, progress).Run();
}

TriangleMesh
MarchingTetrahedra(const BCCLattice &                                        lattice,
                   const std::vector<float> &                                values,
                   const MarchingTetrahedraParameters &                      parameters,
                   itk::MultiThreaderBase *                                  threader,
                   const std::function<double(const section_math::Vec3 &)> & function,
                   const SurfaceProgress &                                   progress)
{
  if (values.size() != static_cast<std::size_t>(lattice.NumberOfCorners()) + lattice.NumberOfCentres())
  {
    itkGenericExceptionMacro("MarchingTetrahedra: " << values.size() << " values for a lattice of "
                                                    << lattice.NumberOfCorners() + lattice.NumberOfCentres()
                                                    << " points");
  }
  return MarchingTetrahedra(lattice, values.data(), parameters, threader, function, progress);
}

} // namespace dgi
