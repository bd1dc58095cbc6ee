"""ESNI bringup: the `esni` command line, the graph description, params and experiments."""
