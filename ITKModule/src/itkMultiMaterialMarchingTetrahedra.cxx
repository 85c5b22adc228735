/*=========================================================================
 *  DiscGuidedInterpolation: region-correspondence shape-based interpolation.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#include "itkMultiMaterialMarchingTetrahedra.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <unordered_map>

namespace dgi
{
namespace
{
using marching_detail::ForEachJob;
using marching_detail::ForEachJobReporting;
using marching_detail::ThreadCount;
using section_math::Vec3;

/** The crossings of the edges owned by the points of one layer (corners or centres) whose
 * materials differ (the edges a point owns: see CrossingLayer). Points in id order. */
struct MaterialCrossingLayer
{
  std::vector<std::uint32_t>         Point; // lattice ids, increasing
  std::vector<std::uint32_t>         Row;   // per row j of the layer, its first entry in Point; then the end
  std::vector<std::uint16_t>         Mask;  // crossing edges of each
  std::vector<std::uint32_t>         First; // its first crossing (layer-local, then global)
  std::vector<std::array<double, 3>> Points;
  std::vector<std::uint32_t>         Owners;
};

/** A vertex of a triangle before numbering: a crossing (global id), a face point or an inner
 * point (indices into the job's lists). */
enum : std::uint64_t
{
  CrossingRef = 0,
  FaceRef = 1ull << 62,
  CellRef = 2ull << 62,
  RefKind = 3ull << 62
};

struct PendingTriangle
{
  std::uint64_t V[3];
  std::uint32_t Tag; // material inside << 16 | material outside (normal from inside to outside)
};

/** A face holding three materials: its lattice points (sorted) and its three crossings. */
struct FaceRecord
{
  std::array<std::uint32_t, 3> Key;
  std::array<std::uint32_t, 3> Crossings;
};

/** The inner point of a tetrahedron with three or four materials: its face points (job-local
 * indices) and its four lattice points. */
struct CellRecord
{
  std::array<std::uint32_t, 4> Faces;
  std::uint32_t                NumberOfFaces;
  std::array<std::uint32_t, 4> Points;
};

struct FaceKeyHash
{
  std::size_t
  operator()(const std::array<std::uint32_t, 3> & k) const
  {
    std::uint64_t h = k[0];
    h = h * 0x9E3779B97F4A7C15ull + k[1];
    h = h * 0x9E3779B97F4A7C15ull + k[2];
    return static_cast<std::size_t>(h ^ (h >> 29));
  }
};

/** The state and passes of MultiMaterialMarchingTetrahedra:
 * FindCrossings: materials and values -> per layer of points, the crossings of its edges.
 * NumberCrossings: the layers' crossings -> global ids.
 * MakeTriangles: per layer of cells, the tetrahedra's triangles with their vertices as refs.
 * Assemble: the refs numbered (crossings, then face points and inner points in job order).
 * Regularise, then Split: one mesh per label. */
class MultiMaterialAlgorithm
{
public:
  MultiMaterialAlgorithm(const BCCLattice &                   lattice,
                         const std::uint16_t *                materials,
                         const float *                        values,
                         std::size_t                          numberOfLabels,
                         const MaterialFunction &             function,
                         const MarchingTetrahedraParameters & parameters,
                         itk::MultiThreaderBase *             threader,
                         const SurfaceProgress &              progress)
    : m_Lattice(lattice)
    , m_Materials(materials)
    , m_Values(values)
    , m_Labels(numberOfLabels)
    , m_Function(function)
    , m_Parameters(parameters)
    , m_Threader(threader)
    , m_Progress(progress)
    , m_N{ lattice.Size[0], lattice.Size[1], lattice.Size[2] }
    , m_Zero(1e-4 * lattice.Spacing)
  {}

  std::vector<TriangleMesh>
  Run()
  {
    this->ClassifyRows();
    this->FindCrossings(0.0, 0.35);
    this->NumberCrossings();
    this->MakeTriangles(0.35, 0.5);
    TriangleMesh               mesh;
    std::vector<std::uint32_t> owner, tags;
    std::vector<char>          junction;
    this->Assemble(mesh, owner, tags, junction);
    this->Report(0.55);
    if (m_Parameters.Regularise)
    {
      marching_detail::Regulariser(mesh,
                                   owner,
                                   m_Lattice,
                                   m_Parameters.MaximumNormalChangeDegrees,
                                   1e-6 * m_Lattice.Spacing * m_Lattice.Spacing,
                                   m_Threader,
                                   &junction,
                                   &tags)
        .Run(m_Progress ? SurfaceProgress([this](double f) { m_Progress(0.55 + 0.4 * f); }) : SurfaceProgress());
    }
    std::vector<std::uint32_t>().swap(owner);
    std::vector<char>().swap(junction);
    auto meshes = this->Split(mesh, tags);
    this->Report(1.0);
    return meshes;
  }

private:
  void
  Report(double f) const
  {
    if (m_Progress)
    {
      m_Progress(f);
    }
  }

  /** The value of a lattice point for the crossings with the outside; 0 counts as just inside. */
  double
  Value(std::uint32_t id) const
  {
    const double x = static_cast<double>(m_Values[id]);
    return x == 0.0 ? m_Zero : x;
  }

  /** Pass 0: the material of every row of corners and of centres that holds only one (Mixed
   * where it holds several), so that the passes below pass over the rows where nothing changes. */
  void
  ClassifyRows()
  {
    const std::size_t n0 = m_N[0], n1 = m_N[1], n2 = m_N[2];
    m_CornerRows.assign(n1 * n2, 0);
    m_CentreRows.assign((n1 - 1) * (n2 - 1), 0);
    ForEachJob(m_Threader, 2 * n2 - 1, [&](std::size_t job) {
      const bool        centre = job >= n2;
      const std::size_t k = centre ? job - n2 : job;
      const std::size_t ni = centre ? n0 - 1 : n0, nj = centre ? n1 - 1 : n1;
      for (std::size_t j = 0; j < nj; ++j)
      {
        const std::uint16_t * row = m_Materials + (centre ? m_Lattice.CentreId(0, j, k) : m_Lattice.CornerId(0, j, k));
        const std::uint16_t   first = row[0];
        const bool            one = std::all_of(row + 1, row + ni, [first](std::uint16_t m) { return m == first; });
        (centre ? m_CentreRows[j + nj * k] : m_CornerRows[j + nj * k]) = one ? first : MixedRow;
      }
    });
  }

  /** Whether the rows (j, k) .. (j + 1, k + 1) of corners and of centres that exist all hold one
   * and the same material: then no edge of a point of corner row (j, k) or centre row (j, k),
   * and no tetrahedron of cell row (j, k), crosses between materials. */
  bool
  UniformAround(std::size_t j, std::size_t k) const
  {
    const std::size_t   n1 = m_N[1], n2 = m_N[2];
    const std::uint32_t m = m_CornerRows[j + n1 * k];
    if (m == MixedRow)
    {
      return false;
    }
    for (std::size_t b = 0; b < 2; ++b)
    {
      for (std::size_t a = 0; a < 2; ++a)
      {
        if (j + a < n1 && k + b < n2 && m_CornerRows[j + a + n1 * (k + b)] != m)
        {
          return false;
        }
        if (j + a + 1 < n1 && k + b + 1 < n2 && m_CentreRows[j + a + (n1 - 1) * (k + b)] != m)
        {
          return false;
        }
      }
    }
    return true;
  }

  /** Pass 1: per layer of corners (jobs 0 .. n2-1) and centres (n2 .. 2 n2-2), the crossings of
   * the edges its points own (corner: +x, +y, +z corners; centre: +x, +y, +z centres, then the
   * eight corners of its cell, edge 3 + a + 2b + 4c for corner (i + a, j + b, k + c)). */
  void
  FindCrossings(double from, double to)
  {
    const std::size_t n2 = m_N[2];
    m_Layers.resize(2 * n2 - 1);
    ForEachJobReporting(
      m_Threader,
      2 * n2 - 1,
      [this, n2](std::size_t job) {
        const bool              centre = job >= n2;
        const std::size_t       k = centre ? job - n2 : job;
        const std::size_t       ni = centre ? m_N[0] - 1 : m_N[0], nj = centre ? m_N[1] - 1 : m_N[1];
        const std::size_t       nk = centre ? m_N[2] - 1 : m_N[2];
        MaterialCrossingLayer & layer = m_Layers[job];
        DifferenceCache         cache;
        layer.Row.resize(nj + 1);
        for (std::size_t j = 0; j < nj; ++j)
        {
          layer.Row[j] = static_cast<std::uint32_t>(layer.Point.size());
          if (this->UniformAround(j, k))
          {
            continue;
          }
          for (std::size_t i = 0; i < ni; ++i)
          {
            const std::uint32_t p = centre ? m_Lattice.CentreId(i, j, k) : m_Lattice.CornerId(i, j, k);
            const std::uint16_t mp = m_Materials[p];
            std::uint32_t       q[11];
            std::uint16_t       mask = 0;
            const std::size_t   at[3] = { i, j, k }, n[3] = { ni, nj, nk };
            for (unsigned int d = 0; d < 3; ++d)
            {
              if (at[d] + 1 < n[d])
              {
                const std::size_t s[3] = { i + (d == 0), j + (d == 1), k + (d == 2) };
                q[d] = centre ? m_Lattice.CentreId(s[0], s[1], s[2]) : m_Lattice.CornerId(s[0], s[1], s[2]);
                mask |= static_cast<std::uint16_t>((m_Materials[q[d]] != mp) << d);
              }
            }
            if (centre)
            {
              for (unsigned int e = 0; e < 8; ++e)
              {
                q[3 + e] = m_Lattice.CornerId(i + (e & 1u), j + ((e >> 1) & 1u), k + ((e >> 2) & 1u));
                mask |= static_cast<std::uint16_t>((m_Materials[q[3 + e]] != mp) << (3 + e));
              }
            }
            if (mask == 0)
            {
              continue;
            }
            layer.Point.push_back(p);
            layer.Mask.push_back(mask);
            layer.First.push_back(static_cast<std::uint32_t>(layer.Points.size()));
            for (unsigned int e = 0; e < 11; ++e)
            {
              if (mask & (1u << e))
              {
                this->PlaceCrossing(layer, p, q[e], cache);
              }
            }
          }
        }
        layer.Row[nj] = static_cast<std::uint32_t>(layer.Point.size());
      },
      m_Progress,
      from,
      to);
  }

  /** D_a - D_b at lattice points, for a < b, by (point, a, b): a point next to another label
   * ends several edges between the two, owned by one layer's points. */
  using DifferenceCache = std::unordered_map<std::uint64_t, double>;

  /** m_Function(x of lattice point p, a, b) for two labels, through the cache (D_b - D_a is the
   * negated D_a - D_b, exactly). */
  double
  LatticeDifference(std::uint32_t p, const Vec3 & x, std::uint32_t a, std::uint32_t b, DifferenceCache & cache) const
  {
    const std::uint64_t key = (static_cast<std::uint64_t>(p) << 32) | (std::min(a, b) << 16) | std::max(a, b);
    const auto          entry = cache.try_emplace(key, 0.0);
    if (entry.second)
    {
      entry.first->second = m_Function(x, std::min(a, b), std::max(a, b));
    }
    return a < b ? entry.first->second : -entry.first->second;
  }

  /** The crossing of the edge (p, q), whose materials differ, with the nearer point as owner. */
  void
  PlaceCrossing(MaterialCrossingLayer & layer, std::uint32_t p, std::uint32_t q, DifferenceCache & cache) const
  {
    const std::uint16_t mp = m_Materials[p], mq = m_Materials[q];
    // `in` holds label a, `out` the other material b (0: outside).
    const bool          pIn = mp != 0;
    const std::uint32_t in = pIn ? p : q, out = pIn ? q : p;
    const std::uint32_t a = pIn ? mp : mq, b = pIn ? mq : mp;
    const Vec3          xi = m_Lattice.PointPosition(in), xo = m_Lattice.PointPosition(out);
    double              vi, vo;
    if (b == 0)
    {
      vi = this->Value(in);
      vo = static_cast<double>(m_Values[out]);
    }
    else
    {
      vi = this->LatticeDifference(in, xi, a, b, cache);
      vo = this->LatticeDifference(out, xo, a, b, cache);
    }
    // The points' materials say which side each is on; values that disagree by a rounding (or a
    // tie) are moved just to their side.
    vi = std::max(vi, m_Zero);
    vo = std::min(vo, -m_Zero);
    double t = vi / (vi - vo);
    if (m_Parameters.RefineCrossings && m_Function)
    {
      const double f = m_Function(Lerp(xi, xo, t), a, b);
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
    const Vec3 x = Lerp(xi, xo, t);
    layer.Points.push_back({ x[0], x[1], x[2] });
    layer.Owners.push_back(t < 0.5 ? in : out);
  }

  static Vec3
  Lerp(const Vec3 & a, const Vec3 & b, double t)
  {
    return section_math::MakeVec3(a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]), a[2] + t * (b[2] - a[2]));
  }

  /** Pass 2: the layers' crossings numbered layer after layer; the points and owners gathered. */
  void
  NumberCrossings()
  {
    std::size_t total = 0;
    for (auto & layer : m_Layers)
    {
      for (auto & f : layer.First)
      {
        f += static_cast<std::uint32_t>(total);
      }
      total += layer.Points.size();
      if (total >= (std::uint64_t{ 1 } << 31))
      {
        itkGenericExceptionMacro("The surfaces have more than 2^31 vertices; raise the surface spacing.");
      }
    }
    m_Points.reserve(total);
    m_Owner.reserve(total);
    for (auto & layer : m_Layers)
    {
      m_Points.insert(m_Points.end(), layer.Points.begin(), layer.Points.end());
      m_Owner.insert(m_Owner.end(), layer.Owners.begin(), layer.Owners.end());
      std::vector<std::array<double, 3>>().swap(layer.Points);
      std::vector<std::uint32_t>().swap(layer.Owners);
    }
  }

  /** The global id of the crossing of edge (p, q), whose materials differ; a and b their
   * lattice indices. */
  std::uint32_t
  CrossingOf(std::uint32_t p, const BCCLattice::PointIndex & a, std::uint32_t q, const BCCLattice::PointIndex & b) const
  {
    std::uint32_t          owner;
    unsigned int           edge;
    BCCLattice::PointIndex o;
    if (a.Centre == b.Centre)
    {
      const bool aFirst = p < q;
      owner = aFirst ? p : q;
      o = aFirst ? a : b;
      const BCCLattice::PointIndex & other = aFirst ? b : a;
      edge = other.I != o.I ? 0 : other.J != o.J ? 1 : 2;
    }
    else
    {
      o = a.Centre ? a : b;
      owner = a.Centre ? p : q;
      const BCCLattice::PointIndex & c = a.Centre ? b : a;
      edge = 3 + static_cast<unsigned int>((c.I - o.I) + 2 * (c.J - o.J) + 4 * (c.K - o.K));
    }
    const MaterialCrossingLayer & layer = m_Layers[o.Centre ? m_N[2] + o.K : o.K];
    const auto                    it =
      std::lower_bound(layer.Point.begin() + layer.Row[o.J], layer.Point.begin() + layer.Row[o.J + 1], owner);
    const std::size_t   e = static_cast<std::size_t>(it - layer.Point.begin());
    const std::uint32_t below = static_cast<std::uint32_t>(layer.Mask[e]) & ((1u << edge) - 1u);
    return layer.First[e] + static_cast<std::uint32_t>(__builtin_popcount(below));
  }

  struct Job
  {
    std::vector<PendingTriangle> Triangles;
    std::vector<FaceRecord>      Faces;
    std::vector<CellRecord>      Cells;
  };

  /** Pass 3: per layer of cells k, the tetrahedra of the faces between cell (i, j, k) and the
   * next cell along each axis: cell centres c0, c1 and two consecutive corners of the face. */
  void
  MakeTriangles(double from, double to)
  {
    const std::size_t cells[3] = { m_N[0] - 1, m_N[1] - 1, m_N[2] - 1 };
    m_Jobs.resize(cells[2]);
    ForEachJobReporting(
      m_Threader,
      cells[2],
      [&](std::size_t k) {
        Job & job = m_Jobs[k];
        for (unsigned int axis = 0; axis < 3; ++axis)
        {
          const unsigned int u = (axis + 1) % 3, v = (axis + 2) % 3;
          for (std::size_t j = 0; j < cells[1]; ++j)
          {
            if (this->UniformAround(j, k))
            {
              continue;
            }
            for (std::size_t i = 0; i < cells[0]; ++i)
            {
              std::size_t c1[3] = { i, j, k };
              c1[axis] += 1;
              if (c1[axis] >= cells[axis])
              {
                continue;
              }
              std::uint32_t          ids[6];
              BCCLattice::PointIndex at[6];
              ids[0] = m_Lattice.CentreId(i, j, k);
              at[0] = { true, i, j, k };
              ids[1] = m_Lattice.CentreId(c1[0], c1[1], c1[2]);
              at[1] = { true, c1[0], c1[1], c1[2] };
              for (unsigned int m = 0; m < 4; ++m)
              {
                std::size_t f[3] = { c1[0], c1[1], c1[2] };
                f[u] += (m == 1 || m == 2);
                f[v] += (m >= 2);
                ids[2 + m] = m_Lattice.CornerId(f[0], f[1], f[2]);
                at[2 + m] = { false, f[0], f[1], f[2] };
              }
              const std::uint16_t m0 = m_Materials[ids[0]];
              bool                same = true;
              for (unsigned int q = 1; q < 6; ++q)
              {
                same = same && m_Materials[ids[q]] == m0;
              }
              if (same)
              {
                continue;
              }
              for (unsigned int m = 0; m < 4; ++m)
              {
                const std::uint32_t          tet[4] = { ids[0], ids[1], ids[2 + m], ids[2 + (m + 1) % 4] };
                const BCCLattice::PointIndex tetAt[4] = { at[0], at[1], at[2 + m], at[2 + (m + 1) % 4] };
                this->Tetrahedron(tet, tetAt, job);
              }
            }
          }
        }
      },
      m_Progress,
      from,
      to);
  }

  /** The triangles of one tetrahedron (see MultiMaterialMarchingTetrahedra). */
  void
  Tetrahedron(const std::uint32_t * v, const BCCLattice::PointIndex * at, Job & job) const
  {
    std::uint16_t mat[4];
    for (int q = 0; q < 4; ++q)
    {
      mat[q] = m_Materials[v[q]];
    }
    std::uint16_t distinct[4];
    int           nd = 0;
    for (int q = 0; q < 4; ++q)
    {
      if (std::find(distinct, distinct + nd, mat[q]) == distinct + nd)
      {
        distinct[nd++] = mat[q];
      }
    }
    if (nd < 2)
    {
      return;
    }
    Vec3 pos[4];
    for (int q = 0; q < 4; ++q)
    {
      pos[q] = m_Lattice.PointPosition(at[q]);
    }
    auto mid = [&](int a, int b) { return Lerp(pos[a], pos[b], 0.5); };
    auto crossingOf = [&](int a, int b) { return this->CrossingOf(v[a], at[a], v[b], at[b]); };
    auto crossing = [&](int a, int b) { return CrossingRef | crossingOf(a, b); };
    // Adds triangle (r0, r1, r2) with proxies (p0, p1, p2), r0 the crossing of edge (x, y):
    // oriented so that its normal points from x's material to y's (as proxies: crossings at edge
    // midpoints, face points at face centres, the inner point at the mean of those, where
    // the orientation is not in doubt).
    auto add = [&](std::uint64_t r0,
                   std::uint64_t r1,
                   std::uint64_t r2,
                   const Vec3 &  p0,
                   const Vec3 &  p1,
                   const Vec3 &  p2,
                   int           x,
                   int           y) {
      const Vec3      e1 = p1 - p0, e2 = p2 - p0, d = pos[y] - pos[x];
      const double    n[3] = { e1[1] * e2[2] - e1[2] * e2[1],
                               e1[2] * e2[0] - e1[0] * e2[2],
                               e1[0] * e2[1] - e1[1] * e2[0] };
      const bool      flip = n[0] * d[0] + n[1] * d[1] + n[2] * d[2] < 0.0;
      PendingTriangle t;
      t.V[0] = r0;
      t.V[1] = flip ? r2 : r1;
      t.V[2] = flip ? r1 : r2;
      t.Tag = (static_cast<std::uint32_t>(mat[x]) << 16) | mat[y];
      job.Triangles.push_back(t);
    };
    if (nd == 2)
    {
      int inside[4], outside[4], ni = 0, no = 0;
      for (int q = 0; q < 4; ++q)
      {
        (mat[q] == mat[0] ? inside[ni++] : outside[no++]) = q;
      }
      if (ni == 1 || no == 1)
      {
        const int   lone = ni == 1 ? inside[0] : outside[0];
        const int * others = ni == 1 ? outside : inside;
        add(crossing(lone, others[0]),
            crossing(lone, others[1]),
            crossing(lone, others[2]),
            mid(lone, others[0]),
            mid(lone, others[1]),
            mid(lone, others[2]),
            lone,
            others[0]);
        return;
      }
      const int  a = inside[0], b = inside[1], c = outside[0], d = outside[1];
      const auto ac = crossing(a, c), ad = crossing(a, d), bd = crossing(b, d), bc = crossing(b, c);
      add(ac, ad, bd, mid(a, c), mid(a, d), mid(b, d), a, c);
      add(ac, bd, bc, mid(a, c), mid(b, d), mid(b, c), a, c);
      return;
    }
    // Three or four materials: face points, the inner point, fans.
    static constexpr int faces[4][3] = { { 1, 2, 3 }, { 0, 2, 3 }, { 0, 1, 3 }, { 0, 1, 2 } };
    CellRecord           cell{};
    cell.NumberOfFaces = 0;
    std::uint32_t faceIndex[4];
    Vec3          faceProxy[4];
    Vec3          innerProxy = section_math::MakeVec3(0.0, 0.0, 0.0);
    for (int f = 0; f < 4; ++f)
    {
      const int * fv = faces[f];
      if (mat[fv[0]] != mat[fv[1]] && mat[fv[0]] != mat[fv[2]] && mat[fv[1]] != mat[fv[2]])
      {
        FaceRecord                   record;
        std::array<std::uint32_t, 3> key{ { v[fv[0]], v[fv[1]], v[fv[2]] } };
        std::sort(key.begin(), key.end());
        record.Key = key;
        record.Crossings = { { crossingOf(fv[0], fv[1]), crossingOf(fv[1], fv[2]), crossingOf(fv[0], fv[2]) } };
        faceIndex[f] = static_cast<std::uint32_t>(job.Faces.size());
        job.Faces.push_back(record);
        cell.Faces[cell.NumberOfFaces++] = faceIndex[f];
        faceProxy[f] = (pos[fv[0]] + pos[fv[1]] + pos[fv[2]]) * (1.0 / 3.0);
        innerProxy = innerProxy + faceProxy[f];
      }
    }
    innerProxy = innerProxy * (1.0 / static_cast<double>(cell.NumberOfFaces));
    for (int q = 0; q < 4; ++q)
    {
      cell.Points[q] = v[q];
    }
    const std::uint64_t inner = CellRef | job.Cells.size();
    job.Cells.push_back(cell);
    for (int f = 0; f < 4; ++f)
    {
      const int * fv = faces[f];
      const int   a = fv[0], b = fv[1], c = fv[2];
      if (mat[a] == mat[b] && mat[b] == mat[c])
      {
        continue;
      }
      if (mat[a] != mat[b] && mat[a] != mat[c] && mat[b] != mat[c])
      {
        const std::uint64_t face = FaceRef | faceIndex[f];
        const int           edges[3][2] = { { a, b }, { b, c }, { a, c } };
        for (const auto & e : edges)
        {
          add(crossing(e[0], e[1]), face, inner, mid(e[0], e[1]), faceProxy[f], innerProxy, e[0], e[1]);
        }
        continue;
      }
      // Two materials on the face: the lone point and the segment between its two crossings.
      const int lone = mat[a] == mat[b] ? c : mat[a] == mat[c] ? b : a;
      const int o1 = lone == a ? b : a, o2 = lone == c ? b : c;
      add(crossing(lone, o1), crossing(lone, o2), inner, mid(lone, o1), mid(lone, o2), innerProxy, lone, o1);
    }
  }

  /** Pass 4: the mesh (crossings, then face points and inner points in job order, each face
   * point once), the owners, the triangles' tags and the junction marks. */
  void
  Assemble(TriangleMesh &               mesh,
           std::vector<std::uint32_t> & owner,
           std::vector<std::uint32_t> & tags,
           std::vector<char> &          junction)
  {
    mesh.Points = std::move(m_Points);
    owner = std::move(m_Owner);
    const std::size_t                                                            nCrossings = mesh.Points.size();
    std::unordered_map<std::array<std::uint32_t, 3>, std::uint32_t, FaceKeyHash> faceIds;
    auto nearest = [&](const std::array<double, 3> & x, const std::uint32_t * points, int n) {
      std::uint32_t best = points[0];
      double        bestDistance = std::numeric_limits<double>::max();
      for (int q = 0; q < n; ++q)
      {
        const Vec3   p = m_Lattice.PointPosition(points[q]);
        const double d = (p[0] - x[0]) * (p[0] - x[0]) + (p[1] - x[1]) * (p[1] - x[1]) + (p[2] - x[2]) * (p[2] - x[2]);
        if (d < bestDistance)
        {
          bestDistance = d;
          best = points[q];
        }
      }
      return best;
    };
    // The points, job after job (each face point once): one pass, for the face points' order.
    std::size_t added = 0;
    for (const auto & job : m_Jobs)
    {
      added += job.Faces.size() + job.Cells.size(); // at most
    }
    mesh.Points.reserve(nCrossings + added);
    owner.reserve(nCrossings + added);
    faceIds.reserve(added);
    std::vector<std::vector<std::uint32_t>> faceIdsOfJob(m_Jobs.size()), cellIdsOfJob(m_Jobs.size());
    for (std::size_t jobIndex = 0; jobIndex < m_Jobs.size(); ++jobIndex)
    {
      auto & job = m_Jobs[jobIndex];
      auto & faceGlobal = faceIdsOfJob[jobIndex];
      auto & cellGlobal = cellIdsOfJob[jobIndex];
      faceGlobal.resize(job.Faces.size());
      for (std::size_t f = 0; f < job.Faces.size(); ++f)
      {
        const auto & record = job.Faces[f];
        const auto   found = faceIds.find(record.Key);
        if (found != faceIds.end())
        {
          faceGlobal[f] = found->second;
          continue;
        }
        std::array<double, 3> x{ { 0.0, 0.0, 0.0 } };
        for (const auto c : record.Crossings)
        {
          for (int d = 0; d < 3; ++d)
          {
            x[d] += mesh.Points[c][d] / 3.0;
          }
        }
        const auto id = static_cast<std::uint32_t>(mesh.Points.size());
        faceIds.emplace(record.Key, id);
        faceGlobal[f] = id;
        mesh.Points.push_back(x);
        owner.push_back(nearest(x, record.Key.data(), 3));
      }
      cellGlobal.resize(job.Cells.size());
      for (std::size_t c = 0; c < job.Cells.size(); ++c)
      {
        const auto &          cell = job.Cells[c];
        std::array<double, 3> x{ { 0.0, 0.0, 0.0 } };
        for (std::uint32_t f = 0; f < cell.NumberOfFaces; ++f)
        {
          for (int d = 0; d < 3; ++d)
          {
            x[d] += mesh.Points[faceGlobal[cell.Faces[f]]][d] / static_cast<double>(cell.NumberOfFaces);
          }
        }
        cellGlobal[c] = static_cast<std::uint32_t>(mesh.Points.size());
        mesh.Points.push_back(x);
        owner.push_back(nearest(x, cell.Points.data(), 4));
      }
      std::vector<FaceRecord>().swap(job.Faces);
      std::vector<CellRecord>().swap(job.Cells);
    }
    if (mesh.Points.size() >= (std::uint64_t{ 1 } << 31))
    {
      itkGenericExceptionMacro("The surfaces have more than 2^31 vertices; raise the surface spacing.");
    }
    // The triangles, job after job, in parallel.
    std::vector<std::size_t> firstTriangle(m_Jobs.size() + 1, 0);
    for (std::size_t jobIndex = 0; jobIndex < m_Jobs.size(); ++jobIndex)
    {
      firstTriangle[jobIndex + 1] = firstTriangle[jobIndex] + m_Jobs[jobIndex].Triangles.size();
    }
    mesh.Triangles.resize(firstTriangle.back());
    tags.resize(firstTriangle.back());
    marching_detail::ForEachJob(m_Threader, m_Jobs.size(), [&](std::size_t jobIndex) {
      auto &       job = m_Jobs[jobIndex];
      const auto & faceGlobal = faceIdsOfJob[jobIndex];
      const auto & cellGlobal = cellIdsOfJob[jobIndex];
      std::size_t  at = firstTriangle[jobIndex];
      for (const auto & t : job.Triangles)
      {
        auto & tri = mesh.Triangles[at];
        for (int q = 0; q < 3; ++q)
        {
          const std::uint64_t r = t.V[q], index = r & ~RefKind;
          tri[q] = (r & RefKind) == CrossingRef ? static_cast<std::uint32_t>(index)
                   : (r & RefKind) == FaceRef   ? faceGlobal[index]
                                                : cellGlobal[index];
        }
        tags[at++] = t.Tag;
      }
      std::vector<PendingTriangle>().swap(job.Triangles);
    });
    // A vertex is a junction where its triangles lie on more than one interface (a pair of
    // materials); the face and inner points always are. Whatever the order the triangles are
    // seen in, a crossing's first pair stays, and any other pair marks it.
    constexpr std::uint32_t                 NoPair = std::numeric_limits<std::uint32_t>::max();
    std::vector<std::atomic<std::uint32_t>> pairOf(nCrossings);
    std::vector<std::atomic<char>>          marked(nCrossings);
    const std::size_t                       chunk = 65536;
    marching_detail::ForEachJob(m_Threader, (nCrossings + chunk - 1) / chunk, [&](std::size_t c) {
      for (std::size_t w = c * chunk; w < std::min(nCrossings, (c + 1) * chunk); ++w)
      {
        pairOf[w].store(NoPair, std::memory_order_relaxed);
        marked[w].store(0, std::memory_order_relaxed);
      }
    });
    const std::size_t nTriangles = mesh.Triangles.size();
    marching_detail::ForEachJob(m_Threader, (nTriangles + chunk - 1) / chunk, [&](std::size_t c) {
      for (std::size_t t = c * chunk; t < std::min(nTriangles, (c + 1) * chunk); ++t)
      {
        const std::uint32_t in = tags[t] >> 16, out = tags[t] & 0xFFFFu;
        const std::uint32_t pair = (std::min(in, out) << 16) | std::max(in, out);
        for (const auto w : mesh.Triangles[t])
        {
          if (w < nCrossings)
          {
            std::uint32_t seen = NoPair;
            if (!pairOf[w].compare_exchange_strong(seen, pair, std::memory_order_relaxed) && seen != pair)
            {
              marked[w].store(1, std::memory_order_relaxed);
            }
          }
        }
      }
    });
    junction.assign(mesh.Points.size(), 1);
    marching_detail::ForEachJob(m_Threader, (nCrossings + chunk - 1) / chunk, [&](std::size_t c) {
      for (std::size_t w = c * chunk; w < std::min(nCrossings, (c + 1) * chunk); ++w)
      {
        junction[w] = marked[w].load(std::memory_order_relaxed);
      }
    });
  }

  /** Pass 6: each label's mesh: the triangles with the label inside as they are, those with it
   * outside turned over; its points renumbered in mesh order. */
  std::vector<TriangleMesh>
  Split(const TriangleMesh & mesh, const std::vector<std::uint32_t> & tags) const
  {
    std::vector<std::size_t> count(m_Labels + 2, 0);
    for (const auto tag : tags)
    {
      ++count[(tag >> 16) + 1];
      ++count[(tag & 0xFFFFu) + 1];
    }
    for (std::size_t l = 1; l < count.size(); ++l)
    {
      count[l] += count[l - 1];
    }
    // Per material: its triangles (index, turned over if it is outside).
    std::vector<std::uint32_t> list(count.back());
    std::vector<std::size_t>   fill(count.begin(), count.end() - 1);
    for (std::uint32_t t = 0; t < tags.size(); ++t)
    {
      list[fill[tags[t] >> 16]++] = t << 1;
      list[fill[tags[t] & 0xFFFFu]++] = (t << 1) | 1u;
    }
    // The labels are dealt to one job per thread, each with a point table as large as the
    // mesh's: a label's points are found, sorted (mesh order) and renumbered through it.
    std::vector<TriangleMesh> meshes(m_Labels);
    const std::size_t         threads = ThreadCount(m_Threader);
    std::atomic<std::size_t>  next{ 0 };
    constexpr std::uint32_t   None = std::numeric_limits<std::uint32_t>::max();
    ForEachJob(m_Threader, std::min(threads, m_Labels), [&](std::size_t) {
      std::vector<std::uint32_t> local(mesh.Points.size(), None);
      std::vector<std::uint32_t> used;
      for (std::size_t l = next++; l < m_Labels; l = next++)
      {
        const std::size_t begin = count[l + 1], end = count[l + 2];
        used.clear();
        for (std::size_t e = begin; e < end; ++e)
        {
          for (const auto w : mesh.Triangles[list[e] >> 1])
          {
            if (local[w] == None)
            {
              local[w] = 0;
              used.push_back(w);
            }
          }
        }
        std::sort(used.begin(), used.end());
        TriangleMesh & out = meshes[l];
        out.Points.resize(used.size());
        for (std::size_t q = 0; q < used.size(); ++q)
        {
          out.Points[q] = mesh.Points[used[q]];
          local[used[q]] = static_cast<std::uint32_t>(q);
        }
        out.Triangles.resize(end - begin);
        for (std::size_t e = begin; e < end; ++e)
        {
          const auto & tri = mesh.Triangles[list[e] >> 1];
          auto &       o = out.Triangles[e - begin];
          o = { local[tri[0]], local[tri[1]], local[tri[2]] };
          if (list[e] & 1u)
          {
            std::swap(o[1], o[2]);
          }
        }
        for (const auto w : used)
        {
          local[w] = None;
        }
      }
    });
    return meshes;
  }

  const BCCLattice &                   m_Lattice;
  const std::uint16_t *                m_Materials;
  const float *                        m_Values;
  const std::size_t                    m_Labels;
  const MaterialFunction &             m_Function;
  const MarchingTetrahedraParameters & m_Parameters;
  itk::MultiThreaderBase *             m_Threader;
  const SurfaceProgress &              m_Progress;
  const std::size_t                    m_N[3];
  const double                         m_Zero;
  static constexpr std::uint32_t       MixedRow = 0x10000;
  std::vector<std::uint32_t>           m_CornerRows, m_CentreRows; // ClassifyRows
  std::vector<MaterialCrossingLayer>   m_Layers;
  std::vector<std::array<double, 3>>   m_Points;
  std::vector<std::uint32_t>           m_Owner;
  std::vector<Job>                     m_Jobs;
};
} // namespace

std::vector<TriangleMesh>
MultiMaterialMarchingTetrahedra(const BCCLattice &                   lattice,
                                const std::uint16_t *                materials,
                                const float *                        values,
                                std::size_t                          numberOfLabels,
                                const MaterialFunction &             function,
                                const MarchingTetrahedraParameters & parameters,
                                itk::MultiThreaderBase *             threader,
                                const SurfaceProgress &              progress)
{
  if (numberOfLabels >= 0xFFFFu)
  {
    itkGenericExceptionMacro("MultiMaterialMarchingTetrahedra: " << numberOfLabels
                                                                 << " labels; at most 65534 fit its materials.");
  }
  const auto & size = lattice.Size;
  if (size[0] < 2 || size[1] < 2 || size[2] < 2)
  {
    return std::vector<TriangleMesh>(numberOfLabels);
  }
  return MultiMaterialAlgorithm(lattice, materials, values, numberOfLabels, function, parameters, threader, progress)
    .Run();
}

} // namespace dgi
