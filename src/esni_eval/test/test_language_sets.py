"""The frozen blind language sets: they load, keep their freeze, and stay out of training."""

import datetime
import pathlib

from esni_core.knowledge import load_knowledge_base
from esni_eval.language_sets import language_set_path, load_language_set, SETS, TUNED_ON
from esni_language.corpus import load_corpus
from esni_language.normalise import as_transcript
from esni_language.parser import REFUSAL_CODES, USER
import pytest
import yaml

# The parser's own development sentences (esni_language/test/data), in the source tree.
DEV_SENTENCES = (pathlib.Path(__file__).resolve().parents[2] / 'esni_language' / 'test'
                 / 'data' / 'dev_sentences.yaml')


@pytest.fixture(scope='module')
def sets():
    return {name: load_language_set(name) for name in SETS}


def test_both_sets_are_frozen_on_their_date_and_large_enough(sets):
    assert {name: s.frozen for name, s in sets.items()} == {
        'blind_text': datetime.date(2026, 12, 17), 'blind_speech': datetime.date(2026, 12, 17)}
    assert len(sets['blind_text'].examples) >= 150
    assert len(sets['blind_speech'].examples) >= 60


def test_every_expectation_names_knowledge_base_words(sets):
    kb = load_knowledge_base()
    names = set(kb.objects) | set(kb.sections) | set(kb.categories) | {USER}
    for language_set in sets.values():
        for example in language_set.examples:
            allowed = set(REFUSAL_CODES) if example.kind == 'Refusal' else names
            assert set(example.args) <= allowed, (language_set.name, example.expect)


def test_speech_sentences_come_from_the_text_set(sets):
    text = {(as_transcript(e.text), e.expect) for e in sets['blind_text'].examples}
    for example in sets['blind_speech'].examples:
        assert (as_transcript(example.text), example.expect) in text


def test_no_blind_sentence_is_in_the_language_model_training_text(sets):
    # The speech recogniser's language model and the classifier learn from the corpus: a
    # blind sentence copied into it would no longer be blind.
    corpus = load_corpus()
    trained = {as_transcript(line) for line in
               [e.text for e in corpus.train + corpus.heldout] + list(corpus.templates)}
    for language_set in sets.values():
        for example in language_set.examples:
            assert as_transcript(example.text) not in trained, (language_set.name, example.text)


def test_no_blind_sentence_is_a_development_sentence(sets):
    # The parser is tuned on its development sentences: a blind one among them is tuned on.
    entries = yaml.safe_load(DEV_SENTENCES.read_text())
    entries = entries['dev']
    developed = {as_transcript(entry['text']) for entry in entries}
    assert len(developed) >= 50
    for language_set in sets.values():
        for example in language_set.examples:  # those tuned on since are left out
            assert as_transcript(example.text) not in developed, (language_set.name,
                                                                  example.text)


def test_sentences_tuned_on_are_left_out_of_the_blind_figures(sets):
    left_out = {as_transcript(e.text) for s in sets.values() for e in s.left_out}
    assert left_out == set(TUNED_ON)
    for language_set in sets.values():
        assert not {as_transcript(e.text) for e in language_set.examples} & set(TUNED_ON)


def test_unknown_set_and_bad_entries_are_refused(tmp_path, monkeypatch):
    with pytest.raises(ValueError, match='no language set'):
        language_set_path('train')
    bad = tmp_path / 'blind_text.yaml'
    bad.write_text('frozen: 2026-12-17\ncommands:\n  - {text: hi, expect: "Fly[moon]"}\n')
    monkeypatch.setattr('esni_eval.language_sets.language_set_path', lambda name: bad)
    with pytest.raises(ValueError, match='command #1'):
        load_language_set('blind_text')
    bad.write_text('commands: []\n')
    with pytest.raises(ValueError, match='frozen'):
        load_language_set('blind_text')
