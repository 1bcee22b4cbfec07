# Google Benchmark programs, one per topic: bench_<topic>.cpp -> robosolve_bench_<topic>.
file(GLOB ROBOSOLVE_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src ${ROBOSOLVE_BENCH_SOURCES})
  get_filename_component(stem ${src} NAME_WE)
  add_executable(robosolve_${stem} ${src})
  target_link_libraries(robosolve_${stem} PRIVATE robosolve_lib benchmark::benchmark robosolve_warnings)
endforeach()
