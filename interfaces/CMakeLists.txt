# Transports and clocks: they know nothing of the platform.
foreach(area file dds can time node)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
