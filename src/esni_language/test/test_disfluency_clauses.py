"""The spoken-form steps: hesitations taken out, and clause ends found without punctuation."""

from esni_language import clauses, disfluency
from esni_language.corpus import load_corpus
from esni_language.normalise import as_transcript
from esni_language.parser import Parser
from hypothesis import given, strategies as st
import pytest


@pytest.fixture(scope='module')
def parser():
    return Parser()


@pytest.mark.parametrize('heard, clean', [
    ('um bring me uh the apple', 'bring me the apple'),
    ('bring me like the apple', 'bring me the apple'),
    ('i would like an orange', 'i would like an orange'),
    ('what is the weather like', 'what is the weather like'),
    ('bring me the the apple', 'bring me the apple'),
    ('go to the kit go to the kitchen', 'go to the kitchen'),
    ('can you bring can you bring me the book', 'can you bring me the book'),
    ('bring the cup to the kitchen', 'bring the cup to the kitchen'),
    ('swap the apple and the banana', 'swap the apple and the banana'),
    # asides ask for nothing, unless "to" follows
    ("just to let you know i 'm on the balcony", "just to i 'm on the balcony"),
    ("i 'm in the bathroom if you need me", "i 'm in the bathroom"),
    ('if you want me to fetch it', 'if you want me to fetch it'),
    ('let you let you know', ''),
    # terms of endearment after a greeting or at the end
    ('hello love bring me the apple', 'hello bring me the apple'),
    ('bring me the apple love dear', 'bring me the apple'),
    ("i 'd love a cup", "i 'd love a cup"),
])
def test_hesitations_go(heard, clean):
    assert ' '.join(disfluency.clean(heard.split())) == clean


def test_a_restart_across_a_comma_goes_with_the_comma():
    assert disfluency.clean('bring me the , the apple'.split()) == 'bring me the apple'.split()


_WORDS = ['bring', 'me', 'the', 'apple', 'go', 'to', 'kitchen', 'um', 'like', 'i', 'would',
          'let', 'you', 'know', 'if', 'need', 'love', 'hello', ',', '.']


@given(st.lists(st.sampled_from(_WORDS), max_size=20))
def test_cleaning_only_removes_and_is_idempotent(words):
    cleaned = disfluency.clean(words)
    rest = iter(words)
    assert all(token in rest for token in cleaned)  # a subsequence, in order
    assert not any(token in disfluency.FILLERS for token in cleaned)
    assert disfluency.clean(cleaned) == cleaned


def test_marks_and_sentences_round_trip():
    words, marks = clauses.marks_of(['hey', ',', 'i', 'am', 'cold', '.', 'help', '.'])
    assert words == ['hey', 'i', 'am', 'cold', 'help']
    assert marks == ['', ',', '', '', '.']
    assert clauses.sentences_of(words, marks) == [['hey', ',', 'i', 'am', 'cold'], ['help']]


@pytest.mark.parametrize('heard, sentences', [
    ('hey i want to take a shower can you swap my cloth and toothbrush',
     ['hey , i want to take a shower', 'can you swap my cloth and toothbrush']),
    ('i want a banana i am at bedroom', ['i want a banana', 'i am at bedroom']),
    # a command verb that cannot attach to the word before it opens a sentence
    ("don't bring the apple bring the banana",
     ["do n't bring the apple", 'bring the banana']),
    ("i'm not feeling well bring me my pills", ["i 'm not feeling well", 'bring me my pills']),
    ('go to the kitchen and then bring me a cup',
     ['go to the kitchen', 'and then bring me a cup']),
    ('go to the bedroom next to the bathroom', ['go to the bedroom next to the bathroom']),
    ('bring the book from the studio to the bedroom',
     ['bring the book from the studio to the bedroom']),
])
def test_boundaries_are_found_without_punctuation(parser, heard, sentences):
    found = parser.boundaries.split(parser._stream(heard))
    assert [' '.join(sentence) for sentence in found] == sentences


def test_the_typed_boundaries_of_the_heldout_commands_are_found(parser):
    # The held-out commands' own punctuation, taken away, is found again from the words.
    # No boundary goes before a preposition, so "no, to the kitchen" loses its second comma
    # (the correction still works: the "no" opens a clause).
    missed, typed = [], 0
    for example in load_corpus().heldout:
        words, marks = clauses.marks_of(parser._stream(example.text.lower()))
        found = parser.boundaries.predict(words)
        typed += sum(bool(mark) for mark in marks)
        missed += [example.text for mark, guess in zip(marks, found) if mark and not guess]
    assert len(missed) <= typed // 20, missed


@given(st.lists(st.sampled_from(_WORDS[:-2] + ['and', 'then', 'not', 'no']), max_size=25))
def test_split_keeps_every_word_in_order(words):
    finder = clauses.BoundaryFinder([['go', 'home', '.', 'bring', 'it']])
    split = finder.split(words)
    assert [w for sentence in split for w in sentence if w != ','] == words
    assert as_transcript(' '.join(words)) == ' '.join(words) or ',' in words or '.' in words


def test_no_boundary_inside_a_multi_word_name():
    streams = [['i', 'want', 'tea', '.', 'i', 'am', 'cold', '.']] * 5
    words = ['i', 'want', 'tea', 'i', 'am', 'cold']
    assert clauses.BoundaryFinder(streams).split(words) != [words]
    kept = clauses.BoundaryFinder(streams, phrases=[('tea', 'i', 'am')])
    assert kept.split(words) == [words]
