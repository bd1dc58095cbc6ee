"""Exploration of an unseen home: the agent's memory, strategies, the experiment and the node."""
