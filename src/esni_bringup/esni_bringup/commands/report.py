"""``esni report [--check]``: the READMEs' figures, rendered from the benchmark result files."""

import argparse
import json
import os
import pathlib
import sys
from typing import Optional

HELP = "rewrite the READMEs' figure blocks from bench/results/*.json (--check: only compare)"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the report's options."""
    parser.add_argument('--check', action='store_true',
                        help='change nothing; exit 1 and print a diff when a README differs '
                             'from what report would write')
    parser.add_argument('--root', default=None,
                        help='repository root (default $ESNI_ROOT, which ./esni and env.sh '
                             'set, else the current directory)')


def repository_root(given: Optional[str] = None) -> pathlib.Path:
    """Return the repository root: ``given``, else ``$ESNI_ROOT``, else the current directory."""
    return pathlib.Path(given or os.environ.get('ESNI_ROOT') or os.getcwd())


def load_results(root: pathlib.Path) -> dict[str, dict]:
    """
    Return every result file of ``report.RESULT_FILES`` under ``root``, parsed.

    :raises ValueError: naming a missing or unreadable file and the bench that writes it.
    """
    from esni_bringup.report import RESULT_FILES, RESULTS_DIR
    results = {}
    for name in RESULT_FILES:
        path = root / RESULTS_DIR / f'{name}.json'
        try:
            results[name] = json.loads(path.read_text())
        except FileNotFoundError:
            raise ValueError(f'{path} is missing: write it with python3 bench/{name}_bench.py '
                             f'--write') from None
        except json.JSONDecodeError as error:
            raise ValueError(f'{path}: not JSON ({error})') from None
    return results


def rendered_files(root: pathlib.Path) -> dict[str, tuple[str, str]]:
    """
    Return README path -> (its text now, the text report writes), for every README.

    :raises ValueError: a missing result file or README, or broken markers.
    """
    from esni_bringup.report import BLOCKS, render_files
    results = load_results(root)
    texts = {}
    for path in dict.fromkeys(path for path, _ in BLOCKS.values()):
        try:
            texts[path] = (root / path).read_text()
        except FileNotFoundError:
            raise ValueError(f'{root / path} is missing (is {root} the repository root? '
                             f'use --root)') from None
    try:
        new = render_files(texts, results)
    except KeyError as error:
        raise ValueError(f'a result file lacks a figure: {error.args[0]} (run the bench '
                         f'again with --write)') from None
    return {path: (texts[path], new[path]) for path in new}


def run(args: argparse.Namespace) -> int:
    """Rewrite (or with --check compare) the READMEs; return 1 on a difference or error."""
    from esni_bringup.report import diff
    root = repository_root(args.root)
    try:
        files = rendered_files(root)
    except ValueError as error:
        print(f'esni report: {error}', file=sys.stderr)
        return 1
    differ = [path for path, (old, new) in files.items() if old != new]
    if args.check:
        for path in differ:
            sys.stdout.write(diff(path, *files[path]))
        if differ:
            print(f'esni report --check: {len(differ)} README(s) differ from the result '
                  f'files: {", ".join(differ)}; run ./esni report', file=sys.stderr)
            return 1
        print(f'esni report --check: {len(files)} READMEs match the result files')
        return 0
    for path in differ:
        (root / path).write_text(files[path][1])
        print(f'rewrote {path}')
    print(f'{len(files) - len(differ)} of {len(files)} READMEs were up to date')
    return 0
