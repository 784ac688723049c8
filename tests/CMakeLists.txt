# One folder of tests per module; each folder's CMakeLists adds its executables with belay_add_test.
foreach(dir sym rbd config plugin nlp ipopt install)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
