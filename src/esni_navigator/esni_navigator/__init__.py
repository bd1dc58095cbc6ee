"""ESNI navigation: section paths, boundary-point waypoints, grid paths, Navigate action."""
