# Cross-cutting tests: the shipped example traces and the command-line behaviour.
mpos_add_gtest(example_trace_tests test_example_traces.cpp LIBS mpos_training)
mpos_add_gtest(test_lease_tests test_lease.cpp)

mpos_add_process_test(NAME cli_solve
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_solve_cli.sh
          $<TARGET_FILE:mpos> ${PROJECT_SOURCE_DIR})
mpos_add_process_test(NAME cli_advise
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_advise_cli.sh
          $<TARGET_FILE:mpos> ${PROJECT_SOURCE_DIR})
# The README's numpy.genfromtxt line, run as written on the shipped traces (Debian's python3 with
# python3-numpy: MPOS_PYTHON3, the interpreter `mpos plot` uses).
mpos_add_process_test(NAME readme_numpy_recipe
  COMMAND ${MPOS_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_readme_numpy.py ${PROJECT_SOURCE_DIR})
mpos_add_process_test(NAME mposd_missing_device
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_mposd_missing_device.sh $<TARGET_FILE:mposd>)
mpos_add_process_test(NAME example_traces_are_reproducible
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_examples_reproducible.sh
          $<TARGET_FILE:mpos-tracegen> ${PROJECT_SOURCE_DIR})

# The kernel tier's initramfs builder, on the host. The tier itself boots a VM:
# tests/kernel/run_tier.sh runs it, not ctest.
mpos_add_process_test(NAME kernel_tier_initramfs_builder TIMEOUT 120
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/kernel/test_build_initramfs.sh)

# Counts heap calls on the RT threads; it replaces malloc, so not under the sanitizers.
if(MPOS_HEAP_COUNTING)
  mpos_add_gtest(rt_no_heap_tests rt/test_no_heap_in_rt_loop.cpp
                 LIBS mpos_rt_stages mpos_rsi_link mpos_replay mpos_training mpos_test_heap_counter)
endif()

# Every end-to-end test leases its loopback ports and DDS domain at run time
# (tests/support/test_lease.*), so two runs on one machine never collide. One at a time
# (SERIAL): they run the robot in real time and measure timing.
set(e2e ${CMAKE_CURRENT_SOURCE_DIR}/e2e)
set(bin ${CMAKE_BINARY_DIR}/bin)

# mposd against the robot simulator over loopback, 10 s per case.
foreach(cycle 4 12)
  foreach(mode relative absolute)
    mpos_add_process_test(NAME e2e_rsi_${cycle}ms_${mode} SERIAL TIMEOUT 120
      COMMAND bash ${e2e}/test_rsi_loopback.sh ${bin} ${PROJECT_SOURCE_DIR} ${cycle} ${mode})
  endforeach()
endforeach()
mpos_add_process_test(NAME e2e_sigterm SERIAL TIMEOUT 60
  COMMAND bash ${e2e}/test_sigterm.sh ${bin} ${PROJECT_SOURCE_DIR})
mpos_add_process_test(NAME e2e_trace_warnings SERIAL TIMEOUT 60
  COMMAND bash ${e2e}/test_trace_warnings.sh ${bin} ${PROJECT_SOURCE_DIR})

# The simulated cell end to end (issue 4's acceptance): training, positioning through the robot
# program's RSI tags, sensor failure.
foreach(cycle 4 12)
  foreach(mode relative absolute)
    mpos_add_process_test(NAME e2e_cell_accuracy_${cycle}ms_${mode} SERIAL TIMEOUT 180
      COMMAND python3 ${e2e}/test_cell.py ${bin} accuracy ${cycle} ${mode})
  endforeach()
endforeach()
foreach(case failure observability telemetry udp)
  set(name ${case})
  if(case STREQUAL "failure")
    set(name sensor_failure)
  elseif(case STREQUAL "udp")
    set(name udp_stream)
  endif()
  mpos_add_process_test(NAME e2e_cell_${name} SERIAL TIMEOUT 180
    COMMAND python3 ${e2e}/test_cell.py ${bin} ${case})
endforeach()

# Paper 5.2: a sensor added without a training (learnt from ten positionings, accepted), then
# standing in for a killed one; a replaced sensor re-taught. About 60 s.
mpos_add_process_test(NAME e2e_cell_added_sensor SERIAL TIMEOUT 300
  COMMAND python3 ${e2e}/test_cell.py ${bin} added)

# Issue 14, part 2: a process force after positioning, with and without the one-side approach
# (six parts each). About 20 s.
mpos_add_process_test(NAME e2e_cell_one_side_approach SERIAL TIMEOUT 300
  COMMAND python3 ${e2e}/test_cell.py ${bin} approach)

# Issue 14, part 3: the saturating cell; a positioning started beyond s3's linear range is
# warned of. About 25 s.
mpos_add_process_test(NAME e2e_cell_linear_range SERIAL TIMEOUT 300
  COMMAND python3 ${e2e}/test_cell.py ${bin} linear)

# Issue 14, part 6: a part on a conveyor at 1, 10 and 100 mm/s, tracked with the conveyor
# encoder's velocity fed forward, with the loop's estimate, and without. About 60 s.
mpos_add_process_test(NAME e2e_cell_line_tracking SERIAL TIMEOUT 300
  COMMAND python3 ${e2e}/test_cell.py ${bin} line)

# Issue 14: the observability advisor's suggested sensor for the poorly observable B, added to
# the cell; the R² it predicted against a training with it. About 25 s.
mpos_add_process_test(NAME e2e_cell_advise SERIAL TIMEOUT 300
  COMMAND python3 ${e2e}/test_cell_advise.py ${bin})

# Issue 9's hostile network: mposd against mpos-cellsim with lost, late, duplicated and
# reordered packets, strays and floods, the robot holding mposd's limits as its own and counting
# every violation, the books compared with the robot's sum. One seed per cycle and mode here
# (MPOS_HOSTILE_SEEDS=N runs N); about 15 s each.
set(seed 1)
foreach(cycle 4 12)
  foreach(mode relative absolute)
    mpos_add_process_test(NAME e2e_hostile_random_${cycle}ms_${mode} SERIAL TIMEOUT 240
      COMMAND python3 ${e2e}/test_hostile_network.py ${bin} random ${cycle} ${mode} ${seed})
    math(EXPR seed "${seed} + 1")
  endforeach()
endforeach()
mpos_add_process_test(NAME e2e_hostile_liveness_4ms_relative SERIAL TIMEOUT 240
  COMMAND python3 ${e2e}/test_hostile_network.py ${bin} liveness 4 relative)
mpos_add_process_test(NAME e2e_hostile_liveness_12ms_absolute SERIAL TIMEOUT 240
  COMMAND python3 ${e2e}/test_hostile_network.py ${bin} liveness 12 absolute)
foreach(mode relative absolute)
  mpos_add_process_test(NAME e2e_hostile_reproductions_${mode} SERIAL TIMEOUT 240
    COMMAND python3 ${e2e}/test_hostile_network.py ${bin} reproductions ${mode})
endforeach()
mpos_add_process_test(NAME e2e_hostile_cycle_mismatch SERIAL TIMEOUT 240
  COMMAND python3 ${e2e}/test_hostile_network.py ${bin} mismatch)
