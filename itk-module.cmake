# ITK module description, read by ITK's module system when this repository is placed in
# ITK/Modules/Remote (DiscGuidedInterpolation.remote.cmake; README.md, "ITK"). The standalone
# build does not use it. DEPENDS: the modules of every ITK header the module's code includes;
# TEST_DEPENDS: those of its tests and the image IO they read their data with (checked without an
# ITK source tree by ITKModule.DependsCoverIncludes, test/CheckITKModuleDepends.cmake).
set(DOCUMENTATION "Dense label maps from sparse annotations by region-correspondence
(maximal disc guided) shape-based interpolation, for parallel and non-parallel
cross-sections, and their closed surfaces.")

itk_module(DiscGuidedInterpolation
  DEPENDS
    ITKCommon
    ITKMesh
  TEST_DEPENDS
    ITKGoogleTest
    ITKIOImageBase
    ITKIONIFTI
    ITKIONRRD
    ITKDistanceMap
    ITKImageGrid
    ITKThresholding
    ITKConnectedComponents
  DESCRIPTION
    "${DOCUMENTATION}"
  EXCLUDE_FROM_DEFAULT
)
