# Only for an ITK remote-module build (the top-level CMakeLists.txt adds this folder after
# itk_module_impl, which adds a module's src/ only at the module's root): the module's library
# DiscGuidedInterpolation from the same sources. The standalone build compiles them into
# DiscGuidedInterpolationFilters (ITKModule/CMakeLists.txt) and does not read this file.
file(GLOB _dgi_module_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cxx)
itk_module_add_library(DiscGuidedInterpolation ${_dgi_module_sources})
