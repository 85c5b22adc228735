# Configures and builds test/slicer/sem/negative, which must fail to link naming
# ModuleEntryPoint (a CLI's main with C++ linkage under SEM's C wrapper).
#   cmake -DSOURCE=<negative folder> -DWORK=<folder> -DGENERATOR=<gen> -DCXX=<compiler> -P CheckNegative.cmake
file(REMOVE_RECURSE "${WORK}")
execute_process(COMMAND ${CMAKE_COMMAND} -S "${SOURCE}" -B "${WORK}" -G "${GENERATOR}" -DCMAKE_CXX_COMPILER=${CXX}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the negative control did not configure:\n${out}\n${err}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build "${WORK}" RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc EQUAL 0)
  message(FATAL_ERROR "a CLI whose main has C++ linkage linked against SEM's C wrapper: the harness would not catch it")
endif()
if(NOT "${out}${err}" MATCHES "ModuleEntryPoint")
  message(FATAL_ERROR "the negative control failed, but not at ModuleEntryPoint:\n${out}\n${err}")
endif()
message(STATUS "as expected, a C++ main does not link under SEM's wrapper")
