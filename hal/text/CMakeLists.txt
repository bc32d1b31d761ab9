# mpos_text: numbers as text, the one parser and the one formatter of mpos (number_text.hpp), and
# the fixed-buffer writer of the RT packets (buffer_writer.hpp).
#
# Beside hal/ (the value types every part shares) as a library of its own, depending on nothing
# but the standard library, because both sides use it: the RT RSI codec (drivers/rsi) needs the
# heap-free core and must not depend on training/ (Eigen, JSON, files: the non-RT side), and
# training's file formats must not depend on an RSI driver; mpos_hal itself stays header-only.
# training/ adds the std::string conveniences on top (training/include/mpos/training/number_text.hpp).
add_library(mpos_text STATIC src/number_text.cpp)
target_include_directories(mpos_text PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mpos_text PRIVATE mpos_warnings)
# For targets that compile the sources themselves (the RSI fuzzer, for coverage).
set(MPOS_TEXT_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/src/number_text.cpp PARENT_SCOPE)
set(MPOS_TEXT_INCLUDE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/include PARENT_SCOPE)

if(MPOS_BUILD_TESTS)
  mpos_add_gtest(text_tests tests/test_number_text.cpp LIBS mpos_text)
endif()
