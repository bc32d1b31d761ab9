# `mpos-cellsim`: a long-running simulated robot cell — the KUKA controller's side of RSI, the arm
# and the paper's Fig. 4 sensors (drivers/sim) — controlled through a Unix socket.
add_library(mpos_cellsim_core STATIC
  can_sensor_sender.cpp
  cell_loop.cpp
  cell_network.cpp
  cellsim_types.cpp
  commands.cpp
  csv_log.cpp
  extra_sensor.cpp
  net_faults.cpp
  process_force.cpp
  rob_packet.cpp
  robot_monitor.cpp
  robot_program.cpp
  rsi_judge.cpp
  sensor_sender.cpp
  stamped_receive.cpp
  status_json.cpp)
target_include_directories(mpos_cellsim_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mpos_cellsim_core
  PUBLIC mpos_sim mpos_rsi mpos_net mpos_udp mpos_hal mpos_rt nlohmann_json::nlohmann_json
         Threads::Threads
  PRIVATE mpos_warnings)
# The packets' numbers (mpos_text's formatter), the CSV log's writer and atomic file (training/).
target_link_libraries(mpos_cellsim_core PUBLIC mpos_text mpos_training)
# --sensors can: the driver's frame codec and raw socket, the same code mposd reads them with.
target_link_libraries(mpos_cellsim_core PUBLIC mpos_socketcan)

add_executable(mpos-cellsim main.cpp)
target_link_libraries(mpos-cellsim PRIVATE mpos_cellsim_core CLI11::CLI11 mpos_warnings)

if(MPOS_BUILD_TESTS)
  # The pieces on their own.
  mpos_add_gtest(cellsim_tests
    tests/test_rob_packet.cpp
    tests/test_commands.cpp
    tests/test_net_faults.cpp
    tests/test_process_force.cpp
    tests/test_robot_monitor.cpp
    tests/test_rsi_judge.cpp
    tests/test_can_sensor_sender.cpp
    LIBS mpos_cellsim_core)
  if(TARGET cellsim_tests)
    # The driver's fake CAN port (drivers/socketcan/tests/fake_can_port.hpp).
    target_include_directories(cellsim_tests PRIVATE ${PROJECT_SOURCE_DIR}/drivers/socketcan/tests)
  endif()
  # The built binary against a fake mposd over loopback.
  mpos_add_gtest(cellsim_process_tests tests/test_cellsim_process.cpp LIBS mpos_cellsim_core
                 PROCESS)
  if(TARGET cellsim_process_tests)
    target_compile_definitions(cellsim_process_tests PRIVATE
      MPOS_CELLSIM_BIN="$<TARGET_FILE:mpos-cellsim>")
    add_dependencies(cellsim_process_tests mpos-cellsim)
  endif()
endif()

include(GNUInstallDirs)
install(TARGETS mpos-cellsim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
