# One CMocka executable per module; each module folder registers its own.
foreach(dir core lcm daemon replay sim gates)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
