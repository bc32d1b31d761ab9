# `mpos`, the command line for integrators.
add_library(mpos_cli STATIC daemon_commands.cpp name_lists.cpp solve_command.cpp)
target_include_directories(mpos_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mpos_cli PUBLIC mpos_training mpos_control CLI11::CLI11 nlohmann_json::nlohmann_json
  PRIVATE mpos_warnings)

add_executable(mpos main.cpp)
target_link_libraries(mpos PRIVATE mpos_cli mpos_warnings)
