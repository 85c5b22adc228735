/*=========================================================================
 *  DiscGuidedInterpolation: region-correspondence shape-based interpolation.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkDiscGuidedInterpolatedDistance_h
#define itkDiscGuidedInterpolatedDistance_h

#include "itkDataObject.h"
#include "itkObjectFactory.h"
#include "itkSectionInterpolator.h"

#include <memory>
#include <vector>

namespace itk
{

/** \class DiscGuidedInterpolatedDistance
 * \brief The interpolated signed distance of every label at any 3-D point, as a pipeline data
 * object: what DiscGuidedInterpolationImageFilter computed from the sections (one sequence of
 * sections, or one per axis for slices across several axes), handed to
 * DiscGuidedInterpolationSurfaceFilter, which samples it on its lattice.
 *
 * It holds the sequences' interpolations (sections' distances, correspondences, distance
 * function) and the labels they interpolate, and the memory estimate of the interpolation that
 * made it (the surface filter's estimates add to it). Empty until the interpolation filter ran
 * with KeepDistanceFunction on.
 * \ingroup DiscGuidedInterpolation
 */
template <typename TLabel>
class ITK_TEMPLATE_EXPORT DiscGuidedInterpolatedDistance : public DataObject
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(DiscGuidedInterpolatedDistance);

  using Self = DiscGuidedInterpolatedDistance;
  using Superclass = DataObject;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;
  using LabelType = TLabel;
  using InterpolatorType = dgi::SectionInterpolator<TLabel>;
  using LabelListType = std::vector<TLabel>;

  itkNewMacro(Self);
  itkTypeMacro(DiscGuidedInterpolatedDistance, DataObject);

  /** Takes the sequences' interpolations, the sorted labels they interpolate, how they are
   * combined and the memory estimate of the run that made them (bytes). */
  void
  SetSequences(std::vector<std::unique_ptr<InterpolatorType>> sequences,
               const LabelListType &                          labels,
               dgi::SequenceCombination                       combination,
               double                                         runBytes)
  {
    m_Sequences.clear();
    m_SequenceList.clear();
    for (auto & sequence : sequences)
    {
      m_SequenceList.push_back(sequence.get());
      m_Sequences.push_back(std::shared_ptr<const InterpolatorType>(std::move(sequence)));
    }
    m_Labels = labels;
    m_Combination = combination;
    m_RunBytes = runBytes;
    this->Modified();
  }

  /** How the sequences are combined (one per orientation, or one per group of labels). */
  dgi::SequenceCombination
  GetCombination() const
  {
    return m_Combination;
  }

  /** The surface distance of label `labelIndex` (an index into GetLabels) at x, combined over
   * the sequences (SurfaceDistanceOfSequences, SurfaceDistanceOfLabelGroups). */
  double
  SurfaceDistance(const dgi::section_math::Vec3 & x, std::size_t labelIndex) const
  {
    if (m_SequenceList.size() == 1)
    {
      return m_SequenceList[0]->GetFunction().SurfaceDistance(x, labelIndex, m_SequenceList[0]->GetCap());
    }
    if (m_Combination == dgi::SequenceCombination::LabelGroups)
    {
      return dgi::SurfaceDistanceOfLabelGroups(m_SequenceList, x, m_Labels[labelIndex]);
    }
    return dgi::SurfaceDistanceOfSequences(m_SequenceList, x, labelIndex);
  }

  /** The sequences, in the order in which EvaluateSequences and SurfaceDistanceOfSequences
   * combine them. */
  const std::vector<const InterpolatorType *> &
  GetSequences() const
  {
    return m_SequenceList;
  }

  const LabelListType &
  GetLabels() const
  {
    return m_Labels;
  }

  /** The memory estimate of the interpolation that made this (bytes). */
  double
  GetRunBytes() const
  {
    return m_RunBytes;
  }

  bool
  IsEmpty() const
  {
    return m_Sequences.empty();
  }

  /** Frees the sequences (the pipeline's release of this data). */
  void
  Initialize() override
  {
    Superclass::Initialize();
    m_Sequences.clear();
    m_SequenceList.clear();
    m_Labels.clear();
    m_Combination = dgi::SequenceCombination::Orientations;
    m_RunBytes = 0.0;
  }

  /** Shares the sequences of another distance (the pipeline's graft). */
  void
  Graft(const DataObject * data) override
  {
    if (const auto * other = dynamic_cast<const Self *>(data))
    {
      m_Sequences = other->m_Sequences;
      m_SequenceList = other->m_SequenceList;
      m_Labels = other->m_Labels;
      m_Combination = other->m_Combination;
      m_RunBytes = other->m_RunBytes;
    }
  }

protected:
  DiscGuidedInterpolatedDistance() = default;
  ~DiscGuidedInterpolatedDistance() override = default;

  void
  PrintSelf(std::ostream & os, Indent indent) const override
  {
    Superclass::PrintSelf(os, indent);
    os << indent << "Sequences: " << m_Sequences.size() << std::endl;
    os << indent << "Labels: " << m_Labels.size() << std::endl;
    os << indent << "RunBytes: " << m_RunBytes << std::endl;
  }

private:
  std::vector<std::shared_ptr<const InterpolatorType>> m_Sequences;
  std::vector<const InterpolatorType *>                m_SequenceList;
  LabelListType                                        m_Labels;
  dgi::SequenceCombination                             m_Combination{ dgi::SequenceCombination::Orientations };
  double                                               m_RunBytes{ 0.0 };
};

} // namespace itk

#endif
