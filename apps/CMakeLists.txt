# Apps
