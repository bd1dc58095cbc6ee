"""N-best rescoring and the hearing's confidence (esni_language.hearing), on given hearings."""

from esni_language.hearing import (clean_transcript, distinct, Hearing, understand,
                                   word_posteriors)
from esni_language.parser import Parser
from hypothesis import given, settings, strategies
import pytest


@pytest.fixture(scope='module')
def parser():
    return Parser()


def test_the_best_hypothesis_that_parses_wins_over_a_refused_one(parser):
    hearing = Hearing(('fetch my office from the wardrobe', 'fetch my glasses from the bedroom',
                       'fetch my glasses from the bed room'),
                      (('fetch', 0.9), ('my', 0.9), ('office', 0.3)))
    assert not parser.parse(hearing.text).ok
    heard = understand(hearing, parser.parse)
    assert heard.rescored and heard.text == 'fetch my glasses from the bedroom'
    assert heard.result.query is not None
    assert heard.agreement == pytest.approx(2 / 3)
    assert heard.word_posterior == pytest.approx(0.7)
    assert heard.confidence == pytest.approx(2 / 3 * 0.7)


def test_without_rescoring_the_refusal_would_be_kept(parser):
    hearing = Hearing(('fetch my office from the wardrobe', 'fetch my glasses from the bedroom'))
    assert understand(hearing, parser.parse, depth=1).result.ok is False


def test_a_best_hypothesis_that_parses_is_kept_and_its_word_posteriors_set_the_confidence(
        parser):
    hearing = Hearing(('bring me the apple', 'bring me the apple please'),
                      (('bring', 0.4), ('me', 0.9), ('the', 0.3), ('apple', 1.0)))
    heard = understand(hearing, parser.parse)
    assert not heard.rescored and heard.agreement == 1.0
    assert heard.confidence == pytest.approx(0.65)


def test_hypotheses_that_disagree_about_the_object_lower_the_confidence(parser):
    hearing = Hearing(('bring me the apple', 'bring me the orange', 'bring me the banana',
                       'bring me the apple now'), (('apple', 1.0),))
    heard = understand(hearing, parser.parse)
    assert heard.agreement == 0.5 and heard.confidence == 0.5


def test_silence_is_understood_as_nothing_sure(parser):
    heard = understand(Hearing(()), parser.parse)
    assert heard.text == '' and heard.result is None and heard.confidence == 0.0


def test_recogniser_markers_are_cleaned_and_duplicates_dropped():
    assert clean_transcript('<s> go to(2) the [NOISE] kitchen <sil> </s>') == \
        'go to the kitchen'
    assert distinct(['go home', '<s> go home </s>', '', 'go to home', 'go'], depth=2) == \
        ('go home', 'go to home')
    assert word_posteriors([('<s>', 1.0), ('go', 1.0001), ('<sil>', 0.2), ('home', -0.1)]) == \
        (('go', 1.0), ('home', 0.0))


@settings(max_examples=150, deadline=None)
@given(strategies.lists(strategies.text(max_size=40), max_size=12),
       strategies.lists(strategies.tuples(strategies.text(max_size=10),
                                          strategies.floats(allow_nan=False)), max_size=8))
def test_any_hearing_gives_a_confidence_between_0_and_1(parser, alternatives, words):
    hearing = Hearing(distinct(alternatives), word_posteriors(words))
    heard = understand(hearing, parser.parse)
    assert 0.0 <= heard.confidence <= 1.0
    assert heard.text in hearing.alternatives or heard.text == ''


def test_a_heard_yes_stays_a_yes_and_its_kinds_agree(parser):
    hearing = Hearing(('yes', 'yes the', 'yes in the kitchen', 'yeah'), (('yes', 0.9),))
    heard = understand(hearing, parser.parse)
    assert heard.text == 'yes' and not heard.rescored
    assert heard.agreement == 0.5  # yes, yeah; not 'yes the' nor the request
    no = understand(Hearing(('no', 'nope', 'no thanks', 'go'), (('no', 1.0),)), parser.parse)
    assert no.text == 'no' and no.confidence == 0.75
