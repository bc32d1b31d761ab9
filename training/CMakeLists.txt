# Non-RT training: trace files, the solver and its quality figures, model files, reports; and
# the file pieces every non-RT writer shares: the atomic file write (atomic_file.hpp), the CSV
# reader and writer (csv.hpp), numbers as std::string (number_text.hpp, over mpos_text).
add_library(mpos_training
  src/added_signal.cpp
  src/alignment_model.cpp
  src/atomic_file.cpp
  src/column_selection.cpp
  src/csv.cpp
  src/file_error.cpp
  src/model_file.cpp
  src/number_text.cpp
  src/linear_range.cpp
  src/linear_range_check.cpp
  src/linear_range_json.cpp
  src/observability.cpp
  src/observability_advice.cpp
  src/point_sensor.cpp
  src/report.cpp
  src/response_fit.cpp
  src/solve_variants.cpp
  src/solve_deltas.cpp
  src/singular_values.cpp
  src/solver.cpp
  src/tall_qr.cpp
  src/trace_alignment.cpp
  src/trace_file.cpp
  src/training_profile.cpp)
target_include_directories(mpos_training PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mpos_training
  PUBLIC mpos_hal mpos_text Eigen3::Eigen
  PRIVATE mpos_warnings nlohmann_json::nlohmann_json)

if(MPOS_BUILD_TESTS)
  mpos_add_gtest(training_tests
    tests/test_added_signal.cpp
    tests/test_atomic_file.cpp
    tests/test_csv.cpp
    tests/test_trace_file.cpp
    tests/test_solver.cpp
    tests/test_model_file.cpp
    tests/test_training_profile.cpp
    tests/test_solve_variants.cpp
    tests/test_solve_reference.cpp
    tests/test_singular_values.cpp
    tests/test_tall_qr.cpp
    tests/test_linear_range.cpp
    tests/test_linear_range_check.cpp
    tests/test_observability_advice.cpp
    LIBS mpos_training)
  # src/ too: test_singular_values and test_tall_qr check detail:: pieces of the solve directly.
  target_include_directories(training_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/support
                                                    ${CMAKE_CURRENT_SOURCE_DIR}/src)
  # Traces with a known delay and backlash come from the simulated cell (drivers/sim).
  mpos_add_gtest(trace_alignment_tests tests/test_trace_alignment.cpp LIBS mpos_training mpos_sim)
endif()
