# The real-time core: SPSC rings, the triple buffer (latest-value hand-offs: the active model,
# the newest frame and command), RT thread set-up, the periodic timer and latency statistics.
# Knows only hal/.
add_library(mpos_rt
  src/latency_stats.cpp
  src/periodic_timer.cpp
  src/rt_setup.cpp
  src/template_checks.cpp)
target_include_directories(mpos_rt PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mpos_rt PUBLIC mpos_hal Threads::Threads PRIVATE mpos_warnings)

if(MPOS_BUILD_TESTS)
  mpos_add_gtest(rt_tests
    tests/test_spsc_ring.cpp
    tests/test_triple_buffer.cpp
    tests/test_periodic_timer.cpp
    tests/test_latency_stats.cpp
    tests/test_rt_setup.cpp
    tests/test_window_sum.cpp
    LIBS mpos_rt)
  # ThreadSanitizer runs the threaded tests 5-15x slower: they use fewer items then.
  if(MPOS_TSAN)
    target_compile_definitions(rt_tests PRIVATE MPOS_RT_TSAN=1)
  endif()
endif()

if(MPOS_BUILD_BENCHMARKS)
  add_executable(bench_ring bench/bench_ring.cpp)
  target_link_libraries(bench_ring PRIVATE mpos_rt benchmark::benchmark Boost::headers
                        mpos_warnings)
endif()
