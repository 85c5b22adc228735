# Runs a libFuzzer harness for CTest (test/fuzz/CMakeLists.txt):
#   MODE=replay: every file of INPUTS once (an empty or missing folder fails);
#   MODE=fuzz:   RUNS executions (at most SECONDS) of fuzzing with seed 1 from the seeds INPUTS,
#                new inputs kept in CORPUS, a crashing input written to ARTIFACTS (then this
#                fails and names it).
# A crash, a sanitizer report, a leak, a hang over 10 s per input or over 2 GB fails.
set(_limits -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=2048)
if(MODE STREQUAL "replay")
  file(GLOB _inputs LIST_DIRECTORIES false "${INPUTS}/*")
  if(NOT _inputs)
    message(FATAL_ERROR "no inputs in ${INPUTS}")
  endif()
  list(LENGTH _inputs _count)
  # Given files (not a folder), libFuzzer runs each once and does not fuzz.
  execute_process(COMMAND "${HARNESS}" ${_limits} ${_inputs} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${HARNESS} failed (${rc}) on an input of ${INPUTS}:\n${out}")
  endif()
  message(STATUS "${_count} inputs of ${INPUTS} ran cleanly")
elseif(MODE STREQUAL "fuzz")
  file(MAKE_DIRECTORY "${CORPUS}" "${ARTIFACTS}")
  execute_process(COMMAND "${HARNESS}" ${_limits} -seed=1 -runs=${RUNS} -max_total_time=${SECONDS} -print_final_stats=1
                          -artifact_prefix=${ARTIFACTS}/ "${CORPUS}" "${INPUTS}"
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  string(REGEX MATCH "stat::number_of_executed_units: *[0-9]+" runs "${out}")
  if(NOT rc EQUAL 0)
    file(GLOB _artifacts "${ARTIFACTS}/*")
    message(FATAL_ERROR "${HARNESS} found a failure (${rc}); input: ${_artifacts}\n${out}")
  endif()
  message(STATUS "${HARNESS}: clean (seed 1, at most ${RUNS} executions or ${SECONDS} s); ${runs}")
else()
  message(FATAL_ERROR "MODE must be replay or fuzz")
endif()
