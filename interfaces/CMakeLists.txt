# Transports and clocks, which know nothing of the platform; and platform/, the geometry and
# units that the controller and the plant share.
foreach(area file dds can time node platform)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
