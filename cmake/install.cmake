# The installed package: `cmake --install build [--prefix P]` puts
#   lib/libanisamp_<layer>.a             the layers (core ... evaluation), one static library each
#   include/anisamp/<layer>/*.h          their headers, the public API (docs/api.md)
#   bin/anisamp                          the command-line tool
#   lib/cmake/anisamp/                   anisampConfig.cmake: targets anisamp::core, anisamp::io, ...,
#                                        anisamp::evaluation, anisamp::anisamp (everything),
#                                        anisamp::cli (the executable) and the CTest helper
#                                        anisamp_add_spectrum_test (anisampTesting.cmake)
#   lib/pkgconfig/anisamp.pc             the same library for pkg-config users
# tests/consumer_example builds against an installed tree, by CMake and by pkg-config.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

get_property(ANISAMP_LAYER_TARGETS GLOBAL PROPERTY ANISAMP_LAYERS)
install(TARGETS ${ANISAMP_LAYER_TARGETS} anisamp_library anisamp EXPORT anisampTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# Headers keep the source tree's layout under include/anisamp: src/<layer>/ for the core layers,
# targets/ and optimizers/ for the two libraries above them. The CLI's headers are not API.
foreach(layer core io samplers spectra integrands variance scenes evaluation)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/src/${layer} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/anisamp
          FILES_MATCHING PATTERN "*.h")
endforeach()
foreach(layer targets optimizers)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${layer} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/anisamp
          FILES_MATCHING PATTERN "*.h" PATTERN "presets" EXCLUDE)
endforeach()

set(ANISAMP_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/anisamp)
install(EXPORT anisampTargets NAMESPACE anisamp:: DESTINATION ${ANISAMP_CMAKE_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/anisampConfig.cmake.in
                              ${CMAKE_CURRENT_BINARY_DIR}/anisampConfig.cmake
                              INSTALL_DESTINATION ${ANISAMP_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/anisampConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/anisampConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/anisampConfigVersion.cmake
              ${PROJECT_SOURCE_DIR}/cmake/anisampTesting.cmake ${PROJECT_SOURCE_DIR}/cmake/anisamp_expect_exit.cmake
        DESTINATION ${ANISAMP_CMAKE_DIR})

# pkg-config: the layers from the top down (static libraries resolve left to right), then what
# they need that has no .pc file of its own on Debian (FFTW's OpenMP companions, Ceres).
set(ANISAMP_PC_LIBS "")
foreach(layer evaluation scenes optimizers targets variance integrands spectra samplers io core)
  string(APPEND ANISAMP_PC_LIBS " -lanisamp_${layer}")
endforeach()
# Relocatable: the prefix is found from the .pc file's own place, whatever --prefix installs to.
file(RELATIVE_PATH ANISAMP_PC_TO_PREFIX /root/${CMAKE_INSTALL_LIBDIR}/pkgconfig /root)
configure_file(${PROJECT_SOURCE_DIR}/cmake/anisamp.pc.in ${CMAKE_CURRENT_BINARY_DIR}/anisamp.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/anisamp.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# The Python module, where Debian's python3 looks for packages under a prefix
# (PREFIX/lib/python3/dist-packages: on sys.path for /usr and /usr/local installs; elsewhere put
# it on PYTHONPATH).
if(TARGET anisamp_python)
  set(ANISAMP_PYTHON_DIR lib/python3/dist-packages CACHE STRING "where `cmake --install` puts the Python module")
  install(TARGETS anisamp_python LIBRARY DESTINATION ${ANISAMP_PYTHON_DIR})
endif()
