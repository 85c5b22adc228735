/*=========================================================================
 *  DiscGuidedInterpolation: region-correspondence shape-based interpolation.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkDiscGuidedInterpolationImageFilterEnums_h
#define itkDiscGuidedInterpolationImageFilterEnums_h

#include <cstdint>
#include <ostream>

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
   * region-level alignment of the two sections (an extension of the paper, itkRegionAlignment.h). */
  enum class Method : uint8_t
  {
    ShapeBased = 0,
    CentroidGuided = 1,
    DiscGuided1999 = 2,
    DiscGuided = 3,
    DiscGuidedAligned = 4
  };

  /** True for the methods that move along a point correspondence between two sections (the
   * three disc-guided ones): they have correspondence fields, keep the sections' intersection
   * and bend the blend by the curvature term. */
  static constexpr bool
  MovesAlongCorrespondence(Method method)
  {
    return method != Method::ShapeBased && method != Method::CentroidGuided;
  }

  /** What the sections of the last update were: slices of a label map across one axis, slices
   * of a label map across more than one axis (each axis's slices interpolated as a sequence of
   * their own), or oriented cross-sections given one by one (AddSection). */
  enum class SectionLayout : uint8_t
  {
    SlicesAlongOneAxis = 0,
    SlicesAlongSeveralAxes = 1,
    OrientedSections = 2
  };

  /** Which slices of a label map count as annotated for each label (slices along one axis).
   * Shared: every slice that holds any label is annotated for every label: the user drew the
   * slice, so a label absent from it is absent there (tiled atlases, and structures drawn
   * together slice by slice). PerLabel: each label's own slices (those that hold it) are its
   * annotated slices, and labels whose slices differ are interpolated apart (the liver drawn on
   * slices 10, 20, 30 and a kidney on 15 and 25). Auto: PerLabel where the labels' slices
   * interleave (more than a fifth of the slices within the labels' own spans lack the label, see
   * DiscGuidedInterpolationImageFilter), else Shared. */
  enum class LabelSlices : uint8_t
  {
    Auto = 0,
    Shared = 1,
    PerLabel = 2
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

inline std::ostream &
operator<<(std::ostream & out, const DiscGuidedInterpolationImageFilterEnums::SectionLayout value)
{
  switch (value)
  {
    case DiscGuidedInterpolationImageFilterEnums::SectionLayout::SlicesAlongOneAxis:
      return out << "SlicesAlongOneAxis";
    case DiscGuidedInterpolationImageFilterEnums::SectionLayout::SlicesAlongSeveralAxes:
      return out << "SlicesAlongSeveralAxes";
    case DiscGuidedInterpolationImageFilterEnums::SectionLayout::OrientedSections:
      return out << "OrientedSections";
  }
  return out << "Unknown";
}

inline std::ostream &
operator<<(std::ostream & out, const DiscGuidedInterpolationImageFilterEnums::LabelSlices value)
{
  switch (value)
  {
    case DiscGuidedInterpolationImageFilterEnums::LabelSlices::Auto:
      return out << "Auto";
    case DiscGuidedInterpolationImageFilterEnums::LabelSlices::Shared:
      return out << "Shared";
    case DiscGuidedInterpolationImageFilterEnums::LabelSlices::PerLabel:
      return out << "PerLabel";
  }
  return out << "Unknown";
}

} // namespace itk

#endif
