"""``esni parse "TEXT" [--json]``: show the contextual query and task plan of a command."""

import argparse
import importlib

HELP = 'parse a command into its contextual query and basic tasks, without executing it'
MODULE = 'esni_language.parse_cli'


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the parser's options (defined by esni_language)."""
    importlib.import_module(MODULE).add_arguments(parser)


def run(args: argparse.Namespace) -> int:
    """Parse and print; exit code 1 for a refusal."""
    return importlib.import_module(MODULE).run(args)
