# The ITK filters: templates and declarations in include/, and the code that is not a template
# (the marching tetrahedra: itkMarchingTetrahedra.cxx) compiled from src/ into a static library
# that everything links. Position-independent: the Python module links it into a shared object.
file(GLOB _dgi_filter_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cxx)
add_library(DiscGuidedInterpolationFilters STATIC ${_dgi_filter_sources})
target_include_directories(DiscGuidedInterpolationFilters PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(DiscGuidedInterpolationFilters PUBLIC ${ITK_LIBRARIES})
target_compile_features(DiscGuidedInterpolationFilters PUBLIC cxx_std_17)
set_target_properties(DiscGuidedInterpolationFilters PROPERTIES POSITION_INDEPENDENT_CODE ON)
