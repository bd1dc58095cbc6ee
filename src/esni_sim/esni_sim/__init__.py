"""The simulated ESNI grid robot: the true world, motion, perception, pickup and drop."""
