# hexplorer::can — the robot's CAN protocol (header-only codec, real-time), candump logs,
# the Linux SocketCAN bus endpoint and control::Transport over it, and the remote leg I/O
# HAL backend over any frame port.  Needs only the Linux kernel headers.
hexplorer_add_part(can SOURCES candump_log.cpp socketcan_bus.cpp socketcan_transport.cpp can_leg_io.cpp)
target_link_libraries(hexplorer_can PUBLIC hexplorer::control hexplorer::hal)
install(FILES ${PROJECT_SOURCE_DIR}/can/hexplorer.dbc DESTINATION ${CMAKE_INSTALL_DATADIR}/hexplorer/can)
