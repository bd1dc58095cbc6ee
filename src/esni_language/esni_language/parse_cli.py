"""
``esni parse "TEXT" [--json]``: show what the parser makes of a command, without a robot.

Prints the contextual query and its basic tasks (or the refusal); ``--json`` prints exactly
one JSON object: ``{"query": "Bring", "args": ["banana", "bedroom"], "steps": [...]}``, or
``{"query": null, "error": "..."}`` for a refusal. Exit code 0, or 1 for a refusal.
"""

import argparse
import functools
import json
import sys
from typing import Optional

from esni_core.knowledge import load_knowledge_base
from esni_language.conversions import result_to_plan
from esni_language.parser import Parser, spoken


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the options of ``esni parse``."""
    parser.add_argument('text', nargs='+', help='the command, e.g. "bring me a banana" '
                        '(several words without quotes are joined)')
    parser.add_argument('--json', action='store_true',
                        help='print one JSON object instead of text')
    parser.add_argument('--knowledge-base', metavar='FILE', default=None,
                        help='knowledge base YAML (default: the one shipped with esni_core)')


def run(args: argparse.Namespace) -> int:
    """Parse ``args.text`` and print the result; return 0, or 1 for a refusal."""
    text = ' '.join(args.text) if isinstance(args.text, list) else str(args.text)
    try:
        parser = _parser(getattr(args, 'knowledge_base', None))
    except ValueError as error:
        if args.json:
            print(json.dumps({'query': None, 'error': str(error)}))
        else:
            print(f'esni parse: {error}', file=sys.stderr)
        return 1
    result = parser.parse(text)
    plan = result_to_plan(result, parser.knowledge_base)
    if args.json:
        if result.refusal is not None:
            data = {'query': None, 'error': result.refusal.reason}
        else:
            data = plan.to_dict()
            if result.user_location:
                data['user_location'] = result.user_location
        print(json.dumps(data))
        return 0 if result.ok else 1
    if result.refusal is not None:
        print(f'refused: {result.refusal.reason}')
    elif result.is_statement:
        print(f'statement: you are in the {spoken(result.outcome.location)} '
              '(remembered as your place, nothing to do)')
    elif result.is_cancel:
        print('cancel: stop the current task')
    else:
        print(f'query: {result.query}')
        print('plan:')
        for number, step in enumerate(plan.steps, 1):
            print(f'  {number}. {step.text}')
    if result.user_location and not result.is_statement:
        print(f'user location: {spoken(result.user_location)}')
    return 0 if result.ok else 1


@functools.lru_cache(maxsize=4)
def _parser(knowledge_base_path: Optional[str]) -> Parser:
    """Return a parser for a knowledge base file, built once per process."""
    return Parser(load_knowledge_base(knowledge_base_path))


def main() -> int:
    """Run as ``python -m esni_language.parse_cli TEXT``."""
    parser = argparse.ArgumentParser(prog='esni parse', description=__doc__.strip().split('\n')[0])
    add_arguments(parser)
    return run(parser.parse_args())


if __name__ == '__main__':
    sys.exit(main())
