# Writes the build's git describe into OUT from TEMPLATE (cmake -P, at every build). configure_file
# leaves OUT untouched when its content would not change, so an unchanged tree rebuilds nothing.
execute_process(COMMAND git describe --always --dirty WORKING_DIRECTORY ${SOURCE_DIR}
  OUTPUT_VARIABLE VANTAGE_GIT_DESCRIBE OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT VANTAGE_GIT_DESCRIBE)
  set(VANTAGE_GIT_DESCRIBE "unknown")  # not a git checkout (a source archive)
endif()
configure_file(${TEMPLATE} ${OUT} @ONLY)
