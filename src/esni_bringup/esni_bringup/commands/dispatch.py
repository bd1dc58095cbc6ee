"""
Sub-commands whose logic lives in a node package (``esni evaluate exploration`` → esni_explorer).

The package module provides ``add_arguments(parser)`` and ``run(args) -> int``; this wires
it under a parent command, so the logic is written once, beside the algorithm it measures.
"""

import argparse
import importlib


def add_targets(parser: argparse.ArgumentParser, targets: dict[str, tuple[str, str]]) -> None:
    """
    Add one sub-parser per target, each delegating to ``module``.

    :param targets: target name -> (module path, help line).
    """
    subparsers = parser.add_subparsers(dest='target', metavar='TARGET', required=True)
    for name, (module_name, help_text) in targets.items():
        sub = subparsers.add_parser(name, help=help_text,
                                    description=help_text.replace('%%', '%'))
        try:
            module = importlib.import_module(module_name)
        except ImportError as error:
            sub.set_defaults(run=_missing(module_name, error))
            continue
        module.add_arguments(sub)
        sub.set_defaults(run=module.run)


def _missing(module_name: str, error: ImportError):
    def run(args: argparse.Namespace) -> int:
        print(f'esni: {module_name} is not available ({error}); build it with ./esni build')
        return 1
    return run
