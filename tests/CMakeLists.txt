# Cross-cutting tests: the shipped example traces and the command-line behaviour.
mpos_add_gtest(example_trace_tests test_example_traces.cpp LIBS mpos_training)

add_test(NAME cli_solve
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_solve_cli.sh
          $<TARGET_FILE:mpos> ${PROJECT_SOURCE_DIR})
# The README's numpy.genfromtxt line, run as written on the shipped traces (Debian's python3 with
# python3-numpy: MPOS_PYTHON3, the interpreter `mpos plot` uses).
add_test(NAME readme_numpy_recipe
  COMMAND ${MPOS_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_readme_numpy.py ${PROJECT_SOURCE_DIR})
add_test(NAME example_traces_are_reproducible
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_examples_reproducible.sh
          $<TARGET_FILE:mpos-tracegen> ${PROJECT_SOURCE_DIR})

# Counts heap calls on the RT threads; it replaces malloc, so not under the sanitizers.
if(NOT MPOS_SANITIZE AND NOT MPOS_TSAN)
  mpos_add_gtest(rt_no_heap_tests rt/test_no_heap_in_rt_loop.cpp
                 LIBS mpos_rt_stages mpos_rsi_link mpos_replay mpos_training)
endif()

# mposd against the robot simulator over loopback, 10 s per case; one at a time, since they
# measure timing.
set(port 49310)
foreach(cycle 4 12)
  foreach(mode relative absolute)
    add_test(NAME e2e_rsi_${cycle}ms_${mode}
      COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/e2e/test_rsi_loopback.sh
              ${CMAKE_BINARY_DIR}/bin ${PROJECT_SOURCE_DIR} ${cycle} ${mode} ${port})
    set_tests_properties(e2e_rsi_${cycle}ms_${mode} PROPERTIES RUN_SERIAL TRUE TIMEOUT 120)
    math(EXPR port "${port} + 1")
  endforeach()
endforeach()

add_test(NAME e2e_sigterm
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/e2e/test_sigterm.sh ${CMAKE_BINARY_DIR}/bin
          ${PROJECT_SOURCE_DIR} 49330)
set_tests_properties(e2e_sigterm PROPERTIES RUN_SERIAL TRUE TIMEOUT 60)

add_test(NAME e2e_trace_warnings
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/e2e/test_trace_warnings.sh ${CMAKE_BINARY_DIR}/bin
          ${PROJECT_SOURCE_DIR} 49331)
set_tests_properties(e2e_trace_warnings PROPERTIES RUN_SERIAL TRUE TIMEOUT 60)

# The simulated cell end to end (issue 4's acceptance): training, positioning through the robot
# program's RSI tags, sensor failure. One at a time: they run the robot in real time.
set(port 49500)
foreach(cycle 4 12)
  foreach(mode relative absolute)
    add_test(NAME e2e_cell_accuracy_${cycle}ms_${mode}
      COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/e2e/test_cell.py ${CMAKE_BINARY_DIR}/bin
              accuracy ${cycle} ${mode} ${port})
    set_tests_properties(e2e_cell_accuracy_${cycle}ms_${mode} PROPERTIES RUN_SERIAL TRUE
                         TIMEOUT 180)
    math(EXPR port "${port} + 1")
  endforeach()
endforeach()
add_test(NAME e2e_cell_sensor_failure
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/e2e/test_cell.py ${CMAKE_BINARY_DIR}/bin
          failure 49510)
add_test(NAME e2e_cell_observability
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/e2e/test_cell.py ${CMAKE_BINARY_DIR}/bin
          observability 49511)
add_test(NAME e2e_cell_telemetry
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/e2e/test_cell.py ${CMAKE_BINARY_DIR}/bin
          telemetry 49514)
add_test(NAME e2e_cell_udp_stream
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/e2e/test_cell.py ${CMAKE_BINARY_DIR}/bin
          udp 49516)
set_tests_properties(e2e_cell_sensor_failure e2e_cell_observability e2e_cell_telemetry
                     e2e_cell_udp_stream
                     PROPERTIES RUN_SERIAL TRUE TIMEOUT 180)

# Issue 9's hostile network: mposd against mpos-cellsim with lost, late, duplicated and
# reordered packets, strays and floods, the robot holding mposd's limits as its own and counting
# every violation, the books compared with the robot's sum. One seed per cycle and mode here
# (MPOS_HOSTILE_SEEDS=N runs N); about 15 s each.
set(port 49600)
set(seed 1)
foreach(cycle 4 12)
  foreach(mode relative absolute)
    add_test(NAME e2e_hostile_random_${cycle}ms_${mode}
      COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/e2e/test_hostile_network.py
              ${CMAKE_BINARY_DIR}/bin random ${cycle} ${mode} ${seed} ${port})
    math(EXPR port "${port} + 1")
    math(EXPR seed "${seed} + 1")
  endforeach()
endforeach()
add_test(NAME e2e_hostile_liveness_4ms_relative
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/e2e/test_hostile_network.py
          ${CMAKE_BINARY_DIR}/bin liveness 4 relative 49610)
add_test(NAME e2e_hostile_liveness_12ms_absolute
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/e2e/test_hostile_network.py
          ${CMAKE_BINARY_DIR}/bin liveness 12 absolute 49611)
add_test(NAME e2e_hostile_reproductions_relative
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/e2e/test_hostile_network.py
          ${CMAKE_BINARY_DIR}/bin reproductions relative 49612)
add_test(NAME e2e_hostile_reproductions_absolute
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/e2e/test_hostile_network.py
          ${CMAKE_BINARY_DIR}/bin reproductions absolute 49613)
add_test(NAME e2e_hostile_cycle_mismatch
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/e2e/test_hostile_network.py
          ${CMAKE_BINARY_DIR}/bin mismatch 49614)
set_tests_properties(
  e2e_hostile_random_4ms_relative e2e_hostile_random_4ms_absolute
  e2e_hostile_random_12ms_relative e2e_hostile_random_12ms_absolute
  e2e_hostile_liveness_4ms_relative e2e_hostile_liveness_12ms_absolute
  e2e_hostile_reproductions_relative e2e_hostile_reproductions_absolute
  e2e_hostile_cycle_mismatch
  PROPERTIES RUN_SERIAL TRUE TIMEOUT 240)
