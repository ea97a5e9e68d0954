cmake_minimum_required(VERSION 3.25)
project(revisit VERSION 0.1.0 LANGUAGES CXX)

option(REVISIT_BUILD_TESTS "Build the GoogleTest suite" ON)
option(REVISIT_BUILD_BENCHMARKS "Build the Google Benchmark executables" ON)
option(REVISIT_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(REVISIT_SANITIZE_THREAD "Build with ThreadSanitizer (scripts/test-tsan: the planner, pins and launch tests)" OFF)
option(REVISIT_FUZZ "Build the libFuzzer targets of tests/fuzz (clang; scripts/fuzz)" OFF)
option(REVISIT_BUILD_PYTHON "Build the Python module revisit (pybind11, src/python)" ON)
# With the Python module every library is also linked into a shared object: position-
# independent code. The sanitized and fuzz builds (no module) keep their own, cached, objects.
if(REVISIT_BUILD_PYTHON)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()
if(REVISIT_SANITIZE AND REVISIT_SANITIZE_THREAD)
  message(FATAL_ERROR "REVISIT_SANITIZE (ASan) and REVISIT_SANITIZE_THREAD (TSan) cannot be combined")
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

# The libraries' versions, checked here (README, "The two commands"): at least Debian 12's, and
# CGAL 5.5.x exactly: PolygonSet's move swaps the protected members of CGAL 5.5's
# General_polygon_set_2 (include/revisit/core/kernel.h, which static_asserts it too).
find_package(CGAL 5.5 REQUIRED)
if(CGAL_VERSION VERSION_GREATER_EQUAL 5.6)
  message(FATAL_ERROR "revisit needs CGAL 5.5.x, found ${CGAL_VERSION}: PolygonSet's move "
                      "(include/revisit/core/kernel.h) relies on CGAL 5.5's General_polygon_set_2")
endif()
find_package(Boost 1.74 REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(CLI11 2.1 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(MPFR REQUIRED IMPORTED_TARGET mpfr>=4.2)
pkg_check_modules(GMPXX REQUIRED IMPORTED_TARGET gmpxx>=6.2)
# Debian's libgeographiclib-dev ships a pkg-config file (its FindGeographicLib.cmake only sets
# variables, no imported target).
pkg_check_modules(GEOGRAPHICLIB REQUIRED IMPORTED_TARGET geographiclib>=2.1)
# S-57 ENC cells are read through GDAL/OGR (CMake's FindGDAL gives GDAL::GDAL).
find_package(GDAL 3.6 REQUIRED)
find_package(Threads REQUIRED)
# The executables' allocator (revisit_fast_allocator below).
find_package(TBB REQUIRED COMPONENTS tbbmalloc_proxy)

# Warnings and rounding-mode safety on our own targets only.
function(revisit_target_options target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  # CGAL's interval filters and our directed roundings need the compiler to respect the
  # rounding mode.
  target_compile_options(${target} PUBLIC -frounding-math)
  if(REVISIT_SANITIZE)
    # UBSan's vptr check flags CGAL's own arrangement iterators (they static_cast the DCEL's
    # base face to the derived type, an idiom of CGAL's Arr_dcel): not our code, and our code
    # has no polymorphic downcasts, so that one check is off; every other check stays on.
    target_compile_options(${target} PUBLIC -fsanitize=address,undefined -fno-sanitize=vptr -fno-omit-frame-pointer)
    target_link_options(${target} PUBLIC -fsanitize=address,undefined -fno-sanitize=vptr)
  endif()
  if(REVISIT_SANITIZE_THREAD)
    target_compile_options(${target} PUBLIC -fsanitize=thread)
    target_link_options(${target} PUBLIC -fsanitize=thread)
  endif()
endfunction()

# TBB's scalable allocator for a whole executable: linking libtbbmalloc_proxy replaces malloc,
# free and operator new in the process (TBB's documented use). CGAL's boolean operations
# allocate and free small arrangement records and lazy-exact nodes by the million, and glibc's
# malloc took 28 % of `revisit launch`'s samples (perf: _int_malloc, _int_free and
# malloc_consolidate, which walks the fast bins before each large request): with TBB's, the
# default map's launch region takes 5.6 s instead of 6.2 s, the same bytes written. Only
# executables: a library must not choose its host's allocator (the Python module keeps
# Python's), and the sanitizers bring their own. --no-as-needed: nothing calls the proxy by
# name, and the allocator only takes over if the library is loaded.
function(revisit_fast_allocator target)
  if(NOT REVISIT_SANITIZE AND NOT REVISIT_SANITIZE_THREAD AND NOT REVISIT_FUZZ)
    target_link_libraries(${target} PRIVATE -Wl,--push-state,--no-as-needed TBB::tbbmalloc_proxy -Wl,--pop-state)
  endif()
endfunction()

# ---- core: kernel types, Error, Certainty, InOut, the parsed Map --------------------------
# src/io/files/ (namespace revisit::io::files: user files read, outputs written) lives here:
# every reader, in every library and in the fuzz targets, opens user files through it, every
# command writes through its OutputDir, and it needs nothing but POSIX.
add_library(revisit_core STATIC src/core/map.cpp src/core/plain_geometry.cpp src/core/time_limit.cpp
  src/io/files/user_file.cpp src/io/files/output.cpp)
# revisit/core/version.h, from project(VERSION): one owner of the version number.
configure_file(include/revisit/core/version.h.in ${PROJECT_BINARY_DIR}/include/revisit/core/version.h @ONLY)
target_include_directories(revisit_core PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(revisit_core PUBLIC PkgConfig::GMPXX)
revisit_target_options(revisit_core)

# ---- geometry: certified directions, sectors, disks, hulls/pockets, erosion (CGAL) --------
add_library(revisit_geometry STATIC
  src/geometry/directions.cpp
  src/geometry/polygon_ops.cpp
  src/geometry/inset.cpp
  src/geometry/lazy_once.cpp
  src/geometry/polygon_check.cpp
  src/geometry/shapes.cpp
  src/geometry/clearance.cpp)
target_link_libraries(revisit_geometry PUBLIC revisit_core CGAL::CGAL PkgConfig::MPFR)
revisit_target_options(revisit_geometry)

# ---- sensor: visibility area of eq. 3 and the range-only ring ------------------------------
add_library(revisit_sensor STATIC src/sensor/visibility.cpp)
target_link_libraries(revisit_sensor PUBLIC revisit_geometry)
revisit_target_options(revisit_sensor)

# ---- registration: slices over heading cells, A2D, uncertain landmarks ---------------------
add_library(revisit_registration STATIC src/registration/registration.cpp)
target_link_libraries(revisit_registration PUBLIC revisit_sensor)
revisit_target_options(revisit_registration)

# ---- motion: heading grid, cones, WBACK/BACK, first-hit sets, BACKF, departure sets ------
add_library(revisit_motion STATIC
  src/motion/headings.cpp
  src/motion/backprojection.cpp
  src/motion/problem.cpp
  src/motion/plain_bounds.cpp
  src/motion/scene.cpp
  src/motion/set_cache.cpp
  src/motion/bounds.cpp
  src/motion/leg.cpp
  src/motion/sweep.cpp)
target_link_libraries(revisit_motion PUBLIC revisit_registration)
revisit_target_options(revisit_motion)

# ---- planning: landmark graph, lazy edge evaluation on the workers, Boost.Graph A* -------
add_library(revisit_planning STATIC
  src/planning/edge_store.cpp
  src/planning/distances.cpp
  src/planning/tour.cpp
  src/planning/planner.cpp
  src/planning/launch.cpp
  src/planning/plan_output.cpp)
target_link_libraries(revisit_planning PUBLIC revisit_motion revisit_plan_file Threads::Threads)
revisit_target_options(revisit_planning)

# ---- interval: outward-rounded intervals, box tests, SIVIA paver (no CGAL inside) ----------
set(REVISIT_INTERVAL_SOURCES
  src/interval/interval.cpp
  src/interval/paver.cpp
  src/interval/box_tests.cpp
  src/interval/ray_tests.cpp)
add_library(revisit_interval STATIC ${REVISIT_INTERVAL_SOURCES})
target_link_libraries(revisit_interval PUBLIC revisit_core PkgConfig::MPFR)
target_include_directories(revisit_interval SYSTEM PUBLIC ${Boost_INCLUDE_DIRS})
revisit_target_options(revisit_interval)

# ---- check: polygon pairs vs interval pavings, paving files, the sets to check (CGAL) ------
add_library(revisit_check STATIC
  src/check/crosscheck.cpp
  src/check/sets.cpp
  src/check/paving_file.cpp)
target_link_libraries(revisit_check PUBLIC revisit_motion revisit_interval)
revisit_target_options(revisit_check)

# ---- plan_file: plan.json written and read, in plain values (io/plan/plan_file.h; no CGAL inside)
add_library(revisit_plan_file STATIC src/io/plan/plan_file.cpp)
target_link_libraries(revisit_plan_file PUBLIC revisit_core PRIVATE nlohmann_json::nlohmann_json)
revisit_target_options(revisit_plan_file)

# ---- import: CSV points and GeoJSON areas of other tools, made into map text (io/import/import.h;
# no CGAL inside: the map reader, revisit_map, judges the text)
add_library(revisit_import STATIC
  src/io/import/csv_points.cpp
  src/io/import/geojson_areas.cpp
  src/io/import/imported_map.cpp)
target_link_libraries(revisit_import PUBLIC revisit_core PRIVATE nlohmann_json::nlohmann_json)
revisit_target_options(revisit_import)

# ---- sim: Monte Carlo validation with the raw sensor model (no CGAL inside) -----------------
add_library(revisit_sim STATIC
  src/sim/detection.cpp
  src/sim/simulate.cpp
  src/sim/dive.cpp
  src/sim/tightness.cpp)
target_link_libraries(revisit_sim PUBLIC revisit_core revisit_plan_file)
revisit_target_options(revisit_sim)

# ---- geodesy: local ENU metres <-> WGS-84 through GeographicLib (io/geodesy; no CGAL) ------
add_library(revisit_geodesy STATIC src/io/geodesy/geo.cpp)
target_link_libraries(revisit_geodesy PUBLIC revisit_core PRIVATE PkgConfig::GEOGRAPHICLIB)
revisit_target_options(revisit_geodesy)

# ---- map: the map reader (io/map: the schema, its feature kit, the JSON DOM builder, exact
# predicates) ---------------------------------------------------------------------------------
add_library(revisit_map STATIC
  src/io/map/map_reader.cpp
  src/io/map/map_json.cpp
  src/io/map/feature_reader.cpp
  src/io/map/exact_predicates.cpp)
target_link_libraries(revisit_map PUBLIC revisit_core
  PRIVATE revisit_geodesy revisit_geometry nlohmann_json::nlohmann_json)
revisit_target_options(revisit_map)

# ---- layers: GeoJSON layers, SVG figures and the pieces they are drawn with (io/layers) -----
add_library(revisit_layers STATIC
  src/io/layers/geojson.cpp
  src/io/layers/svg.cpp
  src/io/layers/figures.cpp)
target_link_libraries(revisit_layers PUBLIC revisit_core PRIVATE revisit_geodesy nlohmann_json::nlohmann_json)
revisit_target_options(revisit_layers)

# ---- chart: S-57 ENC cells through GDAL/OGR (no CGAL inside) --------------------------------
add_library(revisit_chart STATIC src/io/import/chart.cpp)
target_link_libraries(revisit_chart PUBLIC revisit_core PRIVATE GDAL::GDAL)
revisit_target_options(revisit_chart)

# ---- mission: plans out as vehicle missions (MOOS-IvP behaviours, operator sheet; no CGAL) --
add_library(revisit_mission STATIC src/io/mission/moos.cpp)
target_link_libraries(revisit_mission PUBLIC revisit_plan_file revisit_sim PRIVATE PkgConfig::GEOGRAPHICLIB)
revisit_target_options(revisit_mission)

# ---- api: the front door, revisit/revisit.h (plain values in and out, no CGAL type) ----------
# The command line and the Python module are written on it; `find_package(revisit)` gives it
# as revisit::revisit.
add_library(revisit_api STATIC src/api/revisit.cpp src/api/outputs.cpp src/api/chart.cpp)
target_link_libraries(revisit_api PUBLIC revisit_core revisit_plan_file
  PRIVATE revisit_planning revisit_map revisit_layers revisit_geodesy revisit_sim revisit_mission revisit_chart revisit_import)
# revisit_viewer (viz/CMakeLists.txt) is linked below, once it is defined: the front door's
# html_page.
set_target_properties(revisit_api PROPERTIES EXPORT_NAME revisit)
revisit_target_options(revisit_api)

# ---- the revisit executable ------------------------------------------------------------------
set(REVISIT_CLI_SOURCES
  src/cli/main.cpp
  src/cli/common.cpp
  src/cli/cmd_regmap.cpp
  src/cli/cmd_backproject.cpp
  src/cli/cmd_validate.cpp
  src/cli/cmd_import.cpp
  src/cli/import_map.cpp
  src/cli/cmd_import_chart.cpp
  src/cli/cmd_export.cpp
  src/cli/cmd_pave.cpp
  src/cli/cmd_check.cpp
  src/cli/set_options.cpp
  src/cli/cmd_plan.cpp
  src/cli/cmd_simulate.cpp
  src/cli/cmd_campaign.cpp)
add_executable(revisit ${REVISIT_CLI_SOURCES})
target_link_libraries(revisit PRIVATE revisit_api revisit_check revisit_planning nlohmann_json::nlohmann_json revisit_map revisit_layers revisit_geodesy revisit_import revisit_plan_file revisit_interval revisit_sim revisit_chart revisit_mission CLI11::CLI11)
revisit_target_options(revisit)
revisit_fast_allocator(revisit)
# The browser viewer, embedded for `revisit plan --html` (viz/CMakeLists.txt).
add_subdirectory(viz)
target_link_libraries(revisit_api PRIVATE revisit_viewer)

# ---- the installed package: cmake --install build [--prefix P] --------------------------------
# The executable, the front door's headers (revisit/revisit.h and the plain headers it
# includes: no CGAL type), the static libraries behind it and revisitConfig.cmake, so that
# find_package(revisit) gives revisit::revisit.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set(REVISIT_API_LIBRARIES revisit_api revisit_core revisit_plan_file revisit_planning revisit_motion
    revisit_registration revisit_sensor revisit_geometry revisit_map revisit_layers revisit_geodesy revisit_sim revisit_mission
    revisit_chart revisit_import revisit_viewer)
install(TARGETS revisit RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS ${REVISIT_API_LIBRARIES} EXPORT revisitTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(FILES include/revisit/revisit.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/revisit)
install(FILES include/revisit/core/certainty.h include/revisit/core/error.h include/revisit/core/map.h
              include/revisit/core/plain_polygon.h include/revisit/core/sided.h
              include/revisit/core/time_limit.h ${PROJECT_BINARY_DIR}/include/revisit/core/version.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/revisit/core)
install(FILES include/revisit/io/plan/plan_file.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/revisit/io/plan)
set(REVISIT_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/revisit)
install(EXPORT revisitTargets NAMESPACE revisit:: DESTINATION ${REVISIT_CMAKE_DIR})
configure_package_config_file(src/api/revisitConfig.cmake.in ${PROJECT_BINARY_DIR}/revisitConfig.cmake
                              INSTALL_DESTINATION ${REVISIT_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/revisitConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/revisitConfig.cmake ${PROJECT_BINARY_DIR}/revisitConfigVersion.cmake
        DESTINATION ${REVISIT_CMAKE_DIR})

if(REVISIT_BUILD_PYTHON)
  add_subdirectory(src/python)
  # revisit campaign runs `python3 -m revisit.campaign` with the interpreter the module is built for.
  set_source_files_properties(src/cli/cmd_campaign.cpp PROPERTIES COMPILE_DEFINITIONS
    "REVISIT_PYTHON=\"${REVISIT_PYTHON}\";REVISIT_PYTHON_DIR=\"${REVISIT_PYTHON_DIR}\"")
endif()

if(REVISIT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(REVISIT_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(REVISIT_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
