# The robot handshake on GPIO lines (DigitalIo): the handshake logic and its fake-backed tests
# need nothing but hal/; the backend for the real kernel needs libgpiod 1.x (libgpiod-dev).
add_library(mpos_gpiod src/gpio_handshake.cpp src/debounced_input.cpp)
target_include_directories(mpos_gpiod PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mpos_gpiod PUBLIC mpos_hal PRIVATE mpos_warnings)

# The libgpiod backend. On by default; a build for a box without GPIO can turn it off.
option(MPOS_WITH_LIBGPIOD "Build the libgpiod GPIO backend (drivers/gpiod)" ON)
if(MPOS_WITH_LIBGPIOD)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(LIBGPIOD IMPORTED_TARGET libgpiod)
  if(NOT LIBGPIOD_FOUND)
    message(FATAL_ERROR
      "drivers/gpiod: libgpiod not found by pkg-config. Install libgpiod-dev (scripts/deps.sh), "
      "or configure with -DMPOS_WITH_LIBGPIOD=OFF to build without the GPIO backend.")
  endif()
  if(LIBGPIOD_VERSION VERSION_LESS 1.6 OR NOT LIBGPIOD_VERSION VERSION_LESS 2.0)
    message(FATAL_ERROR
      "drivers/gpiod: libgpiod ${LIBGPIOD_VERSION} found; the backend is written for 1.6..1.x "
      "(a 2.x backend is not written yet: see include/mpos/gpiod/libgpiod_backend.hpp), or "
      "configure with -DMPOS_WITH_LIBGPIOD=OFF.")
  endif()
  message(STATUS "drivers/gpiod: libgpiod ${LIBGPIOD_VERSION}")
  add_library(mpos_gpiod_libgpiod src/libgpiod_v1_backend.cpp)
  target_link_libraries(mpos_gpiod_libgpiod PUBLIC mpos_gpiod PRIVATE PkgConfig::LIBGPIOD
                        mpos_warnings)
endif()

if(MPOS_BUILD_TESTS)
  mpos_add_gtest(gpiod_tests tests/test_debounced_input.cpp tests/test_gpio_handshake.cpp
                 tests/test_gpio_handshake_recovery.cpp LIBS mpos_gpiod GTest::gmock)
  target_include_directories(gpiod_tests PRIVATE tests)
  # Counts heap calls with malloc interposed (tests/support/heap_counter.hpp).
  if(MPOS_HEAP_COUNTING)
    mpos_add_gtest(gpiod_no_heap_tests tests/test_gpio_handshake_no_heap.cpp
                   LIBS mpos_gpiod mpos_test_heap_counter)
    target_include_directories(gpiod_no_heap_tests PRIVATE tests)
  endif()
  # Against the real kernel's gpio-sim (the PREEMPT_RT VM tier); skips without
  # MPOS_GPIO_SIM_DIR and MPOS_GPIO_CHIP. One at a time: the cases share the simulated chip.
  if(MPOS_WITH_LIBGPIOD)
    add_executable(gpiod_device_tests tests/device/test_gpiod_device.cpp)
    target_include_directories(gpiod_device_tests PRIVATE tests)
    target_link_libraries(gpiod_device_tests PRIVATE mpos_gpiod_libgpiod GTest::gmock GTest::gtest_main
                          mpos_warnings)
    gtest_discover_tests(gpiod_device_tests DISCOVERY_TIMEOUT 60
                         PROPERTIES LABELS device RUN_SERIAL TRUE)
  endif()
endif()
