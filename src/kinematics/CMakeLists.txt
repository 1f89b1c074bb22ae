# hexplorer::kinematics — non-real-time kinematics helpers (workspace construction).
add_library(hexplorer_kinematics workspace_builder.cpp)
add_library(hexplorer::kinematics ALIAS hexplorer_kinematics)
set_target_properties(hexplorer_kinematics PROPERTIES EXPORT_NAME kinematics
                      POSITION_INDEPENDENT_CODE ON)
target_link_libraries(hexplorer_kinematics PUBLIC hexplorer::hexplorer)
hexplorer_warnings(hexplorer_kinematics)
install(TARGETS hexplorer_kinematics EXPORT hexplorerTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
