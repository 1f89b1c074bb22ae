# Apps
add_subdirectory(hexplorer-kinematics)
add_subdirectory(hexplorer-sim)
