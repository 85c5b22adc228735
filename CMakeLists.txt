cmake_minimum_required(VERSION 3.16)
# C as well as C++: Debian's ITK checks HDF5 with a C compiler.
project(DiscGuidedInterpolation VERSION 0.1.0 LANGUAGES C CXX)

# Built inside an ITK source tree as a remote module (ITK's module system has already read
# itk-module.cmake): hand over to ITK's macros. See README.md, "ITK".
if(ITK_SOURCE_DIR)
  set(DiscGuidedInterpolation_INCLUDE_DIRS ${CMAKE_CURRENT_SOURCE_DIR}/ITKModule/include)
  # The module's compiled code: library DiscGuidedInterpolation from ITKModule/src, which ITK
  # does not add itself (it adds a src/ at the module's root only).
  set(DiscGuidedInterpolation_LIBRARIES DiscGuidedInterpolation)
  itk_module_impl()
  # ITK installs a module's headers from include/ at the module's root; ours are in
  # ITKModule/include.
  install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ITKModule/include/
          DESTINATION ${DiscGuidedInterpolation_INSTALL_INCLUDE_DIR} COMPONENT Development)
  set_property(GLOBAL APPEND PROPERTY ITKTargets_MODULES DiscGuidedInterpolation)
  add_subdirectory(ITKModule/src)
  return()
endif()

# The project's homepage: the Slicer module's documentation-url, the extension's homepage and
# the repository of its ExtensionsIndex entry (a git URL, e.g. https://github.com/OWNER/REPO).
# Default: the checkout's git remote "origin" when it is a web URL. Slicer's extension build
# machines clone the extension from its index entry's scmurl and pass no other setting, so
# there it is the repository's own URL.
set(_dgi_homepage_default "")
find_package(Git QUIET)
if(GIT_FOUND AND EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/.git")
  execute_process(COMMAND ${GIT_EXECUTABLE} -C "${CMAKE_CURRENT_SOURCE_DIR}" remote get-url origin
                  RESULT_VARIABLE _dgi_git_rc OUTPUT_VARIABLE _dgi_origin OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(_dgi_git_rc EQUAL 0)
    string(REGEX REPLACE "^git@([^:/]+):" "https://\\1/" _dgi_origin "${_dgi_origin}")
    string(REGEX REPLACE "\\.git$" "" _dgi_origin "${_dgi_origin}")
    if(_dgi_origin MATCHES "^https?://[^ ]+$")
      set(_dgi_homepage_default "${_dgi_origin}")
    endif()
  endif()
endif()
set(DGI_HOMEPAGE "${_dgi_homepage_default}" CACHE STRING "Homepage and git repository URL (Slicer module documentation-url, extension homepage, scmurl)")
set(DGI_ICONURL "" CACHE STRING "URL of the extension icon (default: SlicerModule/DiscGuidedInterpolation.png under DGI_HOMEPAGE, GitHub layout)")

# A 3D Slicer extension: configured with -DSlicer_DIR=<Slicer build>/Slicer-build, the command
# line is built as a Slicer CLI module (SEMMacroBuildCLI) and the segment-editor effect as a
# scripted module, and both are packaged as the extension described here (README.md, "3D
# Slicer"). Without Slicer_DIR none of this is used and the build is the standalone one.
set(EXTENSION_NAME DiscGuidedInterpolation)
set(EXTENSION_HOMEPAGE "${DGI_HOMEPAGE}")
set(EXTENSION_CATEGORY "Segmentation")
set(EXTENSION_CONTRIBUTORS "DiscGuidedInterpolation developers")
set(EXTENSION_DESCRIPTION "Interpolates sparsely annotated label maps into dense ones by region-correspondence (maximal disc guided) shape-based interpolation, and extracts closed surfaces. A CLI module and a segment-editor effect, Fill between slices (disc-guided).")
if(DGI_ICONURL)
  set(EXTENSION_ICONURL "${DGI_ICONURL}")
elseif(DGI_HOMEPAGE)
  set(EXTENSION_ICONURL "${DGI_HOMEPAGE}/raw/main/SlicerModule/DiscGuidedInterpolation.png")
else()
  set(EXTENSION_ICONURL "")
endif()
set(EXTENSION_SCREENSHOTURLS "")
set(EXTENSION_DEPENDS "NA")
set(EXTENSION_STATUS "Beta")
set(EXTENSION_BUILD_SUBDIRECTORY ".")
if(Slicer_DIR)
  if(NOT DGI_HOMEPAGE)
    message(WARNING "The extension has no homepage (no DGI_HOMEPAGE, and the checkout's git remote origin is not "
                    "a web URL): its module documentation link is empty and no ExtensionsIndex entry is written. "
                    "Configure with -DDGI_HOMEPAGE=<repository URL> to set it.")
  endif()
  find_package(Slicer REQUIRED)
  include(${Slicer_USE_FILE})
  set(DGI_SLICER_EXTENSION ON)
  set(DGI_SEM_CLI ON)
elseif(SlicerExecutionModel_DIR)
  # A standalone SlicerExecutionModel (-DSlicerExecutionModel_DIR=<its build or install>, no
  # Slicer_DIR), as BRAINSTools builds its CLIs: SEMMacroBuildCLI builds the command line into
  # SEM's CLI folders; the rest of the build is the standalone one.
  find_package(SlicerExecutionModel REQUIRED)
  include(${SlicerExecutionModel_USE_FILE})
  set(DGI_SEM_CLI ON)
endif()
# The ExtensionsIndex entries for this extension, from the variables above: the JSON entry of
# Slicer 5.8 and later (Schemas/slicer-extension-catalog-entry-schema-v1.0.2.json) and the
# .s4ext of earlier Slicers.
if(DGI_HOMEPAGE)
  configure_file(SlicerModule/DiscGuidedInterpolation.s4ext.in ${CMAKE_BINARY_DIR}/DiscGuidedInterpolation.s4ext @ONLY)
  configure_file(SlicerModule/DiscGuidedInterpolation.json.in ${CMAKE_BINARY_DIR}/DiscGuidedInterpolation.json @ONLY)
  # ITK's Modules/Remote entry, pinned to the checkout's commit (README.md, "ITK").
  set(DGI_GIT_TAG "main")
  if(GIT_FOUND AND EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/.git")
    execute_process(COMMAND ${GIT_EXECUTABLE} -C "${CMAKE_CURRENT_SOURCE_DIR}" rev-parse HEAD
                    OUTPUT_VARIABLE DGI_GIT_TAG OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  endif()
  configure_file(DiscGuidedInterpolation.remote.cmake.in ${CMAKE_BINARY_DIR}/DiscGuidedInterpolation.remote.cmake @ONLY)
endif()

# Standalone build against an installed ITK (Debian's libinsighttoolkit5-dev).
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# The tests need GoogleTest and xmllint, which a Slicer extension build does not provide.
if(DGI_SLICER_EXTENSION)
  option(DGI_BUILD_TESTING "Build the tests" OFF)
else()
  option(DGI_BUILD_TESTING "Build the tests" ON)
endif()
# The Python module needs pybind11 and numpy, which Slicer's SDK does not have; the extension's
# effect does not need it (it runs the CLI module).
if(DGI_SLICER_EXTENSION)
  option(DGI_BUILD_PYTHON "Build the Python module discinterp (built when pybind11 and numpy are found)" OFF)
else()
  option(DGI_BUILD_PYTHON "Build the Python module discinterp (built when pybind11 and numpy are found)" ON)
endif()
option(DGI_BUILD_BENCHMARKS "Build the benchmarks and their smoke tests" ON)

# AddressSanitizer + UndefinedBehaviorSanitizer build (doc/reliability.md): every target,
# the tests included, is compiled and linked with the sanitizers; run.sh runs the tests with the
# options and suppressions of test/sanitizers/. Any undefined behaviour aborts. With clang the
# code is also instrumented for libFuzzer (-fsanitize=fuzzer-no-link), so that the same build
# can hold the fuzz harnesses (DGI_BUILD_FUZZERS) without compiling the libraries twice.
option(DGI_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(DGI_BUILD_FUZZERS "Build the libFuzzer harnesses of test/fuzz (needs clang; implies DGI_SANITIZE)" OFF)
if(DGI_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "DGI_BUILD_FUZZERS needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++-14 "
                        "-DCMAKE_C_COMPILER=clang-14 (Debian: clang-14 libclang-rt-14-dev)")
  endif()
  set(DGI_SANITIZE ON CACHE BOOL "Build with AddressSanitizer and UndefinedBehaviorSanitizer" FORCE)
endif()
if(DGI_SANITIZE)
  set(_dgi_sanitize_flags -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(${_dgi_sanitize_flags})
  # pointer-overflow stays recoverable so that test/sanitizers/ubsan.supp can suppress ITK's own
  # report (UBSAN_OPTIONS halt_on_error=1 still stops at any other); a non-recoverable check
  # aborts before suppressions are looked at.
  list(APPEND _dgi_sanitize_flags -fsanitize-recover=pointer-overflow)
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    list(APPEND _dgi_sanitize_flags -fsanitize=fuzzer-no-link)
  endif()
  add_compile_options(${_dgi_sanitize_flags})
  # How the tests run: suppressions for third-party libraries only (test/sanitizers/), and exit
  # status 86 on any report, so that a test expecting the tool's status 1 on bad input cannot
  # pass over a sanitizer report. run.sh sources sanitizer-environment.sh before it builds (the
  # GoogleTest discovery runs the tests) and tests; the fuzz tests also get it from CTest.
  set(_dgi_san ${PROJECT_SOURCE_DIR}/test/sanitizers)
  # The sanitizers symbolize their reports with llvm-symbolizer: the suppressions match function
  # names, which a report without a symbolizer lacks (and ASan then prints a warning on stderr,
  # which the one-line error tests see). Debian's llvm-14 has it.
  find_program(DGI_LLVM_SYMBOLIZER NAMES llvm-symbolizer-14 llvm-symbolizer
               PATHS /usr/lib/llvm-14/bin)
  if(NOT DGI_LLVM_SYMBOLIZER)
    message(FATAL_ERROR "The sanitizer build needs llvm-symbolizer to symbolize reports and match the "
                        "suppressions of test/sanitizers/ (Debian: apt install llvm-14)")
  endif()
  set(DGI_SANITIZER_ENVIRONMENT
    "ASAN_SYMBOLIZER_PATH=${DGI_LLVM_SYMBOLIZER}"
    "ASAN_OPTIONS=exitcode=86:detect_leaks=1:check_initialization_order=1:strict_init_order=1:detect_odr_violation=2"
    "LSAN_OPTIONS=exitcode=86:suppressions=${_dgi_san}/lsan.supp:print_suppressions=0"
    "UBSAN_OPTIONS=exitcode=86:halt_on_error=1:print_stacktrace=1:suppressions=${_dgi_san}/ubsan.supp")
  set(_dgi_env_script "# Generated by CMake (DGI_SANITIZE): the sanitizers' options for the tests.\n")
  foreach(_dgi_var ${DGI_SANITIZER_ENVIRONMENT})
    string(APPEND _dgi_env_script "export ${_dgi_var}\n")
  endforeach()
  file(WRITE ${CMAKE_BINARY_DIR}/sanitizer-environment.sh "${_dgi_env_script}")
endif()

# Only the ITK modules we use; these image IOs are the tools' (GDCM's is in the DICOM part,
# IO/CMakeLists.txt, loaded when a DICOM image or series is read).
find_package(ITK 5.2 REQUIRED COMPONENTS
  ITKCommon
  ITKIOImageBase
  ITKIONRRD
  ITKIONIFTI
  ITKIOMeta
  ITKZLIB
  ITKIOPNG
  ITKDistanceMap
  ITKConnectedComponents
  ITKImageGrid
  ITKImageIntensity
  ITKThresholding
)
include(${ITK_USE_FILE})
if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  include(${PROJECT_SOURCE_DIR}/cmake/DGIClangITKCompat.cmake)
endif()

# Tests are registered in every folder below (wrapping/ too): enable them first.
if(DGI_BUILD_TESTING OR DGI_BUILD_FUZZERS)
  enable_testing()
endif()

include(${PROJECT_SOURCE_DIR}/cmake/DGINlohmannJson.cmake)
add_subdirectory(ITKModule)
add_subdirectory(IO)
add_subdirectory(SlicerModule)
# The Python package discinterp (pybind11 on numpy) and the ITK wrapping files (before the
# tests: the effect's tests use discinterp).
add_subdirectory(wrapping)

if(DGI_BUILD_TESTING)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(test)
  add_subdirectory(ITKModule/test)
endif()
if(DGI_BUILD_FUZZERS)
  add_subdirectory(test/fuzz)
endif()

# The Slicer extension: the segment-editor effect, then the extension's description and
# package (Slicer's own scripts).
if(DGI_SLICER_EXTENSION)
  add_subdirectory(SlicerModule/SegmentEditorDiscGuidedFillBetweenSlices)
  include(${Slicer_EXTENSION_GENERATE_CONFIG})
  include(${Slicer_EXTENSION_CPACK})
endif()
