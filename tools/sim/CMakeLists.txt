# Simulator bridge: libcormp_bridge.so, the daemon's code path (adapter ->
# core -> MANEUVER encode) behind a small C API for the Python bridges
# (highway-env, SUMO) in this folder. Built when the adapter library exists.
set(CORMP_ADAPTER_TARGET "")
foreach(t cormp_adapter cormp_lcm)
  if(TARGET ${t} AND CORMP_ADAPTER_TARGET STREQUAL "")
    set(CORMP_ADAPTER_TARGET ${t})
  endif()
endforeach()

if(CORMP_ADAPTER_TARGET STREQUAL "" OR NOT TARGET cormp_lcmtypes)
  message(STATUS "tools/sim: adapter or lcmtypes target missing, bridge not built")
  return()
endif()

add_library(cormp_bridge SHARED bridge.c)
target_include_directories(cormp_bridge PRIVATE ${PROJECT_SOURCE_DIR}/src/lcm ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cormp_bridge PRIVATE ${CORMP_ADAPTER_TARGET} cormp_core cormp_lcmtypes cormp_warnings)
# Python finds it next to the generated Python types: <build>/tools/sim/libcormp_bridge.so
set_target_properties(cormp_bridge PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
add_dependencies(cormp_bridge cormp_lcmtypes_py)
set(CORMP_BRIDGE_LIB $<TARGET_FILE:cormp_bridge> PARENT_SCOPE)
