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
    // map has a boundary. The output grid is cut into blocks of `block` voxels; the points of
    // the blocks on a boundary of the label are evaluated, and a lattice point in any other
    // block takes the block's side (inside or outside) without evaluating the distance. The
    // band then grows block by block wherever a lattice edge joins an evaluated point to one
    // on the other side that was not evaluated (SampleLattice, GrowBand), within the blocks
    // around the boundary; where it would grow beyond them, the label is sampled everywhere
    // after all. Every lattice edge whose ends lie on different sides then has both ends
    // evaluated, so the mesh is the one that sampling everywhere gives. The lattice needs to
    // cover only the blocks around the boundary.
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
    // A sequence's labels are indexed among its own: with labels annotated on different slices
    // (SequenceCombination::LabelGroups) each sequence holds only its group's labels.
    const auto & own = interpolator->GetLabels();
    for (std::size_t label = l == AllLabels ? 0 : l; label < (l == AllLabels ? m_Labels.size() : l + 1); ++label)
    {
      const auto it = std::find(own.begin(), own.end(), m_Labels[label]);
      if (it != own.end())
      {
        any =
          interpolator->GrowLabelBox(static_cast<std::size_t>(it - own.begin()), frame.Origin, frame.Axes, lo, hi) ||
          any;
      }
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
  // The box of the blocks that may be evaluated (on a boundary or around one) and of the blocks
  // inside (those of an object that meets the grid's faces reach beyond the others), grown by 3
  // cells: beyond them every point takes an outside block's side, and the lattice's border,
  // forced outside, lies there.
  std::array<std::size_t, 3> first{ { blocks.Count[0], blocks.Count[1], blocks.Count[2] } }, last{ { 0, 0, 0 } };
  bool                       any = false;
  for (std::size_t z = blocks.From[2]; z < blocks.To[2]; ++z)
  {
    for (std::size_t y = blocks.From[1]; y < blocks.To[1]; ++y)
    {
      for (std::size_t x = blocks.From[0]; x < blocks.To[0]; ++x)
      {
        const std::size_t b = x + blocks.Count[0] * (y + blocks.Count[1] * z);
        // Single label: 1, 4, 5, 6 (see BlockStates); several: 4, 5 or a label's material.
        if (blocks.State[b] >= 1 || (!blocks.Material.empty() && blocks.Material[b] != 0))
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
  // On the boundary: a block with both sides, or one side next to a block of the other (26
  // neighbours). Around it, where the band may grow (see SampleLattice): the blocks next to a
  // block in another state (the smallest and largest state over the 26 neighbours differ), and
  // their neighbours.
  // States ordered outside (0), both (1), inside (2): a block has a neighbour of the other side
  // where the largest (outside) or the smallest (inside) over its neighbours is the other.
  std::vector<std::uint8_t> order(state.size());
  for (std::size_t b = 0; b < state.size(); ++b)
  {
    order[b] = state[b] == 0 ? 0 : state[b] == 1 ? 2 : 1;
  }
  const auto                lowest = this->FilterBlocks(result, order, false);
  const auto                highest = this->FilterBlocks(result, order, true);
  std::vector<std::uint8_t> around(state.size());
  for (std::size_t b = 0; b < state.size(); ++b)
  {
    around[b] = lowest[b] != highest[b];
  }
  around = this->FilterBlocks(result, around, true);
  for (std::size_t b = 0; b < state.size(); ++b)
  {
    const bool on = state[b] == 2 || (state[b] == 0 && highest[b] == 2) || (state[b] == 1 && lowest[b] == 0);
    // 4: on the boundary; 5, 6: around it, outside or inside; 0, 1: skipped, outside or inside.
    state[b] = on ? 4 : around[b] ? static_cast<std::uint8_t>(5 + state[b]) : state[b];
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
  std::atomic<std::size_t> evaluated{ 0 };
  const PointBlocks        pointBlocks = this->MakePointBlocks(frame, labelLattice, blocks);
  // First the blocks on the boundary; every other point takes its block's side. The lattice's
  // outer layer is forced outside so that every surface closes (objects touching the grid's
  // border included).
  this->ForEachLatticeSlice(lattice, from, to, [&](bool centre, std::size_t k) {
    const std::size_t         ni = centre ? n[0] - 1 : n[0], nj = centre ? n[1] - 1 : n[1];
    const double              off = centre ? 0.5 : 0.0;
    std::vector<float>        row(ni);
    std::vector<std::uint8_t> kind(ni, 4); // the block state of each point of the row
    std::size_t               count = 0;
    const auto &              blockOf = centre ? pointBlocks.Centre : pointBlocks.Corner;
    for (std::size_t j = 0; j < nj; ++j)
    {
      // The row's points from the whole lattice's first point of the row, so that a smaller box
      // of the lattice evaluates the same points to the same bits.
      const dgi::section_math::Vec3 x0 =
        lattice.Position(off - static_cast<double>(lattice.First[0]), j + off, k + off);
      if (!everywhere)
      {
        const std::size_t rowBlock = blocksCount[0] * (blockOf[1][j] + blocksCount[1] * blockOf[2][k]);
        for (std::size_t i = 0; i < ni; ++i)
        {
          kind[i] = state[blockOf[0][i] + rowBlock];
        }
      }
      this->EvaluateRow(lattice, x0, kind, l, far, row, count);
      this->StoreRow(labelLattice, pointBlocks, centre, j, k, row, values);
    }
    evaluated += count;
  });
  if (everywhere)
  {
    evaluatedPoints = evaluated;
    return true;
  }
  // Then the band grows block by block wherever a lattice edge joins an evaluated point to one
  // that took its block's side and lies on the other side, until none does: every edge whose
  // ends lie on different sides then has both ends evaluated, and the mesh is the one that
  // sampling everywhere gives, from far fewer points than a fixed band wide enough for every
  // case.
  const bool grown = this->GrowBand(
    labelLattice,
    blocks,
    pointBlocks,
    [values](std::uint32_t id) { return values[id] >= 0.0f; },
    [&state](std::size_t b) { return state[b] >= 5; },
    [&](bool centre, std::size_t first, std::size_t last, std::size_t j, std::size_t k) {
      const double       off = centre ? 0.5 : 0.0;
      std::vector<float> row(last - first);
      this->EvaluateRun(lattice,
                        lattice.Position(off - static_cast<double>(lattice.First[0]), j + off, k + off),
                        first,
                        last,
                        l,
                        row.data());
      for (std::size_t i = first; i < last; ++i)
      {
        values[centre ? lattice.CentreId(i, j, k) : lattice.CornerId(i, j, k)] =
          this->StoredValue(labelLattice, pointBlocks, centre, i, j, k, row[i - first]);
      }
      evaluated += last - first;
    });
  evaluatedPoints = evaluated;
  return grown;
}

template <typename TLabelImage>
auto
DiscGuidedInterpolationSurfaceFilter<TLabelImage>::MakePointBlocks(const Frame &        frame,
                                                                   const LabelLattice & labelLattice,
                                                                   const Blocks &       blocks) const -> PointBlocks
{
  PointBlocks  result;
  const auto & n = labelLattice.Lattice.Size;
  for (unsigned int d = 0; d < 3; ++d)
  {
    const std::size_t count = blocks.Count[d];
    for (const bool centre : { false, true })
    {
      auto &            of = centre ? result.Centre[d] : result.Corner[d];
      auto &            first = centre ? result.CentreFrom[d] : result.CornerFrom[d];
      auto &            last = centre ? result.CentreTo[d] : result.CornerTo[d];
      const std::size_t points = centre ? n[d] - 1 : n[d];
      auto &            box = centre ? result.CentreBox[d] : result.CornerBox[d];
      of.resize(points);
      box.resize(points);
      first.assign(count, 0);
      last.assign(count, 0);
      for (std::size_t i = 0; i < points; ++i)
      {
        const double u = labelLattice.Coordinate(d, static_cast<double>(i) + (centre ? 0.5 : 0.0));
        box[i] = frame.FaceDistance(u, d);
        // Non-decreasing in i: each block's points along the axis are a range.
        const std::size_t b = frame.VoxelOf(u, d) / blocks.Size[d];
        of[i] = b;
        if (first[b] == last[b])
        {
          first[b] = i;
        }
        last[b] = i + 1;
      }
    }
  }
  return result;
}

template <typename TLabelImage>
bool
DiscGuidedInterpolationSurfaceFilter<TLabelImage>::Fixed(const PointBlocks &     pointBlocks,
                                                         const dgi::BCCLattice & lattice,
                                                         bool                    centre,
                                                         std::size_t             i,
                                                         std::size_t             j,
                                                         std::size_t             k)
{
  return BoxDistanceOf(pointBlocks, centre, i, j, k) <= 0.0 || OnBorder(lattice, centre, i, j, k);
}

template <typename TLabelImage>
template <typename TClassOf, typename TMayAdd, typename TEvaluate>
bool
DiscGuidedInterpolationSurfaceFilter<TLabelImage>::GrowBand(const LabelLattice & labelLattice,
                                                            const Blocks &       blocks,
                                                            const PointBlocks &  pointBlocks,
                                                            TClassOf &&          classOf,
                                                            TMayAdd &&           mayAdd,
                                                            TEvaluate &&         evaluate)
{
  // The blocks evaluated so far, and those added last: at first the blocks on a boundary (4).
  std::vector<std::uint8_t> evaluated(blocks.State.size(), 0);
  std::vector<std::size_t>  added;
  for (std::size_t b = 0; b < blocks.State.size(); ++b)
  {
    if (blocks.State[b] == 4)
    {
      evaluated[b] = 1;
      added.push_back(b);
    }
  }
  const dgi::BCCLattice & lattice = labelLattice.Lattice;
  const auto &            n = lattice.Size;
  const auto &            count = blocks.Count;
  const std::size_t       jobs = 64;
  // fn(j, k, first, last) for each row j of layer k of block b's points (corners, or centres):
  // points first .. last-1.
  auto forEachRow = [&](std::size_t b, bool centre, auto && fn) {
    const std::size_t at[3] = { b % count[0], (b / count[0]) % count[1], b / (count[0] * count[1]) };
    const auto &      from = centre ? pointBlocks.CentreFrom : pointBlocks.CornerFrom;
    const auto &      to = centre ? pointBlocks.CentreTo : pointBlocks.CornerTo;
    if (to[0][at[0]] <= from[0][at[0]])
    {
      return;
    }
    for (std::size_t k = from[2][at[2]]; k < to[2][at[2]]; ++k)
    {
      for (std::size_t j = from[1][at[1]]; j < to[1][at[1]]; ++j)
      {
        fn(j, k, from[0][at[0]], to[0][at[0]]);
      }
    }
  };
  auto blockOf = [&](bool centre, std::size_t i, std::size_t j, std::size_t k) {
    const auto & of = centre ? pointBlocks.Centre : pointBlocks.Corner;
    return of[0][i] + count[0] * (of[1][j] + count[1] * of[2][k]);
  };
  for (bool first = true;; first = false)
  {
    dgi::ThrowIfAborted(this);
    if (!first)
    {
      // The points of the blocks added, row run by row run.
      this->GetMultiThreader()->ParallelizeArray(
        0,
        jobs,
        [&](SizeValueType job) {
          for (std::size_t a = job * added.size() / jobs; a < (job + 1) * added.size() / jobs; ++a)
          {
            for (const bool centre : { false, true })
            {
              forEachRow(added[a], centre, [&](std::size_t j, std::size_t k, std::size_t i0, std::size_t i1) {
                evaluate(centre, i0, i1, j, k);
              });
            }
          }
        },
        nullptr);
    }
    // The blocks, not evaluated, of the points across an edge from the added blocks' points of
    // another class.
    std::vector<std::vector<std::size_t>> found(jobs);
    std::atomic<bool>                     beyond{ false };
    this->GetMultiThreader()->ParallelizeArray(
      0,
      jobs,
      [&](SizeValueType job) {
        auto & out = found[job];
        auto   check = [&](const auto pClass, bool centre, std::size_t i, std::size_t j, std::size_t k) {
          const std::uint32_t q = centre ? lattice.CentreId(i, j, k) : lattice.CornerId(i, j, k);
          const std::size_t   b = blockOf(centre, i, j, k);
          if (!evaluated[b] && classOf(q) != pClass)
          {
            if (mayAdd(b))
            {
              out.push_back(b);
            }
            else if (!Fixed(pointBlocks, lattice, centre, i, j, k))
            {
              beyond = true;
            }
          }
        };
        for (std::size_t a = job * added.size() / jobs; a < (job + 1) * added.size() / jobs && !beyond; ++a)
        {
          for (const bool centre : { false, true })
          {
            const std::size_t ni = centre ? n[0] - 1 : n[0], nj = centre ? n[1] - 1 : n[1],
                              nk = centre ? n[2] - 1 : n[2];
            forEachRow(added[a], centre, [&](std::size_t j, std::size_t k, std::size_t i0, std::size_t i1) {
              for (std::size_t i = i0; i < i1; ++i)
              {
                const auto p = classOf(centre ? lattice.CentreId(i, j, k) : lattice.CornerId(i, j, k));
                // The six neighbours of the same kind along the axes.
                if (i > 0)
                  check(p, centre, i - 1, j, k);
                if (i + 1 < ni)
                  check(p, centre, i + 1, j, k);
                if (j > 0)
                  check(p, centre, i, j - 1, k);
                if (j + 1 < nj)
                  check(p, centre, i, j + 1, k);
                if (k > 0)
                  check(p, centre, i, j, k - 1);
                if (k + 1 < nk)
                  check(p, centre, i, j, k + 1);
                // The eight of the other kind: a corner's centres are the cells i-1 or i (each
                // axis), a centre's corners the points i or i+1.
                for (unsigned int c = 0; c < 8; ++c)
                {
                  const std::size_t di = c & 1u, dj = (c >> 1) & 1u, dk = (c >> 2) & 1u;
                  if (centre)
                  {
                    check(p, false, i + di, j + dj, k + dk);
                  }
                  else if (i >= di && j >= dj && k >= dk && i - di + 1 < n[0] && j - dj + 1 < n[1] && k - dk + 1 < n[2])
                  {
                    check(p, true, i - di, j - dj, k - dk);
                  }
                }
              }
            });
          }
        }
      },
      nullptr);
    if (beyond)
    {
      return false;
    }
    added.clear();
    for (const auto & list : found)
    {
      added.insert(added.end(), list.begin(), list.end());
    }
    std::sort(added.begin(), added.end());
    added.erase(std::unique(added.begin(), added.end()), added.end());
    if (added.empty())
    {
      return true;
    }
    for (const auto b : added)
    {
      evaluated[b] = 1;
    }
  }
}

template <typename TLabelImage>
void
DiscGuidedInterpolationSurfaceFilter<TLabelImage>::EvaluateRow(const dgi::BCCLattice &           lattice,
                                                               const Vec3 &                      x0,
                                                               const std::vector<std::uint8_t> & kind,
                                                               std::size_t                       l,
                                                               float                             far,
                                                               std::vector<float> &              row,
                                                               std::size_t &                     count) const
{
  const std::size_t ni = row.size();
  // Runs of points to evaluate.
  for (std::size_t first = 0; first < ni;)
  {
    if (kind[first] != 4)
    {
      row[first] = kind[first] == 1 || kind[first] == 6 ? far : -far;
      ++first;
      continue;
    }
    std::size_t last = first;
    while (last < ni && kind[last] == 4)
    {
      ++last;
    }
    this->EvaluateRun(lattice, x0, first, last, l, row.data() + first);
    count += last - first;
    first = last;
  }
}

template <typename TLabelImage>
void
DiscGuidedInterpolationSurfaceFilter<TLabelImage>::EvaluateRun(const dgi::BCCLattice & lattice,
                                                               const Vec3 &            x0,
                                                               std::size_t             first,
                                                               std::size_t             last,
                                                               std::size_t             l,
                                                               float *                 out) const
{
  const auto &                  interpolators = this->GetDistance()->GetSequences();
  const auto                    dx = lattice.Axes[0] * lattice.Spacing;
  const dgi::section_math::Vec3 xs = x0 + (dx * (static_cast<double>(first + lattice.First[0])));
  if (interpolators.size() == 1)
  {
    interpolators[0]->GetFunction().SurfaceDistanceRow(xs, dx, last - first, l, interpolators[0]->GetCap(), out);
    return;
  }
  for (std::size_t i = first; i < last; ++i)
  {
    out[i - first] = static_cast<float>(
      this->GetDistance()->SurfaceDistance(x0 + (dx * (static_cast<double>(i + lattice.First[0]))), l));
  }
}

template <typename TLabelImage>
void
DiscGuidedInterpolationSurfaceFilter<TLabelImage>::StoreRow(const LabelLattice &       labelLattice,
                                                            const PointBlocks &        pointBlocks,
                                                            bool                       centre,
                                                            std::size_t                j,
                                                            std::size_t                k,
                                                            const std::vector<float> & row,
                                                            float *                    values) const
{
  const dgi::BCCLattice & lattice = labelLattice.Lattice;
  for (std::size_t i = 0; i < row.size(); ++i)
  {
    values[centre ? lattice.CentreId(i, j, k) : lattice.CornerId(i, j, k)] =
      this->StoredValue(labelLattice, pointBlocks, centre, i, j, k, row[i]);
  }
}

template <typename TLabelImage>
float
DiscGuidedInterpolationSurfaceFilter<TLabelImage>::StoredValue(const LabelLattice & labelLattice,
                                                               const PointBlocks &  pointBlocks,
                                                               bool                 centre,
                                                               std::size_t          i,
                                                               std::size_t          j,
                                                               std::size_t          k,
                                                               float                v) const
{
  // The grid's border closes objects that touch it half a voxel beyond the last voxels, where
  // their voxels end (the far-point rule would extend them): the field is capped by the signed
  // distance to the grid's box. Outside on the lattice's border.
  const auto h = static_cast<float>(labelLattice.Lattice.Spacing);
  v = std::min(v, static_cast<float>(BoxDistanceOf(pointBlocks, centre, i, j, k)));
  if (OnBorder(labelLattice.Lattice, centre, i, j, k) || !std::isfinite(v))
  {
    v = std::min(std::isfinite(v) ? v : -h, -h);
  }
  return v;
}

template <typename TLabelImage>
double
DiscGuidedInterpolationSurfaceFilter<TLabelImage>::BoxDistanceOf(const PointBlocks & pointBlocks,
                                                                 bool                centre,
                                                                 std::size_t         i,
                                                                 std::size_t         j,
                                                                 std::size_t         k)
{
  const auto & axisBox = centre ? pointBlocks.CentreBox : pointBlocks.CornerBox;
  return std::min({ axisBox[0][i], axisBox[1][j], axisBox[2][k] });
}

template <typename TLabelImage>
bool
DiscGuidedInterpolationSurfaceFilter<TLabelImage>::OnBorder(const dgi::BCCLattice & lattice,
                                                            bool                    centre,
                                                            std::size_t             i,
                                                            std::size_t             j,
                                                            std::size_t             k)
{
  const std::size_t e = centre ? 1 : 0; // a layer of centres has one point less along each axis
  return i < 2 || j < 2 || k < 2 || i + 2 + e >= lattice.Size[0] || j + 2 + e >= lattice.Size[1] ||
         k + 2 + e >= lattice.Size[2];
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
  return std::min({ frame.FaceDistance(u[0], 0), frame.FaceDistance(u[1], 1), frame.FaceDistance(u[2], 2) });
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
  // On a boundary: a block of several materials, or of one next to a block of another one (26
  // neighbours). Around them, where the band may grow (see SampleMaterials): the blocks next to
  // a block of another material or of several (the smallest and largest material over the 26
  // neighbours differ), and their neighbours. 4 on a boundary, 5 around them, 0 skipped.
  std::vector<std::uint16_t> one(material.size());
  for (std::size_t b = 0; b < material.size(); ++b)
  {
    one[b] = material[b] == Mixed ? 0 : material[b];
  }
  const auto                lowest = this->FilterBlocks(result, material, false); // Mixed counts as the largest
  const auto                highest = this->FilterBlocks(result, material, true);
  const auto                highestOne = this->FilterBlocks(result, one, true); // of the blocks of one material
  std::vector<std::uint8_t> around(material.size());
  for (std::size_t b = 0; b < material.size(); ++b)
  {
    around[b] = lowest[b] != highest[b];
  }
  around = this->FilterBlocks(result, around, true);
  for (std::size_t b = 0; b < material.size(); ++b)
  {
    const bool on = material[b] == Mixed || lowest[b] != material[b] || highestOne[b] != material[b];
    result.State[b] = on ? 4 : around[b] ? 5 : 0;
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
  const PointBlocks       pointBlocks = this->MakePointBlocks(frame, labelLattice, blocks);
  // A skipped point's distance: no larger than its distance to a boundary (see SampleLattice).
  const float far =
    static_cast<float>(std::min({ block[0] * spacing[0], block[1] * spacing[1], block[2] * spacing[2] }));
  std::atomic<std::size_t>      evaluated{ 0 };
  const dgi::section_math::Vec3 dx = lattice.Axes[0] * lattice.Spacing;
  // Points first .. last-1 of row j of layer k: the union's distance and the material, stored.
  auto evaluateRun = [&](bool centre, std::size_t first, std::size_t last, std::size_t j, std::size_t k) {
    const double                  off = centre ? 0.5 : 0.0;
    std::vector<float>            row(last - first);
    std::vector<std::uint16_t>    rowMaterial(last - first);
    const dgi::section_math::Vec3 xs = lattice.Position(off - static_cast<double>(lattice.First[0]), j + off, k + off) +
                                       (dx * (static_cast<double>(first + lattice.First[0])));
    function.SurfaceLabelRow(xs, dx, last - first, cap, row.data(), rowMaterial.data());
    for (std::size_t i = first; i < last; ++i)
    {
      const std::uint32_t id = centre ? lattice.CentreId(i, j, k) : lattice.CornerId(i, j, k);
      values[id] = this->StoredValue(labelLattice, pointBlocks, centre, i, j, k, row[i - first]);
      materials[id] = values[id] >= 0.0f ? rowMaterial[i - first] : std::uint16_t{ 0 };
    }
    evaluated += last - first;
  };
  // First the blocks on a boundary; every other point takes its block's material.
  this->ForEachLatticeSlice(lattice, from, to, [&](bool centre, std::size_t k) {
    const std::size_t ni = centre ? n[0] - 1 : n[0], nj = centre ? n[1] - 1 : n[1];
    const auto &      blockOf = centre ? pointBlocks.Centre : pointBlocks.Corner;
    for (std::size_t j = 0; j < nj; ++j)
    {
      const std::size_t rowBlock = count[0] * (blockOf[1][j] + count[1] * blockOf[2][k]);
      for (std::size_t first = 0; first < ni;)
      {
        if (!everywhere && blocks.State[blockOf[0][first] + rowBlock] != 4)
        {
          const std::uint16_t m = blocks.Material[blockOf[0][first] + rowBlock];
          const std::uint32_t id = centre ? lattice.CentreId(first, j, k) : lattice.CornerId(first, j, k);
          values[id] = this->StoredValue(labelLattice, pointBlocks, centre, first, j, k, m != 0 ? far : -far);
          materials[id] = values[id] >= 0.0f ? m : std::uint16_t{ 0 };
          ++first;
          continue;
        }
        std::size_t last = first + 1;
        while (last < ni && (everywhere || blocks.State[blockOf[0][last] + rowBlock] == 4))
        {
          ++last;
        }
        evaluateRun(centre, first, last, j, k);
        first = last;
      }
    }
  });
  if (everywhere)
  {
    evaluatedPoints = evaluated;
    return true;
  }
  // Then the band grows wherever an edge joins an evaluated point to one of another material that
  // took its block's (see SampleLattice).
  const bool grown = this->GrowBand(
    labelLattice,
    blocks,
    pointBlocks,
    [materials](std::uint32_t id) { return materials[id]; },
    [&blocks](std::size_t b) { return blocks.State[b] == 5; },
    evaluateRun);
  evaluatedPoints = evaluated;
  return grown;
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
