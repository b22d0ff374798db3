# One folder per executable (a process node or a tool); each is a thin layer
# over the modules. Every apps/<name>/CMakeLists.txt is picked up.
file(GLOB app_dirs CONFIGURE_DEPENDS LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${app_dirs})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
