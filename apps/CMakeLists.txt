# Apps
add_subdirectory(hexplorer-kinematics)
add_subdirectory(hexplorer-sim)
add_subdirectory(hexplorer-tables)
add_subdirectory(hexplorer-calibrate)
add_subdirectory(hexplorer-robot)
add_subdirectory(hexplorer-legnode)
add_subdirectory(hexplorer-campaign)
