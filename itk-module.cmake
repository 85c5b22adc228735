# ITK module description, read by ITK's module system when this repository is placed in
# ITK/Modules/Remote (see README.md). The standalone build does not use it.
set(DOCUMENTATION "Dense label maps from sparse annotations by region-correspondence
(maximal disc guided) shape-based interpolation, for parallel and non-parallel
cross-sections.")

itk_module(DiscGuidedInterpolation
  DEPENDS
    ITKCommon
    ITKImageFilterBase
  TEST_DEPENDS
    ITKTestKernel
    ITKGoogleTest
    ITKDistanceMap
  DESCRIPTION
    "${DOCUMENTATION}"
  EXCLUDE_FROM_DEFAULT
)
