# The version mpos and mposd print (--version): `git describe --tags --always --dirty` of the
# checkout at configure time, or the project's version outside a git checkout (a source tarball).
# One generated header, mpos/version.hpp, for both.
set(mpos_version "${PROJECT_VERSION}")
find_package(Git QUIET)
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} describe --tags --always --dirty
                  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                  OUTPUT_VARIABLE mpos_git_version OUTPUT_STRIP_TRAILING_WHITESPACE
                  RESULT_VARIABLE mpos_git_result ERROR_QUIET)
  if(mpos_git_result EQUAL 0 AND NOT mpos_git_version STREQUAL "")
    set(mpos_version "${mpos_git_version}")
  endif()
endif()
set(MPOS_VERSION "${mpos_version}" CACHE INTERNAL "the version mpos --version prints")
configure_file(version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/include/mpos/version.hpp @ONLY)
add_library(mpos_version INTERFACE)
target_include_directories(mpos_version INTERFACE ${CMAKE_CURRENT_BINARY_DIR}/include)

if(MPOS_BUILD_TESTS)
  add_test(NAME cli_version_and_help
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_version_and_help.sh $<TARGET_FILE:mpos>
            $<TARGET_FILE:mposd> ${PROJECT_SOURCE_DIR}/apps/mpos/exit_codes.hpp "${MPOS_VERSION}")
endif()
