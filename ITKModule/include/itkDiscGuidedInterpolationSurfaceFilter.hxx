/*=========================================================================
 *  DiscGuidedInterpolation: region-correspondence shape-based interpolation.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkDiscGuidedInterpolationSurfaceFilter_hxx
#define itkDiscGuidedInterpolationSurfaceFilter_hxx

#include "itkDiscGuidedInterpolationSurfaceFilter.h"

#include "itkGridSampler.h"
#include "itkLargeArray.h"
#include "itkMultiThreaderBase.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <sstream>

namespace itk
{

template <typename TLabelImage>
DiscGuidedInterpolationSurfaceFilter<TLabelImage>::DiscGuidedInterpolationSurfaceFilter()
{
  this->SetNumberOfRequiredInputs(1);
  this->AddRequiredInputName("Distance");
  this->SetNumberOfRequiredOutputs(1);
  this->SetNthOutput(0, this->MakeOutput(0));
}

template <typename TLabelImage>
DataObject::Pointer
DiscGuidedInterpolationSurfaceFilter<TLabelImage>::MakeOutput(DataObjectPointerArraySizeType)
{
  return MeshListObjectType::New().GetPointer();
}

template <typename TLabelImage>
void
DiscGuidedInterpolationSurfaceFilter<TLabelImage>::VerifyPreconditions() ITKv5_CONST
{
  Superclass::VerifyPreconditions();
  if (!(m_SurfaceSpacing <= 0.0 || std::isfinite(m_SurfaceSpacing)))
  {
    itkExceptionMacro("Surface spacing must be finite; got " << m_SurfaceSpacing << ".");
  }
}

template <typename TLabelImage>
void
DiscGuidedInterpolationSurfaceFilter<TLabelImage>::GenerateInputRequestedRegion()
{
  Superclass::GenerateInputRequestedRegion();
  if (auto * map = const_cast<LabelImageType *>(this->GetInput()))
  {
    map->SetRequestedRegionToLargestPossibleRegion();
  }
}

template <typename TLabelImage>
void
DiscGuidedInterpolationSurfaceFilter<TLabelImage>::GenerateData()
{
  const DistanceType * distance = this->GetDistance();
  if (distance->IsEmpty())
  {
    itkExceptionMacro("The interpolated distance is empty: run the interpolation filter with KeepDistanceFunction "
                      "on, and give its GetDistanceOutput().");
  }
  this->GetMultiThreader()->SetNumberOfWorkUnits(this->GetNumberOfWorkUnits());
  m_Labels = distance->GetLabels();
  MeshListType meshes;
  m_EstimatedMemory = 0;
  m_MemoryEstimate = {};
  m_SurfaceEvaluatedPoints = 0;
  m_SurfaceLatticePoints = 0;
  const Frame       frame = this->MakeFrame();
  const std::size_t nLabels = m_Labels.size();
  if (this->GenerateSharedSurfaces(frame, meshes))
  {
    this->GetOutput()->Set(std::move(meshes));
    return;
  }
  for (std::size_t l = 0; l < nLabels; ++l)
  {
    LabelLattice labelLattice;
    if (!this->MakeLabelLattice(frame, l, labelLattice))
    {
      meshes.emplace_back(); // the label is on no section: no surface
      continue;
    }
    // For speed (SparseSurfaceSampling): the surface of a label lies where its dense label
    // map has a boundary. The output grid is cut into blocks of `block` voxels; blocks holding
    // or touching a boundary of the label, and their neighbours, are "evaluated"; a lattice
    // point in any other block takes the block's side (inside or outside) without evaluating
    // the distance. The neighbours that touch no boundary form a ring around the evaluated
    // band: every lattice point there is evaluated and must come out on its block's side, or
    // the label is sampled everywhere after all. With that check, every lattice edge whose
    // ends lie on different sides has both ends evaluated, so the mesh is the one that
    // sampling everywhere gives. The lattice then needs to cover only the evaluated blocks.
    const Blocks       blocks = this->BlockStates(frame, labelLattice, l);
    const LabelLattice whole = labelLattice;
    if (m_SparseSurfaceSampling)
    {
      this->CropToEvaluatedBlocks(frame, blocks, labelLattice);
    }
    this->CheckLatticeMemory(frame, labelLattice, l, meshes);
    dgi::LargeArray<float> values(labelLattice.Lattice.NumberOfCorners() +
                                  labelLattice.Lattice.NumberOfCentres()); // every point written below
    std::size_t            evaluated = 0;
    const float            first = static_cast<float>(l) / static_cast<float>(nLabels);
    const float            sampled = (static_cast<float>(l) + 0.6f) / static_cast<float>(nLabels);
    if (!this->SampleLattice(
          frame, labelLattice, blocks, l, !m_SparseSurfaceSampling, values.data(), evaluated, first, sampled))
    {
      // Progress stays where it is (it never goes back) while the label is sampled everywhere.
      labelLattice = whole;
      this->CheckLatticeMemory(frame, labelLattice, l, meshes);
      values = dgi::LargeArray<float>(labelLattice.Lattice.NumberOfCorners() + labelLattice.Lattice.NumberOfCentres());
      this->SampleLattice(frame, labelLattice, blocks, l, true, values.data(), evaluated, sampled, sampled);
    }
    const dgi::BCCLattice & lattice = labelLattice.Lattice;
    m_SurfaceEvaluatedPoints += evaluated;
    m_SurfaceLatticePoints += values.size();
    // The function the lattice samples, for the crossings' refinement: the label's distance
    // capped by the signed distance to the grid's box (as StoreRow).
    const auto function = [&](const dgi::section_math::Vec3 & x) {
      const dgi::section_math::Vec3 r = x - frame.Origin;
      const double                  u[3] = { r * frame.Axes[0], r * frame.Axes[1], r * frame.Axes[2] };
      return std::min(distance->SurfaceDistance(x, l), this->BoxDistance(frame, u));
    };
    // The mesh's passes report the rest of the label's share, and stop on an abort.
    const dgi::SurfaceProgress progress = [this, l, nLabels](double f) {
      this->UpdateProgress((static_cast<float>(l) + 0.6f + 0.4f * static_cast<float>(f)) / static_cast<float>(nLabels));
      dgi::ThrowIfAborted(this);
    };
    meshes.push_back(dgi::MarchingTetrahedra(
      lattice, values.data(), m_SurfaceParameters, this->GetMultiThreader(), function, progress));
    this->UpdateProgress(static_cast<float>(l + 1) / static_cast<float>(nLabels));
  }
  this->GetOutput()->Set(std::move(meshes));
}

template <typename TLabelImage>
auto
DiscGuidedInterpolationSurfaceFilter<TLabelImage>::MakeFrame() const -> Frame
{
  // The lattice's axes are the label map's grid axes, from its first voxel.
  const LabelImageType *             map = this->GetInput();
  const auto &                       direction = map->GetDirection();
  typename LabelImageType::PointType origin;
  map->TransformIndexToPhysicalPoint(map->GetLargestPossibleRegion().GetIndex(), origin);
  Frame frame;
  for (unsigned int d = 0; d < 3; ++d)
  {
    frame.Spacing[d] = map->GetSpacing()[d];
    frame.Size[d] = map->GetLargestPossibleRegion().GetSize()[d];
  }
  const auto & spacing = frame.Spacing;
  frame.Cell = m_SurfaceSpacing > 0.0 ? m_SurfaceSpacing : std::min({ spacing[0], spacing[1], spacing[2] });
  for (unsigned int r = 0; r < 3; ++r)
  {
    frame.Origin[r] = origin[r];
    for (unsigned int d = 0; d < 3; ++d)
    {
      frame.Axes[d][r] = direction[r][d];
    }
  }
  for (const auto * interpolator : this->GetDistance()->GetSequences())
  {
    frame.Reach = std::max(frame.Reach, interpolator->GetReach());
    frame.Cap = std::max(frame.Cap, interpolator->GetCap());
    for (const auto & pose : interpolator->GetSequence().GetPoses())
    {
      frame.Pixel = std::max({ frame.Pixel, pose.Spacing[0], pose.Spacing[1] });
    }
  }
  return frame;
}

template <typename TLabelImage>
bool
DiscGuidedInterpolationSurfaceFilter<TLabelImage>::MakeLabelLattice(const Frame &  frame,
                                                                    std::size_t    l,
                                                                    LabelLattice & result) const
{
  // The label's sections and their neighbours grown by the largest correspondence, the pixels
  // and the caps beyond the end sections, within the label map's box.
  Vec3 & lo = result.Lo;
  Vec3 & hi = result.Hi;
  lo.Fill(std::numeric_limits<double>::max());
  hi.Fill(std::numeric_limits<double>::lowest());
  bool any = false;
  for (const auto * interpolator : this->GetDistance()->GetSequences())
  {
    for (std::size_t label = l == AllLabels ? 0 : l; label < (l == AllLabels ? m_Labels.size() : l + 1); ++label)
    {
      any = interpolator->GrowLabelBox(label, frame.Origin, frame.Axes, lo, hi) || any;
    }
  }
  if (!any)
  {
    return false;
  }
  const double h = frame.Cell;
  const auto & spacing = frame.Spacing;
  const auto & size = frame.Size;
  for (unsigned int d = 0; d < 3; ++d)
  {
    const double margin = frame.Reach + 0.5 * frame.Pixel + frame.Cap + 3.0 * h;
    lo[d] = std::max(lo[d] - margin, -0.5 * spacing[d] - 3.0 * h);
    hi[d] = std::min(hi[d] + margin, (static_cast<double>(size[d]) - 0.5) * spacing[d] + 3.0 * h);
    if (!(hi[d] > lo[d]))
    {
      hi[d] = lo[d];
    }
  }
  // The label's lattice starts at lo; a smaller box of it (CropToEvaluatedBlocks) keeps its
  // points.
  result.Start = lo;
  result.Lattice.First = { { 0, 0, 0 } };
  this->SetLatticeBox(frame, result);
  return true;
}

template <typename TLabelImage>
void
DiscGuidedInterpolationSurfaceFilter<TLabelImage>::SetLatticeBox(const Frame & frame, LabelLattice & result) const
{
  // The lattice's points from Lo (moved down to one of the label's lattice points) to Hi. Along
  // the third axis the box starts at a multiple of two of the regulariser's slabs (it merges the
  // even slabs first, then the odd ones), so that a smaller box of the label gives the same mesh.
  const double      h = frame.Cell;
  dgi::BCCLattice & lattice = result.Lattice;
  lattice.Spacing = h;
  lattice.Axes = frame.Axes;
  for (unsigned int d = 0; d < 3; ++d)
  {
    const std::size_t step = d == 2 ? 2 * dgi::marching_detail::Regulariser::SlabLayers : 1;
    lattice.First[d] =
      step * static_cast<std::size_t>(std::floor(std::max(0.0, result.Lo[d] - result.Start[d]) / (h * step)));
    result.Lo[d] = result.Coordinate(d, 0.0);
    result.Hi[d] = std::max(result.Hi[d], result.Lo[d]);
    lattice.Size[d] = static_cast<std::size_t>(std::ceil((result.Hi[d] - result.Lo[d]) / h)) + 1;
  }
  for (unsigned int r = 0; r < 3; ++r)
  {
    lattice.Origin[r] = frame.Origin[r] + result.Start[0] * frame.Axes[0][r] + result.Start[1] * frame.Axes[1][r] +
                        result.Start[2] * frame.Axes[2][r];
  }
}

template <typename TLabelImage>
void
DiscGuidedInterpolationSurfaceFilter<TLabelImage>::CropToEvaluatedBlocks(const Frame &  frame,
                                                                         const Blocks & blocks,
                                                                         LabelLattice & result) const
{
  // The box of the blocks that are evaluated (near or ring), grown by 3 cells: beyond them every
  // point takes an outside block's side, and the lattice's border, forced outside, lies there.
  std::array<std::size_t, 3> first{ { blocks.Count[0], blocks.Count[1], blocks.Count[2] } }, last{ { 0, 0, 0 } };
  bool                       any = false;
  for (std::size_t z = blocks.From[2]; z < blocks.To[2]; ++z)
  {
    for (std::size_t y = blocks.From[1]; y < blocks.To[1]; ++y)
    {
      for (std::size_t x = blocks.From[0]; x < blocks.To[0]; ++x)
      {
        if (blocks.State[x + blocks.Count[0] * (y + blocks.Count[1] * z)] >= 2)
        {
          const std::size_t at[3] = { x, y, z };
          for (unsigned int d = 0; d < 3; ++d)
          {
            first[d] = std::min(first[d], at[d]);
            last[d] = std::max(last[d], at[d]);
          }
          any = true;
        }
      }
    }
  }
  if (!any)
  {
    return;
  }
  const double h = frame.Cell;
  for (unsigned int d = 0; d < 3; ++d)
  {
    const double sp = frame.Spacing[d];
    const double from = (static_cast<double>(first[d] * blocks.Size[d]) - 0.5) * sp - 3.0 * h;
    const double to =
      (static_cast<double>(std::min(frame.Size[d], (last[d] + 1) * blocks.Size[d])) - 0.5) * sp + 3.0 * h;
    result.Lo[d] = std::max(result.Lo[d], from);
    result.Hi[d] = std::max(result.Lo[d], std::min(result.Hi[d], to));
  }
  this->SetLatticeBox(frame, result);
}

template <typename TLabelImage>
void
DiscGuidedInterpolationSurfaceFilter<TLabelImage>::CheckLatticeMemory(const Frame &        frame,
                                                                      const LabelLattice & labelLattice,
                                                                      std::size_t          l,
                                                                      const MeshListType & meshes)
{
  const dgi::BCCLattice & lattice = labelLattice.Lattice;
  const double            h = frame.Cell;
  // Lattice point ids are 32-bit, and each point holds a float: refuse what cannot be held.
  const double points = 2.0 * static_cast<double>(lattice.Size[0]) * static_cast<double>(lattice.Size[1]) *
                        static_cast<double>(lattice.Size[2]);
  if (points > 1.5e9)
  {
    itkExceptionMacro("The surface lattice would have " << points << " points (cell " << h
                                                        << " mm); raise the surface spacing.");
  }
  // The lattice's values, and the mesh: crossings (position, owner, crossing-table entry,
  // triangles, the regulariser's incidence lists, with the vectors' growth: at most about
  // 300 bytes each; the sides' bit rows and block states are a few percent more) of a
  // surface no larger than the lattice box's, about 3 per cell face of it; the meshes of
  // the labels before it; and the interpolation the distance holds.
  const double a = static_cast<double>(lattice.Size[0]), b = static_cast<double>(lattice.Size[1]),
               c = static_cast<double>(lattice.Size[2]);
  const double lattice_bytes = (l == AllLabels ? 6.0 : 4.0) * points; // a float, and a material
  const double mesh_bytes = 300.0 * 3.0 * 2.0 * (a * b + b * c + c * a);
  double       held = 0.0;
  for (const auto & mesh : meshes)
  {
    held += 24.0 * static_cast<double>(mesh.Points.capacity()) + 12.0 * static_cast<double>(mesh.Triangles.capacity());
  }
  const double       run = this->GetDistance()->GetRunBytes();
  std::ostringstream lattice_name;
  if (l == AllLabels)
  {
    lattice_name << "the surface lattice of all " << m_Labels.size() << " labels";
  }
  else
  {
    lattice_name << "the surface lattice of label "
                 << static_cast<typename NumericTraits<LabelType>::PrintType>(m_Labels[l]);
  }
  lattice_name << " (" << lattice.Size[0] << " x " << lattice.Size[1] << " x " << lattice.Size[2] << " cells of " << h
               << " mm)";
  MemoryEstimate estimate;
  estimate.Bytes = run + 1.1 * (lattice_bytes + mesh_bytes + held);
  estimate.Parts = { { "the interpolation", run },
                     { lattice_name.str(), lattice_bytes },
                     { "its mesh", mesh_bytes + held } };
  interpolation_detail::CheckMemoryBudget(estimate, m_MemoryBudget, m_EstimatedMemory, m_MemoryEstimate);
}

template <typename TLabelImage>
auto
DiscGuidedInterpolationSurfaceFilter<TLabelImage>::BlockGrid(const Frame &        frame,
                                                             const LabelLattice & labelLattice) const -> Blocks
{
  Blocks                       result;
  std::array<std::size_t, 3> & block = result.Size;
  std::array<std::size_t, 3> & blocks = result.Count;
  const auto &                 spacing = frame.Spacing;
  const auto &                 size = frame.Size;
  const double                 h = frame.Cell;
  for (unsigned int d = 0; d < 3; ++d)
  {
    block[d] = std::max<std::size_t>(2, static_cast<std::size_t>(std::ceil(h / spacing[d])) + 1);
    blocks[d] = (size[d] + block[d] - 1) / block[d];
    // The blocks of the label's lattice box and two more on each side (the near blocks and
    // their neighbours below need them); the others are outside.
    const std::size_t from = frame.VoxelOf(labelLattice.Lo[d], d) / block[d];
    const std::size_t to = frame.VoxelOf(labelLattice.Hi[d], d) / block[d] + 1;
    result.From[d] = from > 2 ? from - 2 : 0;
    result.To[d] = std::min(blocks[d], to + 2);
  }
  return result;
}

template <typename TLabelImage>
auto
DiscGuidedInterpolationSurfaceFilter<TLabelImage>::BlockStates(const Frame &        frame,
                                                               const LabelLattice & labelLattice,
                                                               std::size_t          l) -> Blocks
{
  Blocks                             result = this->BlockGrid(frame, labelLattice);
  const std::array<std::size_t, 3> & block = result.Size;
  const std::array<std::size_t, 3> & blocks = result.Count;
  const auto &                       size = frame.Size;
  // Block states: 0 outside, 1 inside, 2 both; then as below.
  std::vector<std::uint8_t> & state = result.State;
  const LabelType             label = m_Labels[l];
  if (!m_SparseSurfaceSampling)
  {
    return result;
  }
  const auto & from = result.From;
  const auto & to = result.To;
  state.assign(blocks[0] * blocks[1] * blocks[2], 0);
  const LabelType * map = this->GetInput()->GetBufferPointer();
  this->GetMultiThreader()->ParallelizeArray(
    from[2],
    to[2],
    [&](SizeValueType bz) {
      std::vector<std::uint8_t> seen(blocks[0] * blocks[1], 0); // bit 0: outside voxel, bit 1: inside
      for (std::size_t z = bz * block[2]; z < std::min(size[2], (bz + 1) * block[2]); ++z)
      {
        for (std::size_t y = from[1] * block[1]; y < std::min(size[1], to[1] * block[1]); ++y)
        {
          const LabelType * row = map + size[0] * (y + size[1] * z);
          std::uint8_t *    seenRow = seen.data() + blocks[0] * (y / block[1]);
          for (std::size_t bx = from[0], x = from[0] * block[0]; bx < to[0]; ++bx)
          {
            std::uint8_t seenHere = 0;
            for (const std::size_t end = std::min(size[0], x + block[0]); x < end; ++x)
            {
              seenHere |= row[x] == label ? 2 : 1;
            }
            seenRow[bx] |= seenHere;
          }
        }
      }
      for (std::size_t by = from[1]; by < to[1]; ++by)
      {
        for (std::size_t bx = from[0]; bx < to[0]; ++bx)
        {
          const std::size_t b = bx + blocks[0] * by;
          state[b + seen.size() * bz] = seen[b] == 3 ? 2 : seen[b] >> 1;
        }
      }
    },
    nullptr);
  // Near: a block with both sides, or next to a block in another state (26 neighbours:
  // the smallest and largest state over them differ); evaluated: near or next to a near
  // block.
  const auto                lowest = this->FilterBlocks(result, state, false);
  std::vector<std::uint8_t> near = this->FilterBlocks(result, state, true);
  for (std::size_t b = 0; b < state.size(); ++b)
  {
    near[b] = state[b] == 2 || lowest[b] != near[b];
  }
  const auto evaluated = this->FilterBlocks(result, near, true);
  for (std::size_t b = 0; b < state.size(); ++b)
  {
    // 4: near; 5, 6: ring, outside or inside; 0, 1: skipped, outside or inside.
    state[b] = near[b] ? 4 : evaluated[b] ? static_cast<std::uint8_t>(5 + state[b]) : state[b];
  }
  return result;
}

template <typename TLabelImage>
template <typename TFunction>
void
DiscGuidedInterpolationSurfaceFilter<TLabelImage>::ForEachLatticeSlice(const dgi::BCCLattice & lattice,
                                                                       float                   from,
                                                                       float                   to,
                                                                       TFunction &&            fn)
{
  // One lattice slice of corners (jobs 0 .. n2-1) or of centres (n2 .. 2 n2-2) per job; progress
  // between batches of slices, from this thread.
  const std::size_t          n2 = lattice.Size[2];
  const dgi::SurfaceProgress progress = [this, from, to](double f) {
    this->UpdateProgress(from + (to - from) * static_cast<float>(f));
    dgi::ThrowIfAborted(this);
  };
  dgi::marching_detail::ForEachJobReporting(
    this->GetMultiThreader(),
    2 * n2 - 1,
    [&](std::size_t job) {
      dgi::ThrowIfAborted(this);
      fn(job >= n2, job >= n2 ? job - n2 : job);
    },
    progress,
    0.0,
    1.0);
}

template <typename TLabelImage>
bool
DiscGuidedInterpolationSurfaceFilter<TLabelImage>::SampleLattice(const Frame &        frame,
                                                                 const LabelLattice & labelLattice,
                                                                 const Blocks &       blocks,
                                                                 std::size_t          l,
                                                                 bool                 everywhere,
                                                                 float *              values,
                                                                 std::size_t &        evaluatedPoints,
                                                                 float                from,
                                                                 float                to)
{
  const auto &                       spacing = frame.Spacing;
  const dgi::BCCLattice &            lattice = labelLattice.Lattice;
  const auto &                       n = lattice.Size;
  const std::array<std::size_t, 3> & block = blocks.Size;
  const std::array<std::size_t, 3> & blocksCount = blocks.Count;
  const std::vector<std::uint8_t> &  state = blocks.State;
  // The side of a skipped point, as a distance no larger than its distance to the boundary.
  const float far =
    static_cast<float>(std::min({ block[0] * spacing[0], block[1] * spacing[1], block[2] * spacing[2] }));
  std::atomic<bool>        disagreed{ false };
  std::atomic<std::size_t> evaluated{ 0 };
  // The lattice's outer layer is forced outside so that every surface closes (objects touching
  // the grid's border included).
  this->ForEachLatticeSlice(lattice, from, to, [&](bool centre, std::size_t k) {
    const std::size_t         ni = centre ? n[0] - 1 : n[0], nj = centre ? n[1] - 1 : n[1];
    const double              off = centre ? 0.5 : 0.0;
    std::vector<float>        row(ni);
    std::vector<std::uint8_t> kind(ni, 4); // the block state of each point of the row
    std::size_t               count = 0;
    auto                      blockOf = [&](double u, unsigned int d) { return frame.VoxelOf(u, d) / block[d]; };
    for (std::size_t j = 0; j < nj; ++j)
    {
      // The row's points from the whole lattice's first point of the row, so that a smaller box
      // of the lattice evaluates the same points to the same bits.
      const dgi::section_math::Vec3 x0 =
        lattice.Position(off - static_cast<double>(lattice.First[0]), j + off, k + off);
      if (!everywhere)
      {
        const std::size_t by = blockOf(labelLattice.Coordinate(1, j + off), 1),
                          bz = blockOf(labelLattice.Coordinate(2, k + off), 2);
        for (std::size_t i = 0; i < ni; ++i)
        {
          kind[i] =
            state[blockOf(labelLattice.Coordinate(0, i + off), 0) + blocksCount[0] * (by + blocksCount[1] * bz)];
        }
      }
      this->EvaluateRow(lattice, x0, kind, l, far, row, count, disagreed);
      this->StoreRow(frame, labelLattice, centre, j, k, row, values, [](std::size_t, double, float) {});
    }
    evaluated += count;
  });
  evaluatedPoints = evaluated;
  return !disagreed;
}

template <typename TLabelImage>
void
DiscGuidedInterpolationSurfaceFilter<TLabelImage>::EvaluateRow(const dgi::BCCLattice &           lattice,
                                                               const Vec3 &                      x0,
                                                               const std::vector<std::uint8_t> & kind,
                                                               std::size_t                       l,
                                                               float                             far,
                                                               std::vector<float> &              row,
                                                               std::size_t &                     count,
                                                               std::atomic<bool> &               disagreed) const
{
  const auto &      interpolators = this->GetDistance()->GetSequences();
  const auto        dx = lattice.Axes[0] * lattice.Spacing;
  const std::size_t ni = row.size();
  // Runs of points to evaluate.
  for (std::size_t first = 0; first < ni;)
  {
    if (kind[first] < 2)
    {
      row[first] = kind[first] == 1 ? far : -far;
      ++first;
      continue;
    }
    std::size_t last = first;
    while (last < ni && kind[last] >= 2)
    {
      ++last;
    }
    const dgi::section_math::Vec3 xs = x0 + (dx * (static_cast<double>(first + lattice.First[0])));
    if (interpolators.size() == 1)
    {
      interpolators[0]->GetFunction().SurfaceDistanceRow(
        xs, dx, last - first, l, interpolators[0]->GetCap(), row.data() + first);
    }
    else
    {
      for (std::size_t i = first; i < last; ++i)
      {
        row[i] = static_cast<float>(
          this->GetDistance()->SurfaceDistance(x0 + (dx * (static_cast<double>(i + lattice.First[0]))), l));
      }
    }
    count += last - first;
    for (std::size_t i = first; i < last; ++i)
    {
      // Ring points must lie on their block's side (see BlockStates).
      if (kind[i] >= 5 && (row[i] >= 0.0f) != (kind[i] == 6))
      {
        disagreed = true;
      }
    }
    first = last;
  }
}

template <typename TLabelImage>
template <typename TCapped>
void
DiscGuidedInterpolationSurfaceFilter<TLabelImage>::StoreRow(const Frame &              frame,
                                                            const LabelLattice &       labelLattice,
                                                            bool                       centre,
                                                            std::size_t                j,
                                                            std::size_t                k,
                                                            const std::vector<float> & row,
                                                            float *                    values,
                                                            TCapped &&                 capped) const
{
  // The row's extent on the lattice, and its points' frame coordinates (mm from the frame's origin).
  const dgi::BCCLattice & lattice = labelLattice.Lattice;
  const std::size_t       ni = row.size();
  const std::size_t       nj = centre ? lattice.Size[1] - 1 : lattice.Size[1];
  const std::size_t       nk = centre ? lattice.Size[2] - 1 : lattice.Size[2];
  const double            off = centre ? 0.5 : 0.0;
  const double            h = frame.Cell;
  for (std::size_t i = 0; i < ni; ++i)
  {
    float v = row[i];
    // The grid's border closes objects that touch it half a voxel beyond the last
    // voxels, where their voxels end (the far-point rule would extend them): the
    // field is capped by the signed distance to the grid's box.
    const double u[3] = { labelLattice.Coordinate(0, i + off),
                          labelLattice.Coordinate(1, j + off),
                          labelLattice.Coordinate(2, k + off) };
    const double box = this->BoxDistance(frame, u);
    v = std::min(v, static_cast<float>(box));
    capped(i, box, v);
    // Two layers of corners and of centres: the tetrahedra end at the outer cells'
    // centres, whose faces reach the second layer of corners.
    const bool border = i < 2 || j < 2 || k < 2 || i + 2 >= ni || j + 2 >= nj || k + 2 >= nk;
    if (border || !std::isfinite(v))
    {
      v = std::min(std::isfinite(v) ? v : -static_cast<float>(h), -static_cast<float>(h));
    }
    values[centre ? lattice.CentreId(i, j, k) : lattice.CornerId(i, j, k)] = v;
  }
}

template <typename TLabelImage>
template <typename T>
std::vector<T>
DiscGuidedInterpolationSurfaceFilter<TLabelImage>::FilterBlocks(const Blocks &         blocks,
                                                                const std::vector<T> & in,
                                                                bool                   max) const
{
  // Axis by axis, each pass parallel over block layers.
  const auto &   count = blocks.Count;
  const auto &   from = blocks.From;
  const auto &   to = blocks.To;
  std::vector<T> a = in, b = in;
  auto           pass = [&](const std::vector<T> & src, std::vector<T> & dst, unsigned int axis) {
    const std::size_t stride = axis == 0 ? 1 : axis == 1 ? count[0] : count[0] * count[1];
    this->GetMultiThreader()->ParallelizeArray(
      from[2],
      to[2],
      [&](SizeValueType z) {
        for (std::size_t y = from[1]; y < to[1]; ++y)
        {
          for (std::size_t x = from[0]; x < to[0]; ++x)
          {
            const std::size_t at[3] = { x, y, static_cast<std::size_t>(z) };
            const std::size_t i = x + count[0] * (y + count[1] * static_cast<std::size_t>(z));
            T                 v = src[i];
            if (at[axis] > 0)
            {
              v = max ? std::max(v, src[i - stride]) : std::min(v, src[i - stride]);
            }
            if (at[axis] + 1 < count[axis])
            {
              v = max ? std::max(v, src[i + stride]) : std::min(v, src[i + stride]);
            }
            dst[i] = v;
          }
        }
      },
      nullptr);
  };
  pass(in, a, 0);
  pass(a, b, 1);
  pass(b, a, 2);
  return a;
}

template <typename TLabelImage>
double
DiscGuidedInterpolationSurfaceFilter<TLabelImage>::BoxDistance(const Frame & frame, const double u[3]) const
{
  double box = std::numeric_limits<double>::max();
  for (unsigned int d = 0; d < 3; ++d)
  {
    box = std::min(
      { box, u[d] + 0.5 * frame.Spacing[d], (static_cast<double>(frame.Size[d]) - 0.5) * frame.Spacing[d] - u[d] });
  }
  return box;
}

template <typename TLabelImage>
bool
DiscGuidedInterpolationSurfaceFilter<TLabelImage>::GenerateSharedSurfaces(const Frame & frame, MeshListType & meshes)
{
  const DistanceType * distance = this->GetDistance();
  const std::size_t    nLabels = m_Labels.size();
  if (!m_SharedSurfaces || nLabels < 2 || nLabels >= Mixed - 1 || distance->GetSequences().size() != 1)
  {
    return false;
  }
  const auto & interpolator = *distance->GetSequences()[0];
  const auto & function = interpolator.GetFunction();
  const double cap = interpolator.GetCap();
  LabelLattice labelLattice;
  if (!this->MakeLabelLattice(frame, AllLabels, labelLattice))
  {
    meshes.assign(nLabels, dgi::TriangleMesh()); // no label on any section
    return true;
  }
  const Blocks       blocks = this->BlockMaterials(frame, labelLattice);
  const LabelLattice whole = labelLattice;
  if (m_SparseSurfaceSampling)
  {
    this->CropToEvaluatedBlocks(frame, blocks, labelLattice);
  }
  this->CheckLatticeMemory(frame, labelLattice, AllLabels, meshes);
  auto points = [](const LabelLattice & l) { return l.Lattice.NumberOfCorners() + l.Lattice.NumberOfCentres(); };
  dgi::LargeArray<float>         values(points(labelLattice)); // every point written below
  dgi::LargeArray<std::uint16_t> materials(points(labelLattice));
  std::size_t                    evaluated = 0;
  if (!this->SampleMaterials(
        frame, labelLattice, blocks, !m_SparseSurfaceSampling, values.data(), materials.data(), evaluated, 0.0f, 0.5f))
  {
    labelLattice = whole;
    this->CheckLatticeMemory(frame, labelLattice, AllLabels, meshes);
    values = dgi::LargeArray<float>(points(labelLattice));
    materials = dgi::LargeArray<std::uint16_t>(points(labelLattice));
    this->SampleMaterials(frame, labelLattice, blocks, true, values.data(), materials.data(), evaluated, 0.5f, 0.5f);
  }
  m_SurfaceEvaluatedPoints = evaluated;
  m_SurfaceLatticePoints = values.size();
  // The crossings' function: between a label and the outside, the union's distance capped by the
  // grid's box (as the lattice's values); between two labels, the difference of their distances.
  const dgi::MaterialFunction crossing = [&](const Vec3 & x, std::uint32_t a, std::uint32_t b) {
    if (b == 0)
    {
      const Vec3   r = x - frame.Origin;
      const double u[3] = { r * frame.Axes[0], r * frame.Axes[1], r * frame.Axes[2] };
      return std::min(function.SurfaceUnionDistance(x, cap), this->BoxDistance(frame, u));
    }
    return function.SurfaceLabelDifference(x, cap, a - 1, b - 1);
  };
  const dgi::SurfaceProgress progress = [this](double f) {
    this->UpdateProgress(0.5f + 0.5f * static_cast<float>(f));
    dgi::ThrowIfAborted(this);
  };
  meshes = dgi::MultiMaterialMarchingTetrahedra(labelLattice.Lattice,
                                                materials.data(),
                                                values.data(),
                                                nLabels,
                                                crossing,
                                                m_SurfaceParameters,
                                                this->GetMultiThreader(),
                                                progress);
  this->UpdateProgress(1.0f);
  return true;
}

template <typename TLabelImage>
auto
DiscGuidedInterpolationSurfaceFilter<TLabelImage>::BlockMaterials(const Frame &        frame,
                                                                  const LabelLattice & labelLattice) -> Blocks
{
  // The blocks of BlockStates, over the box of all labels' lattice.
  Blocks result = this->BlockGrid(frame, labelLattice);
  if (!m_SparseSurfaceSampling)
  {
    return result;
  }
  result.State.assign(result.Count[0] * result.Count[1] * result.Count[2], 0);
  const auto & block = result.Size;
  const auto & count = result.Count;
  const auto & from = result.From;
  const auto & to = result.To;
  const auto & size = frame.Size;
  // Each block's material: 0 outside, label index + 1, Mixed where it holds several.
  std::vector<std::uint16_t> & material = result.Material;
  material.assign(count[0] * count[1] * count[2], 0);
  const LabelType * map = this->GetInput()->GetBufferPointer();
  this->GetMultiThreader()->ParallelizeArray(
    from[2],
    to[2],
    [&](SizeValueType bz) {
      // Per block of the layer: its first material, or Mixed.
      std::vector<std::uint16_t> seen(count[0] * count[1], Mixed - 1);
      LabelType                  last = m_Labels[0];
      std::uint16_t              lastMaterial = 1;
      for (std::size_t z = bz * block[2]; z < std::min(size[2], (bz + 1) * block[2]); ++z)
      {
        for (std::size_t y = from[1] * block[1]; y < std::min(size[1], to[1] * block[1]); ++y)
        {
          const LabelType * row = map + size[0] * (y + size[1] * z);
          std::uint16_t *   seenRow = seen.data() + count[0] * (y / block[1]);
          for (std::size_t bx = from[0], x = from[0] * block[0]; bx < to[0]; ++bx)
          {
            std::uint16_t & here = seenRow[bx];
            for (const std::size_t end = std::min(size[0], x + block[0]); x < end; ++x)
            {
              if (row[x] != last)
              {
                const auto it = std::lower_bound(m_Labels.begin(), m_Labels.end(), row[x]);
                last = row[x];
                lastMaterial =
                  it != m_Labels.end() && *it == row[x] ? static_cast<std::uint16_t>(it - m_Labels.begin() + 1) : 0;
              }
              here = here == Mixed - 1 ? lastMaterial : here == lastMaterial ? here : Mixed;
            }
          }
        }
      }
      for (std::size_t by = from[1]; by < to[1]; ++by)
      {
        for (std::size_t bx = from[0]; bx < to[0]; ++bx)
        {
          const std::size_t b = bx + count[0] * by;
          material[b + seen.size() * bz] = seen[b] == Mixed - 1 ? 0 : seen[b];
        }
      }
    },
    nullptr);
  // Near: a block of several materials, or next to a block of another material or of several
  // (the smallest and largest material over the 26 neighbours differ); evaluated: near or next to
  // a near block. 4 near, 5 ring, 0 skipped.
  const auto                lowest = this->FilterBlocks(result, material, false);
  const auto                highest = this->FilterBlocks(result, material, true);
  std::vector<std::uint8_t> near(material.size());
  for (std::size_t b = 0; b < material.size(); ++b)
  {
    near[b] = material[b] == Mixed || lowest[b] != highest[b];
  }
  const auto evaluated = this->FilterBlocks(result, near, true);
  for (std::size_t b = 0; b < material.size(); ++b)
  {
    result.State[b] = near[b] ? 4 : evaluated[b] ? 5 : 0;
  }
  return result;
}

template <typename TLabelImage>
bool
DiscGuidedInterpolationSurfaceFilter<TLabelImage>::SampleMaterials(const Frame &        frame,
                                                                   const LabelLattice & labelLattice,
                                                                   const Blocks &       blocks,
                                                                   bool                 everywhere,
                                                                   float *              values,
                                                                   std::uint16_t *      materials,
                                                                   std::size_t &        evaluatedPoints,
                                                                   float                from,
                                                                   float                to)
{
  const auto &            spacing = frame.Spacing;
  const dgi::BCCLattice & lattice = labelLattice.Lattice;
  const auto &            n = lattice.Size;
  const auto &            block = blocks.Size;
  const auto &            count = blocks.Count;
  const auto &            interpolator = *this->GetDistance()->GetSequences()[0];
  const auto &            function = interpolator.GetFunction();
  const double            cap = interpolator.GetCap();
  // A skipped point's distance: no larger than its distance to a boundary (see SampleLattice).
  const float far =
    static_cast<float>(std::min({ block[0] * spacing[0], block[1] * spacing[1], block[2] * spacing[2] }));
  std::atomic<bool>        disagreed{ false };
  std::atomic<std::size_t> evaluated{ 0 };
  this->ForEachLatticeSlice(lattice, from, to, [&](bool centre, std::size_t k) {
    const std::size_t             ni = centre ? n[0] - 1 : n[0], nj = centre ? n[1] - 1 : n[1];
    const double                  off = centre ? 0.5 : 0.0;
    std::vector<float>            row(ni);
    std::vector<std::uint16_t>    rowMaterial(ni);
    std::size_t                   counted = 0;
    auto                          blockOf = [&](double u, unsigned int d) { return frame.VoxelOf(u, d) / block[d]; };
    const dgi::section_math::Vec3 dx = lattice.Axes[0] * lattice.Spacing;
    for (std::size_t j = 0; j < nj; ++j)
    {
      const dgi::section_math::Vec3 x0 =
        lattice.Position(off - static_cast<double>(lattice.First[0]), j + off, k + off);
      const std::size_t by = blockOf(labelLattice.Coordinate(1, j + off), 1),
                        bz = blockOf(labelLattice.Coordinate(2, k + off), 2);
      auto blockAt = [&](std::size_t i) {
        return blockOf(labelLattice.Coordinate(0, i + off), 0) + count[0] * (by + count[1] * bz);
      };
      // Runs of points to evaluate; the others take their block's material.
      for (std::size_t first = 0; first < ni;)
      {
        if (!everywhere && blocks.State[blockAt(first)] < 2)
        {
          const std::uint16_t m = blocks.Material[blockAt(first)];
          rowMaterial[first] = m;
          row[first] = m != 0 ? far : -far;
          ++first;
          continue;
        }
        std::size_t last = first + 1;
        while (last < ni && (everywhere || blocks.State[blockAt(last)] >= 2))
        {
          ++last;
        }
        const dgi::section_math::Vec3 xs = x0 + (dx * (static_cast<double>(first + lattice.First[0])));
        function.SurfaceLabelRow(xs, dx, last - first, cap, row.data() + first, rowMaterial.data() + first);
        counted += last - first;
        first = last;
      }
      // Ring points within the grid's box must have their block's material (beyond the box every
      // point is outside, whatever the block of its nearest voxel holds).
      this->StoreRow(frame, labelLattice, centre, j, k, row, values, [&](std::size_t i, double box, float v) {
        if (!everywhere && box >= 0.0)
        {
          const std::size_t   b = blockAt(i);
          const std::uint16_t m = v >= 0.0f ? rowMaterial[i] : std::uint16_t{ 0 };
          if (blocks.State[b] == 5 && m != blocks.Material[b])
          {
            disagreed = true;
          }
        }
      });
      for (std::size_t i = 0; i < ni; ++i)
      {
        const std::uint32_t id = centre ? lattice.CentreId(i, j, k) : lattice.CornerId(i, j, k);
        materials[id] = values[id] >= 0.0f ? rowMaterial[i] : std::uint16_t{ 0 };
      }
    }
    evaluated += counted;
  });
  evaluatedPoints = evaluated;
  return !disagreed;
}

template <typename TLabelImage>
void
DiscGuidedInterpolationSurfaceFilter<TLabelImage>::PrintSelf(std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "SurfaceSpacing: " << m_SurfaceSpacing << std::endl;
  os << indent << "Regularise: " << m_SurfaceParameters.Regularise << std::endl;
  os << indent << "SparseSurfaceSampling: " << m_SparseSurfaceSampling << std::endl;
  os << indent << "SharedSurfaces: " << m_SharedSurfaces << std::endl;
  os << indent << "MemoryBudget: " << m_MemoryBudget << std::endl;
  os << indent << "EstimatedMemory: " << m_EstimatedMemory << std::endl;
  os << indent << "SurfaceLatticePoints: " << m_SurfaceLatticePoints << std::endl;
  os << indent << "SurfaceEvaluatedPoints: " << m_SurfaceEvaluatedPoints << std::endl;
}

} // namespace itk

#endif
