# Runs `edelweiss frame --dump-exr OUT` under a file-size limit (sh's ulimit -f) and expects what
# a full disk gives: a non-zero exit (not a SIGXFSZ kill), one message naming the file and the error, and no file at all in OUT (neither the dump nor its temporary).
# NAME: the file the message must name (default the dump); ARGS: more arguments (a ;-list);
# LIMIT: in 512-byte blocks (default 64, under the test room's 160x90 dump; its PNG is 19 KB).
if(NOT LIMIT)
  set(LIMIT 64)
endif()
if(NOT NAME)
  set(NAME "frame_00000\\.exr")
endif()
file(REMOVE_RECURSE ${OUT})
file(MAKE_DIRECTORY ${OUT})
execute_process(COMMAND sh -c "ulimit -f ${LIMIT} && exec \"$0\" \"$@\"" ${EXE} --headless --width 160 --height 90 --scene test-room
                        frame --dump-exr ${OUT} ${ARGS}
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc MATCHES "^[1-9][0-9]*$")
  message(FATAL_ERROR "expected a non-zero exit, got '${rc}':\n${err}")
endif()
if(NOT err MATCHES "${NAME}: [^\n]*File too large")
  message(FATAL_ERROR "exit ${rc}, but stderr does not name ${NAME} and 'File too large':\n${err}")
endif()
file(GLOB left ${OUT}/* ${OUT}/.*)
if(left)
  message(FATAL_ERROR "files left behind: ${left}")
endif()
