hexplorer_test(test_forward_kinematics SOURCES test_forward_kinematics.cpp LABELS unit)
hexplorer_test(test_inverse_kinematics SOURCES test_inverse_kinematics.cpp LABELS unit)
hexplorer_test(test_jacobian SOURCES test_jacobian.cpp LABELS unit)
hexplorer_test(test_workspace SOURCES test_workspace.cpp LIBS hexplorer::kinematics LABELS unit)
