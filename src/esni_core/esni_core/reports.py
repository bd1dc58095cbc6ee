"""
The command-line shell shared by ESNI's evaluations and experiments.

An evaluation module has ``add_arguments(parser)`` and ``run(args) -> int`` (what
``esni evaluate <target>`` in esni_bringup calls) and ``main(argv)`` for ``python -m``.
``run_report`` is the usual body of ``run``: evaluate, print the report as text or, with
``--json``, as one JSON object, and turn a bad option into one line on stderr.
``module_main`` is the whole of ``main``.
"""

import argparse
import json
import sys
from typing import Any, Callable, Optional


def run_report(prog: str, evaluate: Callable[[argparse.Namespace], dict],
               format_report: Callable[[dict], str],
               args: argparse.Namespace) -> Optional[dict]:
    """
    Evaluate ``args`` and print the report: JSON with ``args.json``, else its text.

    A ``ValueError`` or ``KeyError`` (a bad option, home or name) is printed to stderr as
    ``PROG: message`` instead.

    :returns: the report, or None after an error (the caller exits with code 2).
    """
    try:
        report = evaluate(args)
    except (ValueError, KeyError) as error:
        message = error.args[0] if isinstance(error, KeyError) and error.args else error
        print(f'{prog}: {message}', file=sys.stderr)
        return None
    print(json.dumps(report) if args.json else format_report(report))
    return report


def module_main(prog: str, doc: str, add_arguments: Callable[[argparse.ArgumentParser], Any],
                run: Callable[[argparse.Namespace], int],
                argv: Optional[list[str]] = None) -> int:
    """
    Parse ``argv`` with ``add_arguments`` and return ``run(args)``: a module's ``main``.

    :param doc: the module docstring; its first line describes the command in ``--help``.
    """
    parser = argparse.ArgumentParser(prog=prog, description=doc.strip().splitlines()[0])
    add_arguments(parser)
    return run(parser.parse_args(argv))
