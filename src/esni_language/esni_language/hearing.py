"""
What was heard, and what it most likely means: n-best rescoring and a confidence (no rclpy).

The recogniser's best transcript is often one word off, and the word it gets wrong is
usually the one that matters ("fetch my closet" for "fetch my glasses"). Its n-best list
mostly holds the right words a little lower. :func:`understand` therefore parses the n-best
hypotheses and takes the best-ranked one that the parser understands, and it says how sure
that choice is:

- **agreement**: the share of the n-best hypotheses that mean the same (the same query and
  arguments) as the chosen one; a hypothesis list that hesitates between two objects gives
  about one half;
- **word posterior**: the mean posterior probability of the recogniser's best words
  (pocketsphinx's word confidence): low when much of the utterance was guessed.

The confidence is their product. A commander asks back below its threshold. Chosen on the
development speech set (``bench/speech_bench.py --sweep``): with at most 2 wrong actions
per 100 commands, this product let the commander act on more right commands without asking
than the agreement alone, the lowest posterior of the thing and place words, or the lower
of those two.
"""

from dataclasses import dataclass
import re
from typing import Callable, Iterable, Optional

from esni_language.answers import pure_answer
from esni_language.parser import ParseResult

DEPTH = 10  # n-best hypotheses parsed
CONFIRM_BELOW = 0.55  # a query heard with less confidence is asked back (commander default)


@dataclass(frozen=True)
class Hearing:
    """
    The recogniser's answer for one utterance.

    :param alternatives: distinct n-best transcripts, best first; empty for silence.
    :param words: the best transcript's words with their posterior probabilities (0 to 1).
    """

    alternatives: tuple[str, ...]
    words: tuple[tuple[str, float], ...] = ()

    @property
    def text(self) -> str:
        """Return the recogniser's best transcript ('' for silence)."""
        return self.alternatives[0] if self.alternatives else ''


@dataclass(frozen=True)
class Understanding:
    """
    The transcript chosen from a hearing, its parse and how sure the choice is.

    :param agreement: share of the parsed hypotheses meaning the same as the chosen one.
    :param word_posterior: mean posterior of the recogniser's best words (1 without any).
    """

    text: str
    result: Optional[ParseResult]
    agreement: float
    word_posterior: float
    rescored: bool

    @property
    def confidence(self) -> float:
        """Return how sure the hearing is of the meaning, 0 to 1."""
        return self.agreement * self.word_posterior


def clean_transcript(text: str) -> str:
    """Return a recogniser transcript without its markers (``<sil>``, ``[noise]``, ``(2)``)."""
    text = re.sub(r'<[^>]*>|\[[^\]]*\]|\(\d+\)', ' ', text.lower())
    return ' '.join(text.split())


def distinct(transcripts: Iterable[str], depth: int = DEPTH) -> tuple[str, ...]:
    """Return the first ``depth`` distinct non-empty cleaned transcripts, in order."""
    seen: list[str] = []
    for text in transcripts:
        text = clean_transcript(text)
        if text and text not in seen:
            seen.append(text)
            if len(seen) >= depth:
                break
    return tuple(seen)


def understand(hearing: Hearing, parse: Callable[[str], ParseResult],
               depth: int = DEPTH) -> Understanding:
    """
    Choose the hypothesis to act on and say how sure it is.

    The best-ranked hypothesis that the parser understands (a query, a statement or a
    cancel) or that is an answer (yes, no: :func:`esni_language.answers.pure_answer`) wins;
    if none does, the recogniser's best, with its refusal. An answer means its kind, so
    that "yes" and "yeah" agree, and a heard "yes" is never replaced by a lower "yes in the
    kitchen".

    :param parse: text -> ParseResult (``Parser.parse``).
    """
    hypotheses = hearing.alternatives[:depth]
    if not hypotheses:
        return Understanding('', None, 0.0, 0.0, False)
    results = [parse(text) for text in hypotheses]
    answers = [pure_answer(text) for text in hypotheses]
    meanings = [f'answer:{answer}' if answer else result.expect
                for answer, result in zip(answers, results)]
    chosen = next((index for index, (answer, result) in enumerate(zip(answers, results))
                   if answer or result.ok), 0)
    agreement = meanings.count(meanings[chosen]) / len(meanings)
    posteriors = [probability for _, probability in hearing.words]
    word_posterior = sum(posteriors) / len(posteriors) if posteriors else 1.0
    return Understanding(hypotheses[chosen], results[chosen], agreement, word_posterior,
                         chosen > 0)


def word_posteriors(segments: Iterable[tuple[str, float]]) -> tuple[tuple[str, float], ...]:
    """Return recogniser segments as ``(word, posterior)``, markers and fillers left out."""
    words = []
    for word, probability in segments:
        word = clean_transcript(word)
        if word:
            words.append((word, max(0.0, min(1.0, float(probability)))))
    return tuple(words)
