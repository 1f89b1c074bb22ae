# Closed-loop tests of the simulation backends (label: sim).
hexplorer_test(test_kinematic_walk SOURCES test_kinematic_walk.cpp LIBS hexplorer::sim hexplorer::urdf LABELS sim)
