# Runs the edelweiss command ARGS (a ;-list), expects exit 0, and checks that stdout+stderr match
# every regular expression in EXPECT (a ;-list) exactly ONCE each (a warning said once, not per
# primitive or per frame).
execute_process(COMMAND ${EXE} ${ARGS} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "exit ${rc}:\n${out}\n${err}")
endif()
set(all "${out}${err}")
foreach(e IN LISTS EXPECT)
  string(REGEX MATCHALL "${e}" found "${all}")
  list(LENGTH found n)
  if(NOT n EQUAL 1)
    message(FATAL_ERROR "'${e}' appears ${n} times, not once:\n${all}")
  endif()
endforeach()
