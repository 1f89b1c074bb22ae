# tests for gait are registered here
hexplorer_test(test_gait_modulo SOURCES test_modulo.cpp LABELS unit)
hexplorer_test(test_butterworth SOURCES test_butterworth.cpp LABELS unit)
hexplorer_test(test_crab_angle SOURCES test_crab_angle.cpp LABELS unit)
hexplorer_test(test_duty_factor SOURCES test_duty_factor.cpp LABELS unit)
hexplorer_test(test_relative_phase SOURCES test_relative_phase.cpp LABELS unit)
hexplorer_test(test_phase SOURCES test_phase.cpp LABELS unit)
hexplorer_test(test_stability_margin SOURCES test_stability_margin.cpp LABELS unit)
hexplorer_test(test_gait_realtime SOURCES test_gait_realtime.cpp LABELS unit)
