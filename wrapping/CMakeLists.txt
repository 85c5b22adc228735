# wrapping/: two unrelated things share this folder, as ITK's layout wants.
#
# 1. Inside an ITK source tree built with ITK_WRAP_PYTHON (the remote-module build, see the
#    top-level CMakeLists.txt), ITK's wrapping processes this file with its macros defined: the
#    *.wrap files here expose the filters as itk.DiscGuidedInterpolationImageFilter and
#    itk.SignedChamferDistanceImageFilter (SWIG).
# 2. In the standalone build, the pybind11 module `discinterp` on numpy (src/, python/).
if(COMMAND itk_wrap_module)
  itk_wrap_module(DiscGuidedInterpolation)
  set(WRAPPER_SUBMODULE_ORDER
    itkSignedChamferDistanceImageFilter
    itkDiscGuidedInterpolationImageFilter)
  itk_auto_load_submodules()
  itk_end_wrap_module()
  return()
endif()

# The .wrap files cannot be run here (Debian's ITK has no wrapping); a test parses them with
# stand-ins for ITK's macros and checks classes, template arguments and dimensions against
# ITKModule/include (wrapping/test/CheckWrapFiles.cmake).
# With this compiler and ITK's headers, every wrapped instantiation must compile.
if(DGI_BUILD_TESTING)
  string(REPLACE ";" "|" _dgi_itk_includes "${ITK_INCLUDE_DIRS}")
  add_test(NAME ITKWrapping.WrapFiles
    COMMAND ${CMAKE_COMMAND} -DWRAP_DIR=${CMAKE_CURRENT_SOURCE_DIR} -DINCLUDE_DIR=${PROJECT_SOURCE_DIR}/ITKModule/include
            -DINSTANTIATIONS=${CMAKE_CURRENT_BINARY_DIR}/WrappedInstantiations.cxx -DCXX=${CMAKE_CXX_COMPILER}
            "-DCXX_FLAGS=$<$<BOOL:${DGI_CLANG_ITK_COMPAT_HEADER}>:-include|${DGI_CLANG_ITK_COMPAT_HEADER}>"
            "-DCXX_INCLUDES=${_dgi_itk_includes}" -P ${CMAKE_CURRENT_SOURCE_DIR}/test/CheckWrapFiles.cmake)
endif()

if(NOT DGI_BUILD_PYTHON)
  return()
endif()

# Debian's /usr/bin/python3 with python3-numpy, python3-dev and pybind11-dev. The first python3
# on PATH may be another one without numpy (pyenv, say): prefer an interpreter that imports
# numpy unless Python_EXECUTABLE is given.
if(CMAKE_VERSION VERSION_LESS 3.18)
  message(WARNING "The Python module discinterp is not built: it needs CMake 3.18 or newer.")
  return()
endif()
# In a Slicer extension build, Slicer's Python (its SDK sets PYTHON_EXECUTABLE), so that the
# module imports in Slicer.
if(NOT Python_EXECUTABLE AND DGI_SLICER_EXTENSION AND PYTHON_EXECUTABLE)
  set(Python_EXECUTABLE "${PYTHON_EXECUTABLE}" CACHE FILEPATH "Python interpreter of the discinterp module")
endif()
if(NOT Python_EXECUTABLE)
  find_program(_dgi_path_python NAMES python3)
  set(_dgi_candidates ${_dgi_path_python} /usr/bin/python3)
  unset(_dgi_path_python CACHE)
  foreach(candidate ${_dgi_candidates})
    if(EXISTS "${candidate}")
      execute_process(COMMAND "${candidate}" -c "import numpy" RESULT_VARIABLE _dgi_numpy_missing
                      OUTPUT_QUIET ERROR_QUIET)
      if(_dgi_numpy_missing EQUAL 0)
        set(Python_EXECUTABLE "${candidate}" CACHE FILEPATH "Python interpreter of the discinterp module")
        break()
      endif()
    endif()
  endforeach()
endif()
find_package(Python 3.7 COMPONENTS Interpreter Development.Module NumPy)
if(Python_FOUND)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
if(NOT Python_FOUND OR NOT Python_NumPy_FOUND OR NOT pybind11_FOUND)
  message(WARNING "The Python module discinterp is not built: it needs Python 3 with numpy and its "
                  "headers, and pybind11 (Debian: apt install python3-dev python3-numpy pybind11-dev). "
                  "Set DGI_BUILD_PYTHON=OFF to silence this.")
  return()
endif()
message(STATUS "discinterp: Python ${Python_VERSION} (${Python_EXECUTABLE}), numpy ${Python_NumPy_VERSION}, "
               "pybind11 ${pybind11_VERSION}")

# The package in the build tree: build/python/discinterp/{__init__.py,_discinterp*.so}.
set(DGI_PYTHON_BUILD_DIR ${PROJECT_BINARY_DIR}/python)
configure_file(python/discinterp/__init__.py ${DGI_PYTHON_BUILD_DIR}/discinterp/__init__.py @ONLY)

# NO_EXTRAS: no link-time optimisation (minutes of serial linking on small machines).
pybind11_add_module(_discinterp MODULE NO_EXTRAS
  src/discinterpModule.cxx
  src/discinterpArrays.cxx
  src/discinterpOptions.cxx
  src/discinterpProgress.cxx
  src/discinterpFilter.cxx
  src/discinterpLabelMaps.cxx
  src/discinterpSections.cxx
  src/discinterpFiles.cxx
  src/discinterpClinical.cxx)
target_link_libraries(_discinterp PRIVATE DiscGuidedInterpolationFilters DiscGuidedInterpolationIO
                                          DiscGuidedInterpolationVTKPart DiscGuidedInterpolationDICOMPart)
# Of the static library, dgiImageIO and the section readers are used, and of the parts, VTK's
# contour-file reader and GDCM's image IO: link only the shared libraries they need.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang" AND NOT APPLE AND NOT WIN32)
  target_link_options(_discinterp PRIVATE "LINKER:--as-needed") # GNU ld and lld; not Apple's ld or MSVC
endif()
set_target_properties(_discinterp PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${DGI_PYTHON_BUILD_DIR}/discinterp)

# Installed as <prefix>/${DGI_PYTHON_INSTALL_DIR}/discinterp; with Debian's python3 and the
# default prefix /usr/local that folder is on sys.path.
set(DGI_PYTHON_INSTALL_DIR "lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages"
    CACHE STRING "Install folder of the discinterp package, relative to CMAKE_INSTALL_PREFIX")
install(TARGETS _discinterp LIBRARY DESTINATION ${DGI_PYTHON_INSTALL_DIR}/discinterp)
install(FILES ${DGI_PYTHON_BUILD_DIR}/discinterp/__init__.py DESTINATION ${DGI_PYTHON_INSTALL_DIR}/discinterp)

if(DGI_BUILD_TESTING)
  # pytest on the build-tree package, against the command-line tools built here.
  add_test(NAME Python.pytest
    COMMAND ${Python_EXECUTABLE} -m pytest ${CMAKE_CURRENT_SOURCE_DIR}/test -q -p no:cacheprovider
    WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
  set_tests_properties(Python.pytest PROPERTIES
    ENVIRONMENT "PYTHONPATH=${DGI_PYTHON_BUILD_DIR};PYTHONDONTWRITEBYTECODE=1;DGI_CLI=$<TARGET_FILE:DiscGuidedInterpolation>;DGI_PHANTOM=$<TARGET_FILE:DiscGuidedInterpolationPhantom>"
    TIMEOUT 300)
  # pip into a venv and python3 -m build, from this build's module (not in the sanitizer build,
  # whose module needs the sanitizer runtime preloaded).
  if(NOT DGI_SANITIZE)
    add_test(NAME Python.PipInstallsIntoAVenv
      COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test/check_pip_install.py ${PROJECT_SOURCE_DIR}
              ${PROJECT_BINARY_DIR} ${PROJECT_VERSION})
    set_tests_properties(Python.PipInstallsIntoAVenv PROPERTIES TIMEOUT 300 RUN_SERIAL ON)
  endif()
endif()
