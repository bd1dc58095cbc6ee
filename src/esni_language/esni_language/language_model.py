"""
The speech recogniser's domain language: sentences, an n-gram model or a JSGF grammar.

Built from the knowledge base words (objects, places, categories and their synonyms) and the
command corpus (its training commands and its templates), never from a separate word list.
Files are generated on first use into a cache directory, named by a hash of their inputs, so
a changed knowledge base or corpus gives a new model and nothing is downloaded.

People say more words than the domain sentences hold ("I'd be ever so grateful"). A
recogniser that knows only the domain words hears each of those as the nearest domain word,
often a thing or a room ("stove", "table"), which the parser then acts on. The n-gram model
therefore also holds a **background vocabulary**: the most frequent words of pocketsphinx's
general English model, as unigrams that share a small part of the probability
(:data:`BACKGROUND_WORDS`, :data:`BACKGROUND_WEIGHT`). They are heard as themselves, and
the parser treats them as the words they are.
"""

import hashlib
import itertools
import math
import os
import pathlib
import re
import tempfile
from typing import Iterable, Optional, Union

from esni_core.knowledge import KnowledgeBase
from esni_language.corpus import Corpus
from esni_language.normalise import normalise
from pocketsphinx import get_model_path, NGramModel
from pocketsphinx.lm import ArpaBoLM

SLOT = re.compile(r'\{(object|place|category)\}')
BACKGROUND_WORDS = 5000   # most frequent general English words added as unigrams
BACKGROUND_WEIGHT = 0.05  # their share of the unigram probability
_WORD = re.compile(r"[a-z]+(?:'[a-z]+)?")


def default_cache_dir() -> pathlib.Path:
    """Return ``$ESNI_CACHE_DIR``, else ``$XDG_CACHE_HOME/esni``, else ``~/.cache/esni``."""
    if os.environ.get('ESNI_CACHE_DIR'):
        return pathlib.Path(os.environ['ESNI_CACHE_DIR'])
    base = os.environ.get('XDG_CACHE_HOME') or os.path.join(os.path.expanduser('~'), '.cache')
    return pathlib.Path(base) / 'esni'


def model_dir() -> pathlib.Path:
    """Return the directory of pocketsphinx's shipped en-US model."""
    return pathlib.Path(get_model_path()) / 'en-us'


# Pronunciations of knowledge-base words that the CMU dictionary lacks ("duvet", "wc").
OWN_PRONUNCIATIONS = pathlib.Path(__file__).resolve().parent / 'data' / 'pronunciations.dict'


def load_pronunciations(path: Union[str, pathlib.Path, None] = None) -> dict[str, list[str]]:
    """
    Return ``word -> [dictionary lines]``: the CMU dictionary shipped with pocketsphinx.

    With no ``path``, ESNI's own pronunciations (:data:`OWN_PRONUNCIATIONS`) are added to it.
    Alternative pronunciations (``word(2)``) are kept with their word.
    """
    paths = [pathlib.Path(path)] if path else [model_dir() / 'cmudict-en-us.dict',
                                               OWN_PRONUNCIATIONS]
    pronunciations: dict[str, list[str]] = {}
    for source in paths:
        with open(source, encoding='utf-8') as handle:
            for line in handle:
                head = line.split(' ', 1)[0]
                if head:
                    pronunciations.setdefault(head.split('(', 1)[0], []).append(
                        line.rstrip('\n'))
    return pronunciations


def slot_words(knowledge_base: KnowledgeBase) -> dict[str, list[str]]:
    """Return the words for each template slot, from the knowledge base."""
    def said(names: Iterable[str], synonyms) -> list[str]:
        words = []
        for name in names:
            for word in (name.replace('_', ' '), *synonyms(name)):
                word = normalise(word)
                if word and word not in words:
                    words.append(word)
        return words

    return {
        'object': said(knowledge_base.objects, lambda n: knowledge_base.objects[n].synonyms),
        'place': said(knowledge_base.sections, lambda n: knowledge_base.sections[n].synonyms),
        'category': said(knowledge_base.categories, lambda n: knowledge_base.categories[n]),
    }


def words_of(text: str) -> list[str]:
    """Return the words of ``text`` as the recogniser spells them (``can't`` kept whole)."""
    return _WORD.findall(normalise(text))


def corpus_sentences(corpus: Corpus, known: Optional[Iterable[str]] = None) -> list[str]:
    """Return each sentence of the training commands (refusals of unknown words excepted)."""
    known = set(known) if known is not None else None
    sentences = []
    for example in corpus.train:
        if example.kind == 'Refusal' and example.args != ('outside',):
            continue
        for sentence in re.split(r'[.!?;]', example.text):
            words = words_of(sentence)
            if words and (known is None or all(word in known for word in words)):
                sentences.append(' '.join(words))
    return sentences


def domain_sentences(knowledge_base: KnowledgeBase, corpus: Corpus,
                     known: Optional[Iterable[str]] = None) -> list[str]:
    """
    Return the sentences the domain model is estimated from.

    The corpus training commands (each sentence of each), and every template filled so that
    each slot word appears in it at least once (slots cycled together, not multiplied out).

    :param known: words the recogniser can pronounce; sentences with other words are left
        out (``wc`` is not in the CMU dictionary).
    """
    known = set(known) if known is not None else None
    sentences = corpus_sentences(corpus, known)

    def add(text: str) -> None:
        words = words_of(text)
        if words and (known is None or all(word in known for word in words)):
            sentences.append(' '.join(words))

    fills = slot_words(knowledge_base)
    for template in corpus.templates:
        slots = SLOT.findall(template)
        if not slots:
            add(template)
            continue
        if not all(fills[slot] for slot in slots):
            continue  # e.g. a knowledge base without categories
        count = max(len(fills[slot]) for slot in slots)
        cycles = [itertools.cycle(fills[slot][offset % len(fills[slot]):]
                                  + fills[slot][:offset % len(fills[slot])])
                  for offset, slot in enumerate(slots)]
        for _ in range(count):
            values = iter([next(cycle) for cycle in cycles])
            add(SLOT.sub(lambda _match: next(values), template))
    return sentences


def jsgf_grammar(knowledge_base: KnowledgeBase, corpus: Corpus,
                 known: Optional[Iterable[str]] = None) -> str:
    """Return a JSGF grammar: the templates with slot rules, and the training sentences."""
    known = set(known) if known is not None else None
    fills = slot_words(knowledge_base)

    def ok(text: str) -> bool:
        return known is None or all(word in known for word in text.split())

    rules = {slot: ' | '.join(word for word in words if ok(word))
             for slot, words in fills.items()}
    alternatives = []
    for template in corpus.templates:
        text = ' '.join(words_of(SLOT.sub(lambda m: f'SLOT{m.group(1)}', template)))
        if ok(re.sub(r'slot(object|place|category)', '', text)):
            alternatives.append(re.sub(r'slot(object|place|category)', r'<\1>', text))
    for sentence in corpus_sentences(corpus, known):
        if sentence not in alternatives:
            alternatives.append(sentence)
    body = '\n    | '.join(alternatives)
    return ('#JSGF V1.0;\ngrammar esni;\n'
            + ''.join(f'<{slot}> = {words};\n' for slot, words in rules.items() if words)
            + f'public <command> = {body};\n')


def background_vocabulary(pronunciations: dict[str, list[str]], count: int = BACKGROUND_WORDS
                          ) -> list[tuple[str, float]]:
    """
    Return the ``count`` most frequent words of the general English model, with log10 P.

    Only words of the pronunciation dictionary; ranked by the general model's unigram
    probability.
    """
    if count <= 0:
        return []
    general = NGramModel.readfile(str(model_dir() / 'en-us.lm.bin'))
    to_log10 = math.log10(1.0001)  # pocketsphinx's log base
    ranked = sorted(((general.prob([word]), word) for word in pronunciations
                     if _WORD.fullmatch(word)), reverse=True)
    return [(word, score * to_log10) for score, word in ranked[:count]]


def add_background(arpa: str, vocabulary: list[tuple[str, float]],
                   weight: float = BACKGROUND_WEIGHT) -> str:
    """
    Return an ARPA model with the words of ``vocabulary`` added as unigrams.

    The new words share ``weight`` of the unigram probability, in proportion to their
    general probability; the model's own unigrams keep ``1 - weight``. Words the model has
    already are left as they are.
    """
    lines = arpa.split('\n')
    start = lines.index('\\1-grams:') + 1
    end = next(index for index in range(start, len(lines)) if not lines[index].strip())
    own = {line.split()[1] for line in lines[start:end]}
    new = [(word, log) for word, log in vocabulary if word not in own]
    if not new:
        return arpa
    keep = math.log10(1.0 - weight)
    total = math.log10(sum(10 ** log for _, log in new))
    unigrams = []
    for line in lines[start:end]:
        fields = line.split()
        fields[0] = f'{float(fields[0]) + keep:.4f}'
        unigrams.append(' '.join(fields))
    unigrams += [f'{log - total + math.log10(weight):.4f} {word} 0.0000' for word, log in new]
    header = [re.sub(r'^ngram 1=\d+$', f'ngram 1={len(unigrams)}', line)
              for line in lines[:start]]
    return '\n'.join(header + unigrams + lines[end:])


def _digest(*parts: str) -> str:
    digest = hashlib.sha256()
    for part in parts:
        digest.update(part.encode('utf-8'))
        digest.update(b'\0')
    return digest.hexdigest()[:16]


def _write_atomically(path: pathlib.Path, text: str) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    handle, temporary = tempfile.mkstemp(dir=path.parent, prefix=path.name, suffix='.tmp')
    with os.fdopen(handle, 'w', encoding='utf-8') as stream:
        stream.write(text)
    os.replace(temporary, path)


def build_model_files(knowledge_base: KnowledgeBase, corpus: Corpus, mode: str = 'ngram',
                      cache_dir: Union[str, pathlib.Path, None] = None,
                      background: int = BACKGROUND_WORDS) -> dict[str, str]:
    """
    Generate (or reuse from the cache) the files a pocketsphinx decoder needs.

    :param mode: ``ngram`` (a trigram ARPA model of :func:`domain_sentences`, with the
        background vocabulary), ``jsgf`` (a grammar of the templates and commands) or
        ``default`` (pocketsphinx's general English model and full dictionary).
    :param background: words of the background vocabulary (ngram mode; 0: none).
    :returns: decoder settings: ``dict`` and one of ``lm`` or ``jsgf``.
    :raises ValueError: for an unknown mode.
    """
    if mode == 'default':
        return {'lm': str(model_dir() / 'en-us.lm.bin'),
                'dict': str(model_dir() / 'cmudict-en-us.dict')}
    if mode not in ('ngram', 'jsgf'):
        raise ValueError(f'unknown language model mode {mode!r}: use ngram, jsgf or default')
    pronunciations = load_pronunciations()
    sentences = domain_sentences(knowledge_base, corpus, pronunciations)
    if mode == 'ngram':
        text = '\n'.join(sentences) + '\n'
    else:
        text = jsgf_grammar(knowledge_base, corpus, pronunciations)
    directory = pathlib.Path(cache_dir) if cache_dir else default_cache_dir() / 'language'
    digest = _digest(mode, text, str(background), str(BACKGROUND_WEIGHT),
                     OWN_PRONUNCIATIONS.read_text(encoding='utf-8'))
    stem = directory / f'{mode}-{digest}'
    model = stem.with_suffix('.lm' if mode == 'ngram' else '.gram')
    dictionary = stem.with_suffix('.dict')
    if not (model.exists() and dictionary.exists()):
        if mode == 'jsgf':
            sentences = sentences + [word for words in slot_words(knowledge_base).values()
                                     for word in words]
        vocabulary = background_vocabulary(pronunciations, background) \
            if mode == 'ngram' else []
        words = sorted({word for sentence in sentences for word in sentence.split()
                        if word in pronunciations} | {word for word, _ in vocabulary})
        _write_atomically(dictionary, '\n'.join(line for word in words
                                                for line in pronunciations[word]) + '\n')
        if mode == 'ngram':
            arpa = ArpaBoLM(text=text, add_start=True)
            arpa.compute()
            lines = []

            class _Sink:
                def write(self, chunk: str) -> None:
                    lines.append(chunk)

            arpa.write(_Sink())
            _write_atomically(model, add_background(''.join(lines), vocabulary,
                                                    BACKGROUND_WEIGHT))
        else:
            _write_atomically(model, text)
    key = 'lm' if mode == 'ngram' else 'jsgf'
    return {key: str(model), 'dict': str(dictionary)}
