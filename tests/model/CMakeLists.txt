# Robot description (models/hexplorer.urdf) and its loader, hexplorer::description.
# The test reads the extension's numbers itself with tinyxml2, independently of the loader.
find_package(tinyxml2 REQUIRED)
hexplorer_test(test_robot_description SOURCES test_robot_description.cpp
  LIBS hexplorer::description tinyxml2::tinyxml2 LABELS unit)
hexplorer_test(test_description_numbers SOURCES test_description_numbers.cpp
  LIBS hexplorer::description tinyxml2::tinyxml2 LABELS unit robustness)
