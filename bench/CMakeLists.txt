# Benchmarks: not tests. Each prints its parameters, then a table; docs/performance.md holds
# their output with the machine and date. Run: build/bench/spectrum_bench [--quick] [-o FILE.md]
file(GLOB ANISAMP_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(src ${ANISAMP_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE anisamp_library)
endforeach()
