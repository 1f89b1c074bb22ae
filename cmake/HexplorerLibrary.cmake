# hexplorer_add_library(<name> <source>...)
# The compiled library hexplorer_<name> (SHARED or STATIC per BUILD_SHARED_LIBS), its alias
# hexplorer::<name> (the exported name), position-independent, versioned, with the project's
# warnings, installed into the hexplorerTargets export set.  The caller adds its own
# dependencies, include directories and headers.
function(hexplorer_add_library name)
  set(target hexplorer_${name})
  add_library(${target} ${ARGN})
  add_library(hexplorer::${name} ALIAS ${target})
  set_target_properties(${target} PROPERTIES
    EXPORT_NAME ${name}
    OUTPUT_NAME ${target}
    POSITION_INDEPENDENT_CODE ON
    VERSION ${PROJECT_VERSION}
    SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
  hexplorer_warnings(${target})
  install(TARGETS ${target} EXPORT hexplorerTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endfunction()
