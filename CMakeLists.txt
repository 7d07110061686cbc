cmake_minimum_required(VERSION 3.25)
project(loftsman VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(LOFTSMAN_TESTS "Build the tests" ON)
option(LOFTSMAN_BENCH "Build the benchmarks" OFF)
option(LOFTSMAN_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(LOFTSMAN_WERROR "Treat warnings as errors (on here and in CI; turn it off for a compiler \
whose warnings this code was not checked against)" ON)

add_compile_options(-Wall -Wextra)
if(LOFTSMAN_WERROR)
  add_compile_options(-Werror)
endif()
if(LOFTSMAN_SANITIZE)
  # g++ 12's -Wmaybe-uninitialized gives false positives inside libstdc++ (std::function in
  # <regex>) once ASan instruments the code; the sanitizers themselves check the real thing.
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all
                      -Wno-maybe-uninitialized)
  add_compile_definitions(LOFTSMAN_SANITIZE=1)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)

# One library per layer; dependencies only downward (docs/architecture.md).
function(loftsman_layer name)
  cmake_parse_arguments(L "" "" "SOURCES;DEPS" ${ARGN})
  add_library(loftsman_${name} STATIC ${L_SOURCES})
  target_include_directories(loftsman_${name} PUBLIC ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(loftsman_${name} PUBLIC ${L_DEPS})
endfunction()

add_subdirectory(src/loftsman)
add_subdirectory(apps/cli)

if(LOFTSMAN_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(LOFTSMAN_BENCH)
  add_subdirectory(bench)
endif()
