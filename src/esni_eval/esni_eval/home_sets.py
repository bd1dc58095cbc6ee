"""
``--homes DIR|SET``: an evaluation run on every home of a set, one row per home, a summary.

An evaluation module keeps its single-home ``evaluate(args)`` and describes its table with
a ``SetTable``: how a report becomes a row, the columns, the measures and what makes a home
*complete*. ``evaluate_homes`` runs ``evaluate`` once per home of
``esni_core.homes.home_set(args.homes)`` with every other option unchanged. Measures are
fractions [0-1], higher is better; the summary gives each one's mean over the homes and its
worst with the home it comes from, and how many homes are complete.
"""

import argparse
from dataclasses import dataclass
import time
from typing import Any, Callable, Optional, Sequence

from esni_core.homes import home_set, HOME_SETS
from esni_core.reports import run_report

Report = dict[str, Any]


@dataclass(frozen=True)
class Column:
    """A table column: shown when the rows have ``key``; ``text`` formats a row's cell."""

    title: str
    key: str
    text: Optional[Callable[[dict], str]] = None
    left: bool = False      # left-aligned (words), else right-aligned (figures)

    def cell(self, row: dict) -> str:
        """Return the text of this column in ``row``."""
        return self.text(row) if self.text else str(row[self.key])


@dataclass(frozen=True)
class SetTable:
    """How one evaluation reports a set of homes (module docstring)."""

    row: Callable[[Report], dict]    # a home's report -> its row (with a bool 'complete')
    columns: tuple[Column, ...]      # after the home; the time column is added
    measures: tuple[str, ...]        # row keys summarised by mean and worst
    complete: str                    # what a complete home is, for the summary line


def add_home_arguments(parser: argparse.ArgumentParser, home_help: str) -> None:
    """Add ``--home`` (default paper) and ``--homes``, which exclude each other."""
    group = parser.add_mutually_exclusive_group()
    group.add_argument('--home', default='paper', help=home_help)
    group.add_argument('--homes', metavar='DIR|SET', default=None,
                       help='run every home of a set (' + ', '.join(HOME_SETS) + ') or every '
                            '*.yaml of a directory with the same options: a row per home, '
                            'mean and worst')


def evaluate_homes(evaluate: Callable[[argparse.Namespace], Report], table: SetTable,
                   args: argparse.Namespace) -> Report:
    """
    Run ``evaluate`` on every home of ``args.homes``; return the rows, summary and reports.

    :raises ValueError: for an unknown set, an empty directory, or what ``evaluate`` raises.
    """
    rows, reports = [], []
    for source in home_set(args.homes):
        started = time.perf_counter()
        report = evaluate(argparse.Namespace(**{**vars(args), 'home': source, 'homes': None}))
        rows.append({'home': report['home'], 'source': source, **table.row(report),
                     'seconds': round(time.perf_counter() - started, 3)})
        reports.append(report)
    return {'homes': str(args.homes), 'complete_means': table.complete, 'rows': rows,
            'summary': summarise(rows, table.measures), 'reports': reports}


def summarise(rows: Sequence[dict], measures: Sequence[str]) -> dict[str, Any]:
    """Return the mean and worst (with its home) of each measure the rows have, and counts."""
    summary: dict[str, Any] = {'homes': len(rows),
                               'complete': sum(bool(row['complete']) for row in rows),
                               'seconds': round(sum(row['seconds'] for row in rows), 3)}
    for measure in measures:
        if rows and measure in rows[0]:
            worst = min(rows, key=lambda row: row[measure])   # the first of equal worst ones
            summary[measure] = {'mean': sum(row[measure] for row in rows) / len(rows),
                                'worst': worst[measure], 'worst_home': worst['home']}
    return summary


def format_homes(report: Report, table: SetTable) -> str:
    """Return the table of ``evaluate_homes``' report: a row per home, then the summary."""
    rows, summary = report['rows'], report['summary']
    columns = [Column('home', 'home', left=True)] + \
        [column for column in table.columns if column.key in rows[0]] + \
        [Column('time s', 'seconds', lambda row: f'{row["seconds"]:.1f}')]
    cells = [[column.title for column in columns]] + \
        [[column.cell(row) for column in columns] for row in rows]
    widths = [max(len(line[i]) for line in cells) for i in range(len(columns))]
    lines = ['  '.join(text.ljust(width) if column.left else text.rjust(width)
                       for column, text, width in zip(columns, line, widths)).rstrip()
             for line in cells]
    titles = {column.key: column.title for column in columns}
    for measure in table.measures:
        if measure in summary:
            figures = summary[measure]
            lines.append(f'{titles.get(measure, measure)}: mean {100 * figures["mean"]:.2f} %, '
                         f'worst {100 * figures["worst"]:.2f} % ({figures["worst_home"]})')
    lines.append(f'{table.complete}: {summary["complete"]} of {summary["homes"]} homes')
    lines.append(f'{summary["homes"]} homes ({report["homes"]}) in {summary["seconds"]:.1f} s')
    return '\n'.join(lines)


def run_home_or_set(prog: str, evaluate: Callable[[argparse.Namespace], Report],
                    format_report: Callable[[Report], str], table: SetTable,
                    args: argparse.Namespace) -> Optional[Report]:
    """``run_report`` for one home, or with ``args.homes`` for every home of the set."""
    if not args.homes:
        return run_report(prog, evaluate, format_report, args)
    return run_report(prog, lambda homes_args: evaluate_homes(evaluate, table, homes_args),
                      lambda report: format_homes(report, table), args)
