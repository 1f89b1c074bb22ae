# tests for gait are registered here
