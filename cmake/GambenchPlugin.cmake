# gambench_add_plugin(<name> SOURCES <files>... [LINK <libs>...] [OUTPUT_DIRECTORY <dir>] [NO_INSTALL])
#
# Builds a gambench plugin: a MODULE library named gambench_plugin_<name>.so that
# links the SDK, exports only its manifest, and records its own build type in its
# fingerprint. Used in-tree and, through find_package(gambench), out of tree.
function(gambench_add_plugin name)
  cmake_parse_arguments(ARG "NO_INSTALL" "OUTPUT_DIRECTORY" "SOURCES;LINK" ${ARGN})
  if(NOT ARG_SOURCES)
    message(FATAL_ERROR "gambench_add_plugin(${name}): SOURCES is required")
  endif()
  add_library(${name} MODULE ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE gambench::sdk ${ARG_LINK})
  target_compile_definitions(${name} PRIVATE "GAMBENCH_PLUGIN_BUILD_TYPE=\"$<CONFIG>\"")
  set_target_properties(${name} PROPERTIES
    PREFIX ""
    OUTPUT_NAME "gambench_plugin_${name}"
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON)
  if(COMMAND gambench_set_warnings)
    gambench_set_warnings(${name})
  endif()
  if(ARG_OUTPUT_DIRECTORY)
    set_target_properties(${name} PROPERTIES LIBRARY_OUTPUT_DIRECTORY "${ARG_OUTPUT_DIRECTORY}")
  elseif(DEFINED GAMBENCH_PLUGIN_OUTPUT_DIR)
    set_target_properties(${name} PROPERTIES LIBRARY_OUTPUT_DIRECTORY "${GAMBENCH_PLUGIN_OUTPUT_DIR}")
  endif()
  if(NOT ARG_NO_INSTALL AND DEFINED GAMBENCH_PLUGIN_INSTALL_DIR)
    install(TARGETS ${name} LIBRARY DESTINATION "${GAMBENCH_PLUGIN_INSTALL_DIR}")
  endif()
endfunction()
