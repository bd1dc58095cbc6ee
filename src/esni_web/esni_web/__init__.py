"""ESNI web: the live page for the person and the caregiver, and the Foxglove bridge."""
