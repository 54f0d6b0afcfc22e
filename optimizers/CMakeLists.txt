# optimizers/: point sets whose spectra match targets (Ceres L-BFGS on the NUFFT objective); the
# layer above targets.
file(GLOB OPTIMIZER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(anisamp_optimizers STATIC ${OPTIMIZER_SOURCES})
anisamp_public_layer(optimizers)
target_link_libraries(anisamp_optimizers PUBLIC anisamp_targets Ceres::ceres ${LEMON_LIBRARIES})
target_include_directories(anisamp_optimizers SYSTEM PRIVATE ${LEMON_INCLUDE_DIRS})
# LEMON's graph containers trip GCC 12's -Wmaybe-uninitialized inside libstdc++ (not our code).
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/projection_snap.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
