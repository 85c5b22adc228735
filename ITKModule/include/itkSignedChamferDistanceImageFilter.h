/*=========================================================================
 *  DiscGuidedInterpolation: region-correspondence shape-based interpolation.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkSignedChamferDistanceImageFilter_h
#define itkSignedChamferDistanceImageFilter_h

#include "itkImageToImageFilter.h"

#include <array>
#include <ostream>
#include <vector>

namespace itk
{

/** \class SignedChamferDistanceImageFilterEnums
 * \brief Chamfer masks of Borgefors (1986).
 * \ingroup DiscGuidedInterpolation
 */
class SignedChamferDistanceImageFilterEnums
{
public:
  /** Chamfer34 (3x3 neighbourhood, 2-D, weights 3 and 4 over 3),
   * Chamfer5711 (5x5 neighbourhood, 2-D only, weights 5, 7, 11 over 5),
   * Chamfer345 (3x3x3 neighbourhood, 3-D only, weights 3, 4, 5 over 3). */
  enum class Mask : uint8_t
  {
    Chamfer34 = 0,
    Chamfer5711 = 1,
    Chamfer345 = 2
  };
};

inline std::ostream &
operator<<(std::ostream & out, const SignedChamferDistanceImageFilterEnums::Mask value)
{
  switch (value)
  {
    case SignedChamferDistanceImageFilterEnums::Mask::Chamfer34:
      return out << "Chamfer34";
    case SignedChamferDistanceImageFilterEnums::Mask::Chamfer5711:
      return out << "Chamfer5711";
    case SignedChamferDistanceImageFilterEnums::Mask::Chamfer345:
      return out << "Chamfer345";
  }
  return out << "Unknown";
}

} // namespace itk

namespace dgi
{

/** \class ChamferMetric
 * \brief Neighbour offsets and their weights in physical units for a chamfer mask.
 *
 * Along an image axis a step weighs exactly the pixel spacing. Any other step weighs its
 * Euclidean length in millimetres times the ratio that Borgefors' integer mask gives that step
 * against its Euclidean length in pixels (4/3 : sqrt 2 for a 3-4 diagonal). For isotropic
 * spacing this is Borgefors' mask exactly; for anisotropic spacing it keeps axis steps exact
 * (the paper works on isotropic pixels).
 *
 * The same metric also measures a vector, which is the paper's "chamfer(l)" of equation 3.
 * \ingroup DiscGuidedInterpolation
 */
template <unsigned int VDimension>
class ChamferMetric
{
public:
  using MaskEnum = itk::SignedChamferDistanceImageFilterEnums::Mask;
  using OffsetType = std::array<int, VDimension>;

  struct Step
  {
    OffsetType offset;
    double     weight; // millimetres
  };

  ChamferMetric() = default;
  ChamferMetric(MaskEnum mask, const std::array<double, VDimension> & spacing);

  /** True when the mask is defined for this dimension. */
  static bool
  IsValidFor(MaskEnum mask)
  {
    if (VDimension == 2)
    {
      return mask == MaskEnum::Chamfer34 || mask == MaskEnum::Chamfer5711;
    }
    if (VDimension == 3)
    {
      return mask == MaskEnum::Chamfer345;
    }
    return false;
  }

  /** All steps of the neighbourhood (both halves). */
  const std::vector<Step> &
  GetSteps() const
  {
    return m_Steps;
  }

  /** Smallest step weight (the spacing along the finest axis). */
  double
  GetMinimumWeight() const
  {
    return m_MinimumWeight;
  }

  /** Chamfer length of a vector given in pixels (may be fractional): the length of the
   * cheapest path from the origin made of the mask's steps, extended linearly. */
  double
  Length(const std::array<double, VDimension> & pixels) const;

  /** For the 2-D 3-4 mask, the weights of its x step, y step and diagonal step, with which
   * Length(dx, dy) = (max - min) * (|dx| >= |dy| ? x : y) + min * diagonal of |dx|, |dy|
   * (what loops over many vectors use). False for other masks. */
  bool
  GetWeights34(double & x, double & y, double & diagonal) const
  {
    x = m_WeightX;
    y = m_WeightY;
    diagonal = m_WeightDiagonal;
    return m_Fast34;
  }

private:
  double
  GeneralLength(const std::array<double, VDimension> & pixels) const;

  std::vector<Step> m_Steps;
  double            m_MinimumWeight{ 1.0 };
  // 2-D 3-4 fast path: weights of the x step, the y step and the diagonal step.
  bool                           m_Fast34{ false };
  double                         m_WeightX{ 1.0 };
  double                         m_WeightY{ 1.0 };
  double                         m_WeightDiagonal{ 1.0 };
  MaskEnum                       m_Mask{ MaskEnum::Chamfer34 };
  std::array<double, VDimension> m_Spacing{};
};

/** Signed chamfer distance of a binary (inside/outside) buffer, written to `out`.
 * Positive inside, negative outside, zero level halfway between inside and outside pixels:
 * an inside pixel whose neighbour across the boundary is one step away gets half that step.
 * Pixels of a class that has no pixel of the other class anywhere get +/- farValue.
 * Buffer layout: first index fastest. This is the kernel that the filter runs on a whole
 * image or on each slice. */
template <unsigned int VDimension>
void
SignedChamferTransform(const unsigned char *                       inside,
                       const std::array<std::size_t, VDimension> & size,
                       const ChamferMetric<VDimension> &           metric,
                       float                                       farValue,
                       float *                                     out);

} // namespace dgi

namespace itk
{

/** \class SignedChamferDistanceImageFilter
 * \brief Signed Borgefors chamfer distance in physical units, positive inside.
 *
 * Pixels different from BackgroundValue are inside. The zero level lies halfway between
 * inside and outside pixels, so that thresholding the output at zero (> 0 is inside)
 * reproduces the input mask exactly. Masks: Chamfer34 and Chamfer5711 in 2-D, Chamfer345
 * in 3-D (the default is Chamfer34 in 2-D and Chamfer345 in 3-D). Distances
 * use the image spacing.
 *
 * In slice-wise mode (3-D images), every slice orthogonal to SliceAxis is transformed as a
 * 2-D image with a 2-D mask (Chamfer34 or Chamfer5711), slices in parallel.
 *
 * Where one class is absent (an empty slice), its pixels get FarValue with the class' sign;
 * by default FarValue is the length of the image diagonal in millimetres, longer than any
 * distance in the image.
 *
 * \ingroup DiscGuidedInterpolation
 */
template <typename TInputImage, typename TOutputImage>
class ITK_TEMPLATE_EXPORT SignedChamferDistanceImageFilter : public ImageToImageFilter<TInputImage, TOutputImage>
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(SignedChamferDistanceImageFilter);

  static constexpr unsigned int ImageDimension = TInputImage::ImageDimension;

  using Self = SignedChamferDistanceImageFilter;
  using Superclass = ImageToImageFilter<TInputImage, TOutputImage>;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;

  using InputImageType = TInputImage;
  using OutputImageType = TOutputImage;
  using InputPixelType = typename InputImageType::PixelType;
  using OutputPixelType = typename OutputImageType::PixelType;
  using MaskEnum = SignedChamferDistanceImageFilterEnums::Mask;

  itkNewMacro(Self);
  itkTypeMacro(SignedChamferDistanceImageFilter, ImageToImageFilter);

  /** Pixels equal to this value are outside. Default 0. */
  itkSetMacro(BackgroundValue, InputPixelType);
  itkGetConstMacro(BackgroundValue, InputPixelType);

  /** Chamfer mask. Default: Chamfer34 in 2-D, Chamfer345 in 3-D. */
  itkSetEnumMacro(Mask, MaskEnum);
  itkGetEnumMacro(Mask, MaskEnum);

  /** Transform each slice orthogonal to SliceAxis as a 2-D image. Default off. */
  itkSetMacro(SliceWise, bool);
  itkGetConstMacro(SliceWise, bool);
  itkBooleanMacro(SliceWise);

  itkSetMacro(SliceAxis, unsigned int);
  itkGetConstMacro(SliceAxis, unsigned int);

  /** Magnitude given to pixels whose class has no counterpart in the image (or slice).
   * A value <= 0 (the default) selects the image diagonal in millimetres. */
  itkSetMacro(FarValue, double);
  itkGetConstMacro(FarValue, double);

protected:
  SignedChamferDistanceImageFilter();
  ~SignedChamferDistanceImageFilter() override = default;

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
  InputPixelType m_BackgroundValue{};
  MaskEnum       m_Mask;
  bool           m_SliceWise{ false };
  unsigned int   m_SliceAxis{ ImageDimension - 1 };
  double         m_FarValue{ 0.0 };
};

} // namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkSignedChamferDistanceImageFilter.hxx"
#endif

#endif
