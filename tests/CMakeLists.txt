find_package(GTest REQUIRED)
include(GoogleTest)

# One test executable per module (tests/test_<module>.cpp).
function(revisit_test name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    REVISIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}" REVISIT_BINARY="$<TARGET_FILE:revisit>")
  revisit_target_options(${name})
  # The tests named in REVISIT_SLOW_<name> (a gtest filter) get the label `slow`, which
  # `scripts/test --quick` leaves out.
  set(slow "${REVISIT_SLOW_${name}}")
  if(slow)
    gtest_discover_tests(${name} TEST_FILTER "-${slow}" DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
    gtest_discover_tests(${name} TEST_FILTER "${slow}" DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900 LABELS slow)
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
  endif()
endfunction()

# The slow tests (5 s or more each on 2 cores), per executable: the full suite runs them all,
# `scripts/test --quick` leaves them out so that it stays under 3 minutes on 2 cores. The pins
# (Pins.*, every output byte for byte) stay in the quick loop although above 5 s. Added for
# that budget (#31): the bad-map and bad-command-line catalogues through the executable
# (test_io reads the same bad maps in the process; EveryBadPlanIsRefused stays), the time-limit,
# thread-cap, pole and pipe refusals (Cli.EveryExitCodeMeansWhatTheReadmeSays keeps exits 0-4),
# the pipe progress, two of the paving catalogue's entries and one sampled region (the others
# stay), the three-target tour (Cli.ATourPlanNamesItsTourAndSimulates keeps a tour), two planner
# cases, the certified snap of every kind and the random-box bearing claims; and in pytest the
# three campaign tests that start a Dask cluster (15 s each).
set(REVISIT_SLOW_test_planning
  "Planner.TheLargestLinkIsTheExhaustiveMaximum:Planner.LazySearch*:Planner.MemoryBudget*:Planner.TargetBehindAWall*:Planner.AnImagingSonars*:Planner.EveryDeparturePoints*:Planner.StartReachingNoLandmark*:Planner.ALegWhoseLargestLink*")
set(REVISIT_SLOW_test_noplan "NoPlanCertificate.TheTargetsSideRunsOutFirstWithFarFewer*:NoPlanCertificate.OneThread*")
set(REVISIT_SLOW_test_sim_plans "Simulation.GeneratedMaps*:Launch.EveryPointOfTheRegion*:Tour.AnUnreachableTarget*:RealWater.*:Tour.ThreeTargetsOnTheDefaultField*")
set(REVISIT_SLOW_test_miss "MissRate.*:Recovery.*:MissCli.*")
set(REVISIT_SLOW_test_motion "Bounds.TheBoundLessStarts*:WrittenSets.TheCertifiedSnap*")
set(REVISIT_SLOW_test_interval "Bearing.ClaimsHoldOnRandomBoxes*")
set(REVISIT_SLOW_test_interval_sets "PolygonSlice.CShape*:PolygonSlice.Star*")
set(REVISIT_SLOW_test_cli "Cli.LaunchOnKeyWest*:Cli.EveryBadMapExits*:Cli.ProgressToAPipe*")
set(REVISIT_SLOW_test_sim "Shapes/RegionDetection.AgreesWithDenseSampling/dilated_polygon")
set(REVISIT_SLOW_test_check
  "EverySetKind/Catalogue.PolygonsAndPavingsAgreeAtTwoTolerances/backf_default_map_L1_to_L2:EverySetKind/Catalogue.PolygonsAndPavingsAgreeAtTwoTolerances/backf_forbidden_in_front_in_a_current")
set(REVISIT_SLOW_test_bad_input
  "*BadInput.EveryBadMapIsRefusedByValidateAndRegmap/*:*BadInput.EveryBadCommandLineIsRefused/*:*BadInput.TimeLimitStops*:*BadInput.ThreadsAreCapped*:*BadInput.PolesAndTheAntimeridian*:*BadInput.PipesAndDevices*")

revisit_test(test_core revisit_core)
revisit_test(test_geometry revisit_geometry)
revisit_test(test_inset revisit_geometry)
revisit_test(test_lazy_once revisit_geometry)
revisit_test(test_registration revisit_registration)
revisit_test(test_motion revisit_motion)
revisit_test(test_planning revisit_planning revisit_map revisit_layers revisit_geodesy nlohmann_json::nlohmann_json)
add_dependencies(test_planning revisit)
revisit_test(test_noplan revisit_planning revisit_map revisit_layers revisit_geodesy)
revisit_test(test_interval revisit_interval)
revisit_test(test_interval_sets revisit_interval)
revisit_test(test_pins)
add_dependencies(test_pins revisit)
revisit_test(test_check revisit_check revisit_motion revisit_map revisit_layers revisit_geodesy)
add_dependencies(test_check revisit)
revisit_test(test_io revisit_map revisit_layers revisit_geodesy revisit_geometry revisit_plan_file revisit_import nlohmann_json::nlohmann_json)
revisit_test(test_io_outputs revisit_map revisit_layers revisit_geodesy revisit_geometry revisit_plan_file revisit_import nlohmann_json::nlohmann_json)
revisit_test(test_cli revisit_core)
add_dependencies(test_cli revisit)
revisit_test(test_sim revisit_sim revisit_planning revisit_map revisit_layers revisit_geodesy)
add_dependencies(test_sim revisit)
revisit_test(test_sim_plans revisit_sim revisit_planning revisit_map revisit_layers revisit_geodesy)
revisit_test(test_miss revisit_sim revisit_planning revisit_map revisit_layers revisit_geodesy)

# Bad maps and bad command lines against the executable, and against its sanitizer build
# (ASan + UBSan) when ${REVISIT_ASAN_BINARY} exists: scripts/test builds only the `revisit`
# target there (-DREVISIT_SANITIZE=ON), since a sanitized build of every CGAL test is too slow.
set(REVISIT_ASAN_BINARY "${PROJECT_SOURCE_DIR}/build-asan/revisit" CACHE FILEPATH
    "revisit built with -DREVISIT_SANITIZE=ON, for test_bad_input (skipped when missing)")
revisit_test(test_bad_input revisit_core)
target_compile_definitions(test_bad_input PRIVATE REVISIT_ASAN_BINARY="${REVISIT_ASAN_BINARY}")
add_dependencies(test_bad_input revisit)

# The browser viewer in headless Chromium, on real runs (tests/viewer/test_viewer.js, Node.js
# and playwright-core): exit 77 is a skip, when Chromium or viz/node_modules is missing.
# REVISIT_NODE is found by viz/CMakeLists.txt.
if(REVISIT_NODE)
  add_test(NAME test_viewer COMMAND ${REVISIT_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/viewer/test_viewer.js
           --revisit $<TARGET_FILE:revisit> --source ${PROJECT_SOURCE_DIR} --work ${CMAKE_CURRENT_BINARY_DIR}/viewer)
else()
  add_test(NAME test_viewer COMMAND sh -c
           "echo 'test_viewer: skipped: Node.js not found; bash scripts/install-deps installs it'; exit 77")
endif()
set_tests_properties(test_viewer PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)

# Charts in (S-57 through GDAL) and missions out (MOOS-IvP), against the library and the
# executable.
revisit_test(test_chart revisit_chart revisit_map revisit_layers revisit_geodesy)
add_dependencies(test_chart revisit)
revisit_test(test_mission revisit_mission revisit_map revisit_layers revisit_geodesy)
add_dependencies(test_mission revisit)

# The executable runs on TBB's allocator (revisit_fast_allocator): the dynamic loader loads
# libtbbmalloc_proxy with it.
if(NOT REVISIT_SANITIZE AND NOT REVISIT_SANITIZE_THREAD AND NOT REVISIT_FUZZ)
  add_test(NAME revisit_allocator
           COMMAND sh -c "LD_TRACE_LOADED_OBJECTS=1 '$<TARGET_FILE:revisit>' | grep -q libtbbmalloc_proxy")
endif()

# The include direction of the modules (tests/layers/check_layers.py): every include points
# down; the self-test plants an upward one and must see it caught.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME include_layers COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/layers/check_layers.py)
  add_test(NAME include_layers_self_test
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/layers/check_layers.py --self-test)
  # No function over 80 lines in io and cli unless its comment says why; the self-test plants one.
  add_test(NAME function_length COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/layers/check_function_length.py)
  add_test(NAME function_length_self_test
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/layers/check_function_length.py --self-test)
  # run_dives' log analysis on made-up dives (no MOOS-IvP needed): what must pass and fail.
  add_test(NAME moos_run_dives_self_test
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/moos/run_dives --self-test)
endif()

# In the loop (tests/moos/run_dives): exported missions flown in the vendored MOOS-IvP helm,
# label `moos`. Registered only when scripts/build-moos has built MOOS-IvP (its cache,
# ${REVISIT_MOOS_CACHE:-/var/cache/revisit-moos}/<tarball sha256>), so the normal build never
# depends on MOOS-IvP; re-run cmake after building it. The driver builds its two apps
# (tests/moos, a CMake project of its own) against that cache.
find_package(Python3 COMPONENTS Interpreter)
execute_process(COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/build-moos --print
                OUTPUT_VARIABLE REVISIT_MOOS_DIR ERROR_QUIET RESULT_VARIABLE revisit_moos_missing
                OUTPUT_STRIP_TRAILING_WHITESPACE)
if(revisit_moos_missing EQUAL 0 AND Python3_Interpreter_FOUND)
  add_test(NAME moos_dives COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/moos/run_dives)
  set_tests_properties(moos_dives PROPERTIES LABELS moos RUN_SERIAL TRUE TIMEOUT 1800 SKIP_RETURN_CODE 77)
  message(STATUS "MOOS-IvP in ${REVISIT_MOOS_DIR}: test moos_dives (ctest -L moos)")
endif()

# The Python module (tests/python, pytest): the same plan.json bytes as the executable, typed
# errors, the time limit, progress, the GIL released, Ctrl-C. The Key West comparisons are
# marked slow (label slow).
if(REVISIT_BUILD_PYTHON)
  set(python_env "PYTHONPATH=${PROJECT_BINARY_DIR}/python" "REVISIT_EXE=$<TARGET_FILE:revisit>"
      "REVISIT_SOURCE=${PROJECT_SOURCE_DIR}")
  add_test(NAME python_module
           COMMAND ${REVISIT_PYTHON} -m pytest -q -p no:cacheprovider -m "not slow" ${CMAKE_CURRENT_SOURCE_DIR}/python)
  add_test(NAME python_module_slow
           COMMAND ${REVISIT_PYTHON} -m pytest -q -p no:cacheprovider -m slow ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python_module PROPERTIES ENVIRONMENT "${python_env}" TIMEOUT 600)
  set_tests_properties(python_module_slow PROPERTIES ENVIRONMENT "${python_env}" TIMEOUT 900 LABELS slow)
  # README's example study (examples/notebook.py): Key West planned, plotted, flown.
  add_test(NAME python_example COMMAND ${REVISIT_PYTHON} ${PROJECT_SOURCE_DIR}/examples/notebook.py
                                       ${CMAKE_CURRENT_BINARY_DIR}/python-keywest.png)
  set_tests_properties(python_example PROPERTIES ENVIRONMENT "${python_env}" TIMEOUT 600 LABELS slow)
endif()

# An installed package used by another project: cmake --install, then find_package(revisit)
# in tests/consumer (label slow: it installs and builds a project).
add_test(NAME package_consumer
         COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR} -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/consumer
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/consumer -DMAP=${PROJECT_SOURCE_DIR}/maps/default.json
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.cmake)
set_tests_properties(package_consumer PROPERTIES TIMEOUT 600 LABELS slow)
