"""``esni parse "TEXT" [--json]`` through its module (the lead wires it into ./esni)."""

import argparse
import json
import subprocess
import sys

from esni_language import parse_cli
import pytest


def run(capsys, *argv):
    parser = argparse.ArgumentParser()
    parse_cli.add_arguments(parser)
    code = parse_cli.run(parser.parse_args(list(argv)))
    return code, capsys.readouterr().out


def test_text_output_shows_query_and_plan(capsys):
    code, out = run(capsys, 'Can you swap my cloth and toothbrush?')
    assert code == 0
    lines = out.splitlines()
    assert lines[0] == 'query: Swap[cloth, toothbrush]'
    assert lines[1] == 'plan:'
    assert lines[2] == '  1. find(cloth)' and lines[9] == '  8. navigate(cloth origin)'


def test_words_without_quotes_are_joined(capsys):
    code, out = run(capsys, 'go', 'to', 'the', 'kitchen')
    assert code == 0 and out.startswith('query: Navigate[kitchen]')


def test_json_output_is_one_object(capsys):
    code, out = run(capsys, '--json', 'I want an banana. I am at bedroom')
    assert code == 0
    data = json.loads(out)
    assert data['query'] == 'Bring' and data['args'] == ['banana', 'bedroom']
    assert [step['text'] for step in data['steps']] == [
        'find(banana)', 'navigate(banana)', 'pickup(banana)', 'navigate(bedroom)',
        'drop(banana)']
    assert data['steps'][3] == {'action': 'navigate', 'target_type': 'section',
                                'target': 'bedroom', 'text': 'navigate(bedroom)'}
    assert data['user_location'] == 'bedroom'


@pytest.mark.parametrize('text, words', [
    ('tell me a joke', 'cannot'),
    ('bring me the bed', "can't be moved"),
    ('', 'empty'),
])
def test_refusals_exit_1(capsys, text, words):
    code, out = run(capsys, '--json', text)
    assert code == 1
    data = json.loads(out)
    assert data['query'] is None and words in data['error'] and set(data) == {'query', 'error'}
    code, out = run(capsys, text)
    assert code == 1 and out.startswith('refused: ') and words in out


def test_statement_and_cancel(capsys):
    code, out = run(capsys, 'I am in the study')
    assert code == 0 and 'statement: you are in the studio' in out
    code, out = run(capsys, '--json', 'stop')
    assert code == 0 and json.loads(out) == {'query': 'Cancel', 'args': [], 'steps': []}


def test_a_bad_knowledge_base_file_is_reported(capsys, tmp_path):
    code, out = run(capsys, '--json', '--knowledge-base', str(tmp_path / 'none.yaml'), 'hi')
    assert code == 1 and 'cannot read knowledge base' in json.loads(out)['error']


def test_runs_as_a_module():
    done = subprocess.run([sys.executable, '-m', 'esni_language.parse_cli', '--json',
                           'where is my computer'], capture_output=True, text=True,
                          timeout=60)
    assert done.returncode == 0, done.stderr
    assert json.loads(done.stdout)['args'] == ['computer']
