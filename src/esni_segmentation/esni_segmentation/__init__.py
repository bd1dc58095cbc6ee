"""Section segmentation of the agent's map: voting (the paper), rooms, boundary points, graph."""
