"""
``bench/reliability.py`` loaded once for the tests that share its harness.

bench/ holds scripts, not a package; pytest puts this directory on ``sys.path``.
"""

import importlib.util
import pathlib

_PATH = pathlib.Path(__file__).resolve().parents[3] / 'bench' / 'reliability.py'
_spec = importlib.util.spec_from_file_location('esni_reliability', _PATH)
reliability = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(reliability)
