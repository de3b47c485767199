# Runs the edelweiss command ARGS (a ;-list) and expects it to fail: a non-zero exit, and stderr
# holding the one message EXPECT (a regular expression) that names what is wrong. With ENV
# (NAME=value), the command runs with that variable set.
if(ENV)
  set(cmd ${CMAKE_COMMAND} -E env ${ENV} ${EXE} ${ARGS})
else()
  set(cmd ${EXE} ${ARGS})
endif()
execute_process(COMMAND ${cmd} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc EQUAL 0)
  message(FATAL_ERROR "expected a failure, got exit 0:\n${out}\n${err}")
endif()
if(NOT err MATCHES "${EXPECT}")
  message(FATAL_ERROR "exit ${rc}, but stderr does not say '${EXPECT}':\n${err}")
endif()
