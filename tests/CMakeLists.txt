find_package(Catch2 2 REQUIRED)
include(Catch)

# One test program; test files mirror src/ (tests/core, tests/model, tests/io, tests/problems/...).
file(GLOB_RECURSE ROBOSOLVE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER ROBOSOLVE_TEST_SOURCES EXCLUDE REGEX "/tools/")
add_executable(robosolve_tests ${ROBOSOLVE_TEST_SOURCES})
target_link_libraries(robosolve_tests PRIVATE robosolve_lib Catch2::Catch2 robosolve_warnings)
target_include_directories(robosolve_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(robosolve_tests PRIVATE
  ROBOSOLVE_SOURCE_DIR="${PROJECT_SOURCE_DIR}" ROBOSOLVE_BINARY="$<TARGET_FILE:robosolve>")
add_dependencies(robosolve_tests robosolve)
catch_discover_tests(robosolve_tests)

# The expression reader against SymPy: 10,000 random expressions (fixed seed) read and evaluated by both
# (tests/core/reader_sympy_test.py; --count/--seed for longer runs). Skipped (exit 77) without python3-sympy.
# The sanitized suite (scripts/sanitize.sh) reads 2,000: GiNaC under ASan is several times slower.
add_executable(robosolve_read_expressions ${CMAKE_CURRENT_SOURCE_DIR}/tools/read_expressions.cpp)
target_link_libraries(robosolve_read_expressions PRIVATE robosolve_lib robosolve_warnings)
add_dependencies(robosolve_tests robosolve_read_expressions)  # built with the tests
set(ROBOSOLVE_READER_COUNT 10000)
if(ROBOSOLVE_SANITIZE)
  set(ROBOSOLVE_READER_COUNT 2000)
endif()
add_test(NAME reader_agrees_with_sympy_on_random_expressions
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/core/reader_sympy_test.py
                 $<TARGET_FILE:robosolve_read_expressions> --count ${ROBOSOLVE_READER_COUNT} --seed 1)
set_tests_properties(reader_agrees_with_sympy_on_random_expressions PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 1800)
# Every name the reader takes as a symbol reads back through SymPy's parse_expr with the "symbols" list.
add_test(NAME reader_names_round_trip_through_sympy
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/core/reader_names_test.py
                 $<TARGET_FILE:robosolve_read_expressions>)
set_tests_properties(reader_names_round_trip_through_sympy PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)

# The DH model's M, c, g against SymPy's own derivation (bench/sympy_anchor.py), bundled and random robots.
add_test(NAME dh_model_agrees_with_sympy
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/problems/inertia/dh_sympy_test.py
                 $<TARGET_FILE:robosolve> ${PROJECT_SOURCE_DIR}/cases --count 6 --seed 1)
set_tests_properties(dh_model_agrees_with_sympy PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 1200)

# The JSON Schema (`robosolve schema`) against every bundled case and the bad-input fixtures (docs/schema.md).
# Skipped (exit 77) where Debian's python3-jsonschema is missing.
add_test(NAME schema_validates_cases
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/schema/validate_cases.py $<TARGET_FILE:robosolve> ${PROJECT_SOURCE_DIR})
set_tests_properties(schema_validates_cases PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
# Every string under "symbolic" of every bundled case reads in SymPy (README, JSON output). Skipped (exit 77)
# where Debian's python3-sympy is missing.
add_test(NAME symbolic_strings_read_in_sympy
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/io/symbolic_strings_test.py $<TARGET_FILE:robosolve> ${PROJECT_SOURCE_DIR})
set_tests_properties(symbolic_strings_read_in_sympy PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
# `cmake --install` puts bin/robosolve, the man page and the bash completion script under the prefix.
add_test(NAME cli_install COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR} -DPREFIX=${CMAKE_CURRENT_BINARY_DIR}/install-test
         -P ${CMAKE_CURRENT_SOURCE_DIR}/apps/install_test.cmake)
# pdflatex compiles the LaTeX of every bundled case with no error and no overfull line (skipped without pdflatex).
add_test(NAME latex_compiles_with_pdflatex
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/io/pdflatex_test.sh $<TARGET_FILE:robosolve> ${PROJECT_SOURCE_DIR})
set_tests_properties(latex_compiles_with_pdflatex PROPERTIES SKIP_RETURN_CODE 77 LABELS latex)
