# The simulated cell: geometry of the paper's Fig. 4, robot mechanics and plant, sensors with
# faults, simulated traces.
add_library(mpos_sim
  src/cell_geometry.cpp
  src/robot_mechanics.cpp
  src/robot_plant.cpp
  src/simulated_cell.cpp
  src/trace_simulator.cpp)
target_include_directories(mpos_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mpos_sim PUBLIC mpos_hal mpos_training PRIVATE mpos_warnings)

if(MPOS_BUILD_TESTS)
  mpos_add_gtest(sim_tests
    tests/test_cell_geometry.cpp
    tests/test_robot_mechanics.cpp
    tests/test_robot_plant.cpp
    tests/test_simulated_cell.cpp
    tests/test_trace_simulator.cpp
    tests/test_linear_range_sim.cpp
    LIBS mpos_sim)
endif()
