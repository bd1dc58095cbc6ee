"""``esni experiment {exploration,segmentation}``: the paper's experiments, reproduced."""

import argparse

from esni_bringup.commands.dispatch import add_targets

HELP = "reproduce the paper's experiments (coverage and sections recognised vs MAS)"

TARGETS = {
    'exploration': ('esni_eval.exploration_experiment',
                    'cells visited / seen vs maximum allowed steps, every strategy'),
    'segmentation': ('esni_eval.segmentation_experiment',
                     'sections recognised and accuracy vs maximum allowed steps'),
}


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add one sub-command per experiment."""
    add_targets(parser, TARGETS)


def run(args: argparse.Namespace) -> int:
    """Never called: each target sets its own ``run``."""
    raise AssertionError('a target sub-command sets run')
