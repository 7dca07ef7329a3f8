# Writes version.hpp with the commit being built (run at every build, rewrites only on change, so
# that a rebuild after a commit never reports the previous commit).
execute_process(COMMAND git rev-parse --short HEAD WORKING_DIRECTORY ${SOURCE_DIR}
                OUTPUT_VARIABLE DEM2D_GIT_HASH OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
execute_process(COMMAND git status --porcelain --untracked-files=no WORKING_DIRECTORY ${SOURCE_DIR}
                OUTPUT_VARIABLE DEM2D_GIT_DIRTY OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT DEM2D_GIT_HASH)
  set(DEM2D_GIT_HASH "unknown")
elseif(DEM2D_GIT_DIRTY)
  set(DEM2D_GIT_HASH "${DEM2D_GIT_HASH}-modified")
endif()
configure_file(${INPUT} ${OUTPUT} @ONLY)
