# tests for model are registered here
