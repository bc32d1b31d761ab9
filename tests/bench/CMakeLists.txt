# Google Benchmarks. Run: build/bin/bench_solve (figures, not pass/fail).
add_executable(bench_solve bench_solve.cpp)
target_link_libraries(bench_solve PRIVATE mpos_training benchmark::benchmark PkgConfig::LAPACKE
                      mpos_warnings)

add_executable(bench_compute bench_compute.cpp)
target_link_libraries(bench_compute PRIVATE mpos_rt_stages benchmark::benchmark mpos_warnings)

# The controller comparison report (issue 4): prints a table; not a pass/fail test.
add_executable(report_controllers report_controllers.cpp)
target_link_libraries(report_controllers PRIVATE mposd_core mpos_sim mpos_warnings)
