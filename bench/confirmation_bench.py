"""
Choose the commander's ``confirm.min_parse_confidence``: questions asked against wrong actions.

Usage: source env.sh && python3 bench/confirmation_bench.py [--thresholds 0.5 0.6 ...]
       [--transcripts]
Runs from the sources (every src/* package goes first on the path, as tools/dev-pytest does).

Every sentence of the corpus's held-out split (``esni_language/data/commands.yaml``) and of
the parser's development sentences (``esni_language/test/data/dev_sentences.yaml``) is
parsed as typed (hearing confidence 1), and judged against its expectation:

- a **right query** is the expected query with the expected arguments; asking about it is
  a question that was not needed;
- a **wrong query** is any other query (the wrong object, another query kind, a query where
  a refusal or a statement was expected): acted on, it is a wrong action; asked about, the
  user can say no;
- refusals, statements and cancels move nothing and are never asked about.

For each threshold the commander's own policy (``esni_commander.confirmation``) decides,
and the table gives, per 100 commands: questions asked (right and wrong queries), questions
about right queries, wrong actions left (wrong queries not asked about), and how many wrong
queries were caught. ``--transcripts`` adds the same table for the sentences as a
recogniser returns them (``as_transcript``: lower case, no punctuation), still with
hearing confidence 1: what the parse threshold alone does for speech.
"""

import argparse
import pathlib
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
SOURCES = [str(path) for path in sorted((ROOT / 'src').iterdir()) if (path / 'setup.py').exists()]
sys.path[:0] = SOURCES

DEV = ROOT / 'src' / 'esni_language' / 'test' / 'data' / 'dev_sentences.yaml'
THRESHOLDS = (0.0, 0.5, 0.6, 0.65, 0.7, 0.75, 0.8, 0.85, 0.9, 0.95, 0.99)


def sentences() -> list[tuple[str, str, str]]:
    """Return (set, text, expectation) of the held-out corpus and the dev sentences."""
    import yaml
    from esni_language.corpus import load_corpus
    rows = [('heldout', example.text, example.expect) for example in load_corpus().heldout]
    rows += [('dev', item['text'], item['expect'])
             for item in yaml.safe_load(DEV.read_text())['dev']]
    return rows


def judged(rows, transcripts: bool) -> list[tuple[float, bool]]:
    """Return (parse confidence, right) of every query parse; other outcomes move nothing."""
    from esni_language.normalise import as_transcript
    from esni_language.parser import Parser
    parser = Parser()
    queries = []
    for _, text, expect in rows:
        result = parser.parse(as_transcript(text) if transcripts else text)
        if result.query is not None:
            queries.append((result, result.expect == expect))
    return queries


def table(queries, count: int, thresholds) -> list[dict]:
    """Return one row per threshold: questions and wrong actions per 100 commands."""
    from esni_commander.confirmation import ConfirmationPolicy
    rows = []
    wrong_total = sum(not right for _, right in queries)
    for threshold in thresholds:
        policy = ConfirmationPolicy(min_parse_confidence=threshold)
        asked_right = sum(right and policy.asks(result) for result, right in queries)
        caught = sum(not right and policy.asks(result) for result, right in queries)
        rows.append({'threshold': threshold, 'questions': 100 * (asked_right + caught) / count,
                     'needless': 100 * asked_right / count,
                     'wrong_actions': 100 * (wrong_total - caught) / count,
                     'caught': caught, 'wrong': wrong_total,
                     'asked_right': asked_right})
    return rows


def show(title: str, rows: list[dict], count: int, queries: int) -> None:
    """Print one table."""
    print(f'\n{title}: {count} commands, {queries} parsed as queries')
    print('threshold | questions /100 | of right queries /100 | wrong actions /100 | '
          'wrong queries caught')
    print('---|---|---|---|---')
    for row in rows:
        print(f'{row["threshold"]:.2f} | {row["questions"]:.1f} | {row["needless"]:.1f} '
              f'({row["asked_right"]}) | {row["wrong_actions"]:.1f} | '
              f'{row["caught"]} of {row["wrong"]}')


def main(argv=None) -> int:
    """Print the tables."""
    options = argparse.ArgumentParser(description=__doc__.split('\n')[1])
    options.add_argument('--thresholds', type=float, nargs='+', default=THRESHOLDS,
                         metavar='P', help='min_parse_confidence values to try')
    options.add_argument('--transcripts', action='store_true',
                         help='also as transcripts (no case, no punctuation)')
    args = options.parse_args(argv)
    rows = sentences()
    sets = {name: sum(row[0] == name for row in rows) for name in ('heldout', 'dev')}
    print(f'sentences: {sets["heldout"]} held-out corpus, {sets["dev"]} development')
    from esni_commander.confirmation import DEFAULT_MIN_PARSE_CONFIDENCE
    print(f'default confirm.min_parse_confidence: {DEFAULT_MIN_PARSE_CONFIDENCE}')
    for transcripts in (False, True) if args.transcripts else (False,):
        queries = judged(rows, transcripts)
        rows_of = table(queries, len(rows), args.thresholds)
        show('transcripts' if transcripts else 'typed', rows_of, len(rows), len(queries))
    return 0


if __name__ == '__main__':
    sys.exit(main())
