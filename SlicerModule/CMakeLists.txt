# File handling shared by the command-line tools.
add_library(DGICommandLineIO STATIC dgiImageIO.cxx dgiDebugPictures.cxx)
target_include_directories(DGICommandLineIO PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(DGICommandLineIO PUBLIC DiscGuidedInterpolationFilters ${ITK_LIBRARIES})

# The command-line tool; it doubles as the Slicer CLI module.
find_path(TCLAP_INCLUDE_DIR tclap/CmdLine.h REQUIRED)
add_executable(DiscGuidedInterpolation DiscGuidedInterpolation.cxx)
target_include_directories(DiscGuidedInterpolation PRIVATE ${TCLAP_INCLUDE_DIR})
target_link_libraries(DiscGuidedInterpolation PRIVATE DiscGuidedInterpolationFilters DGICommandLineIO)
target_compile_definitions(DiscGuidedInterpolation PRIVATE DGI_VERSION="${PROJECT_VERSION}")
install(TARGETS DiscGuidedInterpolation RUNTIME DESTINATION bin)
