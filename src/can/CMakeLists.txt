# hexplorer::can — the candump log reader and writer (include/hexplorer/can/candump_log.hpp).
# The frame codec itself is header-only (include/hexplorer/can/protocol.hpp).
add_library(hexplorer_can candump_log.cpp)  # SHARED or STATIC per BUILD_SHARED_LIBS
add_library(hexplorer::can ALIAS hexplorer_can)
set_target_properties(hexplorer_can PROPERTIES
  EXPORT_NAME can
  OUTPUT_NAME hexplorer_can
  POSITION_INDEPENDENT_CODE ON
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
hexplorer_warnings(hexplorer_can)
target_link_libraries(hexplorer_can PUBLIC hexplorer::hexplorer)

install(TARGETS hexplorer_can EXPORT hexplorerTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES ${PROJECT_SOURCE_DIR}/can/hexplorer.dbc DESTINATION ${CMAKE_INSTALL_DATADIR}/hexplorer/can)

# hexplorer::socketcan — a Linux SocketCAN bus endpoint (include/hexplorer/io/socketcan_bus.hpp):
# CAN_RAW sockets, filters, timeouts, error frames, candump recording of live traffic; and
# control::Transport over it (include/hexplorer/io/socketcan_transport.hpp).
add_library(hexplorer_socketcan socketcan_bus.cpp socketcan_transport.cpp)
add_library(hexplorer::socketcan ALIAS hexplorer_socketcan)
set_target_properties(hexplorer_socketcan PROPERTIES
  EXPORT_NAME socketcan
  OUTPUT_NAME hexplorer_socketcan
  POSITION_INDEPENDENT_CODE ON
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
hexplorer_warnings(hexplorer_socketcan)
target_link_libraries(hexplorer_socketcan PUBLIC hexplorer::can)
install(TARGETS hexplorer_socketcan EXPORT hexplorerTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
