# The I/O library of the tools and the Python module: label-map images (header checks, reading
# with pixel-type dispatch, writing that leaves no partial file), oriented sections (section
# lists, tracked sequences, planar contours and the legacy VTK parser), surfaces and debug
# pictures, and what a tool's run needs from its process (interrupts, outputs of a failed run,
# memory) and how it reports a failure (one line, status 1). No stage of the interpolation
# depends on it.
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
  dgiDebugPictures.cxx
  dgiParts.cxx)
target_include_directories(DiscGuidedInterpolationIO PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(DiscGuidedInterpolationIO PUBLIC DiscGuidedInterpolationFilters ${ITK_LIBRARIES} ${CMAKE_DL_LIBS})
# The parts' module files, as dgiParts.cxx looks for them.
target_compile_definitions(DiscGuidedInterpolationIO PRIVATE
  DGI_PART_PREFIX="${CMAKE_SHARED_MODULE_PREFIX}" DGI_PART_SUFFIX="${CMAKE_SHARED_MODULE_SUFFIX}")
# DICOM RT structure sets (dgiStructureSetIO.cxx).
find_package(DCMTK REQUIRED CONFIG)
target_link_libraries(DiscGuidedInterpolationIO PRIVATE DCMTK::dcmdata DCMTK::ofstd DCMTK::oflog)
if(WIN32)
  target_link_libraries(DiscGuidedInterpolationIO PUBLIC psapi) # GetProcessMemoryInfo (dgiProcess.cxx)
endif()
# It is linked into the Python module, a shared object.
set_target_properties(DiscGuidedInterpolationIO PROPERTIES POSITION_INDEPENDENT_CODE ON)

# The optional parts (dgiParts.h), loaded on first use: VTK (model files, .vtp contour files,
# contour tracing) and GDCM (DICOM series and images). Each is an object library, linked into the
# Python module, and a module the tools load: lib/DiscGuidedInterpolation/ in the build tree
# (beside bin/ and tests/) and in the installation, beside the command line in a Slicer
# extension.
find_package(VTK 9.1 REQUIRED COMPONENTS CommonCore CommonDataModel FiltersCore IOLegacy IOXML IOXMLParser
                                         IOGeometry IOPLY)
add_library(DiscGuidedInterpolationVTKPart OBJECT parts/dgiVtkPart.cxx)
target_link_libraries(DiscGuidedInterpolationVTKPart PUBLIC DiscGuidedInterpolationFilters ${ITK_LIBRARIES}
  VTK::CommonCore VTK::CommonDataModel VTK::FiltersCore VTK::IOLegacy VTK::IOXML VTK::IOXMLParser VTK::IOGeometry
  VTK::IOPLY)
# ITK's GDCM image IO, outside the tools' list of image IOs (the top-level find_package): this
# directory's ITK_LIBRARIES from here on name it too.
find_package(ITK 5.2 REQUIRED COMPONENTS ITKIOGDCM ITKIOImageBase ITKCommon)
add_library(DiscGuidedInterpolationDICOMPart OBJECT parts/dgiDicomPart.cxx)
target_link_libraries(DiscGuidedInterpolationDICOMPart PUBLIC DiscGuidedInterpolationFilters ${ITK_LIBRARIES})
target_include_directories(DiscGuidedInterpolationDICOMPart PRIVATE ${ITK_INCLUDE_DIRS})
set(DGI_PARTS_DIR ${CMAKE_BINARY_DIR}/lib/DiscGuidedInterpolation CACHE INTERNAL "The build tree's folder of the parts")
if(DGI_SEM_CLI)
  if(DEFINED SlicerExecutionModel_CLI_RUNTIME_OUTPUT_DIRECTORY)
    set(_dgi_cli_output_dir ${SlicerExecutionModel_CLI_RUNTIME_OUTPUT_DIRECTORY})
  else()
    set(_dgi_cli_output_dir ${SlicerExecutionModel_DEFAULT_CLI_RUNTIME_OUTPUT_DIRECTORY})
  endif()
  if(DEFINED SlicerExecutionModel_CLI_INSTALL_RUNTIME_DESTINATION)
    set(_dgi_cli_install_dir ${SlicerExecutionModel_CLI_INSTALL_RUNTIME_DESTINATION})
  else()
    set(_dgi_cli_install_dir ${SlicerExecutionModel_DEFAULT_CLI_INSTALL_RUNTIME_DESTINATION})
  endif()
  if(NOT _dgi_cli_output_dir OR NOT _dgi_cli_install_dir)
    message(FATAL_ERROR "SlicerExecutionModel gives no folder for CLI modules "
                        "(SlicerExecutionModel_DEFAULT_CLI_RUNTIME_OUTPUT_DIRECTORY, "
                        "SlicerExecutionModel_DEFAULT_CLI_INSTALL_RUNTIME_DESTINATION)")
  endif()
  # A standalone SEM's default is relative ("bin"), which CMake takes from the binary folder of
  # the CLI's target, SlicerModule/ (Slicer's is absolute, and left as it is).
  get_filename_component(_dgi_cli_output_dir ${_dgi_cli_output_dir} ABSOLUTE
                         BASE_DIR ${PROJECT_BINARY_DIR}/SlicerModule)
endif()
foreach(_dgi_part VTK DICOM)
  target_include_directories(DiscGuidedInterpolation${_dgi_part}Part PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                                                                           ${CMAKE_CURRENT_SOURCE_DIR}/parts)
  set_target_properties(DiscGuidedInterpolation${_dgi_part}Part PROPERTIES POSITION_INDEPENDENT_CODE ON)
  add_library(DiscGuidedInterpolation${_dgi_part} MODULE)
  target_link_libraries(DiscGuidedInterpolation${_dgi_part} PRIVATE DiscGuidedInterpolation${_dgi_part}Part)
  if(DGI_SEM_CLI)
    # Beside the CLI module, where dgiParts.cxx looks first: the folders SEMMacroBuildCLI
    # chooses for the executable (SlicerExecutionModel's CMake/SEMMacroBuildCLI.cmake).
    set_target_properties(DiscGuidedInterpolation${_dgi_part} PROPERTIES
      LIBRARY_OUTPUT_DIRECTORY ${_dgi_cli_output_dir})
    install(TARGETS DiscGuidedInterpolation${_dgi_part} LIBRARY DESTINATION ${_dgi_cli_install_dir}
            COMPONENT RuntimeLibraries)
  else()
    set_target_properties(DiscGuidedInterpolation${_dgi_part} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${DGI_PARTS_DIR})
    install(TARGETS DiscGuidedInterpolation${_dgi_part} LIBRARY DESTINATION lib/DiscGuidedInterpolation)
  endif()
endforeach()
# Whatever links the I/O library (the tools, the tests) may load the parts: built first.
add_custom_target(DiscGuidedInterpolationParts DEPENDS DiscGuidedInterpolationVTK DiscGuidedInterpolationDICOM)
add_dependencies(DiscGuidedInterpolationIO DiscGuidedInterpolationParts)
