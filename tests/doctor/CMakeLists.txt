# odamot-doctor on this machine: verdicts as the kernel's settings say, a fix
# line for every failed check, exit 1 exactly when one failed.
if(TARGET odamot-doctor)
  add_test(NAME doctor COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/doctor_test.sh ${CMAKE_BINARY_DIR}/bin)
  set_tests_properties(doctor PROPERTIES TIMEOUT 300)
endif()
