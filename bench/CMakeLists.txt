# Google Benchmark programs, one per topic: bench_<topic>.cpp -> robosolve_bench_<topic>.
file(GLOB ROBOSOLVE_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src ${ROBOSOLVE_BENCH_SOURCES})
  get_filename_component(stem ${src} NAME_WE)
  add_executable(robosolve_${stem} ${src})
  target_link_libraries(robosolve_${stem} PRIVATE robosolve_lib benchmark::benchmark robosolve_warnings)
endforeach()

# Not a Google Benchmark program: the start-up floor of a GiNaC program, built as robosolve is (static, its
# heap in 2 MB pages).
add_executable(robosolve_ginac_floor ${CMAKE_CURRENT_SOURCE_DIR}/ginac_floor.cpp ${PROJECT_SOURCE_DIR}/apps/robosolve/heap_pages.cpp)
target_link_libraries(robosolve_ginac_floor PRIVATE robosolve_cas)
if(ROBOSOLVE_STATIC_EXE AND ROBOSOLVE_STATIC_CAS AND GINAC_STATIC)
  target_link_options(robosolve_ginac_floor PRIVATE -static)
endif()
