"""Normalisation, tokenising, tagging and the knowledge-base lexicon."""

from esni_core.knowledge import load_knowledge_base, parse_knowledge_base
from esni_language import tokens
from esni_language.lexicon import find_typos, Lexicon, typo_threshold
from esni_language.normalise import normalise
import pytest

KB = load_knowledge_base()


@pytest.mark.parametrize('text, expected', [
    ('Bring ME the   Banana', 'bring me the banana'),
    ('living-room', 'living room'),
    ('living_room', 'living room'),
    ('  tabs\tand\nnewlines\r\n ', 'tabs and newlines'),
    ('caf\u00e9 na\u00efve', 'cafe naive'),
    ('I can\u2019t find it', "i can't find it"),
    ('bell\x07 and\x00 nul', 'bell and nul'),
    ('\u4f60\u597d robot \U0001f600', 'robot'),
    ('', ''),
    (None, ''),
])
def test_normalise(text, expected):
    assert normalise(text) == expected


def test_sentences_and_treebank_words():
    text = normalise("Hey, where is my computer? I can't find it. I dont know; stop!")
    sentences = tokens.split_sentences(text)
    assert sentences == ['hey, where is my computer', "i can't find it", 'i dont know', 'stop']
    assert tokens.tokenize(sentences[1]) == ['i', 'ca', "n't", 'find', 'it']
    assert tokens.tokenize(sentences[2]) == ['i', 'do', "n't", 'know']
    assert tokens.tokenize("i'm in the bedroom") == ['i', "'m", 'in', 'the', 'bedroom']


def test_tagger_learns_corpus_words_and_backs_off_to_closed_classes():
    tagger = tokens.Tagger([['please', 'fetch', 'the', 'cup']], unknown=['fecth'])
    tagged = dict(tagger.tag(['fetch', 'the', 'zorp', 'me', 'not', 'to', 'fecth']))
    assert tagged == {'fetch': tokens.KNOWN, 'the': tokens.DET, 'zorp': tokens.UNKNOWN,
                      'me': tokens.USER, 'not': tokens.NEG, 'to': tokens.PREP,
                      'fecth': tokens.UNKNOWN}
    assert 'fetch' in tagger.known_words and 'zorp' not in tagger.known_words


def test_stems():
    assert tokens.stem('bringing') == tokens.stem('brings') == 'bring'


def _match(lexicon, text, known=('bring', 'me', 'go', 'to', 'where', 'is')):
    tagger = tokens.Tagger([list(known)])
    words = lexicon.split_compounds(tokens.tokenize(normalise(text)))
    return lexicon.match(tagger.tag(words))[1]


@pytest.mark.parametrize('text, names', [
    ('bring me the tv remote', ['remote']),             # longest phrase first (not tv)
    ('go to the living room', ['living_room']),
    ('go to the living-room', ['living_room']),
    ('go to the livingroom', ['living_room']),          # run-together phrase
    ('bring me the bananas', ['banana']),               # plural
    ('bring me the tooth brushes', ['toothbrush']),     # plural inside a phrase
    ('bring me my glasses', ['glasses']),                # a name ending in s stays
    ('bring me something to drink', ['drink']),          # category phrase
    ('bring me a banan in the bedrom', ['banana', 'bedroom']),  # typos
    ('bring the tothbrsh', ['toothbrush']),
    ('go to the washroom', ['bathroom']),                # synonyms
    ('where is my laptop', ['computer']),
    ('bring me the cap', []),                            # 3 letters: never guessed
    ('change the channel', []),                          # 2 edits, other first letter
    ('could you wander over', []),                       # after a subject: a verb
    ('could you make me one', []),                       # other first letter: no "take"
    ('any chance of it', []),                            # 6 letters: one edit only
    ('would you be able to', []),                        # not "table"
    ('move it closer', []),                              # an inflection: not "closet"
    ('the thing i brush my teeth with', ['toothbrush']),  # a possessive inside a phrase
    ('something to keep me warm', ['blanket']),
    ('hand me the towel', ['towel']),                    # one word inside at most
    ('i bannana', []),
    ('the bannana', ['banana']),
])
def test_lexicon_matches(text, names):
    mentions = _match(Lexicon(KB), text)
    assert [mention.name for mention in mentions] == names


def test_typo_threshold_grows_with_length():
    assert [typo_threshold('x' * n) for n in (2, 3, 4, 5, 6, 9, 10, 14)] == \
        [0, 0, 1, 1, 1, 2, 3, 3]


def test_corrected_mentions_say_what_was_heard():
    mention = _match(Lexicon(KB), 'bring the bananna')[0]
    assert (mention.name, mention.words, mention.corrected) == ('banana', 'bananna', True)


def test_closest_names_for_unknown_words():
    lexicon = Lexicon(KB)
    assert lexicon.closest('bedrooom', ['section'])[0] == 'bedroom'
    assert lexicon.closest('bananas', ['object'])[0] == 'banana'
    assert len(lexicon.closest('xylophone', ['object', 'category'])) == 3


def test_find_typos_spares_inflections_and_vocabulary():
    counts = {'bring': 9, 'brng': 1, 'looked': 1, 'look': 5, 'banan': 1, 'apples': 1}
    assert find_typos(counts, {'banana', 'apple'}) == {'brng', 'banan'}


def test_the_words_come_from_the_knowledge_base_only():
    data = {'sections': {'kitchen': {'letter': 'K', 'synonyms': ['galley']},
                         'cellar': {'letter': 'C'}},
            'objects': {'wine': {'sections': {'cellar': 1.0}, 'movable': True,
                                 'synonyms': ['bottle of red']}}}
    lexicon = Lexicon(parse_knowledge_base(data))
    assert [m.name for m in _match(lexicon, 'bring the bottle of red to the galley')] == \
        ['wine', 'kitchen']
    assert _match(lexicon, 'bring me a banana') == []
