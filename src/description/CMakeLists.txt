# hexplorer::description — the robot description (URDF + the <hexplorer:mechanism>
# extension): loader and writer.  urdfdom reads the standard URDF, tinyxml2 the extension;
# both stay PRIVATE: the public header names neither (description_internal.hpp, shared by
# the sources below, is not installed).
find_package(urdfdom REQUIRED)  # no version file on Debian 12 (3.0.1)
find_package(tinyxml2 REQUIRED)
hexplorer_add_part(description SOURCES
  robot_description.cpp  # load_robot_model*: runs the readers and the validation
  urdf_reader.cpp        # urdfdom: links, joints, limits, inertials
  mechanism_reader.cpp   # tinyxml2: the <hexplorer:mechanism> extension element
  number_ranges.cpp      # the physical range of every number
  validation.cpp         # the assembled mechanism against the URDF's joint limits
  writer.cpp)            # write_robot_model
target_link_libraries(hexplorer_description
  PUBLIC hexplorer::kinematics
  PRIVATE urdfdom::urdfdom_model tinyxml2::tinyxml2)
hexplorer_part_dependencies(description PRIVATE "find_dependency(urdfdom)" "find_dependency(tinyxml2)")
