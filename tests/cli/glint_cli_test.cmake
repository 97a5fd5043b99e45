# glint_cli_test(NAME n ARGS ... [EXPECT_EXIT code] [REGEX re...] [FAIL_REGEX re...]
#                [NEEDS_ASSETS] [OUTPUT_FILES f...] [IMAGE_SIZE WxH])
# Registers one end-to-end run of the glint executable. The run happens in its own
# scratch directory under the build tree (never the source tree); @ASSETS@ in ARGS is
# replaced by ../shared/assets, @SRC@ by the source tree and @OUT@ by the scratch dir.
set(GLINT_CLI_RUNNER ${CMAKE_CURRENT_LIST_DIR}/run_cli.cmake)

function(glint_cli_test)
  cmake_parse_arguments(T "NEEDS_ASSETS" "NAME;EXPECT_EXIT;IMAGE_SIZE"
                        "ARGS;REGEX;FAIL_REGEX;OUTPUT_FILES" ${ARGN})
  if(NOT DEFINED T_EXPECT_EXIT)
    set(T_EXPECT_EXIT 0)
  endif()
  set(_out ${CMAKE_CURRENT_BINARY_DIR}/cli/${T_NAME})
  string(REPLACE ";" "\\;" _regex "${T_REGEX}")
  string(REPLACE ";" "\\;" _fail "${T_FAIL_REGEX}")
  add_test(NAME cli.${T_NAME}
    COMMAND ${CMAKE_COMMAND}
      -DEXE=$<TARGET_FILE:glint>
      "-DARGS=${T_ARGS}"
      -DEXPECT_EXIT=${T_EXPECT_EXIT}
      "-DREGEX=${T_REGEX}"
      "-DFAIL_REGEX=${T_FAIL_REGEX}"
      "-DOUTPUT_FILES=${T_OUTPUT_FILES}"
      -DIMAGE_SIZE=${T_IMAGE_SIZE}
      -DNEEDS_ASSETS=${T_NEEDS_ASSETS}
      -DASSETS=${GLINT_SHARED_ASSETS}
      -DSRC=${PROJECT_SOURCE_DIR}
      -DOUT=${_out}
      -P ${GLINT_CLI_RUNNER})
  set_tests_properties(cli.${T_NAME} PROPERTIES LABELS cli SKIP_RETURN_CODE 77)
endfunction()
