# Run at every build (cmake -P): records the source commit for result metadata.
# configure_file only rewrites the output when it changes, so nothing rebuilds needlessly.
execute_process(COMMAND git -C "${SOURCE_DIR}" rev-parse HEAD
                OUTPUT_VARIABLE GAMBENCH_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE
                ERROR_QUIET RESULT_VARIABLE commit_result)
if(NOT commit_result EQUAL 0 OR GAMBENCH_GIT_COMMIT STREQUAL "")
  set(GAMBENCH_GIT_COMMIT "unknown")
endif()
execute_process(COMMAND git -C "${SOURCE_DIR}" status --porcelain --untracked-files=no
                OUTPUT_VARIABLE dirty_files ERROR_QUIET)
if(dirty_files STREQUAL "")
  set(GAMBENCH_GIT_DIRTY "false")
else()
  set(GAMBENCH_GIT_DIRTY "true")
endif()
configure_file("${INPUT}" "${OUTPUT}" @ONLY)
