# The I/O library of the tools and the Python module: label-map images (header checks, reading
# with pixel-type dispatch, writing that leaves no partial file), oriented sections (section
# lists, tracked sequences, planar contours and the legacy VTK parser), surfaces and debug
# pictures, and what a tool's run needs from its process (interrupts, outputs of a failed run,
# memory) and how it reports a failure (one line, status 1). No stage of the interpolation
# depends on it.
find_package(VTK 9.1 REQUIRED COMPONENTS CommonCore CommonDataModel FiltersCore FiltersGeneral IOLegacy IOXML
                                         IOXMLParser IOGeometry IOPLY)

add_library(DiscGuidedInterpolationIO STATIC
  dgiText.cxx
  dgiInterpolationRequest.cxx
  dgiProcess.cxx
  dgiImageIO.cxx
  dgiCompleteness.cxx
  dgiSectionIO.cxx
  dgiContourIO.cxx
  dgiStructureSetIO.cxx
  dgiContourTracing.cxx
  dgiDicomSeries.cxx
  dgiSegmentationIO.cxx
  dgiLegacyPolyData.cxx
  dgiSurfaceIO.cxx
  dgiDebugPictures.cxx)
target_include_directories(DiscGuidedInterpolationIO PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(DiscGuidedInterpolationIO PUBLIC DiscGuidedInterpolationFilters ${ITK_LIBRARIES}
  VTK::CommonCore VTK::CommonDataModel VTK::FiltersCore VTK::IOLegacy VTK::IOXML VTK::IOXMLParser VTK::IOGeometry
  VTK::IOPLY)
# DICOM RT structure sets (dgiStructureSetIO.cxx).
find_package(DCMTK REQUIRED CONFIG)
target_link_libraries(DiscGuidedInterpolationIO PRIVATE DCMTK::dcmdata DCMTK::ofstd DCMTK::oflog)
if(WIN32)
  target_link_libraries(DiscGuidedInterpolationIO PUBLIC psapi) # GetProcessMemoryInfo (dgiProcess.cxx)
endif()
# It is linked into the Python module, a shared object.
set_target_properties(DiscGuidedInterpolationIO PROPERTIES POSITION_INDEPENDENT_CODE ON)
