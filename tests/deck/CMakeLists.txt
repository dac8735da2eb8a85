# tests for deck
