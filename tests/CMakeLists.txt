# One CMocka executable per module; each module folder registers its own.
foreach(dir core lcm daemon replay sim gates)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

# The Python tools (converter, scenario generator, plots, batch): pytest from
# the project's .venv ($CORMP_PYTHON, set by tools/test.sh). The real NGSIM
# data is read from $CORMP_DATA_DIR (default ../shared/data beside the repo).
add_test(NAME tools_pytest
         COMMAND sh -c "exec \"\${CORMP_PYTHON:-python3}\" -m pytest \"$0\" -q -p no:cacheprovider"
                 ${CMAKE_SOURCE_DIR}/tools/tests
         WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(tools_pytest PROPERTIES TIMEOUT 600 LABELS "python"
                     ENVIRONMENT "CORMP_BUILD_DIR=${CMAKE_BINARY_DIR};PYTHONDONTWRITEBYTECODE=1")
