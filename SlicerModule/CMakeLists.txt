# The command-line tool and its Slicer CLI module description; file handling is in IO/.
# nlohmann_json: found or, in a Slicer extension build, fetched by cmake/DGINlohmannJson.cmake.

# The Slicer execution model description of the command line: version and homepage filled in,
# then embedded in the executable (a raw string in a generated header), which prints it for
# --xml. Editing the XML re-runs CMake (configure_file tracks its input).
configure_file(DiscGuidedInterpolation.xml ${CMAKE_CURRENT_BINARY_DIR}/DiscGuidedInterpolation.xml @ONLY)
file(READ ${CMAKE_CURRENT_BINARY_DIR}/DiscGuidedInterpolation.xml DGI_MODULE_DESCRIPTION_XML)
string(FIND "${DGI_MODULE_DESCRIPTION_XML}" ")dgi_module_xml\"" _dgi_delimiter)
if(NOT _dgi_delimiter EQUAL -1)
  message(FATAL_ERROR "DiscGuidedInterpolation.xml contains the raw-string delimiter of dgiSlicerModuleDescription.h.in")
endif()
configure_file(dgiSlicerModuleDescription.h.in ${CMAKE_CURRENT_BINARY_DIR}/dgiSlicerModuleDescription.h @ONLY)
set(DGI_MODULE_DESCRIPTION_FILE ${CMAKE_CURRENT_BINARY_DIR}/DiscGuidedInterpolation.xml CACHE INTERNAL
  "The configured module description (tests validate it)")

# The command line's options and their Slicer form (TCLAP: Debian's libtclap-dev, or the copy
# in Slicer's execution model), shared by the tool and the command-line fuzzer.
find_path(TCLAP_INCLUDE_DIR tclap/CmdLine.h HINTS ${TCLAP_INCLUDE_DIRS} REQUIRED)
add_library(DiscGuidedInterpolationCommandLine STATIC dgiSlicerCommandLine.cxx dgiCommandLineOptions.cxx)
target_include_directories(DiscGuidedInterpolationCommandLine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                                                                     ${CMAKE_CURRENT_BINARY_DIR} ${TCLAP_INCLUDE_DIR})
target_link_libraries(DiscGuidedInterpolationCommandLine PUBLIC DiscGuidedInterpolationIO)
target_compile_definitions(DiscGuidedInterpolationCommandLine PRIVATE DGI_VERSION="${PROJECT_VERSION}")

# The command-line tool; it doubles as the Slicer CLI module. Inside a Slicer extension build
# (Slicer_DIR given, see the top-level CMakeLists.txt) Slicer's SEMMacroBuildCLI builds it, so
# that it lands in Slicer's CLI module folder and is packaged; with a standalone
# SlicerExecutionModel (SlicerExecutionModel_DIR given) SEM's own SEMMacroBuildCLI does, into
# SEM's CLI folders. It stays an executable that prints its own description (EXECUTABLE_ONLY),
# and GenerateCLP only checks the XML.
set(DGI_CLI_LIBRARIES DiscGuidedInterpolationFilters DiscGuidedInterpolationIO DiscGuidedInterpolationCommandLine
                      nlohmann_json::nlohmann_json)
set(DGI_CLI_LIBRARIES ${DGI_CLI_LIBRARIES} PARENT_SCOPE) # test/ builds the CLI as SEMMacroBuildCLI does
if(DGI_SEM_CLI)
  SEMMacroBuildCLI(
    NAME DiscGuidedInterpolation
    EXECUTABLE_ONLY
    CLI_XML_FILE ${DGI_MODULE_DESCRIPTION_FILE}
    TARGET_LIBRARIES ${DGI_CLI_LIBRARIES}
    INCLUDE_DIRECTORIES ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}
  )
  set(_dgi_cli_compiled DiscGuidedInterpolationLib)
else()
  add_executable(DiscGuidedInterpolation DiscGuidedInterpolation.cxx)
  target_link_libraries(DiscGuidedInterpolation PRIVATE ${DGI_CLI_LIBRARIES})
  install(TARGETS DiscGuidedInterpolation RUNTIME DESTINATION bin)
  # A folder holding the CLI alone, for Slicer's "Additional module paths": Slicer runs every
  # executable of a module path with --xml at start-up, and build/bin also holds the phantom,
  # evaluation and benchmark tools.
  add_custom_command(TARGET DiscGuidedInterpolation POST_BUILD
    COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_BINARY_DIR}/slicer-cli
    COMMAND ${CMAKE_COMMAND} -E copy_if_different $<TARGET_FILE:DiscGuidedInterpolation> ${CMAKE_BINARY_DIR}/slicer-cli/
    COMMENT "The Slicer CLI module alone in ${CMAKE_BINARY_DIR}/slicer-cli")
  set(_dgi_cli_compiled DiscGuidedInterpolation)
endif()
target_compile_definitions(${_dgi_cli_compiled} PRIVATE DGI_VERSION="${PROJECT_VERSION}")
