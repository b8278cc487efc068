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

# Subdivision against the novel predictor (issue 4): time per predict() and widths.
add_executable(bench_subdivision bench_subdivision.cpp)
target_link_libraries(bench_subdivision PRIVATE lpvbox::lpvbox benchmark::benchmark)
target_compile_definitions(bench_subdivision PRIVATE LPVBOX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
lpvbox_set_warnings(bench_subdivision)

# Issue 4, parts 2 and 5: tightness of the guaranteed integrator on the motivating example, and
# the width of the aggregations sum / max / max_lemma1 (validate, exact trajectories) on random
# 4-state systems with 8 vertices and the two-vehicle model of spec/highway.md. Prints tables
# (docs/benchmarks.md); not a Google Benchmark program, not run in CI.
add_executable(measure_aggregation measure_aggregation.cpp)
target_link_libraries(measure_aggregation PRIVATE lpvbox::lpvbox)
lpvbox_set_warnings(measure_aggregation)

# Issue 5: the highway application's per-vehicle predictor, 10 vehicles over 2 s (target < 0.2 ms).
add_executable(bench_highway_prediction bench_highway_prediction.cpp)
target_link_libraries(bench_highway_prediction PRIVATE lpvbox::highway benchmark::benchmark)
lpvbox_set_warnings(bench_highway_prediction)

# Issue 6: the robust planner's decision latency, 10 vehicles, depth-3 search (target median < 10 ms).
add_executable(bench_robust_planner bench_robust_planner.cpp)
target_link_libraries(bench_robust_planner PRIVATE lpvbox::highway benchmark::benchmark)
lpvbox_set_warnings(bench_robust_planner)

# Issue 5: containment of the nonlinear bicycle truth by the highway predictor over many seeds
# (rate and largest miss per scenario). Prints a table; see docs/highway.md.
add_executable(measure_highway_containment measure_highway_containment.cpp)
target_link_libraries(measure_highway_containment PRIVATE lpvbox::highway)
lpvbox_set_warnings(measure_highway_containment)

# Issue 19: the robust planner over many seeds of four traffic families (collisions, safe
# decisions, speed, latency, per-mode box widths, containment); prints docs/planner.md's table.
add_executable(measure_planner_families measure_planner_families.cpp)
target_link_libraries(measure_planner_families PRIVATE lpvbox::highway)
lpvbox_set_warnings(measure_planner_families)

# Issue 19, item 3: the lateral box of a braking vehicle, the spec's form against the default.
add_executable(measure_lateral_braking measure_lateral_braking.cpp)
target_link_libraries(measure_lateral_braking PRIVATE lpvbox::highway)
lpvbox_set_warnings(measure_lateral_braking)

# Issue 24: outcomes of predict and certify on 10 000 random models with extreme entries (target:
# 0 inverted boxes, 0 internal errors). Prints a table; not a Google Benchmark program, not run
# in CI.
add_executable(measure_extreme_models measure_extreme_models.cpp)
target_link_libraries(measure_extreme_models PRIVATE lpvbox::lpvbox)
lpvbox_set_warnings(measure_extreme_models)

# Issue 18: the rotating change of coordinates (the oscillatory example: static, rotation alone,
# rotation + block norms against the sampled hull; the oscillatory random family's ratios).
# Prints tables (docs/benchmarks.md); not a Google Benchmark program, not run in CI.
add_executable(measure_generic measure_generic.cpp)
target_link_libraries(measure_generic PRIVATE lpvbox::lpvbox)
lpvbox_set_warnings(measure_generic)

add_executable(measure_rotating measure_rotating.cpp)
target_link_libraries(measure_rotating PRIVATE lpvbox::lpvbox)
target_compile_definitions(measure_rotating PRIVATE LPVBOX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
lpvbox_set_warnings(measure_rotating)

# Issue 18: one guaranteed step in rotating coordinates against the static one, n = 4 with 8
# vertices, paired in one run (target ratio <= 2).
add_executable(bench_coordinates bench_coordinates.cpp)
target_link_libraries(bench_coordinates PRIVATE lpvbox::lpvbox benchmark::benchmark)
lpvbox_set_warnings(bench_coordinates)

add_executable(bench_rotating_step bench_rotating_step.cpp)
target_link_libraries(bench_rotating_step PRIVATE lpvbox::lpvbox benchmark::benchmark)
target_include_directories(bench_rotating_step PRIVATE ${PROJECT_SOURCE_DIR}/src)  # the block norms
lpvbox_set_warnings(bench_rotating_step)
