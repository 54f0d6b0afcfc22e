# Runs ANISAMP_COMMAND (arguments joined by ASCII 31) and fails unless it exits with exactly
# ANISAMP_EXPECT_EXIT; used by anisamp_add_spectrum_test (anisampTesting.cmake).
string(ASCII 31 sep)
string(REPLACE "${sep}" ";" command "${ANISAMP_COMMAND}")
execute_process(COMMAND ${command} RESULT_VARIABLE rc)
if(NOT rc STREQUAL "${ANISAMP_EXPECT_EXIT}")
  list(JOIN command " " shown)
  message(FATAL_ERROR "expected exit ${ANISAMP_EXPECT_EXIT}, got ${rc}: ${shown}")
endif()
message(STATUS "exit ${rc} as expected")
