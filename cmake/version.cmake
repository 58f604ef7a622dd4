# Writes OUTPUT (a header defining ROLLCD_SOURCE_REVISION) from the source
# tree's git state, at every build but touching the file only when the
# revision changed: summary.json records which engine produced a result, so
# that a study run over several sessions can show it came from one engine.
execute_process(COMMAND git -C ${SOURCE_DIR} rev-parse --short=12 HEAD
                OUTPUT_VARIABLE revision OUTPUT_STRIP_TRAILING_WHITESPACE
                RESULT_VARIABLE git_status ERROR_QUIET)
if(NOT git_status EQUAL 0 OR revision STREQUAL "")
  set(revision "unknown")
else()
  # Tracked files changed since the commit: the binary is not that commit's.
  execute_process(COMMAND git -C ${SOURCE_DIR} diff --quiet HEAD -- src include CMakeLists.txt
                  RESULT_VARIABLE dirty ERROR_QUIET)
  if(NOT dirty EQUAL 0)
    set(revision "${revision}-modified")
  endif()
endif()
set(text "#define ROLLCD_SOURCE_REVISION \"${revision}\"\n")
if(EXISTS ${OUTPUT})
  file(READ ${OUTPUT} old)
else()
  set(old "")
endif()
if(NOT old STREQUAL text)
  file(WRITE ${OUTPUT} "${text}")
endif()
