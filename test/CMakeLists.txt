# Phantoms and evaluation measures shared by the tests, the tools and the benchmarks.
add_library(DGIPhantoms INTERFACE)
target_include_directories(DGIPhantoms INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/common)
target_link_libraries(DGIPhantoms INTERFACE ${ITK_LIBRARIES})
