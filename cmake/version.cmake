# cmake -DSRC=<source tree> -DOUT=<header> -P version.cmake: writes OUT, a header defining
# OCEAN_VERSION (the source tree's commit, with "+changes" when a tracked file outside results/
# differs from it; "unknown" outside a git checkout), only when its text changes, so that a
# build rebuilds what includes it only then.
execute_process(COMMAND git -C ${SRC} rev-parse --short=7 HEAD
                OUTPUT_VARIABLE version OUTPUT_STRIP_TRAILING_WHITESPACE
                RESULT_VARIABLE rc ERROR_QUIET)
if(NOT rc EQUAL 0)
  set(version "unknown")
else()
  execute_process(COMMAND git -C ${SRC} diff --quiet HEAD -- . ":(exclude)results"
                  RESULT_VARIABLE changed ERROR_QUIET)
  if(NOT changed EQUAL 0)
    set(version "${version}+changes")
  endif()
endif()
set(text "#pragma once\n#define OCEAN_VERSION \"${version}\"\n")
set(old "")
if(EXISTS ${OUT})
  file(READ ${OUT} old)
endif()
if(NOT old STREQUAL text)
  file(WRITE ${OUT} "${text}")
endif()
