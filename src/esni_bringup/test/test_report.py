"""esni report: marker blocks, the renderers, the command, and the READMEs against the results."""

import argparse
import json
import pathlib
import shutil

from esni_bringup import report
from esni_bringup.commands import report as command
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[3]


def committed_results() -> dict[str, dict]:
    return command.load_results(ROOT)


# --- the READMEs are what report writes from the committed result files ---------------------

@pytest.mark.parametrize('path', sorted({path for path, _ in report.BLOCKS.values()}))
def test_readme_matches_the_committed_results(path):
    old, new = command.rendered_files(ROOT)[path]
    assert old == new, (f'{path} differs from what ./esni report writes from '
                        f'{report.RESULTS_DIR}/*.json (run ./esni report, or run the bench '
                        f'again with --write):\n' + report.diff(path, old, new))


def test_every_result_file_names_its_data_sets():
    for name, document in committed_results().items():
        assert document['bench'] == f'bench/{name}_bench.py'
        assert set(document['data_sets']) <= set(report.DATA_SETS), name
        cases = {'explorer': lambda d: d['results'],
                 'segmentation': lambda d: d['accuracy'] + d['timing'] + [d['experiment']],
                 'navigation': lambda d: [d['paper'], d['grid']],
                 'language': lambda d: [d['parser']['heldout'], *d['speech'],
                                        *d['parser']['sets'].values()],
                 'speech': lambda d: [d],
                 'real_homes': lambda d: d['homes'],
                 'ros2cli': lambda d: d['results'],
                 'search': lambda d: d['cases'],
                 'changing_home': lambda d: d['rows'],
                 'web': lambda d: [d['figures']]}[name](document)
        for case in cases:
            assert case['data_set'] in document['data_sets'], (name, case)


def test_builtin_homes_are_the_development_data_set():
    results = committed_results()
    rows = results['explorer']['results'] + results['segmentation']['accuracy']
    assert rows and all(row['data_set'] == 'development' for row in rows)
    assert results['navigation']['paper']['data_set'] == 'development'


# --- markers -------------------------------------------------------------------------------

TEXT = """# Title

<!-- report:one -->
old one
<!-- /report:one -->

between

<!-- report:two -->
<!-- /report:two -->
end
"""


def test_replace_blocks_rewrites_only_the_bodies():
    new = report.replace_blocks(TEXT, {'one': 'ONE\nlines', 'two': 'TWO\n'}, 'x.md')
    assert new == TEXT.replace('old one', 'ONE\nlines').replace(
        '<!-- report:two -->\n', '<!-- report:two -->\nTWO\n')
    assert report.replace_blocks(new, {'one': 'ONE\nlines', 'two': 'TWO'}, 'x.md') == new


@pytest.mark.parametrize('text,message', [
    ('<!-- report:a -->\nx\n', r'x\.md:1: <!-- report:a --> is never closed'),
    ('<!-- report:a -->\n<!-- /report:b -->\n', r'x\.md:2: .*no <!-- report:b --> is open'),
    ('<!-- /report:a -->\n', 'no <!-- report:a --> is open'),
    ('<!-- report:a -->\n<!-- report:b -->\n', r'report:a \(line 1\) is not closed yet'),
    ('<!-- report:a -->\n<!-- /report:a -->\n<!-- report:a -->\n<!-- /report:a -->\n',
     'appears twice'),
    ('<!-- report: -->\n', 'has no block name'),
    ('<!-- report:a -->\n<!-- /report:a -->\n<!-- report:zz -->\n<!-- /report:zz -->\n',
     r'unknown block report:zz \(known here: a\)'),
    ('no markers\n', r'block report:a is missing'),
])
def test_broken_markers_name_file_line_and_marker(text, message):
    with pytest.raises(ValueError, match=message):
        report.replace_blocks(text, {'a': 'A'}, 'x.md')


# --- pure helpers --------------------------------------------------------------------------

@pytest.mark.parametrize('fraction,text', [(0.99473, '99.47'), (1.0, '100'), (0.9995, '99.95'),
                                           (0.5, '50'), (0.8133, '81.33')])
def test_short_percent(fraction, text):
    assert report.short_percent(fraction) == text


def test_percent_keeps_its_decimals():
    assert report.percent(0.56, 1) == '56.0' and report.percent(0.88903, 2) == '88.90'


@pytest.mark.parametrize('means,expected', [
    ([5.0, 6.0, 6.0], 100), ([6.0, 5.0, 6.0], 150), ([6.0, 6.0, 6.0], 50), ([6.0, 5.9], None)])
def test_all_recognised_from(means, expected):
    series = [{'mas': 50 * (i + 1), 'recognised_mean': m} for i, m in enumerate(means)]
    assert report.all_recognised_from(series, 6) == expected


def test_result_document_has_the_common_keys_and_rounds_floats():
    document = report.result_document('bench/x.py', 'python3 bench/x.py --write', {'n': 1},
                                      1.23456789, ['development'], {'value': 2 / 3},
                                      '2025-01-01', 2, 4.5)
    assert list(document)[:7] == ['bench', 'command', 'arguments', 'date', 'host', 'seconds',
                                  'data_sets']
    assert document['value'] == 0.666667
    assert document['data_sets'] == {'development': report.DATA_SETS['development']}
    assert json.loads(report.dumps(document)) == document
    assert report.dumps(document).endswith('}\n')


def test_result_document_rejects_an_unknown_data_set():
    with pytest.raises(ValueError, match="unknown data set 'test_set': use one of development"):
        report.result_document('b', 'c', {}, 0.0, ['test_set'], {}, 'd', 1, 0.0)


def test_a_missing_figure_is_a_key_error():
    results = committed_results()
    del results['explorer']['results'][0]
    with pytest.raises(KeyError, match='paper/walking_value'):
        report.render_paper_table(results)


def test_the_paper_table_cites_the_result_files():
    results = committed_results()
    table = report.render_paper_table(results)
    planners = results['navigation']['paper']['report']['planners']
    assert f'{planners["esni_first"]["length_ratio_mean"]:.3f} (first-found' in table
    joint = next(row for row in results['segmentation']['accuracy']
                 if (row['home'], row['method']) == ('paper', 'joint'))
    assert f'{100 * joint["accuracy"]:.1f} % (`joint`' in table
    real = next(case for case in results['segmentation']['real_homes']
                if (case['set'], case['method'], case['explore']) == ('real', 'joint', None))
    assert f'{100 * real["mean"]:.2f} % mean, {100 * real["worst"]:.2f} % worst' in table
    assert '**development**' in table
    assert all(len(line) <= 100 for line in table.splitlines() if not line.startswith('|'))


# --- the command ---------------------------------------------------------------------------

@pytest.fixture
def tree(tmp_path):
    """Return a copy of the READMEs and result files, as a repository root."""
    for path in {path for path, _ in report.BLOCKS.values()}:
        (tmp_path / path).parent.mkdir(parents=True, exist_ok=True)
        shutil.copy(ROOT / path, tmp_path / path)
    shutil.copytree(ROOT / report.RESULTS_DIR, tmp_path / report.RESULTS_DIR)
    return tmp_path


def run(root, *options):
    parser = argparse.ArgumentParser()
    command.add_arguments(parser)
    return command.run(parser.parse_args(['--root', str(root), *options]))


def test_check_passes_on_the_repository(capsys):
    assert run(ROOT, '--check') == 0
    assert 'READMEs match the result files' in capsys.readouterr().out


def test_check_prints_a_diff_and_report_rewrites(tree, capsys):
    path = tree / report.RESULTS_DIR / 'navigation.json'
    document = json.loads(path.read_text())
    document['paper']['report']['planners']['esni_first']['length_ratio_mean'] = 1.0999
    path.write_text(report.dumps(document))
    readme = (tree / 'README.md').read_text()
    assert run(tree, '--check') == 1
    captured = capsys.readouterr()
    assert '+| route length / optimal | not reported | 1.100 (first-found' in captured.out
    assert 'README.md' in captured.err and 'run ./esni report' in captured.err
    assert (tree / 'README.md').read_text() == readme          # --check changes nothing
    assert run(tree) == 0
    assert 'rewrote README.md' in capsys.readouterr().out
    assert run(tree, '--check') == 0
    assert '1.100 (first-found' in (tree / 'README.md').read_text()


def test_a_missing_result_file_names_the_bench(tree, capsys):
    (tree / report.RESULTS_DIR / 'explorer.json').unlink()
    assert run(tree, '--check') == 1
    assert 'explorer.json is missing: write it with python3 bench/explorer_bench.py --write' \
        in capsys.readouterr().err


def test_a_wrong_root_is_named(tmp_path, capsys):
    shutil.copytree(ROOT / report.RESULTS_DIR, tmp_path / report.RESULTS_DIR)
    assert run(tmp_path) == 1
    assert 'README.md is missing (is ' in capsys.readouterr().err


def test_the_cli_lists_report():
    from esni_bringup.cli import build_parser
    args = build_parser('report').parse_args(['report', '--check'])
    assert args.check and args.run is command.run
