# `mpos`, the command line for integrators.
add_subdirectory(doctor)
add_library(mpos_cli STATIC daemon_commands.cpp name_lists.cpp solve_command.cpp
  telemetry_options.cpp monitor_command.cpp record_command.cpp plot_command.cpp
  same_file.cpp robot_config_command.cpp rsi_ethernet_config.cpp robot_handshake.cpp
  rsi_diagram.cpp krl_program.cpp robot_readme.cpp doctor_command.cpp tune_irqs_command.cpp
  advise_command.cpp)
target_include_directories(mpos_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mpos_cli PUBLIC mpos_training mpos_control mpos_telemetry mpos_doctor
  CLI11::CLI11 nlohmann_json::nlohmann_json PRIVATE mposd_core mpos_warnings)

# `mpos plot` runs plots/mpos_plot.py with a python3 that has matplotlib: Debian's
# python3-matplotlib belongs to /usr/bin/python3 (a python3 earlier on PATH, e.g. pyenv's, may
# lack it). The script is looked up in $MPOS_PLOTS_DIR, plots/ next to the binary (copied there
# at build), ../share/mpos/plots from the binary (installed), then this source directory.
if(EXISTS /usr/bin/python3)
  set(mpos_default_python /usr/bin/python3)
else()
  find_program(mpos_default_python NAMES python3)
endif()
set(MPOS_PYTHON3 "${mpos_default_python}" CACHE FILEPATH
    "The python3 (with matplotlib) `mpos plot` runs; MPOS_PYTHON overrides it at run time")
target_compile_definitions(mpos_cli PRIVATE MPOS_PLOTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/plots"
                           MPOS_PYTHON3="${MPOS_PYTHON3}")

add_executable(mpos main.cpp)
target_link_libraries(mpos PRIVATE mpos_cli mpos_version mpos_warnings)
# The script next to the binary, refreshed whenever it changes.
set(mpos_plot_script ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/plots/mpos_plot.py)
add_custom_command(OUTPUT ${mpos_plot_script}
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/plots/mpos_plot.py
          ${mpos_plot_script}
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/plots/mpos_plot.py
  VERBATIM)
add_custom_target(mpos_plot_scripts DEPENDS ${mpos_plot_script})
add_dependencies(mpos mpos_plot_scripts)
include(GNUInstallDirs)
install(TARGETS mpos RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(PROGRAMS plots/mpos_plot.py DESTINATION ${CMAKE_INSTALL_DATADIR}/mpos/plots)

if(MPOS_BUILD_TESTS)
  # `mpos robot-config`'s files against mposd's own RSI parser and formatter.
  find_package(pugixml REQUIRED)
  mpos_add_gtest(mpos_robot_config_tests tests/test_robot_config.cpp
                 LIBS mpos_cli mposd_core pugixml::pugixml)
endif()

if(MPOS_BUILD_TESTS)
  # `mpos doctor`'s checks against fake sysfs/procfs trees, and once against this machine.
  mpos_add_gtest(mpos_doctor_tests tests/test_doctor_checks.cpp tests/test_doctor_parsing.cpp
                 tests/test_irq_tuning.cpp
                 LIBS mpos_doctor)
  target_include_directories(mpos_doctor_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/tests)
endif()

if(MPOS_BUILD_TESTS AND MPOS_PROCESS_TESTS)
  # `mpos monitor`, `mpos record` and `mpos plot` run as a user runs them (the binary as a child
  # process). DDS tests use domains 80-89 on lo, with a partition named after the test process.
  add_executable(mpos_cli_tests tests/test_plot_cli.cpp tests/test_telemetry_cli.cpp
                 tests/test_doctor_cli.cpp)
  target_include_directories(mpos_cli_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/tests
                                                  ${PROJECT_SOURCE_DIR}/tests/support)
  target_link_libraries(mpos_cli_tests PRIVATE mpos_telemetry mpos_training mpos_doctor
    nlohmann_json::nlohmann_json GTest::gtest_main mpos_warnings)
  target_compile_definitions(mpos_cli_tests PRIVATE MPOS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             MPOS_CLI="$<TARGET_FILE:mpos>")
  add_dependencies(mpos_cli_tests mpos)
  gtest_discover_tests(mpos_cli_tests TEST_PREFIX cli_ DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT 120 LABELS process)
endif()
