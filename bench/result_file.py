"""
Write a bench's result file (``bench/results/NAME.json``, format of ``esni_bringup.report``).

Shared by the benches that ``./esni report`` renders: the ``--write`` option and the file
itself (the common keys: date, host, load, run time, data sets), so every result file is
written the same way.
"""

import argparse
import datetime
import os
import pathlib
from typing import Any, Mapping, Optional

ROOT = pathlib.Path(__file__).resolve().parent.parent
RESULTS = ROOT / 'bench' / 'results'


def add_write_argument(parser: argparse.ArgumentParser, name: str) -> None:
    """Add ``--write [FILE]``, whose default file is ``bench/results/<name>.json``."""
    default = RESULTS / f'{name}.json'
    parser.add_argument('--write', nargs='?', const=str(default), metavar='FILE',
                        help='also write the figures as JSON (default file '
                             f'{default.relative_to(ROOT)})')


def write_result(path: str, bench: str, command: str, arguments: Mapping[str, Any],
                 seconds: float, data_sets: list[str], payload: Mapping[str, Any],
                 load_average: Optional[float] = None) -> None:
    """
    Write the result file at ``path`` and say so.

    :param seconds: wall time of the whole bench run [s].
    :param load_average: the load the figures were measured under (default: now).
    """
    from esni_bringup.report import dumps, result_document
    if load_average is None:
        load_average = os.getloadavg()[0]
    document = result_document(bench, command, arguments, seconds, data_sets, payload,
                               datetime.date.today().isoformat(), os.cpu_count(),
                               load_average)
    target = pathlib.Path(path)
    target.parent.mkdir(parents=True, exist_ok=True)
    target.write_text(dumps(document))
    print(f'wrote {target}')
