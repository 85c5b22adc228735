# Only for an ITK remote-module build (the top-level CMakeLists.txt adds this folder after
# itk_module_impl, which adds a module's src/ only at the module's root): the module's library
# DiscGuidedInterpolation from the same sources. The standalone build compiles them into
# DiscGuidedInterpolationFilters (ITKModule/CMakeLists.txt) and does not read this file.
file(GLOB _dgi_module_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cxx)
itk_module_add_library(DiscGuidedInterpolation ${_dgi_module_sources})
# The module's code is C++17: ITK 5.2 builds with C++11 unless CMAKE_CXX_STANDARD says otherwise
# (ITK 5.4 requires 17). PUBLIC: the test driver and, through ITK's exported targets, projects
# that use the installed module get it too.
target_compile_features(DiscGuidedInterpolation PUBLIC cxx_std_17)
