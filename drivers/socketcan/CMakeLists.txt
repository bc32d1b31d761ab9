# SocketCAN: CAN and CAN FD distance sensors as a signal source (raw sockets, kernel filters,
# kernel receive stamps), and the frame layout codec mpos-cellsim also sends with.
add_library(mpos_socketcan src/can_signal.cpp src/raw_can_port.cpp src/socketcan_source.cpp)
target_include_directories(mpos_socketcan PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mpos_socketcan PUBLIC mpos_hal PRIVATE mpos_net mpos_warnings)

if(MPOS_BUILD_TESTS)
  mpos_add_gtest(socketcan_tests tests/test_can_signal.cpp tests/test_socketcan_source.cpp
                 LIBS mpos_socketcan)
  if(MPOS_HEAP_COUNTING)
    mpos_add_gtest(socketcan_no_heap_tests tests/test_socketcan_no_heap.cpp
                   LIBS mpos_socketcan mpos_test_heap_counter)
  endif()
  # Runs on a real kernel's vcan0/vcan1 (the kernel tier, tests/kernel/); elsewhere every case
  # skips, saying why.
  mpos_add_gtest(socketcan_device_tests tests/test_socketcan_device.cpp LIBS mpos_socketcan)
endif()
