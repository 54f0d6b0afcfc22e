# anisamp_add_spectrum_test: a CTest test that checks sample tables with `anisamp check`.
#
#   anisamp_add_spectrum_test(NAME name POINTS file [file ...]
#                             (TARGET preset-or-json | GOLDEN golden.exr)
#                             [EXPECT pass|mismatch] [ARGS extra check flags ...])
#
# EXPECT pass (default): the test passes when `anisamp check` exits 0 (every metric within the
# target's tolerances, or the spectrum matches the golden). EXPECT mismatch: it passes only on
# exit 1, a measured mismatch; bad input (exit 2: a missing file, a wrong flag) or a crash fails
# it, so an expected-mismatch test cannot pass for the wrong reason.
# The executable is the package's anisamp::cli, or the variable ANISAMP_EXECUTABLE when set.
function(anisamp_add_spectrum_test)
  cmake_parse_arguments(T "" "NAME;TARGET;GOLDEN;EXPECT" "POINTS;ARGS" ${ARGN})
  if(NOT T_NAME OR NOT T_POINTS)
    message(FATAL_ERROR "anisamp_add_spectrum_test: NAME and POINTS are required")
  endif()
  if((T_TARGET AND T_GOLDEN) OR (NOT T_TARGET AND NOT T_GOLDEN))
    message(FATAL_ERROR "anisamp_add_spectrum_test(${T_NAME}): give one of TARGET or GOLDEN")
  endif()
  if(NOT T_EXPECT)
    set(T_EXPECT pass)
  endif()
  if(T_EXPECT STREQUAL "pass")
    set(expected 0)
  elseif(T_EXPECT STREQUAL "mismatch")
    set(expected 1)
  else()
    message(FATAL_ERROR "anisamp_add_spectrum_test(${T_NAME}): EXPECT is pass or mismatch, not ${T_EXPECT}")
  endif()
  if(ANISAMP_EXECUTABLE)
    set(exe ${ANISAMP_EXECUTABLE})
  else()
    set(exe $<TARGET_FILE:anisamp::cli>)
  endif()
  if(T_TARGET)
    set(against --target ${T_TARGET})
  else()
    set(against --golden ${T_GOLDEN})
  endif()
  # The command travels as one ;-free string: arguments joined by a unit separator.
  string(ASCII 31 sep)
  string(JOIN "${sep}" command ${exe} check ${T_POINTS} ${against} ${T_ARGS})
  add_test(NAME ${T_NAME}
           COMMAND ${CMAKE_COMMAND} "-DANISAMP_COMMAND=${command}" -DANISAMP_EXPECT_EXIT=${expected}
                   -P ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/anisamp_expect_exit.cmake)
endfunction()
