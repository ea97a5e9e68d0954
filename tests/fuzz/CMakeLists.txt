# libFuzzer targets for the readers of user files (REVISIT_FUZZ=ON, clang only: see
# scripts/fuzz, which configures build-fuzz with CC=clang CXX=clang++). Each target compiles
# just the reader's sources with the fuzzer and the sanitizers, not the libraries: the map
# reader needs CGAL only for its one polygon check (src/geometry/polygon_check.cpp).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "REVISIT_FUZZ needs clang (libFuzzer): configure with CC=clang CXX=clang++")
endif()

set(REVISIT_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize=vptr -fno-omit-frame-pointer -g)
set(REVISIT_FUZZ_COMMON ${PROJECT_SOURCE_DIR}/src/core/map.cpp ${PROJECT_SOURCE_DIR}/src/core/time_limit.cpp
                        ${PROJECT_SOURCE_DIR}/src/io/files/user_file.cpp)

function(revisit_fuzz_target name)
  add_executable(${name} ${name}.cpp ${REVISIT_FUZZ_COMMON} ${ARGN})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/include)
  target_compile_options(${name} PRIVATE ${REVISIT_FUZZ_FLAGS} -frounding-math)
  target_link_options(${name} PRIVATE ${REVISIT_FUZZ_FLAGS})
  target_link_libraries(${name} PRIVATE PkgConfig::GMPXX)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
endfunction()

revisit_fuzz_target(fuzz_map_reader
  ${PROJECT_SOURCE_DIR}/src/io/map/map_reader.cpp
  ${PROJECT_SOURCE_DIR}/src/io/map/map_json.cpp
  ${PROJECT_SOURCE_DIR}/src/io/map/feature_reader.cpp
  ${PROJECT_SOURCE_DIR}/src/io/map/exact_predicates.cpp
  ${PROJECT_SOURCE_DIR}/src/io/geodesy/geo.cpp
  ${PROJECT_SOURCE_DIR}/src/geometry/polygon_check.cpp)
target_link_libraries(fuzz_map_reader PRIVATE CGAL::CGAL PkgConfig::MPFR nlohmann_json::nlohmann_json
                      PkgConfig::GEOGRAPHICLIB)

revisit_fuzz_target(fuzz_plan_reader ${PROJECT_SOURCE_DIR}/src/io/plan/plan_file.cpp)
target_link_libraries(fuzz_plan_reader PRIVATE nlohmann_json::nlohmann_json)

revisit_fuzz_target(fuzz_paving_reader ${PROJECT_SOURCE_DIR}/src/check/paving_file.cpp)
target_include_directories(fuzz_paving_reader SYSTEM PRIVATE ${Boost_INCLUDE_DIRS})

revisit_fuzz_target(fuzz_csv_import ${PROJECT_SOURCE_DIR}/src/io/import/csv_points.cpp)

# The chart reader and GDAL's S-57 driver behind it (not instrumented itself: Debian's library;
# a crash inside it is still caught, and a cell it reads must come out as plain values).
revisit_fuzz_target(fuzz_s57_chart ${PROJECT_SOURCE_DIR}/src/io/import/chart.cpp)
target_link_libraries(fuzz_s57_chart PRIVATE GDAL::GDAL)

add_custom_target(fuzz_targets DEPENDS fuzz_map_reader fuzz_plan_reader fuzz_paving_reader fuzz_csv_import
                                       fuzz_s57_chart)
