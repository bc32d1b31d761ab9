# Writes mpos/version.hpp (and version.txt beside it, for the test) from `git describe` of
# SOURCE_DIR, or FALLBACK outside a git checkout; a file whose content would not change is not
# touched, so nothing recompiles. Run at every build: cmake -DSOURCE_DIR= -DOUT_DIR= -DFALLBACK=
# -DTEMPLATE= -P write_version.cmake
set(version "${FALLBACK}")
find_package(Git QUIET)
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} describe --tags --always --dirty
                  WORKING_DIRECTORY ${SOURCE_DIR}
                  OUTPUT_VARIABLE described OUTPUT_STRIP_TRAILING_WHITESPACE
                  RESULT_VARIABLE result ERROR_QUIET)
  if(result EQUAL 0 AND NOT described STREQUAL "")
    set(version "${described}")
  endif()
endif()
set(MPOS_VERSION "${version}")
configure_file(${TEMPLATE} ${OUT_DIR}/mpos/version.hpp.new @ONLY)
file(COPY_FILE ${OUT_DIR}/mpos/version.hpp.new ${OUT_DIR}/mpos/version.hpp ONLY_IF_DIFFERENT)
file(REMOVE ${OUT_DIR}/mpos/version.hpp.new)
file(CONFIGURE OUTPUT ${OUT_DIR}/mpos/version.txt CONTENT "${version}\n")
