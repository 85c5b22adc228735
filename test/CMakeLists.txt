# Inside ITK's build, as a remote module (itk-module.cmake), ITK takes this folder as the module's
# test module: there it builds the ITK filters' GoogleTests (ITKModule/test) into ITK's GoogleTest
# driver, against the module's library and ITK's own GoogleTest; the command line's, Python's and
# Slicer's tests need the standalone build and are not part of it.
if(ITK_SOURCE_DIR AND DEFINED itk-module AND "${${itk-module}_IS_TEST}")
  itk_module_test()
  file(GLOB _dgi_itk_tests ${CMAKE_CURRENT_SOURCE_DIR}/../ITKModule/test/itk*GTest.cxx)
  list(APPEND _dgi_itk_tests ${CMAKE_CURRENT_SOURCE_DIR}/itk/dgiRegisterImageIO.cxx)
  CreateGoogleTestDriver(DiscGuidedInterpolation "${DiscGuidedInterpolation-Test_LIBRARIES}" "${_dgi_itk_tests}")
  target_include_directories(DiscGuidedInterpolationGTestDriver PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/common)
  target_compile_definitions(DiscGuidedInterpolationGTestDriver PRIVATE
    DGI_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
  return()
endif()

# Phantoms and evaluation measures shared by the tests, the tools and the benchmarks.
add_library(DGIPhantoms INTERFACE)
target_include_directories(DGIPhantoms INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/common)
target_link_libraries(DGIPhantoms INTERFACE ${ITK_LIBRARIES})

# End-to-end tests of the command line.
add_executable(CommandLineGTest CommandLineGTest.cxx)
target_link_libraries(CommandLineGTest PRIVATE DGIPhantoms VTK::IOLegacy VTK::CommonDataModel GTest::gtest GTest::gtest_main)
target_compile_definitions(CommandLineGTest PRIVATE DGI_CLI="$<TARGET_FILE:DiscGuidedInterpolation>")
add_dependencies(CommandLineGTest DiscGuidedInterpolation)
set_target_properties(CommandLineGTest PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
gtest_discover_tests(CommandLineGTest DISCOVERY_TIMEOUT 60)

# The bad-input catalogue (command line and filter), interruption, memory limits; determinism
# across threads and runs.
add_executable(ReliabilityGTest BadInputCatalogueGTest.cxx DeterminismGTest.cxx)
find_package(nlohmann_json 3 REQUIRED)
target_link_libraries(ReliabilityGTest PRIVATE DiscGuidedInterpolationFilters DGIPhantoms nlohmann_json::nlohmann_json
  GTest::gtest GTest::gtest_main)
target_compile_definitions(ReliabilityGTest PRIVATE DGI_CLI="$<TARGET_FILE:DiscGuidedInterpolation>")
add_dependencies(ReliabilityGTest DiscGuidedInterpolation)
set_target_properties(ReliabilityGTest PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
gtest_discover_tests(ReliabilityGTest DISCOVERY_TIMEOUT 60)

# DICOM RT structure sets in and out (DCMTK's dcmrt checks what is written).
add_executable(StructureSetGTest StructureSetGTest.cxx)
find_package(DCMTK REQUIRED CONFIG)
# ITKIOGDCM: the test writes CT series with ITK's GDCM IO (the tools' is in their DICOM part).
target_link_libraries(StructureSetGTest PRIVATE DiscGuidedInterpolationIO DGIPhantoms nlohmann_json::nlohmann_json
  DCMTK::dcmrt DCMTK::dcmdata ITKIOGDCM GTest::gtest GTest::gtest_main)
target_compile_definitions(StructureSetGTest PRIVATE DGI_CLI="$<TARGET_FILE:DiscGuidedInterpolation>"
  DGI_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
add_dependencies(StructureSetGTest DiscGuidedInterpolation)
set_target_properties(StructureSetGTest PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
gtest_discover_tests(StructureSetGTest DISCOVERY_TIMEOUT 60)

# Slicer segmentations (.seg.nrrd) in and out.
add_executable(SegmentationGTest SegmentationGTest.cxx)
target_link_libraries(SegmentationGTest PRIVATE DGIPhantoms nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main)
target_compile_definitions(SegmentationGTest PRIVATE DGI_CLI="$<TARGET_FILE:DiscGuidedInterpolation>")
add_dependencies(SegmentationGTest DiscGuidedInterpolation)
set_target_properties(SegmentationGTest PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
gtest_discover_tests(SegmentationGTest DISCOVERY_TIMEOUT 60)

# Command-line tools: phantoms with a known truth, and evaluation of the methods against a truth.
find_path(TCLAP_INCLUDE_DIR tclap/CmdLine.h)
if(NOT TCLAP_INCLUDE_DIR)
  message(FATAL_ERROR "TCLAP (tclap/CmdLine.h) not found; install libtclap-dev")
endif()
set(DGI_TOOLS
  DiscGuidedInterpolationPhantom
  DiscGuidedInterpolationEvaluate
)
foreach(name ${DGI_TOOLS})
  add_executable(${name} tools/${name}.cxx)
  target_include_directories(${name} PRIVATE ${TCLAP_INCLUDE_DIR})
  target_link_libraries(${name} PRIVATE DiscGuidedInterpolationFilters DGIPhantoms DiscGuidedInterpolationIO)
endforeach()

# The tools run end to end, on phantoms and on the real label maps in data/.
# The legacy VTK polydata parser and the contour reader (compared with VTK's own reader).
add_executable(LegacyPolyDataGTest LegacyPolyDataGTest.cxx)
target_link_libraries(LegacyPolyDataGTest PRIVATE DiscGuidedInterpolationIO VTK::IOLegacy VTK::CommonDataModel GTest::gtest
  GTest::gtest_main)
set_target_properties(LegacyPolyDataGTest PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
gtest_discover_tests(LegacyPolyDataGTest DISCOVERY_TIMEOUT 60)

add_executable(LabelValuesGTest LabelValuesGTest.cxx)
target_link_libraries(LabelValuesGTest PRIVATE DiscGuidedInterpolationIO GTest::gtest GTest::gtest_main)
set_target_properties(LabelValuesGTest PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
gtest_discover_tests(LabelValuesGTest DISCOVERY_TIMEOUT 60)

add_executable(ToolsGTest ToolsGTest.cxx)
target_link_libraries(ToolsGTest PRIVATE DiscGuidedInterpolationIO GTest::gtest GTest::gtest_main)
target_include_directories(ToolsGTest PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/common)
target_compile_definitions(ToolsGTest PRIVATE
  DGI_PHANTOM_TOOL="$<TARGET_FILE:DiscGuidedInterpolationPhantom>"
  DGI_EVALUATE_TOOL="$<TARGET_FILE:DiscGuidedInterpolationEvaluate>"
  DGI_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
)
add_dependencies(ToolsGTest ${DGI_TOOLS})
set_target_properties(ToolsGTest PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
gtest_discover_tests(ToolsGTest DISCOVERY_TIMEOUT 60)

# valgrind memcheck of the command line on two phantoms (not in the sanitizer build: valgrind
# cannot run AddressSanitizer's binaries). Runs when valgrind is found (run.sh installs it).
find_program(VALGRIND_EXECUTABLE valgrind)
if(VALGRIND_EXECUTABLE AND NOT DGI_SANITIZE)
  add_test(NAME Valgrind.CommandLine
    COMMAND ${CMAKE_COMMAND} -DVALGRIND=${VALGRIND_EXECUTABLE} -DCLI=$<TARGET_FILE:DiscGuidedInterpolation>
            -DPHANTOM=$<TARGET_FILE:DiscGuidedInterpolationPhantom> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/Valgrind
            -P ${CMAKE_CURRENT_SOURCE_DIR}/sanitizers/ValgrindCommandLine.cmake)
  set_tests_properties(Valgrind.CommandLine PROPERTIES TIMEOUT 300)
elseif(NOT DGI_SANITIZE)
  message(STATUS "valgrind not found: the test Valgrind.CommandLine is left out (install valgrind)")
endif()

# The benchmarks (DGI_BUILD_BENCHMARKS; the sanitizer build leaves them out).
if(DGI_BUILD_BENCHMARKS)
  # The benchmark: accuracy, wall time and peak memory of the methods on phantoms and label maps.
  add_executable(DiscGuidedInterpolationBenchmark benchmark/DiscGuidedInterpolationBenchmark.cxx)
  target_include_directories(DiscGuidedInterpolationBenchmark PRIVATE ${TCLAP_INCLUDE_DIR})
  target_link_libraries(DiscGuidedInterpolationBenchmark PRIVATE DiscGuidedInterpolationFilters DGIPhantoms DiscGuidedInterpolationIO)
  # Its only test: a smoke run (64^3, k = 4, two phantoms, every method) that must exit 0.
  # Benchmarks are not timed tests: nothing here checks a time or a memory figure.
  add_test(NAME Benchmark.QuickRuns COMMAND DiscGuidedInterpolationBenchmark --quick)

  # The surface benchmark: the filter's regularised and plain marching tetrahedra against VTK's
  # discrete flying edges on the dense label map (size, volume, closedness, triangle angles, time).
  # VTK's imported targets from IO/ are not visible here (directory scope): import them.
  if(NOT TARGET VTK::FiltersGeneral)
    find_package(VTK 9.1 REQUIRED COMPONENTS FiltersGeneral FiltersCore CommonDataModel)
  endif()
  add_executable(DiscGuidedInterpolationSurfaceBenchmark benchmark/DiscGuidedInterpolationSurfaceBenchmark.cxx)
  target_include_directories(DiscGuidedInterpolationSurfaceBenchmark PRIVATE ${TCLAP_INCLUDE_DIR})
  target_link_libraries(DiscGuidedInterpolationSurfaceBenchmark PRIVATE
    DiscGuidedInterpolationFilters DGIPhantoms DiscGuidedInterpolationIO VTK::FiltersGeneral VTK::FiltersCore)
  # Its only test: a smoke run (one phantom, 48^3) that must exit 0; nothing checks a time.
  add_test(NAME SurfaceBenchmark.QuickRuns COMMAND DiscGuidedInterpolationSurfaceBenchmark --quick)
endif()

# The command line as a 3D Slicer CLI module: the --xml description (structure, flags, types,
# defaults, enumerations against the tool), runs built as Slicer builds them, progress lines.
if(NOT TARGET VTK::IOXMLParser)
  find_package(VTK 9.1 REQUIRED COMPONENTS IOXMLParser IOLegacy CommonDataModel)
endif()
find_package(nlohmann_json 3 REQUIRED)
add_executable(SlicerModuleGTest SlicerModuleGTest.cxx)
target_link_libraries(SlicerModuleGTest PRIVATE DGIPhantoms VTK::IOXMLParser VTK::IOLegacy VTK::CommonDataModel
  nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main)
target_compile_definitions(SlicerModuleGTest PRIVATE
  DGI_CLI="$<TARGET_FILE:DiscGuidedInterpolation>" DGI_VERSION="${PROJECT_VERSION}")
add_dependencies(SlicerModuleGTest DiscGuidedInterpolation)
set_target_properties(SlicerModuleGTest PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
gtest_discover_tests(SlicerModuleGTest DISCOVERY_TIMEOUT 60)

# ITK's code style (.clang-format, taken from ITK's repository): every C++ file of the project
# must be formatted as clang-format 14 formats it (Debian's clang-format-14; run
# `clang-format-14 -i FILE` to fix one).
find_program(DGI_CLANG_FORMAT NAMES clang-format-14)
if(NOT DGI_CLANG_FORMAT)
  message(FATAL_ERROR "clang-format-14 not found (the style test needs it); install clang-format-14")
endif()
file(GLOB_RECURSE _dgi_cxx_files CONFIGURE_DEPENDS
  LIST_DIRECTORIES false RELATIVE ${PROJECT_SOURCE_DIR}
  ${PROJECT_SOURCE_DIR}/ITKModule/*.h ${PROJECT_SOURCE_DIR}/ITKModule/*.hxx ${PROJECT_SOURCE_DIR}/ITKModule/*.cxx
  ${PROJECT_SOURCE_DIR}/IO/*.h ${PROJECT_SOURCE_DIR}/IO/*.hxx ${PROJECT_SOURCE_DIR}/IO/*.cxx
  ${PROJECT_SOURCE_DIR}/SlicerModule/*.h ${PROJECT_SOURCE_DIR}/SlicerModule/*.cxx
  ${PROJECT_SOURCE_DIR}/wrapping/*.h ${PROJECT_SOURCE_DIR}/wrapping/*.cxx
  ${PROJECT_SOURCE_DIR}/test/*.h ${PROJECT_SOURCE_DIR}/test/*.cxx)
add_test(NAME Style.ClangFormat COMMAND ${DGI_CLANG_FORMAT} --dry-run --Werror --style=file ${_dgi_cxx_files}
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})

# The description validates against the execution model's schema (test/data/ModuleDescription.xsd,
# with the corrections described in test/data/README.md); xmllint comes from libxml2-utils.
find_program(XMLLINT_EXECUTABLE xmllint)
if(NOT XMLLINT_EXECUTABLE)
  message(FATAL_ERROR "xmllint not found (it validates the Slicer module description); install libxml2-utils")
endif()
add_test(NAME SlicerModule.ValidatesAgainstTheSchema
  COMMAND ${CMAKE_COMMAND}
    -DCLI=$<TARGET_FILE:DiscGuidedInterpolation>
    -DXSD=${CMAKE_CURRENT_SOURCE_DIR}/data/ModuleDescription.xsd
    -DXMLLINT=${XMLLINT_EXECUTABLE}
    -DWORK=${CMAKE_CURRENT_BINARY_DIR}/ValidateModuleDescription
    -P ${CMAKE_CURRENT_SOURCE_DIR}/slicer/ValidateModuleDescription.cmake)

# The CLI compiled and linked as SlicerExecutionModel's SEMMacroBuildCLI does in an extension
# build (test/slicer/sem: main renamed ModuleEntryPoint, called from SEM's C wrapper), then run:
# its --xml and its dense map must be the standalone tool's. SlicerCLI.WrapperRefusesCppMain is
# the negative control: a CLI whose main keeps C++ linkage must fail to link that way.
include(${CMAKE_CURRENT_SOURCE_DIR}/slicer/sem/SEMBuildCLI.cmake)
dgi_sem_build_cli(NAME DiscGuidedInterpolationSEM EXECUTABLE_ONLY
  SOURCES ${PROJECT_SOURCE_DIR}/SlicerModule/DiscGuidedInterpolation.cxx
  TARGET_LIBRARIES ${DGI_CLI_LIBRARIES})
target_compile_definitions(DiscGuidedInterpolationSEMLib PRIVATE DGI_VERSION="${PROJECT_VERSION}")
set_target_properties(DiscGuidedInterpolationSEM PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/sem)
add_test(NAME SlicerCLI.RunsAsSEMBuildsIt
  COMMAND ${CMAKE_COMMAND} -DSEM_CLI=$<TARGET_FILE:DiscGuidedInterpolationSEM>
    -DCLI=$<TARGET_FILE:DiscGuidedInterpolation> -DPHANTOM=$<TARGET_FILE:DiscGuidedInterpolationPhantom>
    -DWORK=${CMAKE_CURRENT_BINARY_DIR}/SEMRun -P ${CMAKE_CURRENT_SOURCE_DIR}/slicer/sem/CheckSEMCLI.cmake)
add_test(NAME SlicerCLI.WrapperRefusesCppMain
  COMMAND ${CMAKE_COMMAND} -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/slicer/sem/negative
    -DWORK=${CMAKE_CURRENT_BINARY_DIR}/SEMNegative -DGENERATOR=${CMAKE_GENERATOR}
    -DCXX=${CMAKE_CXX_COMPILER} -P ${CMAKE_CURRENT_SOURCE_DIR}/slicer/sem/CheckNegative.cmake)

# The extension's code builds on Slicer's Windows and macOS build machines: POSIX headers and
# GNU link options only behind guards.
add_test(NAME SlicerExtension.PortableCode
  COMMAND ${CMAKE_COMMAND} -DSOURCE=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/slicer/CheckPortability.cmake)

# itk-module.cmake's DEPENDS and TEST_DEPENDS cover every ITK header the module and its tests
# include (a check that needs no ITK source tree; the remote-module build itself: README.md, "ITK").
add_test(NAME ITKModule.DependsCoverIncludes
  COMMAND ${CMAKE_COMMAND} -DSOURCE=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/CheckITKModuleDepends.cmake)

# The Slicer extension branch of the CMake code, configured against a stand-in for Slicer
# (test/slicer/FakeSlicer): CLI and effect modules, extension description, .s4ext, icon.
add_test(NAME SlicerExtension.Configures
  COMMAND ${CMAKE_COMMAND} -DSOURCE=${PROJECT_SOURCE_DIR} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/CheckSlicerExtension
                           -DVERSION=${PROJECT_VERSION} -P ${CMAKE_CURRENT_SOURCE_DIR}/slicer/CheckSlicerExtension.cmake)

# The segment-editor effect, loaded, registered and run as Slicer does (test/slicer/effect_host.py
# transcribes Slicer's loader and CLI runner) with Debian's python3-vtk9 and the real CLI; and
# every Python file of the effect byte-compiles.
set(DGI_EFFECT_DIR ${PROJECT_SOURCE_DIR}/SlicerModule/SegmentEditorDiscGuidedFillBetweenSlices)
if(TARGET _discinterp AND Python_EXECUTABLE)
  execute_process(COMMAND ${Python_EXECUTABLE} -c "import vtk" RESULT_VARIABLE _dgi_no_vtk OUTPUT_QUIET ERROR_QUIET)
  if(NOT _dgi_no_vtk EQUAL 0)
    message(FATAL_ERROR "${Python_EXECUTABLE} cannot import vtk (the effect's tests need it); install python3-vtk9")
  endif()
  add_test(NAME SlicerEffect.LoadsAndRunsAsInSlicer
    COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/slicer/test_effect_in_slicer.py
      $<TARGET_FILE:DiscGuidedInterpolation>)
  set_tests_properties(SlicerEffect.LoadsAndRunsAsInSlicer PROPERTIES ENVIRONMENT
    "PYTHONPATH=${PROJECT_BINARY_DIR}/python:${CMAKE_CURRENT_SOURCE_DIR}/slicer;PYTHONDONTWRITEBYTECODE=1")
  # Every mode of the CLI module with the command line Slicer's CLI runner builds (transcribed
  # from vtkSlicerCLIModuleLogic in test/slicer/slicer_cli_logic.py).
  add_test(NAME SlicerCLI.EveryModeAsSlicerRunsIt
    COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/slicer/test_cli_modes.py
      $<TARGET_FILE:DiscGuidedInterpolation> $<TARGET_FILE:DiscGuidedInterpolationPhantom>)
  set_tests_properties(SlicerCLI.EveryModeAsSlicerRunsIt PROPERTIES ENVIRONMENT
    "PYTHONPATH=${PROJECT_BINARY_DIR}/python:${CMAKE_CURRENT_SOURCE_DIR}/slicer;PYTHONDONTWRITEBYTECODE=1")
  file(GLOB_RECURSE _dgi_effect_py ${DGI_EFFECT_DIR}/*.py)
  add_test(NAME SlicerEffect.Compiles COMMAND ${Python_EXECUTABLE} -c
    "import py_compile, sys; [py_compile.compile(f, cfile='${CMAKE_CURRENT_BINARY_DIR}/effect-compiled.pyc', doraise=True) for f in sys.argv[1:]]"
    ${_dgi_effect_py})
else()
  message(STATUS "The segment-editor effect's logic is not tested: the Python module discinterp is not built")
endif()
