# mposd, the daemon: configuration, the pipeline's assembly, the control socket.
find_package(yaml-cpp REQUIRED)
# The control socket on its own (net::ControlServer under mposd's name): the mpos CLI links only
# this.
add_library(mpos_control INTERFACE)
target_include_directories(mpos_control INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mpos_control INTERFACE mpos_net)

add_library(mposd_core STATIC
  active_model_builder.cpp
  daemon.cpp
  control_trace.cpp
  daemon_model_changes.cpp
  daemon_models.cpp
  daemon_telemetry.cpp
  status_json.cpp
  daemon_config.cpp
  can_signal_config.cpp
  derived_signal_config.cpp
  camera_config_reader.cpp
  handshake_config_reader.cpp
  rsi_link_setup.cpp
  signal_sources.cpp
  fault_text.cpp
  log_throttle.cpp
  telemetry_bridge.cpp
  training_session.cpp
  progress_watch.cpp
  systemd_notifier.cpp
  yaml_reader.cpp)
target_include_directories(mposd_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mposd_core
  PUBLIC mpos_control mpos_training mpos_hal mpos_rt mpos_rt_stages mpos_rsi_link mpos_udp mpos_replay mpos_socketcan mpos_v4l2 mpos_gpiod mpos_gpiod_libgpiod yaml-cpp
         nlohmann_json::nlohmann_json mpos_telemetry
  PRIVATE mpos_warnings)

add_executable(mposd main.cpp)
target_link_libraries(mposd PRIVATE mposd_core CLI11::CLI11 mpos_version mpos_warnings)

if(MPOS_BUILD_TESTS)
  mpos_add_gtest(mposd_tests tests/test_daemon_config.cpp tests/test_camera_config_reader.cpp
                 tests/test_derived_signal_config.cpp
                 tests/test_handshake_config_reader.cpp tests/test_control_socket.cpp
                 tests/test_log_throttle.cpp tests/test_fault_text.cpp
                 tests/test_systemd_notify.cpp tests/test_loop_params.cpp LIBS mposd_core)
  # Some cases run mposd itself, as a user does.
  target_compile_definitions(mposd_tests PRIVATE MPOS_MPOSD="$<TARGET_FILE:mposd>")
  add_dependencies(mposd_tests mposd)
endif()

include(GNUInstallDirs)
install(TARGETS mposd RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
