# optimizers/: point sets whose spectra match targets (Ceres L-BFGS on the NUFFT objective); the
# layer above targets.
file(GLOB OPTIMIZER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(anisamp_optimizers STATIC ${OPTIMIZER_SOURCES})
anisamp_public_layer(optimizers)
target_link_libraries(anisamp_optimizers PUBLIC anisamp_targets Ceres::ceres)
