# Each library exports only its own headers.
#
# mwd_export_headers(TARGET [HEADERS h...]) gives TARGET an include directory
# of its own, under the build tree, that holds links to exactly its headers
# at their paths from the project root: the header of each of its .cpp files
# that has one, and the header-only files listed after HEADERS (relative to
# the calling CMakeLists.txt). `#include "core/frame.hpp"` then compiles only
# in a target that links mwd_core, so an include that crosses the layering
# (docs/layers.md, checked by scripts/check-layers) fails to build unless the
# library is linked too.
function(mwd_export_headers target)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "" "HEADERS")
  set(root ${PROJECT_BINARY_DIR}/exported/${target})
  file(REMOVE_RECURSE ${root})
  set(headers ${arg_HEADERS})
  get_target_property(sources ${target} SOURCES)
  if(sources)
    foreach(src IN LISTS sources)
      if(src MATCHES "\\.cpp$" AND NOT IS_ABSOLUTE ${src})
        string(REGEX REPLACE "\\.cpp$" ".hpp" hdr ${src})
        if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${hdr})
          list(APPEND headers ${hdr})
        endif()
      endif()
    endforeach()
  endif()
  foreach(hdr IN LISTS headers)
    set(full ${CMAKE_CURRENT_SOURCE_DIR}/${hdr})
    if(NOT EXISTS ${full})
      message(FATAL_ERROR "mwd_export_headers(${target}): no header ${full}")
    endif()
    file(RELATIVE_PATH rel ${PROJECT_SOURCE_DIR} ${full})
    get_filename_component(dir ${root}/${rel} DIRECTORY)
    file(MAKE_DIRECTORY ${dir})
    file(CREATE_LINK ${full} ${root}/${rel} SYMBOLIC)
  endforeach()
  get_target_property(type ${target} TYPE)
  if(type STREQUAL "INTERFACE_LIBRARY")
    target_include_directories(${target} INTERFACE ${root})
  else()
    target_include_directories(${target} PUBLIC ${root})
  endif()
endfunction()
