# FindLCM: locate the LCM SDK and expose
#   odamot::lcm          the C/C++ library with its headers
#   LCM_GEN_EXECUTABLE   lcm-gen
#   LCM_JAR              lcm.jar (for the Java types and lcm-spy)
#   LCM_VERSION
#
# Order: the lcm wheel from PyPI in the project's .venv (LCM 1.5.3, ships
# lib/lcm/cmake/lcmConfig.cmake), any other lcmConfig.cmake on the prefix path,
# then Debian's liblcm-dev 1.3.1, which ships no CMake files (its lcm.pc also
# wants libglib2.0-dev, so we link the library directly instead of using it).

file(GLOB _lcm_venv_prefixes
  "${CMAKE_SOURCE_DIR}/.venv/lib/python3*/site-packages"
  "$ENV{VIRTUAL_ENV}/lib/python3*/site-packages")

find_package(lcm CONFIG QUIET
  HINTS ${LCM_ROOT} ${_lcm_venv_prefixes}
  PATH_SUFFIXES lib/lcm/cmake)

if(lcm_FOUND AND TARGET lcm)
  get_filename_component(_lcm_prefix "${lcm_DIR}/../../.." ABSOLUTE)
  get_target_property(LCM_GEN_EXECUTABLE lcm-gen IMPORTED_LOCATION_RELEASE)
  find_file(LCM_JAR lcm.jar HINTS "${_lcm_prefix}/share/java" NO_DEFAULT_PATH)
  set(LCM_VERSION ${lcm_VERSION})
  set(LCM_PREFIX "${_lcm_prefix}")
  if(NOT TARGET odamot::lcm)
    add_library(odamot::lcm INTERFACE IMPORTED)
    set_target_properties(odamot::lcm PROPERTIES INTERFACE_LINK_LIBRARIES lcm)
  endif()
else()
  find_path(LCM_INCLUDE_DIR lcm/lcm-cpp.hpp)
  find_library(LCM_LIBRARY lcm)
  find_program(LCM_GEN_EXECUTABLE lcm-gen)
  find_file(LCM_JAR lcm.jar PATHS /usr/share/java /usr/local/share/java)
  if(LCM_INCLUDE_DIR AND EXISTS "${LCM_INCLUDE_DIR}/lcm/lcm_version.h")
    file(STRINGS "${LCM_INCLUDE_DIR}/lcm/lcm_version.h" _lcm_ver REGEX "#define LCM_(MAJOR|MINOR|MICRO)_VERSION")
    string(REGEX REPLACE ".*MAJOR_VERSION ([0-9]+).*MINOR_VERSION ([0-9]+).*MICRO_VERSION ([0-9]+).*"
                         "\\1.\\2.\\3" LCM_VERSION "${_lcm_ver}")
  endif()
  if(LCM_INCLUDE_DIR AND LCM_LIBRARY AND NOT TARGET odamot::lcm)
    add_library(odamot::lcm UNKNOWN IMPORTED)
    set_target_properties(odamot::lcm PROPERTIES
      IMPORTED_LOCATION "${LCM_LIBRARY}"
      INTERFACE_INCLUDE_DIRECTORIES "${LCM_INCLUDE_DIR}")
  endif()
  get_filename_component(LCM_PREFIX "${LCM_GEN_EXECUTABLE}/../.." ABSOLUTE)
endif()

include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(LCM
  REQUIRED_VARS LCM_GEN_EXECUTABLE LCM_JAR
  VERSION_VAR LCM_VERSION)
mark_as_advanced(LCM_INCLUDE_DIR LCM_LIBRARY LCM_GEN_EXECUTABLE LCM_JAR)
