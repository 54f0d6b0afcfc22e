# How a user's own project checks its sample tables against a target spectrum in CTest:
# `anisamp check` exits 0 when every metric is within the target's tolerances, 1 when not
# (saying which projection and metric failed, and by how much), 2 on bad input.
# Configure with -DANISAMP=/path/to/anisamp (or have anisamp on PATH).
cmake_minimum_required(VERSION 3.25)
project(anisamp_check_example NONE)
enable_testing()
find_program(ANISAMP anisamp REQUIRED)

# A 32 x 32 lattice has zero power everywhere inside |nu| < 32 = sqrt(N): blue noise's zero disk.
add_test(NAME lattice_matches_blue
         COMMAND ${ANISAMP} check ${CMAKE_CURRENT_SOURCE_DIR}/lattice-1024.txt --target blue)
# The same check can be asked to fail: WILL_FAIL inverts the exit status 1 of a mismatch.
add_test(NAME lattice_does_not_match_wide_cross_l2_zero
         COMMAND ${ANISAMP} check ${CMAKE_CURRENT_SOURCE_DIR}/lattice-1024.txt --target wide-cross --tol-l2 0 --tol 0)
set_tests_properties(lattice_does_not_match_wide_cross_l2_zero PROPERTIES WILL_FAIL TRUE)
