find_package(GTest REQUIRED)
include(GoogleTest)
find_package(OpenCASCADE REQUIRED)

# One test executable per layer directory; every *_test.cpp in it is part of it.
function(loftsman_layer_tests dir)
  cmake_parse_arguments(T "" "" "LIBS" ${ARGN})
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*_test.cpp)
  if(NOT srcs)
    return()
  endif()
  set(name test_${dir})
  add_executable(${name} ${srcs})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    LOFTSMAN_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data"
    LOFTSMAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    LOFTSMAN_BINARY_DIR="${PROJECT_BINARY_DIR}"
    LOFTSMAN_CLI="$<TARGET_FILE:loftsman>")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

loftsman_layer_tests(core LIBS loftsman_core)
loftsman_layer_tests(tmesh LIBS loftsman_tmesh)
loftsman_layer_tests(basis LIBS loftsman_basis)
loftsman_layer_tests(knots LIBS loftsman_knots)
loftsman_layer_tests(star LIBS loftsman_star loftsman_eval)
loftsman_layer_tests(extract LIBS loftsman_eval)
loftsman_layer_tests(eval LIBS loftsman_eval)
loftsman_layer_tests(ops LIBS loftsman_ops loftsman_eval)
loftsman_layer_tests(hull LIBS loftsman_hull loftsman_eval)
loftsman_layer_tests(io LIBS loftsman_io loftsman_examples)
loftsman_layer_tests(io_occt LIBS loftsman_io_occt loftsman_eval loftsman_hull loftsman_examples)
if(TARGET test_io_occt)
  target_include_directories(test_io_occt SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
  # Boolean operations and primitives: the reference hydrostatics of an exported solid.
  target_link_libraries(test_io_occt PRIVATE TKBO TKPrim)
endif()
loftsman_layer_tests(cli LIBS loftsman_eval loftsman_io loftsman_examples loftsman_hull)

# Independent references: OpenCASCADE is used by tests only, never by the library layers here.
file(GLOB ref_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/reference/*_test.cpp)
if(ref_srcs)
  add_executable(test_reference ${ref_srcs})
  target_include_directories(test_reference PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_include_directories(test_reference SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
  target_link_libraries(test_reference PRIVATE loftsman_eval TKernel TKMath TKG3d TKGeomBase
    GTest::gtest GTest::gtest_main)
  gtest_discover_tests(test_reference DISCOVERY_TIMEOUT 60)
endif()

# The native format's JSON Schema, checked with Debian's python3-jsonschema on files we write.
add_test(NAME schema.demo_and_fixtures
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/io/check_schema.py
          ${PROJECT_SOURCE_DIR}/docs/tspline.schema.json $<TARGET_FILE:loftsman>
          ${CMAKE_CURRENT_BINARY_DIR}/schema_check ${CMAKE_CURRENT_SOURCE_DIR}/fixtures)

# The README's quoted console outputs, run against this build (scripts/check_readme.py): they
# fail here when the program's output drifts from them. Not under the sanitizers, whose build
# prints the same and takes minutes over the README's demo, fits and lofts.
if(NOT LOFTSMAN_SANITIZE)
  add_test(NAME readme.console_outputs_match_the_build
    COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/check_readme.py ${PROJECT_SOURCE_DIR}
            $<TARGET_FILE:loftsman> ${PROJECT_SOURCE_DIR}/../shared)
endif()
