"""ESNI language: commands to contextual queries and task plans."""
