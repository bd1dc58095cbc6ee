"""The evaluation shell: text or JSON report, one line on stderr for a bad option."""

import argparse
import json

from esni_core.reports import module_main, run_report
import pytest

PROG = 'esni evaluate thing'


def evaluate(args):
    if args.home == 'nowhere':
        raise ValueError('home nowhere: no such file')
    if args.home == 'keyless':
        raise KeyError("no object named 'piano'")
    return {'home': args.home, 'accuracy': 0.5}


def format_report(report):
    return f'home {report["home"]}: accuracy {100 * report["accuracy"]:.1f} %'


def add_arguments(parser):
    parser.add_argument('--home', default='paper')
    parser.add_argument('--json', action='store_true')


@pytest.mark.parametrize('as_json', [False, True])
def test_the_report_is_printed_as_text_or_json_and_returned(as_json, capsys):
    args = argparse.Namespace(home='flat', json=as_json)
    assert run_report(PROG, evaluate, format_report, args) == {'home': 'flat', 'accuracy': 0.5}
    out = capsys.readouterr().out
    if as_json:
        assert json.loads(out) == {'home': 'flat', 'accuracy': 0.5}
    else:
        assert out == 'home flat: accuracy 50.0 %\n'


@pytest.mark.parametrize('home, line', [
    ('nowhere', 'esni evaluate thing: home nowhere: no such file\n'),
    ('keyless', "esni evaluate thing: no object named 'piano'\n"),  # not KeyError's quotes
])
def test_a_bad_option_is_one_line_on_stderr(home, line, capsys):
    args = argparse.Namespace(home=home, json=False)
    assert run_report(PROG, evaluate, format_report, args) is None
    captured = capsys.readouterr()
    assert captured.err == line and captured.out == ''


def test_module_main_parses_and_runs_with_the_docstring_summary(capsys):
    runs = []
    doc = '\nMeasure a thing on a home.\n\nMore text.\n'
    assert module_main(PROG, doc, add_arguments, lambda args: runs.append(args) or 3,
                       ['--home', 'house']) == 3
    assert runs[0].home == 'house' and not runs[0].json
    with pytest.raises(SystemExit):
        module_main(PROG, doc, add_arguments, lambda args: 0, ['--help'])
    out = capsys.readouterr().out
    assert out.startswith(f'usage: {PROG}') and 'Measure a thing on a home.' in out
