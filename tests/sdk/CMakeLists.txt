# tests for sdk
