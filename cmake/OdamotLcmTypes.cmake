# odamot_lcm_generate(PACKAGE pkg FILES a.lcm ... CPP_TARGET tgt JAR name.jar)
# Runs lcm-gen for C++, Python and Java. One struct per file, named like the file.
function(odamot_lcm_generate)
  cmake_parse_arguments(ARG "" "PACKAGE;CPP_TARGET;JAR" "FILES" ${ARGN})
  set(out ${CMAKE_CURRENT_BINARY_DIR})
  set(cpp_headers)
  set(py_files ${out}/python/${ARG_PACKAGE}/__init__.py)
  set(java_sources)
  foreach(f ${ARG_FILES})
    get_filename_component(type ${f} NAME_WE)
    list(APPEND cpp_headers ${out}/cpp/${ARG_PACKAGE}/${type}.hpp)
    list(APPEND py_files ${out}/python/${ARG_PACKAGE}/${type}.py)
    list(APPEND java_sources ${out}/java/${ARG_PACKAGE}/${type}.java)
  endforeach()

  add_custom_command(OUTPUT ${cpp_headers}
    COMMAND ${LCM_GEN_EXECUTABLE} --cpp --cpp-hpath ${out}/cpp ${ARG_FILES}
    DEPENDS ${ARG_FILES} VERBATIM COMMENT "lcm-gen C++")
  add_custom_command(OUTPUT ${py_files}
    COMMAND ${LCM_GEN_EXECUTABLE} --python --ppath ${out}/python ${ARG_FILES}
    DEPENDS ${ARG_FILES} VERBATIM COMMENT "lcm-gen Python")
  add_custom_command(OUTPUT ${java_sources}
    COMMAND ${LCM_GEN_EXECUTABLE} --java --jpath ${out}/java ${ARG_FILES}
    DEPENDS ${ARG_FILES} VERBATIM COMMENT "lcm-gen Java")

  set(jar ${out}/${ARG_JAR})
  add_custom_command(OUTPUT ${jar}
    COMMAND ${CMAKE_COMMAND} -E rm -rf ${out}/java-classes
    COMMAND ${CMAKE_COMMAND} -E make_directory ${out}/java-classes
    COMMAND ${Java_JAVAC_EXECUTABLE} -nowarn -source 11 -target 11 -cp ${LCM_JAR} -d ${out}/java-classes ${java_sources}
    COMMAND ${Java_JAR_EXECUTABLE} cf ${jar} -C ${out}/java-classes .
    DEPENDS ${java_sources} VERBATIM COMMENT "javac + jar ${ARG_JAR}")

  add_custom_target(${ARG_CPP_TARGET}_gen ALL DEPENDS ${cpp_headers} ${py_files} ${jar})
  add_library(${ARG_CPP_TARGET} INTERFACE)
  add_dependencies(${ARG_CPP_TARGET} ${ARG_CPP_TARGET}_gen)
  target_include_directories(${ARG_CPP_TARGET} SYSTEM INTERFACE $<BUILD_INTERFACE:${out}/cpp>)
  target_link_libraries(${ARG_CPP_TARGET} INTERFACE odamot::lcm)
  set(ODAMOT_LCMTYPES_JAR ${jar} CACHE INTERNAL "")
  set(ODAMOT_LCMTYPES_PYTHON ${out}/python CACHE INTERNAL "")
endfunction()
