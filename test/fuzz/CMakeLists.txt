# libFuzzer harnesses (DGI_BUILD_FUZZERS; clang, in the sanitizer build: doc/reliability.md).
# Per harness three CTest tests:
#   Fuzz.<harness>.Corpus       replays the seed corpus corpus/<harness>/ (small valid examples)
#   Fuzz.<harness>.Regressions  replays every input that once crashed it, regressions/<harness>/
#                               (for the harnesses that have such a folder)
#   Fuzz.<harness>.Run          fuzzes from the seeds for a fixed number of executions with a
#                               fixed seed (-runs, -seed=1: the same inputs on every machine,
#                               so the CI run is reproducible), at most DGI_FUZZ_SECONDS; new
#                               inputs are kept in the build folder, crashes written to
#                               fuzz-artifacts/<harness>/
# Any crash, sanitizer report, leak or hang (-timeout) fails the test.
set(DGI_FUZZ_SECONDS 60 CACHE STRING "At most this many seconds of each harness's fuzzing test (Fuzz.<harness>.Run)")
set(DGI_FUZZ_RUNS_SCALE 1 CACHE STRING "Multiplies each harness's number of fuzzing executions in Fuzz.<harness>.Run")
# Harness and its executions in Fuzz.<harness>.Run (each about 10 s under ASan on the
# 2-core development machine).
set(DGI_FUZZ_HARNESSES
  FuzzTrackedSequence
  FuzzContours
  FuzzSectionList
  FuzzIntegerList
  FuzzCommandLine
  FuzzFilter
  FuzzStructureSet
  FuzzPixelData
)
set(DGI_FUZZ_RUNS_FuzzTrackedSequence 20000)
set(DGI_FUZZ_RUNS_FuzzContours 20000)
set(DGI_FUZZ_RUNS_FuzzSectionList 20000)
set(DGI_FUZZ_RUNS_FuzzIntegerList 200000)
set(DGI_FUZZ_RUNS_FuzzCommandLine 50000)
set(DGI_FUZZ_RUNS_FuzzFilter 1200)
set(DGI_FUZZ_RUNS_FuzzStructureSet 10000)
set(DGI_FUZZ_RUNS_FuzzPixelData 20000)
find_path(TCLAP_INCLUDE_DIR tclap/CmdLine.h REQUIRED)
add_executable(FuzzTrackedSequence FuzzTrackedSequence.cxx)
target_link_libraries(FuzzTrackedSequence PRIVATE DiscGuidedInterpolationIO)
add_executable(FuzzContours FuzzContours.cxx)
target_link_libraries(FuzzContours PRIVATE DiscGuidedInterpolationIO)
add_executable(FuzzSectionList FuzzSectionList.cxx)
target_link_libraries(FuzzSectionList PRIVATE DiscGuidedInterpolationIO)
add_executable(FuzzIntegerList FuzzIntegerList.cxx)
target_link_libraries(FuzzIntegerList PRIVATE DiscGuidedInterpolationIO)
# The command line's parsing: the tool's own options library.
add_executable(FuzzCommandLine FuzzCommandLine.cxx)
target_link_libraries(FuzzCommandLine PRIVATE DiscGuidedInterpolationCommandLine)
add_executable(FuzzStructureSet FuzzStructureSet.cxx)
target_link_libraries(FuzzStructureSet PRIVATE DiscGuidedInterpolationIO)
add_executable(FuzzPixelData FuzzPixelData.cxx)
target_link_libraries(FuzzPixelData PRIVATE DiscGuidedInterpolationIO)
add_executable(FuzzFilter FuzzFilter.cxx)
target_link_libraries(FuzzFilter PRIVATE DiscGuidedInterpolationFilters)

add_custom_target(fuzzers)
foreach(name ${DGI_FUZZ_HARNESSES})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
  add_dependencies(fuzzers ${name})
  add_test(NAME Fuzz.${name}.Corpus
    COMMAND ${CMAKE_COMMAND} -DHARNESS=$<TARGET_FILE:${name}> -DMODE=replay
            -DINPUTS=${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name} -P ${CMAKE_CURRENT_SOURCE_DIR}/RunFuzzer.cmake)
  set(_dgi_fuzz_tests Fuzz.${name}.Corpus Fuzz.${name}.Run)
  if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
    add_test(NAME Fuzz.${name}.Regressions
      COMMAND ${CMAKE_COMMAND} -DHARNESS=$<TARGET_FILE:${name}> -DMODE=replay
              -DINPUTS=${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name} -P ${CMAKE_CURRENT_SOURCE_DIR}/RunFuzzer.cmake)
    list(APPEND _dgi_fuzz_tests Fuzz.${name}.Regressions)
  endif()
  math(EXPR _dgi_runs "${DGI_FUZZ_RUNS_${name}} * ${DGI_FUZZ_RUNS_SCALE}")
  add_test(NAME Fuzz.${name}.Run
    COMMAND ${CMAKE_COMMAND} -DHARNESS=$<TARGET_FILE:${name}> -DMODE=fuzz -DSECONDS=${DGI_FUZZ_SECONDS}
            -DRUNS=${_dgi_runs}
            -DINPUTS=${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name} -DCORPUS=${CMAKE_BINARY_DIR}/fuzz-corpus/${name}
            -DARTIFACTS=${CMAKE_BINARY_DIR}/fuzz-artifacts/${name} -P ${CMAKE_CURRENT_SOURCE_DIR}/RunFuzzer.cmake)
  set_tests_properties(${_dgi_fuzz_tests} PROPERTIES
    ENVIRONMENT "${DGI_SANITIZER_ENVIRONMENT}" LABELS fuzz)
  set_tests_properties(Fuzz.${name}.Run PROPERTIES TIMEOUT 300)
endforeach()
