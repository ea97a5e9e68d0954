find_package(benchmark REQUIRED)

function(revisit_bench name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN} benchmark::benchmark_main)
  revisit_target_options(${name})
  revisit_fast_allocator(${name})  # measured with the allocator the executable runs with
endfunction()

revisit_bench(bench_registration revisit_registration)
revisit_bench(bench_paving revisit_registration revisit_interval)
revisit_bench(bench_planning revisit_planning revisit_map revisit_layers revisit_geodesy)
target_compile_definitions(bench_planning PRIVATE REVISIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(bench_planning PRIVATE ${PROJECT_SOURCE_DIR}/tests)  # field_map.h
revisit_bench(bench_motion revisit_motion)

# Not a Google Benchmark: the certified departure areas of a plan against Monte-Carlo
# estimates of the true ones (the simulator's raw model). See scripts/tightness.
add_executable(tightness tightness.cpp)
target_link_libraries(tightness PRIVATE revisit_sim revisit_map revisit_layers revisit_geodesy)
revisit_target_options(tightness)
