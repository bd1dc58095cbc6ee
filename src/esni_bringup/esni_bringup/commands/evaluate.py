"""``esni evaluate {exploration,segmentation,navigation}``: measure one capability on a home."""

import argparse

from esni_bringup.commands.dispatch import add_targets

HELP = 'measure exploration, segmentation or navigation on any home file'

TARGETS = {
    'exploration': ('esni_eval.exploration_evaluation',
                    'steps to 80%% / 100%% of cells visited and seen, objects found'),
    'segmentation': ('esni_eval.segmentation_evaluation',
                     'cell accuracy, per-section IoU and sections recognised'),
    'navigation': ('esni_eval.navigation_evaluation',
                   'success rate, path length ratio to optimal, planning time'),
}


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add one sub-command per capability."""
    add_targets(parser, TARGETS)


def run(args: argparse.Namespace) -> int:
    """Never called: each target sets its own ``run``."""
    raise AssertionError('a target sub-command sets run')
