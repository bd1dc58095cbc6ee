"""as_transcript: a typed text in the form a speech recogniser returns it."""

import re

from esni_language.normalise import as_transcript, normalise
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
