# Example feed-forward map file (include/hexplorer/calib/feedforward_file.hpp, version 1).
# Knots are [|duty|, |velocity|]; knot 0 is the dead-zone edge (velocity 0); reverse
# branches are magnitudes (PWM -0.5 on L1 below gives about -0.0105 m/s).
# Placeholder numbers until hexplorer-calibrate writes a measured file.
format: hexplorer-feedforward
version: 1
legs:
  - leg: 1
    L1:  # m/s
      forward: [[0.12, 0.0], [0.5, 0.011], [1.0, 0.025]]
      reverse: [[0.12, 0.0], [0.5, 0.0105], [1.0, 0.024]]
    L2: {forward: [[0.12, 0.0], [1.0, 0.025]], reverse: [[0.12, 0.0], [1.0, 0.024]]}
    theta3:  # rad/s
      forward: [[0.15, 0.0], [1.0, 0.30]]
      reverse: [[0.15, 0.0], [1.0, 0.29]]
  - leg: 2
    L1: {forward: [[0.12, 0.0], [1.0, 0.025]], reverse: [[0.12, 0.0], [1.0, 0.024]]}
    L2: {forward: [[0.12, 0.0], [1.0, 0.025]], reverse: [[0.12, 0.0], [1.0, 0.024]]}
    theta3: {forward: [[0.15, 0.0], [1.0, 0.30]], reverse: [[0.15, 0.0], [1.0, 0.29]]}
  - leg: 3
    L1: {forward: [[0.12, 0.0], [1.0, 0.025]], reverse: [[0.12, 0.0], [1.0, 0.024]]}
    L2: {forward: [[0.12, 0.0], [1.0, 0.025]], reverse: [[0.12, 0.0], [1.0, 0.024]]}
    theta3: {forward: [[0.15, 0.0], [1.0, 0.30]], reverse: [[0.15, 0.0], [1.0, 0.29]]}
  - leg: 4
    L1: {forward: [[0.12, 0.0], [1.0, 0.025]], reverse: [[0.12, 0.0], [1.0, 0.024]]}
    L2: {forward: [[0.12, 0.0], [1.0, 0.025]], reverse: [[0.12, 0.0], [1.0, 0.024]]}
    theta3: {forward: [[0.15, 0.0], [1.0, 0.30]], reverse: [[0.15, 0.0], [1.0, 0.29]]}
  - leg: 5
    L1: {forward: [[0.12, 0.0], [1.0, 0.025]], reverse: [[0.12, 0.0], [1.0, 0.024]]}
    L2: {forward: [[0.12, 0.0], [1.0, 0.025]], reverse: [[0.12, 0.0], [1.0, 0.024]]}
    theta3: {forward: [[0.15, 0.0], [1.0, 0.30]], reverse: [[0.15, 0.0], [1.0, 0.29]]}
  - leg: 6
    L1: {forward: [[0.12, 0.0], [1.0, 0.025]], reverse: [[0.12, 0.0], [1.0, 0.024]]}
    L2: {forward: [[0.12, 0.0], [1.0, 0.025]], reverse: [[0.12, 0.0], [1.0, 0.024]]}
    theta3: {forward: [[0.15, 0.0], [1.0, 0.30]], reverse: [[0.15, 0.0], [1.0, 0.29]]}
