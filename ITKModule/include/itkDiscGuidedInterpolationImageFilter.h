/*=========================================================================
 *  DiscGuidedInterpolation: region-correspondence shape-based interpolation.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkDiscGuidedInterpolationImageFilter_h
#define itkDiscGuidedInterpolationImageFilter_h

#include "itkImageToImageFilter.h"
#include "itkInterpolatedDistanceFunction.h"
#include "itkMarchingTetrahedra.h"
#include "itkMaximalDiscs.h"
#include "itkRegionAlignment.h"

#include <map>
#include <ostream>
#include <string>
#include <vector>

namespace itk
{

/** \class DiscGuidedInterpolationImageFilterEnums
 * \ingroup DiscGuidedInterpolation
 */
class DiscGuidedInterpolationImageFilterEnums
{
public:
  /** ShapeBased: linear interpolation of the signed distances along the normal (Raya and
   * Udupa; Herman et al.). CentroidGuided: contours aligned by centroid and bounding box.
   * DiscGuided1999: local centroids of internal maximal discs (paper figure 4a).
   * DiscGuided: disc correspondence with internal and external maximal discs (the paper's
   * new method). DiscGuidedAligned: DiscGuided whose disc correspondences are measured after a
   * region-level alignment of the two sections (our extension, itkRegionAlignment.h). */
  enum class Method : uint8_t
  {
    ShapeBased = 0,
    CentroidGuided = 1,
    DiscGuided1999 = 2,
    DiscGuided = 3,
    DiscGuidedAligned = 4
  };
};

inline std::ostream &
operator<<(std::ostream & out, const DiscGuidedInterpolationImageFilterEnums::Method value)
{
  switch (value)
  {
    case DiscGuidedInterpolationImageFilterEnums::Method::ShapeBased:
      return out << "ShapeBased";
    case DiscGuidedInterpolationImageFilterEnums::Method::CentroidGuided:
      return out << "CentroidGuided";
    case DiscGuidedInterpolationImageFilterEnums::Method::DiscGuided1999:
      return out << "DiscGuided1999";
    case DiscGuidedInterpolationImageFilterEnums::Method::DiscGuided:
      return out << "DiscGuided";
    case DiscGuidedInterpolationImageFilterEnums::Method::DiscGuidedAligned:
      return out << "DiscGuidedAligned";
  }
  return out << "Unknown";
}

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
 * - Annotated slices: by default, the slices holding a voxel of a label (our choice, as the
 *   notes say); or an explicit list for all labels (SetAnnotatedSlices) or per label
 *   (SetLabelAnnotatedSlices). A listed slice may be empty, which caps the object there.
 *   Adjacent annotated slices are fine.
 * - Labels: by default every non-zero label present; SetLabels restricts to some. Voxels of
 *   the other labels are kept as they are; all other voxels are overwritten.
 * - Several labels: the union is interpolated, then each voxel inside it takes the label of
 *   largest interpolated distance: no gaps and no overlaps between touching labels.
 * - Beyond the outermost annotated slices: background (as Slicer's fill between slices).
 * - Annotated slices are reproduced exactly.
 *
 * The output has the input's geometry and pixel type. Errors (an empty map, a single annotated
 * slice, a label absent from the map, invalid geometry) raise an itk::ExceptionObject whose
 * message names the problem.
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

  /** The axis used by the last update (the detected one where SliceAxis is -1). */
  itkGetConstMacro(UsedSliceAxis, int);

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

  /** 2-D chamfer mask of the section distances: Chamfer34 (default, the paper's) or Chamfer5711. */
  itkSetEnumMacro(ChamferMask, ChamferMaskEnum);
  itkGetEnumMacro(ChamferMask, ChamferMaskEnum);

  /** Margin in pixels around a label's bounding box within which its section distances are
   * computed where several labels are interpolated (our choice; beyond it the far-point rule
   * approximates them). The union's distances always cover the whole slice. Default 16. */
  itkSetMacro(SectionMargin, unsigned int);
  itkGetConstMacro(SectionMargin, unsigned int);

  /** Selection rule of the maximal discs (minimum radius, coverage factor, external discs on
   * or off). DiscGuided1999 uses internal discs only, whatever this says. */
  void
  SetDiscParameters(const MaximalDiscParameters & parameters)
  {
    m_DiscParameters = parameters;
    this->Modified();
  }
  const MaximalDiscParameters &
  GetDiscParameters() const
  {
    return m_DiscParameters;
  }

  /** Region matching of DiscGuidedAligned. */
  void
  SetAlignmentParameters(const RegionAlignmentParameters & parameters)
  {
    m_AlignmentParameters = parameters;
    this->Modified();
  }
  const RegionAlignmentParameters &
  GetAlignmentParameters() const
  {
    return m_AlignmentParameters;
  }

  /** Margin in pixels of the band on which point correspondences are computed, beyond the
   * reach of the largest correspondence. Default 2. */
  itkSetMacro(BandMarginPixels, double);
  itkGetConstMacro(BandMarginPixels, double);

  /** Keep the sections, discs and correspondence fields of the last update (for pictures and
   * inspection) instead of freeing them. Default off. */
  itkSetMacro(KeepIntermediates, bool);
  itkGetConstMacro(KeepIntermediates, bool);
  itkBooleanMacro(KeepIntermediates);

  /** Intermediates of the last update (filled with KeepIntermediates on): the union's sections
   * in sweep order and, for the disc-guided methods, one correspondence per pair of neighbours. */
  const std::vector<CrossSection> &
  GetSections() const
  {
    return m_KeptSections;
  }
  const std::vector<PairCorrespondence> &
  GetPairCorrespondences() const
  {
    return m_KeptCorrespondences;
  }

  /** Also extract the surface of every interpolated label (regularised marching tetrahedra on
   * a body-centred cubic lattice sampling the interpolated signed distance itself). Default off. */
  itkSetMacro(ComputeSurfaces, bool);
  itkGetConstMacro(ComputeSurfaces, bool);
  itkBooleanMacro(ComputeSurfaces);

  /** Cell size of the BCC lattice in mm; <= 0 (default) takes the finest input spacing. */
  itkSetMacro(SurfaceSpacing, double);
  itkGetConstMacro(SurfaceSpacing, double);

  /** Surface extraction parameters (regularisation on or off, merge guard). */
  void
  SetSurfaceParameters(const MarchingTetrahedraParameters & parameters)
  {
    m_SurfaceParameters = parameters;
    this->Modified();
  }
  const MarchingTetrahedraParameters &
  GetSurfaceParameters() const
  {
    return m_SurfaceParameters;
  }

  /** After an update with ComputeSurfaces: one closed surface per interpolated label (in the
   * order of GetUsedLabels), physical LPS coordinates, outward normals. The surfaces close half
   * a slice beyond the outermost annotated slices, where the voxels of those slices end. */
  const std::vector<TriangleMesh> &
  GetSurfaces() const
  {
    return m_Surfaces;
  }
  /** Seconds spent sampling the lattice and extracting the surfaces in the last update. */
  itkGetConstMacro(SurfaceSeconds, double);

  /** After an update: number of internal and external discs of each union section (disc-guided
   * methods), in sweep order. */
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

  /** Parses "shape", "centroid", "disc-1999", "disc", "disc-aligned" (the command-line names);
   * false if unknown. */
  static bool
  MethodFromString(const std::string & name, MethodEnum & method);
  static std::string
  MethodToString(MethodEnum method);

protected:
  DiscGuidedInterpolationImageFilter();
  ~DiscGuidedInterpolationImageFilter() override = default;

  void
  VerifyPreconditions() ITKv5_CONST override;

  void
  GenerateInputRequestedRegion() override;

  void
  EnlargeOutputRequestedRegion(DataObject * output) override;

  void
  GenerateData() override;

  void
  PrintSelf(std::ostream & os, Indent indent) const override;

private:
  MethodEnum                            m_Method{ MethodEnum::DiscGuidedAligned };
  MaximalDiscParameters                 m_DiscParameters;
  RegionAlignmentParameters             m_AlignmentParameters;
  double                                m_BandMarginPixels{ 2.0 };
  bool                                  m_KeepIntermediates{ false };
  std::vector<CrossSection>             m_KeptSections;
  std::vector<PairCorrespondence>       m_KeptCorrespondences;
  std::vector<std::array<std::size_t, 2>> m_DiscCounts;
  bool                                  m_ComputeSurfaces{ false };
  double                                m_SurfaceSpacing{ 0.0 };
  MarchingTetrahedraParameters          m_SurfaceParameters;
  std::vector<TriangleMesh>             m_Surfaces;
  double                                m_SurfaceSeconds{ 0.0 };
  int                                   m_SliceAxis{ -1 };
  int                                   m_UsedSliceAxis{ -1 };
  LabelListType                         m_Labels;
  SliceListType                         m_AnnotatedSlices;
  std::map<LabelType, SliceListType>    m_LabelAnnotatedSlices;
  ChamferMaskEnum                       m_ChamferMask{ ChamferMaskEnum::Chamfer34 };
  unsigned int                          m_SectionMargin{ 16 };
  SliceListType                         m_UsedSlices;
  LabelListType                         m_UsedLabels;
};

} // namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkDiscGuidedInterpolationImageFilter.hxx"
#endif

#endif
