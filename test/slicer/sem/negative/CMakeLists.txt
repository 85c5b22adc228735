# Negative control of SlicerCLI.RunsAsSEMBuildsIt: a CLI whose main is a plain C++ function,
# built as SEMMacroBuildCLI builds it (../SEMBuildCLI.cmake). Renamed ModuleEntryPoint, it keeps
# C++ linkage, and SEM's wrapper, which calls extern "C" ModuleEntryPoint, must fail to link.
cmake_minimum_required(VERSION 3.16)
project(SEMNegativeControl CXX)
include(${CMAKE_CURRENT_SOURCE_DIR}/../SEMBuildCLI.cmake)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/CppMain.cxx "int main(int argc, char * argv[]) { return argc > 1 && argv[1] ? 0 : 1; }\n")
dgi_sem_build_cli(NAME CppMain EXECUTABLE_ONLY SOURCES ${CMAKE_CURRENT_BINARY_DIR}/CppMain.cxx)
