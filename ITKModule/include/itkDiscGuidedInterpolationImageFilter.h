/*=========================================================================
 *  DiscGuidedInterpolation: region-correspondence shape-based interpolation.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkDiscGuidedInterpolationImageFilter_h
#define itkDiscGuidedInterpolationImageFilter_h

#include "itkDiscGuidedInterpolatedDistance.h"
#include "itkDiscGuidedInterpolationImageFilterEnums.h"
#include "itkDiscGuidedInterpolationMemory.h"
#include "itkImageToImageFilter.h"
#include "itkSectionInterpolator.h"

#include <map>
#include <ostream>
#include <string>
#include <vector>

namespace itk
{
namespace interpolation_detail
{
template <typename TImage>
struct LabelOccupancy;
} // namespace interpolation_detail

/** \class DiscGuidedInterpolationImageFilter
 * \brief Dense label map from a sparsely annotated one, by shape-based interpolation of
 * signed chamfer distances, guided by region (maximal disc) correspondence.
 *
 * Pipeline: the annotated slices become cross-sections with poses (itkCrossSection.h), each
 * with its signed chamfer distance (itkSignedChamferDistanceImageFilter.h); an interpolated
 * distance function gives the label at any 3-D point (itkInterpolatedDistanceFunction.h); the
 * grid sampler evaluates it on the output grid (itkGridSampler.h).
 *
 * - Slice axis: SliceAxis = -1 (default) detects the axis along which the annotated slices are
 *   separated (the axis whose annotated slices fill the smallest fraction of their span).
 * - Annotated slices: by default, the slices holding a voxel of any label (what a user drew);
 *   or an explicit list for all labels (SetAnnotatedSlices) or per label
 *   (SetLabelAnnotatedSlices). A listed slice may be empty, which caps the object there.
 *   Adjacent annotated slices are fine.
 * - Shared or per-label slices (SetLabelSlices): shared, a slice annotated for one label is
 *   annotated for all, and a label absent from it ends there (fading out by mid-gap, see
 *   InterpolateLabelAlongRay); per-label, each label is interpolated between its own slices only,
 *   labels with different slices apart, and where two such groups meet the deeper one wins.
 *   Auto decides from the map: per-label where the labels' own slices interleave (within the
 *   span of each label's own slices, more than a fifth of all the annotated slices lack the
 *   label, summed over the labels), or where per-label lists were given; else shared.
 * - Labels: by default every non-zero label present; SetLabels restricts to some. Voxels of
 *   the other labels are kept as they are; all other voxels are overwritten.
 * - Several labels: the union is interpolated, then each voxel inside it takes the label of
 *   largest interpolated distance: no gaps and no overlaps between touching labels.
 * - Beyond the outermost annotated slices: background (as Slicer's fill between slices).
 * - Annotated slices are reproduced exactly.
 *
 * - Slices along more than one axis (some axial, some sagittal, some coronal): detected where
 *   SliceAxis is -1 and no slice list is given, from the slices most of whose labelled voxels
 *   have no labelled voxel on the neighbouring slices along that axis (at least two such slices
 *   on at least two axes). Each axis's slices are interpolated as their own sequence; at each
 *   voxel the sequences' distances are averaged with weights inversely proportional to the
 *   square of the distance to each one's nearer section (EvaluateSequences: an orientation counts
 *   the more, the nearer its sections; the maximum, the union of the reconstructions, lets a
 *   far orientation overgrow a near one), and the annotated slices keep their voxels.
 *
 * Oriented cross-sections (freehand 3-D ultrasound, oblique annotations): instead of a label
 * map, give single-slice images (size 1 along one axis, any direction cosines) in sweep order
 * with AddSection, and the output grid as a reference image (SetReferenceImage: its geometry,
 * not its values) or as a spacing (SetOutputSpacing: the sections' bounding box, axes along
 * LPS). They take the same code path as the slices of a label map (SectionInterpolator): the
 * neighbour pair of each point from the signed plane distances, weights from the two distances
 * along the average normal, the correspondence-guided direction with its slope across the planes
 * bounded (MaximumDirectionAngle). Normals are made consistent along the sweep (so that
 * neighbouring sections face the same way: each section's normal is flipped to agree with the previous one, and all of
 * them so that the sweep advances along them); sections that are all parallel are sorted by position. Parallel sections
 * give bit for bit the labels of the same slices in a label map.
 *
 * The output has the input's (or the reference's) geometry and the input's pixel type. Errors
 * (an empty map, a single annotated slice, a label absent from the map, invalid geometry,
 * coincident or perpendicular sections) raise an itk::ExceptionObject whose message names the
 * problem.
 *
 * \ingroup DiscGuidedInterpolation
 */
template <typename TLabelImage>
class ITK_TEMPLATE_EXPORT DiscGuidedInterpolationImageFilter : public ImageToImageFilter<TLabelImage, TLabelImage>
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(DiscGuidedInterpolationImageFilter);

  static constexpr unsigned int ImageDimension = TLabelImage::ImageDimension;
  static_assert(ImageDimension == 3, "DiscGuidedInterpolationImageFilter interpolates 3-D label maps");

  using Self = DiscGuidedInterpolationImageFilter;
  using Superclass = ImageToImageFilter<TLabelImage, TLabelImage>;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;

  using LabelImageType = TLabelImage;
  using LabelType = typename TLabelImage::PixelType;
  using RegionType = typename TLabelImage::RegionType;
  using MethodEnum = DiscGuidedInterpolationImageFilterEnums::Method;
  using SectionLayoutEnum = DiscGuidedInterpolationImageFilterEnums::SectionLayout;
  using LabelSlicesEnum = DiscGuidedInterpolationImageFilterEnums::LabelSlices;
  using ChamferMaskEnum = SignedChamferDistanceImageFilterEnums::Mask;
  using SliceListType = std::vector<IndexValueType>;
  using LabelListType = std::vector<LabelType>;

  itkNewMacro(Self);
  itkTypeMacro(DiscGuidedInterpolationImageFilter, ImageToImageFilter);

  /** Interpolation method. Default DiscGuidedAligned. */
  itkSetEnumMacro(Method, MethodEnum);
  itkGetEnumMacro(Method, MethodEnum);

  /** Axis along which the annotated slices are stacked: 0, 1, 2, or -1 to detect it (default). */
  itkSetMacro(SliceAxis, int);
  itkGetConstMacro(SliceAxis, int);

  /** The axis across which the slices of the last update lie (the detected one where SliceAxis
   * is -1); -1 where they do not lie across one axis (GetUsedSectionLayout says why). */
  itkGetConstMacro(UsedSliceAxis, int);

  /** What the sections of the last update were: slices across one axis (UsedSliceAxis), across
   * several axes (GetUsedAxisSlices), or oriented sections (GetUsedSectionOrder). */
  itkGetEnumMacro(UsedSectionLayout, SectionLayoutEnum);

  /** Labels to interpolate; empty (default) means every non-zero label in the input. */
  void
  SetLabels(const LabelListType & labels)
  {
    m_Labels = labels;
    this->Modified();
  }
  const LabelListType &
  GetLabels() const
  {
    return m_Labels;
  }

  /** Annotated slices (indices along the slice axis) for all labels; empty (default) detects
   * them. */
  void
  SetAnnotatedSlices(const SliceListType & slices)
  {
    m_AnnotatedSlices = slices;
    this->Modified();
  }
  const SliceListType &
  GetAnnotatedSlices() const
  {
    return m_AnnotatedSlices;
  }

  /** Annotated slices of one label, overriding the list for all labels. */
  void
  SetLabelAnnotatedSlices(LabelType label, const SliceListType & slices)
  {
    m_LabelAnnotatedSlices[label] = slices;
    this->Modified();
  }
  void
  ClearLabelAnnotatedSlices()
  {
    m_LabelAnnotatedSlices.clear();
    this->Modified();
  }

  /** Which slices of a label map are annotated for each label (slices along one axis): Auto
   * (default), Shared or PerLabel (DiscGuidedInterpolationImageFilterEnums::LabelSlices). */
  itkSetEnumMacro(LabelSlices, LabelSlicesEnum);
  itkGetEnumMacro(LabelSlices, LabelSlicesEnum);

  /** After an update: the rule the annotated slices followed (Shared or PerLabel; Shared for
   * slices along several axes and for oriented sections, which annotate every label). */
  itkGetEnumMacro(UsedLabelSlices, LabelSlicesEnum);

  /** 2-D chamfer mask of the section distances: Chamfer34 (default, the paper's) or Chamfer5711. */
  itkSetEnumMacro(ChamferMask, ChamferMaskEnum);
  itkGetEnumMacro(ChamferMask, ChamferMaskEnum);

  /** Margin in pixels around the bounding box (over the sections of one grid size) of the
   * union of the interpolated labels, and of each label where several are interpolated, within
   * which the section distances are computed; beyond it the far-point rule approximates them.
   * Default 16. */
  itkSetMacro(SectionMargin, unsigned int);
  itkGetConstMacro(SectionMargin, unsigned int);

  /** Selection rule of the maximal discs (minimum radius, coverage factor, external discs on
   * or off). DiscGuided1999 uses internal discs only, whatever this says. */
  void
  SetDiscParameters(const dgi::MaximalDiscParameters & parameters)
  {
    m_DiscParameters = parameters;
    this->Modified();
  }
  const dgi::MaximalDiscParameters &
  GetDiscParameters() const
  {
    return m_DiscParameters;
  }

  /** Region matching of DiscGuidedAligned. */
  void
  SetAlignmentParameters(const dgi::RegionAlignmentParameters & parameters)
  {
    m_AlignmentParameters = parameters;
    this->Modified();
  }
  const dgi::RegionAlignmentParameters &
  GetAlignmentParameters() const
  {
    return m_AlignmentParameters;
  }

  /** Margin in pixels of the band on which point correspondences are computed, beyond the
   * reach of the largest correspondence: room for the fields' bilinear cells where they are
   * read between pixels (surfaces, oriented sections, kept intermediates). The dense map of a
   * label map's own slices reads them on pixels only and uses no margin. Default 2. */
  itkSetMacro(BandMarginPixels, double);
  itkGetConstMacro(BandMarginPixels, double);

  /** Keep the interpolated distance of the last update in GetDistanceOutput, for
   * DiscGuidedInterpolationSurfaceFilter (which samples it between the sections' pixels, so the
   * correspondence band keeps its margin), instead of freeing it. Default off. */
  itkSetMacro(KeepDistanceFunction, bool);
  itkGetConstMacro(KeepDistanceFunction, bool);
  itkBooleanMacro(KeepDistanceFunction);

  using DistanceType = DiscGuidedInterpolatedDistance<LabelType>;
  /** The interpolated distance of every label (output 1), filled with KeepDistanceFunction on. */
  DistanceType *
  GetDistanceOutput()
  {
    return itkDynamicCastInDebugMode<DistanceType *>(this->ProcessObject::GetOutput(1));
  }
  const DistanceType *
  GetDistanceOutput() const
  {
    return itkDynamicCastInDebugMode<const DistanceType *>(this->ProcessObject::GetOutput(1));
  }

  /** Keep the sections, discs and correspondence fields of the last update (for pictures and
   * inspection) instead of freeing them. Default off. */
  itkSetMacro(KeepIntermediates, bool);
  itkGetConstMacro(KeepIntermediates, bool);
  itkBooleanMacro(KeepIntermediates);

  /** Intermediates of the last update (filled with KeepIntermediates on): the union's sections
   * in sweep order and, for the disc-guided methods, one correspondence per pair of neighbours. */
  const std::vector<dgi::CrossSection> &
  GetSections() const
  {
    return m_KeptSections;
  }
  const std::vector<dgi::PairCorrespondence> &
  GetPairCorrespondences() const
  {
    return m_KeptCorrespondences;
  }

  /** After an update: number of internal and external discs of each union section (disc-guided
   * methods), in sweep order; empty where every slice was annotated and nothing computed. */
  const std::vector<std::array<std::size_t, 2>> &
  GetDiscCounts() const
  {
    return m_DiscCounts;
  }

  /** After an update: the union's annotated slices along the used axis, and the interpolated labels. */
  const SliceListType &
  GetUsedSlices() const
  {
    return m_UsedSlices;
  }
  const LabelListType &
  GetUsedLabels() const
  {
    return m_UsedLabels;
  }

  /** Oriented cross-sections to interpolate instead of the label map (see the class comment):
   * single-slice images in sweep order. */
  void
  AddSection(const LabelImageType * section)
  {
    this->SetNthInput(static_cast<ProcessObject::DataObjectPointerArraySizeType>(1 + m_NumberOfSections),
                      const_cast<LabelImageType *>(section));
    ++m_NumberOfSections;
    this->Modified();
  }
  void
  ClearSections()
  {
    for (unsigned int k = 0; k < m_NumberOfSections; ++k)
    {
      this->SetNthInput(static_cast<ProcessObject::DataObjectPointerArraySizeType>(1 + k), nullptr);
    }
    m_NumberOfSections = 0;
    this->Modified();
  }
  unsigned int
  GetNumberOfSections() const
  {
    return m_NumberOfSections;
  }
  const LabelImageType *
  GetSection(unsigned int k) const
  {
    return itkDynamicCastInDebugMode<const LabelImageType *>(this->GetInput(1 + k));
  }

  /** Output grid of oriented sections: the geometry of this image (any pixel type). */
  void
  SetReferenceImage(const ImageBase<ImageDimension> * reference)
  {
    this->ProcessObject::SetInput("ReferenceImage", const_cast<ImageBase<ImageDimension> *>(reference));
  }
  const ImageBase<ImageDimension> *
  GetReferenceImage() const
  {
    return itkDynamicCastInDebugMode<const ImageBase<ImageDimension> *>(
      this->ProcessObject::GetInput("ReferenceImage"));
  }

  /** Output grid of oriented sections without a reference image: isotropic voxels of this size
   * (mm) over the bounding box of the sections, axes along LPS. */
  itkSetMacro(OutputSpacing, double);
  itkGetConstMacro(OutputSpacing, double);

  /** Largest angle (degrees) between the correspondence-moved interpolation direction and the
   * plain one; beyond it the correspondence is shortened. Default 80. */
  itkSetMacro(MaximumDirectionAngle, double);
  itkGetConstMacro(MaximumDirectionAngle, double);

  /** Disc-guided methods: a point inside both neighbouring sections (along the plain
   * interpolation direction) stays inside, whatever the correspondence, where its two regions
   * are one body: the same structure, overlapping by half the smaller (a moving convex
   * body keeps that intersection). Default on. */
  itkSetMacro(KeepIntersection, bool);
  itkGetConstMacro(KeepIntersection, bool);
  itkBooleanMacro(KeepIntersection);

  /** Disc-guided methods: between two neighbouring sections the distance follows a quadratic
   * along the correspondence where the sections before and after the pair agree on how it
   * bends (doc/methods.md, "Curvature between sections"), instead of the paper's straight
   * blend, which cuts every convex body's chords short: the union's distance, and each label's
   * where several labels meet. Default on. */
  itkSetMacro(Curvature, bool);
  itkGetConstMacro(Curvature, bool);
  itkBooleanMacro(Curvature);

  /** Memory budget in bytes (0, the default: no limit). Before allocating, GenerateData
   * estimates what the run needs (its inputs, the output image, the sections and their distance
   * fields, the correspondence fields); above the budget it throws itk::MemoryAllocationError
   * naming the estimate and the budget, instead of being killed by the system. */
  itkSetMacro(MemoryBudget, SizeValueType);
  itkGetConstMacro(MemoryBudget, SizeValueType);
  /** After an update (or a refusal): the largest memory estimate of the run, in bytes. */
  itkGetConstMacro(EstimatedMemory, SizeValueType);

  using MemoryEstimate = DiscGuidedInterpolationMemoryEstimate;
  /** After an update (or a refusal): the largest estimate of the run, with its parts (the one
   * refused, after a refusal). */
  const MemoryEstimate &
  GetMemoryEstimate() const
  {
    return m_MemoryEstimate;
  }

  /** After an update: the annotated slices along each axis (for every layout of label-map
   * slices), or the order in which oriented sections were interpolated (indices of AddSection). */
  const std::array<SliceListType, 3> &
  GetUsedAxisSlices() const
  {
    return m_UsedAxisSlices;
  }
  const SliceListType &
  GetUsedSectionOrder() const
  {
    return m_UsedSectionOrder;
  }

protected:
  DiscGuidedInterpolationImageFilter();
  ~DiscGuidedInterpolationImageFilter() override = default;

  void
  VerifyPreconditions() ITKv5_CONST override;

  /** Inputs need not share a grid (sections and reference lie anywhere). */
  void
  VerifyInputInformation() ITKv5_CONST override
  {}

  void
  GenerateOutputInformation() override;

  void
  GenerateInputRequestedRegion() override;

  void
  EnlargeOutputRequestedRegion(DataObject * output) override;

  void
  GenerateData() override;

  using Superclass::MakeOutput;
  /** Output 0 is the dense label map, output 1 the interpolated distance. */
  DataObject::Pointer
  MakeOutput(ProcessObject::DataObjectPointerArraySizeType index) override;

  void
  PrintSelf(std::ostream & os, Indent indent) const override;

private:
  using SectionType = dgi::AnnotatedSection<LabelType>;
  using SectionSequenceType = std::vector<SectionType>;
  using InterpolatorType = dgi::SectionInterpolator<LabelType>;

  // The passes of GenerateData, in their order.

  /** The labels asked for (SetLabels), sorted, without repeats; empty for every label. */
  LabelListType
  RequestedLabels() const;

  /** The annotated slices of the label map as sections: one sequence of slices across one
   * axis (OneAxisSequence), or one per axis of slices across several axes. Fills `labels` if
   * empty, and the used axis, layout and slices. */
  std::vector<SectionSequenceType>
  LabelMapSequences(const LabelImageType * input, LabelListType & labels);

  /** The annotated slices across the given or detected axis: one sequence for all labels (shared
   * slices), or one per group of labels with the same slices and at least two of them
   * (per-label slices, whose groups are kept in m_LabelGroups); none where there is nothing to
   * interpolate (NothingToInterpolate). */
  std::vector<SectionSequenceType>
  OneAxisSequences(const LabelImageType *                                       input,
                   const interpolation_detail::LabelOccupancy<LabelImageType> & occupancy,
                   const LabelListType &                                        labels);

  /** The oriented sections in sweep order with consistent normals; fills `labels` if empty. */
  SectionSequenceType
  OrientedSections(LabelListType & labels);

  /** Makes the sections' normals consistent along the sweep and returns the order in which
   * they are interpolated (indices into `sections`). */
  std::vector<std::size_t>
  SweepOrder(SectionSequenceType & sections) const;

  /** Each sequence's interpolation: distances, discs, correspondences, the distance function
   * (the sections' pixels are freed as they are used). */
  std::vector<std::unique_ptr<InterpolatorType>>
  InterpolateSequences(std::vector<SectionSequenceType> & sequences, const LabelListType & labels, bool fromLabelMap);

  /** The interpolated labels on every voxel of the output grid; voxels of labels that are not
   * interpolated keep their value. */
  void
  SampleDenseMap(const std::vector<const InterpolatorType *> & interpolators,
                 const LabelImageType *                        input,
                 const LabelListType &                         labels);

  /** Copies the voxels of slice `index` across `axis` from the input to the output where
   * `copy(value)` holds. */
  template <typename TCopy>
  void
  CopySliceVoxels(const LabelImageType * input, unsigned int axis, IndexValueType index, TCopy copy);

  /** Slices across several axes: the annotated slices keep their voxels. */
  void
  RestoreAnnotatedSlices(const LabelImageType * input, const LabelListType & labels);

  /** Per-label slices: each group's labels keep their voxels on the group's own slices (also
   * those of a group annotated on one slice only, which has no sequence). */
  void
  RestoreGroupSlices(const LabelImageType * input);

  /** After LabelMapSequences: whether the label map's update would give back its input, every
   * slice from the first to the last annotated one being annotated (for every group of labels),
   * with nothing kept that needs the computation (distance function, intermediates). */
  bool
  NothingToInterpolate() const;

  /** How the sequences of the update are combined: one per group of labels where there are
   * groups, else one per orientation. */
  dgi::SequenceCombination
  Combination() const
  {
    return m_LabelGroups.empty() ? dgi::SequenceCombination::Orientations : dgi::SequenceCombination::LabelGroups;
  }

  /** Oriented sections: refuses an output grid that holds none of the object. */
  void
  CheckOutputHoldsTheObject() const;

  /** The estimate of the run's memory before anything large is allocated; throws
   * MemoryAllocationError above the budget. */
  void
  CheckMemoryOfRun(const std::vector<SectionSequenceType> & sequences, const LabelListType & labels);

  MethodEnum                              m_Method{ MethodEnum::DiscGuidedAligned };
  dgi::MaximalDiscParameters              m_DiscParameters;
  dgi::RegionAlignmentParameters          m_AlignmentParameters;
  double                                  m_BandMarginPixels{ 2.0 };
  bool                                    m_KeepIntermediates{ false };
  bool                                    m_KeepDistanceFunction{ false };
  std::vector<dgi::CrossSection>          m_KeptSections;
  std::vector<dgi::PairCorrespondence>    m_KeptCorrespondences;
  std::vector<std::array<std::size_t, 2>> m_DiscCounts;
  int                                     m_SliceAxis{ -1 };
  int                                     m_UsedSliceAxis{ -1 };
  SectionLayoutEnum                       m_UsedSectionLayout{ SectionLayoutEnum::SlicesAlongOneAxis };
  LabelListType                           m_Labels;
  SliceListType                           m_AnnotatedSlices;
  std::map<LabelType, SliceListType>      m_LabelAnnotatedSlices;
  ChamferMaskEnum                         m_ChamferMask{ ChamferMaskEnum::Chamfer34 };
  LabelSlicesEnum                         m_LabelSlices{ LabelSlicesEnum::Auto };
  LabelSlicesEnum                         m_UsedLabelSlices{ LabelSlicesEnum::Shared };
  /** Per-label slices with more than one group: the groups of labels with the same annotated
   * slices (those with two slices or more each have a sequence, in this order); empty where
   * every sequence interpolates every label. */
  std::vector<std::pair<LabelListType, SliceListType>> m_LabelGroups;
  unsigned int                                         m_SectionMargin{ 16 };
  SliceListType                                        m_UsedSlices;
  LabelListType                                        m_UsedLabels;
  unsigned int                                         m_NumberOfSections{ 0 };
  double                                               m_OutputSpacing{ 0.0 };
  double                                               m_MaximumDirectionAngle{ 80.0 };
  bool                                                 m_KeepIntersection{ true };
  bool                                                 m_Curvature{ true };
  std::array<SliceListType, 3>                         m_UsedAxisSlices;
  SliceListType                                        m_UsedSectionOrder;
  SizeValueType                                        m_MemoryBudget{ 0 };
  SizeValueType                                        m_EstimatedMemory{ 0 };
  MemoryEstimate                                       m_MemoryEstimate;
  double                                               m_RunMemory{ 0.0 }; // the estimate without surfaces
};

} // namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkDiscGuidedInterpolationImageFilter.hxx"
#endif

#endif
