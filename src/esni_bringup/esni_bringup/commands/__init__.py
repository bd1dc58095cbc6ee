"""esni sub-commands, one module each (see esni_bringup.cli)."""
