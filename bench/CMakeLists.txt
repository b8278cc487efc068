# Google Benchmark programs (docs/benchmarks.md). Needs Debian's libbenchmark-dev (>= 1.7).
#
#   cmake -S . -B build-bench -G Ninja -DCMAKE_BUILD_TYPE=Release \
#         -DLPVBOX_BUILD_TESTS=OFF -DLPVBOX_BUILD_APPS=OFF -DLPVBOX_BUILD_EXAMPLES=OFF
#   cmake --build build-bench -j2 --target bench_predictor_step
#   build-bench/bench/bench_predictor_step --benchmark_min_time=0.1 \
#         --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

if(NOT CMAKE_BUILD_TYPE STREQUAL "Release" AND NOT CMAKE_BUILD_TYPE STREQUAL "RelWithDebInfo")
  message(WARNING "lpvbox benchmarks: CMAKE_BUILD_TYPE is '${CMAKE_BUILD_TYPE}'; "
                  "timings are only meaningful for an optimised build (Release)")
endif()

# One step (EulerIntegrator::step) of each predictor, a plain-loop reference, 200-step
# horizons through lpvbox::predict(), and heap allocations per step (malloc interposition).
# The program has its own main() (it checks the allocation hook and the reference first), so it
# links benchmark::benchmark, not benchmark::benchmark_main.
add_executable(bench_predictor_step bench_predictor_step.cpp)
target_link_libraries(bench_predictor_step PRIVATE lpvbox::lpvbox benchmark::benchmark)
lpvbox_set_warnings(bench_predictor_step)

# Certification (issue 3): certify() on random stable Metzler systems, n = 2, 4, 8, 16.
add_executable(bench_certify bench_certify.cpp)
target_link_libraries(bench_certify PRIVATE lpvbox::lpvbox benchmark::benchmark)
lpvbox_set_warnings(bench_certify)
