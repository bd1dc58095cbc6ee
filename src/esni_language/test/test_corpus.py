"""The command corpus: big enough, well-formed, and a held-out part nothing trains on."""

from esni_core.knowledge import load_knowledge_base
from esni_language.corpus import Example, load_corpus, parse_expectation
from esni_language.normalise import normalise
from esni_language.parser import REFUSAL_CODES, USER
import pytest

CORPUS = load_corpus()
KB = load_knowledge_base()


def test_at_least_200_commands_split_into_train_and_heldout():
    assert len(CORPUS.train) + len(CORPUS.heldout) >= 200
    assert len(CORPUS.heldout) >= 60


def test_the_split_is_disjoint():
    train = {normalise(example.text) for example in CORPUS.train}
    both = [example.text for example in CORPUS.heldout
            if normalise(example.text) in train and example.text.strip()]
    assert not both, f'held-out commands also in train: {both}'


@pytest.mark.parametrize('part', ['train', 'heldout'])
def test_every_query_class_and_refusal_is_represented(part):
    kinds = {example.kind for example in getattr(CORPUS, part)}
    assert kinds == {'Bring', 'Navigate', 'Find', 'Swap', 'Statement', 'Cancel', 'Refusal'}


def _check(example: Example) -> None:
    names = set(KB.objects) | set(KB.categories)
    places = set(KB.sections) | set(KB.objects) | {USER}
    if example.kind == 'Refusal':
        assert example.args and example.args[0] in REFUSAL_CODES, example
    elif example.kind == 'Cancel':
        assert example.args == (), example
    elif example.kind == 'Statement':
        assert len(example.args) == 1 and example.args[0] in KB.sections, example
    elif example.kind in ('Bring', 'Swap'):
        assert len(example.args) == 2, example
        assert example.args[0] in names, example
        assert example.args[1] in (names if example.kind == 'Swap' else places), example
    else:
        assert len(example.args) == 1, example
        assert example.args[0] in (places if example.kind == 'Navigate' else names), example


def test_every_expectation_names_knowledge_base_entries():
    for example in CORPUS.train + CORPUS.heldout:
        _check(example)


@pytest.mark.parametrize('expect, parsed', [
    ('Bring[banana, user]', ('Bring', ('banana', 'user'))),
    ('Cancel', ('Cancel', ())),
    ('Refusal[outside]', ('Refusal', ('outside',))),
])
def test_parse_expectation(expect, parsed):
    assert parse_expectation(expect) == parsed


@pytest.mark.parametrize('bad', ['Fly[moon]', 'Bring[banana', ''])
def test_bad_expectations_are_named(bad):
    with pytest.raises(ValueError, match='bad expectation'):
        parse_expectation(bad)


def test_a_broken_corpus_file_is_named(tmp_path):
    path = tmp_path / 'commands.yaml'
    path.write_text('train:\n  - {text: hi}\n')
    with pytest.raises(ValueError, match=r'commands.yaml: train\[0\]'):
        load_corpus(path)
