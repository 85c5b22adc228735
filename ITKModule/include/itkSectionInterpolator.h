/*=========================================================================
 *  DiscGuidedInterpolation: region-correspondence shape-based interpolation.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkSectionInterpolator_h
#define itkSectionInterpolator_h

#include "itkDiscGuidedInterpolationImageFilterEnums.h"
#include "itkGridSampler.h"
#include "itkInterpolatedDistanceFunction.h"
#include "itkMarchingTetrahedra.h"
#include "itkMaximalDiscs.h"
#include "itkMultiThreaderBase.h"
#include "itkProgressTransformer.h"
#include "itkRegionAlignment.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <ostream>
#include <vector>

namespace dgi
{

/** Everything that decides how a sequence of sections is interpolated. */
struct SectionInterpolationParameters
{
  using MethodEnum = itk::DiscGuidedInterpolationImageFilterEnums::Method;
  MethodEnum                                       Method{ MethodEnum::DiscGuidedAligned };
  itk::SignedChamferDistanceImageFilterEnums::Mask ChamferMask{
    itk::SignedChamferDistanceImageFilterEnums::Mask::Chamfer34
  };
  /** Margin in pixels around a label's bounding box within which its section distances are
   * computed where several labels are interpolated. */
  unsigned int              SectionMargin{ 16 };
  MaximalDiscParameters     Disc;
  RegionAlignmentParameters Alignment;
  double                    BandMarginPixels{ 2.0 };
  /** Largest angle in degrees between the moved interpolation direction and the plain one: a
   * correspondence nearly parallel to the planes would join far-apart parts of the sections
   * (see InterpolationGuidance). */
  double MaximumDirectionAngle{ 80.0 };
  /** A point inside both sections along the plain ray stays inside where its two regions are
   * one body, overlapping by at least IntersectionOverlap of the smaller (InterpolationGuidance,
   * RegionPairs). */
  bool   KeepIntersection{ true };
  double IntersectionOverlap{ 0.5 };
  /** With a correspondence: within IslandReachPixels pixels of a loose island (a piece of a
   * section of at most IslandMaximumPixels pixels, thinner than the discs' minimum radius,
   * outside the other section's object as it lies, that no region match places; LooseIslands)
   * the plain ray's value where it is larger
   * (InterpolationGuidance::Islands); a negative reach: the moved value everywhere. */
  long        IslandReachPixels{ 4 };
  std::size_t IslandMaximumPixels{ 16 };
  /** With a correspondence: a curvature term where the sections before and after a pair agree
   * on how the distance bends (InterpolatedLabelFunction::CurvatureTerm), on the union's
   * distance and on each label's (LabelDistance), at most CurvatureLimit times the gap; false
   * blends each pair linearly, as the paper does. */
  bool   Curvature{ true };
  double CurvatureLimit{ 1.0 };
  /** Several labels with a correspondence: a pair's labels are compared along the plain ray
   * where the plain projection lands more of the two sections' labelled pixels on their own
   * label than the union's correspondence does, by at least this fraction (ChooseLabelRays;
   * InterpolationGuidance::LabelsAlongPlainRays). Clearly more: near ties keep the moved ray. */
  double PlainLabelRayMargin{ 0.03 };
};

/** \class AnnotatedSection
 * \brief One annotated cross-section as the interpolation takes it: its pose, its label values
 * on the section grid (first in-plane index fastest) and its thickness (the extent of its pixels
 * across the plane, mm). A section is annotated for every label of its sequence: a label absent
 * from it is absent there (labels annotated on different slices are interpolated as sequences
 * of their own, SequenceCombination::LabelGroups).
 * \ingroup DiscGuidedInterpolation
 */
template <typename TLabel>
struct AnnotatedSection
{
  SectionPose         Pose;
  std::vector<TLabel> Pixels;
  double              Thickness{ 1.0 };
};

/** How the sequences of one interpolation are combined at a point. Orientations: every
 * sequence interpolates every label (slices along several axes; EvaluateSequences weighs them by
 * the inverse square of the distance to their nearer section). LabelGroups: each sequence
 * interpolates its own labels on its own sections (labels annotated on different slices);
 * the sequence with the largest union distance decides (EvaluateLabelGroups). */
enum class SequenceCombination
{
  Orientations,
  LabelGroups
};

/** \class SectionInterpolator
 * \brief The pipeline from annotated sections to the interpolated label function: signed
 * chamfer distances of the union and of each label, maximal discs, disc and point
 * correspondence (or centroid-guided pairs) between neighbouring sections, and the interpolated
 * label function over them. One code path for parallel and non-parallel sections: the
 * sequence's pair search and rays are general (SectionSequence). Work runs on the process
 * object's threader with its progress and abort flag.
 * \ingroup DiscGuidedInterpolation
 */
template <typename TLabel>
class SectionInterpolator
{
public:
  using Vec3 = section_math::Vec3;
  using MethodEnum = itk::DiscGuidedInterpolationImageFilterEnums::Method;
  using SectionList = std::vector<AnnotatedSection<TLabel>>;

  SectionInterpolator(const SectionInterpolator &) = delete;
  SectionInterpolator &
  operator=(const SectionInterpolator &) = delete;

  /** Builds everything for `sections` (sweep order, at least two) and the sorted labels, in
   * the passes below: the union's distances, each label's distances (several labels), then the
   * guidance between neighbouring sections (centroid-guided pairs, or maximal discs and the
   * disc and point correspondences), and the interpolated label function over them. The
   * disc-guided methods free the sections' pixels once they are read. */
  SectionInterpolator(SectionList &&                         sections,
                      const std::vector<TLabel> &            labels,
                      const SectionInterpolationParameters & parameters,
                      itk::ProcessObject *                   filter,
                      float                                  progressBegin,
                      float                                  progressEnd)
    : m_Labels(labels)
  {
    std::vector<SectionPose> poses;
    float                    farValue = 0.0f;
    for (const auto & s : sections)
    {
      poses.push_back(s.Pose);
      farValue = std::max(
        farValue,
        static_cast<float>(std::hypot(s.Pose.Size[0] * s.Pose.Spacing[0], s.Pose.Size[1] * s.Pose.Spacing[1])));
    }
    m_Sequence = SectionSequence(poses);
    m_Cap = 0.5 * std::max(sections.front().Thickness, sections.back().Thickness);
    const bool  multiLabel = labels.size() > 1;
    const float span = progressEnd - progressBegin;
    {
      // The union's masks, kept for the labels' distances (which mark the union's pixels of the
      // other labels occupied).
      std::vector<std::vector<unsigned char>> unionMasks;
      {
        itk::ProgressTransformer progress(progressBegin, progressBegin + span * (multiLabel ? 0.375f : 0.75f), filter);
        this->ComputeUnionDistances(
          sections, parameters, farValue, filter, progress.GetProcessObject(), multiLabel ? &unionMasks : nullptr);
      }
      if (multiLabel)
      {
        itk::ProgressTransformer progress(progressBegin + span * 0.375f, progressBegin + span * 0.75f, filter);
        this->ComputeLabelDistances(sections, unionMasks, parameters, farValue, filter, progress.GetProcessObject());
        this->IndexLabelCandidates(farValue, filter);
      }
    }
    // Guidance between each pair of neighbouring sections: maximal discs of every section, then
    // the disc and point correspondences of each pair (or the centroid-guided contour pairs).
    if (parameters.Method == MethodEnum::CentroidGuided)
    {
      this->ComputeCentroidPairs(parameters, filter);
    }
    else if (parameters.Method != MethodEnum::ShapeBased)
    {
      std::vector<std::vector<CorrespondingDisc>> discs(sections.size());
      std::vector<std::vector<CorrespondingDisc>> discsOfPairAfter(sections.size() - 1);
      this->ComputeDiscsAndRegions(sections, parameters, filter, discs, discsOfPairAfter);
      // The sections' pixels are read once more with several labels (ChooseLabelRays); a single
      // label's are freed before the correspondences' bands are built, where a large grid's run
      // peaks.
      if (!multiLabel)
      {
        SectionList().swap(sections);
      }
      this->ComputePairCorrespondences(parameters, filter, discs, discsOfPairAfter);
      if (multiLabel)
      {
        this->ChooseLabelRays(sections, parameters.PlainLabelRayMargin, filter);
        m_Guidance.LabelsAlongPlainRays = &m_LabelsAlongPlainRays;
        SectionList().swap(sections);
      }
    }
    m_Guidance.Curvature = this->CurvatureLimit(parameters);
    m_Guidance.MaximumSlope = std::tan(parameters.MaximumDirectionAngle * 3.14159265358979323846 / 180.0);
    m_Guidance.KeepIntersection = parameters.KeepIntersection;
    m_Function = std::make_unique<InterpolatedLabelFunction<TLabel>>(
      &m_Sequence, &m_Union, m_Labels, &m_LabelSections, m_Guidance);
    filter->UpdateProgress(progressEnd);
  }

  const InterpolatedLabelFunction<TLabel> &
  GetFunction() const
  {
    return *m_Function;
  }
  const SectionSequence &
  GetSequence() const
  {
    return m_Sequence;
  }
  const std::vector<TLabel> &
  GetLabels() const
  {
    return m_Labels;
  }
  /** The union's sections and the pair correspondences (empty for shape and centroid). */
  std::vector<CrossSection> &
  GetUnionSections()
  {
    return m_Union;
  }
  std::vector<PairCorrespondence> &
  GetCorrespondences()
  {
    return m_Correspondences;
  }
  const std::vector<std::array<std::size_t, 2>> &
  GetDiscCounts() const
  {
    return m_DiscCounts;
  }
  /** How far the interpolated shape can move away from the sections' objects (mm): the length
   * of the largest disc correspondence vector, plus what the curvature term can add. */
  double
  GetReach() const
  {
    return m_Reach;
  }
  /** How far beyond the outermost sections the objects end: half the end sections' thickness. */
  double
  GetCap() const
  {
    return m_Cap;
  }

  /** Grows the box [lo, hi] (coordinates along the orthonormal `axes` from `origin`) by the
   * object pixels of label `labelIndex` on its sections and their projections onto the
   * neighbouring planes (where the label fades out); false if no section holds the label. */
  bool
  GrowLabelBox(std::size_t labelIndex, const Vec3 & origin, const std::array<Vec3, 3> & axes, Vec3 & lo, Vec3 & hi)
    const
  {
    const std::vector<CrossSection> & own = m_Labels.size() > 1 ? m_LabelSections[labelIndex] : m_Union;
    const auto &                      poses = m_Sequence.GetPoses();
    bool                              any = false;
    auto                              grow = [&](const Vec3 & x) {
      const Vec3 r = x - origin;
      for (unsigned int d = 0; d < 3; ++d)
      {
        const double u = axes[d] * r;
        lo[d] = std::min(lo[d], u);
        hi[d] = std::max(hi[d], u);
      }
    };
    for (std::size_t k = 0; k < own.size(); ++k)
    {
      const auto & section = own[k];
      if (section.IsEmpty())
      {
        continue;
      }
      // The object's pixel box on this section.
      std::array<std::size_t, 2> objectLo, objectHi;
      if (!section.GetObjectBox(objectLo, objectHi))
      {
        continue;
      }
      any = true;
      const auto & pose = poses[k];
      for (const std::size_t i : { objectLo[0], objectHi[0] - 1 })
      {
        for (const std::size_t j : { objectLo[1], objectHi[1] - 1 })
        {
          const Vec3 x = pose.ToPhysical(static_cast<double>(i + section.GetBoxIndex()[0]),
                                         static_cast<double>(j + section.GetBoxIndex()[1]));
          grow(x);
          for (const std::size_t n : { k - 1, k + 1 })
          {
            if (n < poses.size()) // k - 1 wraps to a huge value for k = 0
            {
              grow(x - (poses[n].Normal * poses[n].Height(x)));
            }
          }
        }
      }
    }
    return any;
  }

private:
  /** The index of label v in m_Labels, or -1 (background, or a label not interpolated). */
  int
  LabelIndex(TLabel v) const
  {
    const auto it = std::lower_bound(m_Labels.begin(), m_Labels.end(), v);
    return v != TLabel{} && it != m_Labels.end() && *it == v ? static_cast<int>(it - m_Labels.begin()) : -1;
  }

  /** The union's signed distance on every section: the pixels of the interpolated labels,
   * over the union's box (its bounding box over the sections of the same grid size, plus the
   * margin, as each label's; the far-point rule beyond). `masks`, if given, receives each
   * section's union mask over its whole grid (1 on those pixels). */
  void
  ComputeUnionDistances(const SectionList &                       sections,
                        const SectionInterpolationParameters &    parameters,
                        float                                     farValue,
                        itk::ProcessObject *                      filter,
                        itk::ProcessObject *                      progress,
                        std::vector<std::vector<unsigned char>> * masks)
  {
    const std::size_t                       nSections = sections.size();
    itk::MultiThreaderBase *                threader = filter->GetMultiThreader();
    std::vector<std::vector<unsigned char>> unionMasks(nSections);
    std::vector<std::array<std::size_t, 4>> objectBoxes(nSections); // lo i, lo j, hi i, hi j (inclusive)
    threader->ParallelizeArray(
      0,
      nSections,
      [&](itk::SizeValueType k) {
        ThrowIfAborted(filter);
        const auto & s = sections[k];
        auto &       mask = unionMasks[k];
        mask.resize(s.Pixels.size());
        std::array<std::size_t, 4> b{ s.Pose.Size[0], s.Pose.Size[1], 0, 0 };
        for (std::size_t j = 0, p = 0; j < s.Pose.Size[1]; ++j)
        {
          for (std::size_t i = 0; i < s.Pose.Size[0]; ++i, ++p)
          {
            mask[p] = this->LabelIndex(s.Pixels[p]) >= 0 ? 1 : 0;
            if (mask[p])
            {
              GrowBox(b, { i, j, i, j });
            }
          }
        }
        objectBoxes[k] = b;
      },
      nullptr);
    using Size2 = std::array<std::size_t, 2>;
    std::map<Size2, std::array<std::size_t, 4>> boxes;
    for (std::size_t k = 0; k < nSections; ++k)
    {
      const auto & b = objectBoxes[k];
      if (b[0] > b[2])
      {
        continue; // no pixel of the union
      }
      GrowBox(boxes.try_emplace(sections[k].Pose.Size, b).first->second, b);
    }
    m_Union.resize(nSections);
    threader->ParallelizeArray(
      0,
      nSections,
      [&](itk::SizeValueType k) {
        ThrowIfAborted(filter);
        const auto & s = sections[k];
        const auto   it = boxes.find(s.Pose.Size);
        Size2        lo{ 0, 0 }, size = s.Pose.Size;
        if (it != boxes.end())
        {
          Size2 hi;
          MarginBox(it->second, s.Pose.Size, parameters.SectionMargin, lo, hi);
          size = { hi[0] - lo[0], hi[1] - lo[1] };
        }
        m_Union[k] = CrossSection(s.Pose, unionMasks[k], lo, size, parameters.ChamferMask, farValue);
        if (!masks)
        {
          std::vector<unsigned char>().swap(unionMasks[k]);
        }
      },
      progress);
    if (masks)
    {
      *masks = std::move(unionMasks);
    }
  }

  /** Grows a bounding box (lo i, lo j, hi i, hi j, inclusive) to hold another. */
  static void
  GrowBox(std::array<std::size_t, 4> & box, const std::array<std::size_t, 4> & other)
  {
    box = {
      std::min(box[0], other[0]), std::min(box[1], other[1]), std::max(box[2], other[2]), std::max(box[3], other[3])
    };
  }

  /** A bounding box (lo i, lo j, hi i, hi j, inclusive) grown by `margin` pixels and clipped to
   * the grid: `lo` inclusive, `hi` exclusive. */
  static void
  MarginBox(const std::array<std::size_t, 4> & b,
            const std::array<std::size_t, 2> & grid,
            std::size_t                        margin,
            std::array<std::size_t, 2> &       lo,
            std::array<std::size_t, 2> &       hi)
  {
    lo = { b[0] > margin ? b[0] - margin : 0, b[1] > margin ? b[1] - margin : 0 };
    hi = { std::min(grid[0], b[2] + 1 + margin), std::min(grid[1], b[3] + 1 + margin) };
  }

  /** Each label's signed distance on every section, over the label's box (empty where the label
   * is absent); `unionMasks` are ComputeUnionDistances' masks. */
  void
  ComputeLabelDistances(const SectionList &                             sections,
                        const std::vector<std::vector<unsigned char>> & unionMasks,
                        const SectionInterpolationParameters &          parameters,
                        float                                           farValue,
                        itk::ProcessObject *                            filter,
                        itk::ProcessObject *                            progress)
  {
    const std::size_t        nSections = sections.size();
    itk::MultiThreaderBase * threader = filter->GetMultiThreader();
    const auto &             labels = m_Labels;
    // Each label's box: its bounding box over the sections of the same grid size, plus the
    // margin (parallel slices of one image share one box per label).
    using Size2 = std::array<std::size_t, 2>;
    std::vector<std::map<Size2, std::array<std::size_t, 4>>> boxes(labels.size());
    for (std::size_t k = 0; k < nSections; ++k)
    {
      const auto & s = sections[k];
      for (std::size_t j = 0, p = 0; j < s.Pose.Size[1]; ++j)
      {
        for (std::size_t i = 0; i < s.Pose.Size[0]; ++i, ++p)
        {
          const int l = this->LabelIndex(s.Pixels[p]);
          if (l < 0)
          {
            continue;
          }
          const std::array<std::size_t, 4> pixel{ i, j, i, j };
          GrowBox(boxes[l].try_emplace(s.Pose.Size, pixel).first->second, pixel);
        }
      }
    }
    m_LabelSections.assign(labels.size(), std::vector<CrossSection>(nSections));
    const std::size_t margin = parameters.SectionMargin;
    threader->ParallelizeArray(
      0,
      labels.size() * nSections,
      [&](itk::SizeValueType job) {
        ThrowIfAborted(filter);
        const std::size_t l = job / nSections;
        const std::size_t k = job % nSections;
        const auto &      s = sections[k];
        const auto        it = boxes[l].find(s.Pose.Size);
        if (it == boxes[l].end())
        {
          m_LabelSections[l][k] = CrossSection::Empty(s.Pose, farValue);
          return;
        }
        Size2 lo, hi;
        MarginBox(it->second, s.Pose.Size, margin, lo, hi);
        // The label's pixels, over its box (all the section reads); the union's pixels of the
        // other labels are occupied: no corner contact of this label runs through them
        // (CrossSection).
        const auto &               inUnion = unionMasks[k];
        const Size2                size{ hi[0] - lo[0], hi[1] - lo[1] };
        std::vector<unsigned char> box(size[0] * size[1]);
        for (std::size_t j = lo[1], b = 0; j < hi[1]; ++j)
        {
          for (std::size_t p = lo[0] + j * s.Pose.Size[0], end = hi[0] + j * s.Pose.Size[0]; p < end; ++p, ++b)
          {
            box[b] = s.Pixels[p] == labels[l] ? 1 : inUnion[p] ? CrossSection::Occupied : 0;
          }
        }
        m_LabelSections[l][k] = CrossSection::OfBox(s.Pose, box, lo, size, parameters.ChamferMask, farValue);
      },
      progress);
  }

  /** Each section's index of the labels near its points (LabelCandidates), for the search of
   * the largest label distance. A label is listed where its distance can reach -8 pixels: a
   * point inside the union is rarely farther from its nearest label; where it is, every label
   * is sampled. */
  void
  IndexLabelCandidates(float farValue, itk::ProcessObject * filter)
  {
    const std::size_t nSections = m_Union.size();
    m_Candidates.assign(nSections, LabelCandidates());
    filter->GetMultiThreader()->ParallelizeArray(
      0,
      nSections,
      [&](itk::SizeValueType k) {
        const auto & spacing = m_Union[k].GetPose().Spacing;
        const double reach = std::min(static_cast<double>(LabelCandidates::Tile) * std::max(spacing[0], spacing[1]),
                                      0.5 * static_cast<double>(farValue));
        m_Candidates[k] = LabelCandidates(m_LabelSections, k, reach);
      },
      nullptr);
    m_Guidance.Candidates = &m_Candidates;
  }

  /** Centroid-guided interpolation: the contour pairs of neighbouring sections. */
  void
  ComputeCentroidPairs(const SectionInterpolationParameters & parameters, itk::ProcessObject * filter)
  {
    const std::size_t        nSections = m_Union.size();
    itk::MultiThreaderBase * threader = filter->GetMultiThreader();
    m_Centroid.resize(nSections - 1);
    threader->ParallelizeArray(
      0,
      nSections - 1,
      [&](itk::SizeValueType k) {
        ThrowIfAborted(filter);
        m_Centroid[k] = CentroidGuidedPair(m_Union[k], m_Union[k + 1], parameters.ChamferMask);
      },
      nullptr);
    m_Guidance.Centroid = &m_Centroid;
  }

  /** The maximal discs of every section (with their labels and, for the aligned method, their
   * regions) and the disc counts; each section's list goes to its two pairs: `discs[k]` to
   * pair k - 1 (its B), `discsOfPairAfter[k]` to pair k (its A). */
  void
  ComputeDiscsAndRegions(const SectionList &                           sections,
                         const SectionInterpolationParameters &        parameters,
                         itk::ProcessObject *                          filter,
                         std::vector<std::vector<CorrespondingDisc>> & discs,
                         std::vector<std::vector<CorrespondingDisc>> & discsOfPairAfter)
  {
    const std::size_t        nSections = sections.size();
    itk::MultiThreaderBase * threader = filter->GetMultiThreader();
    const bool               multiLabel = m_Labels.size() > 1;
    MaximalDiscParameters    discParameters = parameters.Disc;
    if (parameters.Method == MethodEnum::DiscGuided1999)
    {
      discParameters.External = false; // the earlier method has internal discs only
    }
    m_DiscCounts.assign(nSections, { { 0, 0 } });
    const bool                    aligned = parameters.Method == MethodEnum::DiscGuidedAligned;
    std::vector<SectionRegions> & regions = m_Regions;
    regions.resize(aligned || parameters.KeepIntersection ? nSections : 0);
    threader->ParallelizeArray(
      0,
      nSections,
      [&](itk::SizeValueType k) {
        ThrowIfAborted(filter);
        const auto & pose = sections[k].Pose;
        const auto   extracted = ExtractMaximalDiscs(m_Union[k], discParameters);
        discs[k].reserve(extracted.size());
        for (const auto & d : extracted)
        {
          CorrespondingDisc c;
          c.Disc = d;
          if (multiLabel && d.Internal)
          {
            const auto i = static_cast<std::size_t>(std::lround(d.Centre[0]));
            const auto j = static_cast<std::size_t>(std::lround(d.Centre[1]));
            if (i < pose.Size[0] && j < pose.Size[1])
            {
              c.Label = static_cast<unsigned int>(this->LabelIndex(sections[k].Pixels[i + j * pose.Size[0]]) + 1);
            }
          }
          discs[k].push_back(c);
        }
        if (!regions.empty())
        {
          regions[k] = FindSectionRegions(m_Union[k]);
          if (multiLabel)
          {
            for (auto & region : regions[k].Regions)
            {
              std::map<int, std::size_t> votes;
              for (const auto & p : region.Pixels)
              {
                ++votes[this->LabelIndex(sections[k].Pixels[p[0] + p[1] * pose.Size[0]])];
              }
              const auto most = std::max_element(
                votes.begin(), votes.end(), [](const auto & x, const auto & y) { return x.second < y.second; });
              region.StructureLabel = most != votes.end() ? static_cast<unsigned int>(most->first + 1) : 0u;
            }
          }
          if (aligned)
          {
            AssignDiscRegions(discs[k], regions[k], pose.Spacing);
          }
        }
        auto & count = m_DiscCounts[k];
        for (const auto & d : discs[k])
        {
          ++count[d.Disc.Internal ? 0 : 1];
        }
        // Section k's discs serve two pairs: a copy goes to pair k (its A) and the list
        // itself, moved, to pair k - 1 (its B); section 0's serves pair 0 alone. One copy per
        // section instead of two: fewer first touches of new memory.
        if (k + 1 < nSections)
        {
          discsOfPairAfter[k] = k == 0 ? std::move(discs[k]) : discs[k];
        }
      },
      nullptr);
  }

  /** Per pair of sections, whether its labels are compared along the plain ray
   * (InterpolationGuidance::LabelsAlongPlainRays): where the plain projection of each labelled
   * pixel of either section onto the other lands on its own label at least 1 + margin times as
   * often as the union's correspondence from that pixel does. On the development maps
   * (doc/methods.md, "Several labels") the tiled brain atlases' pairs mostly choose the plain
   * ray, the tract atlas's and the organ maps' the moved one. */
  void
  ChooseLabelRays(const SectionList & sections, double margin, itk::ProcessObject * filter)
  {
    const std::size_t nPairs = m_Correspondences.size();
    m_LabelsAlongPlainRays.assign(nPairs, 0);
    ParallelizeInterleaved(filter->GetMultiThreader(), nPairs, [&](itk::SizeValueType k) {
      ThrowIfAborted(filter);
      std::size_t plainAgree = 0, movedAgree = 0;
      for (const bool fromA : { true, false })
      {
        const auto &              self = sections[fromA ? k : k + 1];
        const auto &              other = sections[fromA ? k + 1 : k];
        const auto &              field = fromA ? m_Correspondences[k].OnA : m_Correspondences[k].OnB;
        const SectionPairGeometry geometry(self.Pose, other.Pose);
        const auto &              size = self.Pose.Size;
        const auto &              otherSize = other.Pose.Size;
        auto                      labelAt = [&](double i, double j) {
          const long x = std::lround(i), y = std::lround(j);
          if (x < 0 || y < 0 || x >= static_cast<long>(otherSize[0]) || y >= static_cast<long>(otherSize[1]))
          {
            return -1;
          }
          return this->LabelIndex(
            other.Pixels[static_cast<std::size_t>(x) + static_cast<std::size_t>(y) * otherSize[0]]);
        };
        for (std::size_t j = 0; j < size[1]; ++j)
        {
          for (std::size_t i = 0; i < size[0]; ++i)
          {
            const int l = this->LabelIndex(self.Pixels[i + j * size[0]]);
            if (l < 0)
            {
              continue;
            }
            const double x = static_cast<double>(i), y = static_cast<double>(j);
            double       oi, oj, di = 0.0, dj = 0.0;
            geometry.AToB(x, y, oi, oj);
            if (!field.IsEmpty())
            {
              SectionPairGeometry::ToPixelVector(other.Pose, field.Sample(x, y), di, dj);
            }
            plainAgree += labelAt(oi, oj) == l;
            movedAgree += labelAt(oi + di, oj + dj) == l;
          }
        }
      }
      m_LabelsAlongPlainRays[k] =
        static_cast<double>(plainAgree) >= (1.0 + margin) * static_cast<double>(movedAgree) ? 1 : 0;
    });
  }

  /** Each pair's correspondence (disc and point correspondences, or local centroids), its
   * region matches (aligned method) and bodies (KeepIntersection), and the reach of the
   * largest correspondence. */
  void
  ComputePairCorrespondences(const SectionInterpolationParameters &        parameters,
                             itk::ProcessObject *                          filter,
                             std::vector<std::vector<CorrespondingDisc>> & discs,
                             std::vector<std::vector<CorrespondingDisc>> & discsOfPairAfter)
  {
    const std::size_t             nSections = m_Union.size();
    itk::MultiThreaderBase *      threader = filter->GetMultiThreader();
    const bool                    aligned = parameters.Method == MethodEnum::DiscGuidedAligned;
    std::vector<SectionRegions> & regions = m_Regions;
    const auto kind = parameters.Method == MethodEnum::DiscGuided1999 ? CorrespondenceFieldKind::LocalCentroids
                                                                      : CorrespondenceFieldKind::PointCorrespondence;
    m_Correspondences.resize(nSections - 1);
    m_Bodies.resize(parameters.KeepIntersection ? nSections - 1 : 0);
    const bool islands = parameters.IslandReachPixels >= 0 && !regions.empty();
    m_Islands.assign(islands ? nSections - 1 : 0, LooseIslands());
    ParallelizeInterleaved(threader, nSections - 1, [&](itk::SizeValueType k) {
      ThrowIfAborted(filter);
      std::vector<CorrespondingDisc> discsA = std::move(discsOfPairAfter[k]);
      std::vector<CorrespondingDisc> discsB = std::move(discs[k + 1]);
      if (!m_Bodies.empty())
      {
        m_Bodies[k] =
          RegionPairs(m_Union[k], regions[k], m_Union[k + 1], regions[k + 1], parameters.IntersectionOverlap);
      }
      std::vector<RegionMatch> matches;
      if (aligned)
      {
        matches = MatchRegions(m_Union[k], regions[k], m_Union[k + 1], regions[k + 1], parameters.Alignment);
        SetAlignmentPriors(discsA, matches, true);
        SetAlignmentPriors(discsB, matches, false);
      }
      if (islands)
      {
        const auto & spacing = m_Union[k].GetPose().Spacing;
        m_Islands[k] = LooseIslands(m_Union[k],
                                    regions[k],
                                    m_Union[k + 1],
                                    regions[k + 1],
                                    matches,
                                    parameters.Disc.MinimumRadiusPixels * std::min(spacing[0], spacing[1]),
                                    parameters.IslandMaximumPixels,
                                    parameters.IslandReachPixels);
      }
      m_Correspondences[k] = BuildPairCorrespondence(m_Union[k],
                                                     m_Union[k + 1],
                                                     std::move(discsA),
                                                     std::move(discsB),
                                                     kind,
                                                     parameters.BandMarginPixels,
                                                     this->CurvatureLimit(parameters));
    });
    m_Guidance.Correspondence = &m_Correspondences;
    m_Guidance.Islands = nullptr;
    if (std::any_of(m_Islands.begin(), m_Islands.end(), [](const LooseIslands & i) { return !i.IsEmpty(); }))
    {
      m_Guidance.Islands = &m_Islands;
    }
    if (!m_Bodies.empty())
    {
      m_Guidance.Regions = &m_Regions;
      m_Guidance.Bodies = &m_Bodies;
    }
    for (const auto & pair : m_Correspondences)
    {
      for (const auto * list : { &pair.DiscsA, &pair.DiscsB })
      {
        for (const auto & d : *list)
        {
          m_Reach = std::max(m_Reach, std::sqrt(d.Vector * d.Vector));
        }
      }
    }
    // The curvature term raises a value by at most Curvature Gap / 4 (at mid-gap), and outside
    // an object a section's distance falls by at least 0.94 mm per mm (the chamfer metric's
    // shortest diagonal against the Euclidean): half of it bounds how far the term moves the
    // zero level.
    double gap = 0.0;
    for (const auto & pair : m_Correspondences)
    {
      gap = std::max(gap, pair.LargestGap);
    }
    m_Reach += 0.5 * this->CurvatureLimit(parameters) * gap;
  }

  /** The curvature term's limit (InterpolationGuidance::Curvature): 0 where it is off, and for
   * the methods without a correspondence (shape-based, centroid-guided). */
  static double
  CurvatureLimit(const SectionInterpolationParameters & parameters)
  {
    const bool guided = itk::DiscGuidedInterpolationImageFilterEnums::MovesAlongCorrespondence(parameters.Method);
    return parameters.Curvature && guided ? parameters.CurvatureLimit : 0.0;
  }

  /** fn(k) for k in [0, n) on the threader's work units, the jobs dealt to the units in turn
   *: ParallelizeArray hands each unit one contiguous run, and neighbouring sections cost
   * alike, so a costly stretch of the stack would land on one unit. */
  template <typename TFunction>
  static void
  ParallelizeInterleaved(itk::MultiThreaderBase * threader, std::size_t n, TFunction fn)
  {
    const std::size_t units =
      std::max<std::size_t>(1, std::min<std::size_t>(n, static_cast<std::size_t>(threader->GetNumberOfWorkUnits())));
    threader->ParallelizeArray(
      0,
      units,
      [&](itk::SizeValueType u) {
        for (std::size_t k = static_cast<std::size_t>(u); k < n; k += units)
        {
          fn(static_cast<itk::SizeValueType>(k));
        }
      },
      nullptr);
  }

  std::vector<TLabel>                                m_Labels;
  SectionSequence                                    m_Sequence;
  std::vector<CrossSection>                          m_Union;
  std::vector<std::vector<CrossSection>>             m_LabelSections;
  std::vector<LabelCandidates>                       m_Candidates; // several labels: per section
  std::vector<PairCorrespondence>                    m_Correspondences;
  std::vector<char>                                  m_LabelsAlongPlainRays; // several labels: per pair
  std::vector<SectionRegions>                        m_Regions;              // disc-guided: per section
  std::vector<RegionPairs>                           m_Bodies;               // KeepIntersection: per pair
  std::vector<LooseIslands>                          m_Islands;              // disc-guided: per pair
  std::vector<CentroidGuidedPair>                    m_Centroid;
  std::vector<std::array<std::size_t, 2>>            m_DiscCounts;
  InterpolationGuidance                              m_Guidance;
  std::unique_ptr<InterpolatedLabelFunction<TLabel>> m_Function;
  double                                             m_Reach{ 0.0 };
  double                                             m_Cap{ 0.5 };
};

/** The weights of several sequences over one volume (a label map annotated along more than one
 * axis) at one point. Linear interpolation between two sections at distances a and b from x errs
 * by up to a b / 2 times the second derivative across them, so a sequence counts with weight
 * (a b)^-8 (relative to the smallest a b, which keeps the powers finite): where one orientation's
 * sections are much nearer in that sense it decides almost alone, and where the two are alike
 * they are averaged. (The earlier weight, the inverse square of the distance to the nearer
 * section, ignored the farther one: a coarse orientation near one of its sections pulled a fine
 * one down; doc/methods.md.) */
class SequenceWeights
{
public:
  /** Adds a sequence whose ray at x has parameter t over a gap of `gap` mm; returns false where x
   * lies on one of its sections (that section alone then decides). */
  bool
  Add(double t, double gap)
  {
    const double ab = (t * gap) * ((1.0 - t) * gap);
    if (!(ab > 0.0))
    {
      return false;
    }
    m_Products.push_back(ab);
    m_Smallest = std::min(m_Smallest, ab);
    return true;
  }
  /** The weight of the i-th sequence added. */
  double
  Weight(std::size_t i) const
  {
    const double r = m_Smallest / m_Products[i];
    const double r2 = r * r, r4 = r2 * r2;
    return r4 * r4;
  }
  /** The a b of the i-th sequence added (the smaller, the more it counts). */
  double
  Product(std::size_t i) const
  {
    return m_Products[i];
  }
  std::size_t
  Size() const
  {
    return m_Products.size();
  }

private:
  std::vector<double> m_Products;
  double              m_Smallest{ std::numeric_limits<double>::infinity() };
};

/** Several sequences over one volume: at x, each sequence whose sections span x gives its
 * interpolated distance d_q, and they are averaged with SequenceWeights. On a section of one
 * sequence, that section alone decides, so every annotated slice is reproduced. The label inside
 * comes from the sequence of largest weight that puts x inside. Returns the label; `distance`
 * receives the combined distance (-infinity where no sequence spans x). */
template <typename TLabel>
TLabel
EvaluateSequences(const std::vector<const SectionInterpolator<TLabel> *> & sequences,
                  const section_math::Vec3 &                               x,
                  double &                                                 distance)
{
  SequenceWeights     weights;
  std::vector<double> values;
  std::vector<TLabel> labels;
  for (const auto * q : sequences)
  {
    SectionSequence::Ray ray;
    if (!q->GetSequence().ComputeRay(x, ray))
    {
      continue;
    }
    double       d;
    const TLabel v = q->GetFunction().EvaluateOnRay(ray, d);
    if (!weights.Add(ray.T, ray.Gap))
    {
      distance = d; // on a section of this sequence
      return v;
    }
    values.push_back(d);
    labels.push_back(v);
  }
  if (values.empty())
  {
    distance = -std::numeric_limits<double>::infinity();
    return TLabel{};
  }
  double sum = 0.0, total = 0.0, best = std::numeric_limits<double>::infinity();
  TLabel label{};
  for (std::size_t i = 0; i < values.size(); ++i)
  {
    sum += weights.Weight(i) * values[i];
    total += weights.Weight(i);
    if (values[i] >= 0.0 && weights.Product(i) < best)
    {
      best = weights.Product(i);
      label = labels[i];
    }
  }
  distance = sum / total;
  return distance >= 0.0 ? label : TLabel{};
}

/** The surface distance of label `labelIndex` combined over several sequences with the weights
 * of EvaluateSequences; where no sequence spans x, the largest of their capped extrusions. */
template <typename TLabel>
double
SurfaceDistanceOfSequences(const std::vector<const SectionInterpolator<TLabel> *> & sequences,
                           const section_math::Vec3 &                               x,
                           std::size_t                                              labelIndex)
{
  SequenceWeights     weights;
  std::vector<double> values;
  double              outside = -std::numeric_limits<double>::infinity();
  for (const auto * q : sequences)
  {
    SectionSequence::Ray ray;
    if (!q->GetSequence().ComputeRay(x, ray))
    {
      outside = std::max(outside, q->GetFunction().SurfaceDistance(x, labelIndex, q->GetCap()));
      continue;
    }
    const double d = q->GetFunction().SurfaceDistanceOnRay(ray, labelIndex);
    if (!weights.Add(ray.T, ray.Gap))
    {
      return d;
    }
    values.push_back(d);
  }
  if (values.empty())
  {
    return outside;
  }
  double sum = 0.0, total = 0.0;
  for (std::size_t i = 0; i < values.size(); ++i)
  {
    sum += weights.Weight(i) * values[i];
    total += weights.Weight(i);
  }
  return sum / total;
}

/** Label groups (SequenceCombination::LabelGroups): each sequence interpolates its own labels
 * on its own sections. At x the sequence with the largest union distance decides (the first on
 * ties), so that two groups that meet split the space between them where their interpolated
 * objects are equally deep. Returns the label (0 where no group puts x inside); `distance`
 * receives the largest union distance (-infinity where no sequence spans x). */
template <typename TLabel>
TLabel
EvaluateLabelGroups(const std::vector<const SectionInterpolator<TLabel> *> & groups,
                    const section_math::Vec3 &                               x,
                    double &                                                 distance)
{
  distance = -std::numeric_limits<double>::infinity();
  TLabel label{};
  for (const auto * q : groups)
  {
    double       d;
    const TLabel v = q->GetFunction().Evaluate(x, d);
    if (d > distance)
    {
      distance = d;
      label = v;
    }
  }
  return distance >= 0.0 ? label : TLabel{};
}

/** The surface distance of `label` over label groups: its own group's surface distance, limited
 * where another group's union is deeper (the split of EvaluateLabelGroups); beyond the span of
 * its group's sections, the group's capped extrusion alone. */
template <typename TLabel>
double
SurfaceDistanceOfLabelGroups(const std::vector<const SectionInterpolator<TLabel> *> & groups,
                             const section_math::Vec3 &                               x,
                             TLabel                                                   label)
{
  double own = -std::numeric_limits<double>::infinity();
  double ownUnion = own, other = own;
  for (const auto * q : groups)
  {
    const auto &         labels = q->GetLabels();
    const auto           it = std::lower_bound(labels.begin(), labels.end(), label);
    SectionSequence::Ray ray;
    const double         u = q->GetFunction().UnionDistance(x, ray);
    if (it != labels.end() && *it == label)
    {
      own = q->GetFunction().SurfaceDistance(x, static_cast<std::size_t>(it - labels.begin()), q->GetCap());
      ownUnion = u;
    }
    else
    {
      other = std::max(other, u);
    }
  }
  if (ownUnion == -std::numeric_limits<double>::infinity())
  {
    return own;
  }
  return std::min(own, ownUnion - other);
}

} // namespace dgi

#endif
