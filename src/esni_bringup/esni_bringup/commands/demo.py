"""``esni demo``: the main demonstration."""

import argparse

from esni_core.home_io import describe_home, load_home
from esni_core.homes import DEFAULT_HOME
from esni_core.knowledge import load_knowledge_base

HELP = 'run the main demo (for now: load a home and print it with its sections and objects)'


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the demo's options."""
    parser.add_argument('--home', default=DEFAULT_HOME,
                        help=f'built-in home name or home file (default: {DEFAULT_HOME})')


def run(args: argparse.Namespace) -> int:
    """Load the home and print it; return 0, or 1 if it cannot be loaded."""
    knowledge_base = load_knowledge_base()
    try:
        home = load_home(args.home, knowledge_base)
    except ValueError as error:
        print(f'esni demo: {error}')
        return 1
    print(describe_home(home, knowledge_base))
    return 0
