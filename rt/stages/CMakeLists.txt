# The RT stages' logic: compute (Δr = Jᵀ·Δs, controller, limits, stop criterion) and the RSI
# answer (IPOC echo, correction modes, link bookkeeping). No threads here: see the pipeline.
add_library(mpos_rt_stages
  src/acquisition_stage.cpp
  src/answer_governor.cpp
  src/compute_stage.cpp
  src/controller.cpp
  src/conveyor_encoder.cpp
  src/correction.cpp
  src/derived_signals.cpp
  src/loop_hooks.cpp
  src/one_side_approach.cpp
  src/packet_period.cpp
  src/pipeline.cpp
  src/robot_books.cpp
  src/rsi_answer.cpp
  src/rsi_session.cpp)
target_include_directories(mpos_rt_stages PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mpos_rt_stages PUBLIC mpos_hal mpos_rt PRIVATE mpos_warnings)

if(MPOS_BUILD_TESTS)
  mpos_add_gtest(rt_stage_tests
    tests/test_acquisition_stage.cpp
    tests/test_compute_stage.cpp
    tests/test_controller.cpp
    tests/test_conveyor_encoder.cpp
    tests/test_derived_signals.cpp
    tests/test_one_side_approach.cpp
    tests/test_pipeline.cpp
    tests/test_rsi_answer.cpp
    tests/test_rsi_session.cpp
    LIBS mpos_rt_stages)
  # Counts heap calls; it replaces malloc, so not under the sanitizers.
  if(MPOS_HEAP_COUNTING)
    mpos_add_gtest(rt_stages_no_heap_tests tests/test_derived_signals_no_heap.cpp
                   tests/test_compute_stage_no_heap.cpp
                   LIBS mpos_rt_stages mpos_test_heap_counter)
  endif()
endif()
