find_package(Catch2 2 REQUIRED)
include(Catch)

# One test program; test files mirror src/ (tests/core, tests/model, tests/io, tests/problems/...).
file(GLOB_RECURSE ROBOSOLVE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(robosolve_tests ${ROBOSOLVE_TEST_SOURCES})
target_link_libraries(robosolve_tests PRIVATE robosolve_lib Catch2::Catch2 robosolve_warnings)
target_include_directories(robosolve_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(robosolve_tests PRIVATE
  ROBOSOLVE_SOURCE_DIR="${PROJECT_SOURCE_DIR}" ROBOSOLVE_BINARY="$<TARGET_FILE:robosolve>")
add_dependencies(robosolve_tests robosolve)
catch_discover_tests(robosolve_tests)

# The JSON Schema (`robosolve schema`) against every bundled case and the bad-input fixtures (docs/schema.md).
# Skipped (exit 77) where Debian's python3-jsonschema is missing.
add_test(NAME schema_validates_cases
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/schema/validate_cases.py $<TARGET_FILE:robosolve> ${PROJECT_SOURCE_DIR})
set_tests_properties(schema_validates_cases PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
# `cmake --install` puts bin/robosolve, the man page and the bash completion script under the prefix.
add_test(NAME cli_install COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR} -DPREFIX=${CMAKE_CURRENT_BINARY_DIR}/install-test
         -P ${CMAKE_CURRENT_SOURCE_DIR}/apps/install_test.cmake)
# pdflatex compiles the LaTeX of every bundled case with no error and no overfull line (skipped without pdflatex).
add_test(NAME latex_compiles_with_pdflatex
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/io/pdflatex_test.sh $<TARGET_FILE:robosolve> ${PROJECT_SOURCE_DIR})
set_tests_properties(latex_compiles_with_pdflatex PROPERTIES SKIP_RETURN_CODE 77 LABELS latex)
