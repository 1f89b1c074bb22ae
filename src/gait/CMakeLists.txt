add_library(hexplorer_gait gait_builder.cpp)
add_library(hexplorer::gait ALIAS hexplorer_gait)
set_target_properties(hexplorer_gait PROPERTIES EXPORT_NAME gait)
hexplorer_warnings(hexplorer_gait)
target_link_libraries(hexplorer_gait PUBLIC hexplorer::hexplorer PRIVATE hexplorer::kinematics)
install(TARGETS hexplorer_gait EXPORT hexplorerTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
