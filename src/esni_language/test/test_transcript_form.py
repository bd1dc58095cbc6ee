"""as_transcript: a typed text in the form a speech recogniser returns it."""

import re

from esni_language.normalise import (as_transcript, LARGEST_SAID, normalise, number_words,
                                     ordinal_words)
from hypothesis import given, strategies as st
import pytest


@pytest.mark.parametrize('typed, heard', [
    ('Hey, I want to take a shower. Can you swap my cloth and toothbrush?',
     'hey i want to take a shower can you swap my cloth and toothbrush'),
    ("I'm in the study; don't 'bring' it!", "i'm in the study don't bring it"),
    ('Bring me the... the apple', 'bring me the the apple'),
    ('living-room', 'living room'),
    ('?!', ''),
])
def test_punctuation_and_case_go_inner_apostrophes_stay(typed, heard):
    assert as_transcript(typed) == heard


@given(st.text())
def test_transcript_form_has_only_words_and_is_idempotent(text):
    heard = as_transcript(text)
    assert re.fullmatch(r"([a-z0-9]+('[a-z0-9]+)*( |$))*", heard)
    assert as_transcript(heard) == heard
    assert as_transcript(normalise(text)) == heard


@pytest.mark.parametrize('typed, heard', [
    ('take the book to the 2nd bedroom', 'take the book to the second bedroom'),
    ('bring me 3 apples', 'bring me three apples'),
    ('the 21st', 'the twenty first'),
    ('at 10:30', 'at ten thirty'),
    ('1,000 steps', 'one thousand steps'),
    ('2.5 metres', 'two point five metres'),
    ('113', 'one hundred and thirteen'),
    ('the 40th', 'the fortieth'),
    ('my mp3 player', 'my mp3 player'),      # digits inside a word stay
    ('12345', '12345'),                      # too large to be said
])
def test_numbers_are_said_as_words(typed, heard):
    assert as_transcript(typed) == heard
    assert as_transcript(heard) == heard


@given(st.integers(min_value=0, max_value=LARGEST_SAID))
def test_digits_and_number_words_agree(number):
    said = number_words(number)
    assert re.fullmatch(r'[a-z]+( [a-z]+)*', said)
    assert normalise(str(number)) == said
    assert normalise(f'the {number}th one') == f'the {ordinal_words(number)} one'
    assert as_transcript(f'bring {number}, please') == f'bring {said} please'


@given(st.text(alphabet='0123456789 .,:-/abnd', max_size=30))
def test_no_number_that_can_be_said_is_left_in_digits(text):
    heard = as_transcript(text)
    for digits in re.findall(r'(?<![a-z0-9])[0-9]+(?![a-z0-9])', heard):
        assert int(digits) > LARGEST_SAID
    assert as_transcript(heard) == heard


def test_number_words_reject_what_is_not_said():
    with pytest.raises(ValueError):
        number_words(LARGEST_SAID + 1)
