# hexplorer::can — the candump log reader and writer (include/hexplorer/can/candump_log.hpp).
# The frame codec itself is header-only (include/hexplorer/can/protocol.hpp).
hexplorer_add_library(can candump_log.cpp)
target_link_libraries(hexplorer_can PUBLIC hexplorer::hexplorer)

install(FILES ${PROJECT_SOURCE_DIR}/can/hexplorer.dbc DESTINATION ${CMAKE_INSTALL_DATADIR}/hexplorer/can)

# hexplorer::socketcan — a Linux SocketCAN bus endpoint (include/hexplorer/io/socketcan_bus.hpp):
# CAN_RAW sockets, filters, timeouts, error frames, candump recording of live traffic; and
# control::Transport over it (include/hexplorer/io/socketcan_transport.hpp); the remote leg I/O
# HAL backend over any frame port (include/hexplorer/io/can_leg_io.hpp).
hexplorer_add_library(socketcan socketcan_bus.cpp socketcan_transport.cpp can_leg_io.cpp)
target_link_libraries(hexplorer_socketcan PUBLIC hexplorer::can)
