# Writes OUT (the version header) from SRC/src/version.hpp.in with the current git commit; leaves the
# file untouched when nothing changed, so nothing is rebuilt needlessly.
execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY ${SRC}
                OUTPUT_VARIABLE LVSIM_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
execute_process(COMMAND git status --porcelain --untracked-files=no WORKING_DIRECTORY ${SRC}
                OUTPUT_VARIABLE dirty OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT LVSIM_GIT_COMMIT)
  set(LVSIM_GIT_COMMIT "unknown")
elseif(dirty)
  set(LVSIM_GIT_COMMIT "${LVSIM_GIT_COMMIT}-dirty")
endif()
set(LVSIM_VERSION ${VERSION})
set(LVSIM_COMPILER "${COMPILER_ID} ${COMPILER_VERSION}")
set(LVSIM_BUILD_TYPE ${BUILD_TYPE})
configure_file(${SRC}/src/version.hpp.in ${OUT}.new @ONLY)
file(COPY_FILE ${OUT}.new ${OUT} ONLY_IF_DIFFERENT)
file(REMOVE ${OUT}.new)
