cmake_minimum_required(VERSION 3.18)
project(robosolve VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(ROBOSOLVE_BUILD_TESTS "Build the Catch2 test suite" ON)
option(ROBOSOLVE_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(ROBOSOLVE_STATIC_CAS "Link GiNaC/CLN/GMP statically (halves process start-up)" ON)
option(ROBOSOLVE_STATIC_EXE "Link the robosolve executable fully statically (no dynamic symbol lookup at start-up)" ON)
option(ROBOSOLVE_WERROR "Treat compiler warnings as errors (CI turns it on)" OFF)
option(ROBOSOLVE_FUZZ "Build the libFuzzer target case_fuzzer (fuzz/; clang only; see scripts/fuzz.sh)" OFF)
set(ROBOSOLVE_SANITIZE "" CACHE STRING "Sanitizers to build with, e.g. address,undefined (implies shared linking)")

# Warnings (and, with ROBOSOLVE_WERROR, errors) on every target of the project: library, CLI, tests, benchmarks.
add_library(robosolve_warnings INTERFACE)
target_compile_options(robosolve_warnings INTERFACE -Wall -Wextra $<$<BOOL:${ROBOSOLVE_WERROR}>:-Werror>)
if(ROBOSOLVE_SANITIZE)
  target_compile_options(robosolve_warnings INTERFACE -fsanitize=${ROBOSOLVE_SANITIZE} -fno-omit-frame-pointer)
  target_link_options(robosolve_warnings INTERFACE -fsanitize=${ROBOSOLVE_SANITIZE})
  set(ROBOSOLVE_STATIC_EXE OFF)
endif()

find_package(PkgConfig REQUIRED)
pkg_check_modules(GINAC REQUIRED ginac)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Boost 1.70 REQUIRED)

# GiNaC: static archives when present, since dynamic loading of libginac+libcln costs ~2 ms per process.
find_library(GINAC_STATIC NAMES libginac.a)
find_library(CLN_STATIC NAMES libcln.a)
find_library(GMP_STATIC NAMES libgmp.a)
add_library(robosolve_cas INTERFACE)
target_include_directories(robosolve_cas INTERFACE ${GINAC_INCLUDE_DIRS})
if(ROBOSOLVE_STATIC_CAS AND GINAC_STATIC AND CLN_STATIC AND GMP_STATIC)
  target_link_libraries(robosolve_cas INTERFACE ${GINAC_STATIC} ${CLN_STATIC} ${GMP_STATIC})
else()
  if(ROBOSOLVE_STATIC_CAS)
    message(STATUS "robosolve: static GiNaC/CLN/GMP archives not found: linking them as shared libraries "
                   "(start-up is slower by a few milliseconds)")
  endif()
  target_link_libraries(robosolve_cas INTERFACE ${GINAC_LINK_LIBRARIES})
endif()

# The library: every source under src/ (one folder per layer / problem kind).
file(GLOB_RECURSE ROBOSOLVE_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/*.cpp)
add_library(robosolve_lib STATIC ${ROBOSOLVE_SOURCES})
target_include_directories(robosolve_lib PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(robosolve_lib PUBLIC ROBOSOLVE_VERSION="${PROJECT_VERSION}")
target_link_libraries(robosolve_lib PUBLIC robosolve_cas Eigen3::Eigen fmt::fmt-header-only nlohmann_json::nlohmann_json
                      Boost::boost)
target_link_libraries(robosolve_lib PRIVATE robosolve_warnings)

add_executable(robosolve ${PROJECT_SOURCE_DIR}/apps/robosolve/main.cpp ${PROJECT_SOURCE_DIR}/apps/robosolve/cli_docs.cpp
                         ${PROJECT_SOURCE_DIR}/apps/robosolve/heap_pages.cpp)
target_link_libraries(robosolve PRIVATE robosolve_lib CLI11::CLI11)
if(ROBOSOLVE_SANITIZE OR ROBOSOLVE_FUZZ)  # apps/robosolve/sanitized.hpp
  target_compile_definitions(robosolve PRIVATE ROBOSOLVE_INSTRUMENTED=1)
endif()
target_link_libraries(robosolve PRIVATE robosolve_warnings)
# A single case must solve in milliseconds: with shared libraries the dynamic loader's symbol lookups
# (libstdc++ above all) cost more than the whole 4R derivation.
if(ROBOSOLVE_STATIC_EXE AND ROBOSOLVE_STATIC_CAS AND GINAC_STATIC)
  target_link_options(robosolve PRIVATE -static)
elseif(ROBOSOLVE_STATIC_EXE)
  message(STATUS "robosolve: no static GiNaC archive: the executable is linked with shared libraries")
endif()

# The man page and the bash completion script, generated from the CLI's own option definitions each time
# robosolve is linked (`robosolve generate man`, `robosolve generate bash-completion`), and installed.
add_custom_command(TARGET robosolve POST_BUILD
  COMMAND $<TARGET_FILE:robosolve> generate man > ${PROJECT_BINARY_DIR}/robosolve.1
  COMMAND $<TARGET_FILE:robosolve> generate bash-completion > ${PROJECT_BINARY_DIR}/robosolve.bash
  COMMENT "Generating robosolve.1 and robosolve.bash")
include(GNUInstallDirs)
install(TARGETS robosolve RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES ${PROJECT_BINARY_DIR}/robosolve.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
install(FILES ${PROJECT_BINARY_DIR}/robosolve.bash DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions
        RENAME robosolve)
# The fuzzer: the library instrumented for libFuzzer's coverage and with ASan+UBSan (any UB aborts).
if(ROBOSOLVE_FUZZ)
  set(ROBOSOLVE_FUZZ_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  target_compile_options(robosolve_lib PRIVATE -fsanitize=fuzzer-no-link ${ROBOSOLVE_FUZZ_FLAGS})
  # whatever links the library (the CLI, the tests) gets the sanitizer runtimes: the same build can run the suite
  target_link_options(robosolve_lib INTERFACE -fsanitize=address,undefined)
  add_executable(case_fuzzer ${PROJECT_SOURCE_DIR}/fuzz/case_fuzzer.cpp)
  target_compile_options(case_fuzzer PRIVATE -fsanitize=fuzzer ${ROBOSOLVE_FUZZ_FLAGS})
  target_link_options(case_fuzzer PRIVATE -fsanitize=fuzzer ${ROBOSOLVE_FUZZ_FLAGS})
  target_link_libraries(case_fuzzer PRIVATE robosolve_lib robosolve_warnings)
  # the expression reader with the tree evaluator as its oracle (fuzz/expression_fuzzer.cpp)
  add_executable(expression_fuzzer ${PROJECT_SOURCE_DIR}/fuzz/expression_fuzzer.cpp)
  target_compile_options(expression_fuzzer PRIVATE -fsanitize=fuzzer ${ROBOSOLVE_FUZZ_FLAGS})
  target_link_options(expression_fuzzer PRIVATE -fsanitize=fuzzer ${ROBOSOLVE_FUZZ_FLAGS})
  target_link_libraries(expression_fuzzer PRIVATE robosolve_lib robosolve_warnings)
endif()

if(ROBOSOLVE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ROBOSOLVE_BUILD_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  endif()
endif()
