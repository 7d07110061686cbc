find_package(benchmark REQUIRED)
find_package(OpenCASCADE REQUIRED)
add_executable(loftsman_bench main.cpp eval_bench.cpp star_bench.cpp)
target_include_directories(loftsman_bench SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
target_include_directories(loftsman_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(loftsman_bench PRIVATE loftsman_eval TKernel TKMath TKG3d TKGeomBase
  benchmark::benchmark)

# Hull hydrostatics (issue 5): its own main, printing the ratio to the triangle-mesh baseline.
add_executable(loftsman_hull_bench hull_bench.cpp)
target_include_directories(loftsman_hull_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(loftsman_hull_bench PRIVATE loftsman_hull benchmark::benchmark)

# The curvature at a star point (issue 15): writes the plot in docs/images/star_curvature.svg.
add_executable(loftsman_star_curvature star_curvature.cpp)
target_include_directories(loftsman_star_curvature PRIVATE ${PROJECT_SOURCE_DIR}/tests)
find_package(GTest REQUIRED)  # the tests' star-net helpers report a miss through gtest
target_link_libraries(loftsman_star_curvature PRIVATE loftsman_hull loftsman_star GTest::gtest)
