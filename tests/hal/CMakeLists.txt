# The HAL (include/hexplorer/hal/) and its plant backend (hexplorer::plant, src/plant/).
hexplorer_test(test_hal_lifecycle SOURCES test_hal_lifecycle.cpp LABELS unit)
hexplorer_test(test_forwarding_leg_hardware SOURCES test_forwarding_leg_hardware.cpp LABELS unit)
hexplorer_test(test_plant SOURCES test_plant.cpp LIBS hexplorer::plant hexplorer::description LABELS unit)
hexplorer_test(test_hal_plant_allocations SOURCES test_hal_plant_allocations.cpp
  LIBS hexplorer::plant hexplorer::description hexplorer::gait LABELS unit)
