# How a user's own project checks its sample tables against a target spectrum in CTest, with
# the installed package's helper (cmake/anisampTesting.cmake): `anisamp check` exits 0 when
# every metric is within the target's tolerances, 1 when not (saying which projection and
# metric failed, and by how much), 2 on bad input; EXPECT mismatch passes on exit 1 only.
# Configure with -DCMAKE_PREFIX_PATH=/where/anisamp/is/installed.
cmake_minimum_required(VERSION 3.25)
project(anisamp_check_example LANGUAGES CXX)  # CXX: the package's dependencies (OpenMP, Ceres) are found for a language
enable_testing()
find_package(anisamp 0.1 CONFIG REQUIRED)

# A 32 x 32 lattice has zero power everywhere inside |nu| < 32 = sqrt(N): blue noise's zero disk.
anisamp_add_spectrum_test(NAME lattice_matches_blue
                          POINTS ${CMAKE_CURRENT_SOURCE_DIR}/lattice-1024.txt TARGET blue)
# The same lattice against a target it does not meet, with zero tolerances: a mismatch (exit 1).
anisamp_add_spectrum_test(NAME lattice_does_not_match_wide_cross_l2_zero
                          POINTS ${CMAKE_CURRENT_SOURCE_DIR}/lattice-1024.txt TARGET wide-cross
                          EXPECT mismatch ARGS --tol-l2 0 --tol 0)
# A missing file is bad input (exit 2), not a mismatch: this expected-mismatch test must fail,
# and WILL_FAIL turns that into a pass, so the suite sees that the helper tells the two apart.
anisamp_add_spectrum_test(NAME missing_file_is_not_a_mismatch
                          POINTS ${CMAKE_CURRENT_SOURCE_DIR}/no-such-file.txt TARGET wide-cross
                          EXPECT mismatch)
set_tests_properties(missing_file_is_not_a_mismatch PROPERTIES WILL_FAIL TRUE)
# A golden (anisamp check lattice-1024.txt --write-golden lattice-golden.json --res 16): the
# lattice against its own recorded spectrum, bin by bin (rings, cones, cells).
anisamp_add_spectrum_test(NAME lattice_matches_its_golden
                          POINTS ${CMAKE_CURRENT_SOURCE_DIR}/lattice-1024.txt
                          GOLDEN ${CMAKE_CURRENT_SOURCE_DIR}/lattice-golden.json)
