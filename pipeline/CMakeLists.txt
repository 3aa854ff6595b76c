# texgrid pipeline stages; each stage folder is its own library (texgrid::<stage>).
foreach(stage grid register floor mesh)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${stage}/CMakeLists.txt)
    add_subdirectory(${stage})
  endif()
endforeach()
