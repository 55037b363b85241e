# Closed-loop smoke tests: a few short episodes of highway-env and SUMO driven
# by cormp through libcormp_bridge.so. Python is $CORMP_PYTHON (the project's
# .venv, set by tools/test.sh), else python3; without the simulator packages
# the tests report "skipped" (exit 77).
if(NOT TARGET cormp_bridge)
  return()
endif()

foreach(t highway sumo)
  add_test(NAME sim_${t}_smoke
           COMMAND sh -c "exec \"\${CORMP_PYTHON:-python3}\" \"$0\" --build \"$1\""
                   ${CMAKE_CURRENT_SOURCE_DIR}/smoke_${t}.py ${CMAKE_BINARY_DIR})
  set_tests_properties(sim_${t}_smoke PROPERTIES TIMEOUT 150 SKIP_RETURN_CODE 77
                       LABELS "sim" ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1")
endforeach()
