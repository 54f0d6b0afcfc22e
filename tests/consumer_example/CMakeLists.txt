# A user's project built against an installed anisamp (tests/CMakeLists.txt installs the build
# into a scratch prefix and passes it as CMAKE_PREFIX_PATH): the library through
# find_package(anisamp), and the CTest helper anisamp_add_spectrum_test on the table the
# program writes. The same program is also built through pkg-config (anisamp.pc).
cmake_minimum_required(VERSION 3.25)
project(anisamp_consumer_example LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
enable_testing()
find_package(anisamp 0.1 CONFIG REQUIRED)

add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE anisamp::anisamp)

find_package(PkgConfig REQUIRED)
pkg_check_modules(ANISAMP_PC REQUIRED anisamp)
# The flags exactly as `pkg-config --cflags --libs anisamp` prints them, in their order (a
# Makefile user's `c++ consumer.cpp $(pkg-config --cflags --libs anisamp)`).
add_executable(consumer_pkgconfig consumer.cpp)
target_compile_options(consumer_pkgconfig PRIVATE ${ANISAMP_PC_CFLAGS})
target_link_libraries(consumer_pkgconfig PRIVATE ${ANISAMP_PC_LDFLAGS})

set(table ${CMAKE_CURRENT_BINARY_DIR}/cmj-16x1024.npy)
add_test(NAME consumer_generates_and_checks COMMAND consumer ${table})
add_test(NAME consumer_pkgconfig_generates_and_checks COMMAND consumer_pkgconfig ${table}.pc.npy)
set_tests_properties(consumer_generates_and_checks PROPERTIES FIXTURES_SETUP table)
anisamp_add_spectrum_test(NAME table_matches_blue POINTS ${table} TARGET blue)
anisamp_add_spectrum_test(NAME table_mismatches_wide_cross POINTS ${table} TARGET wide-cross EXPECT mismatch
                          ARGS --tol-l2 0 --tol 0)
set_tests_properties(table_matches_blue table_mismatches_wide_cross PROPERTIES FIXTURES_REQUIRED table)
