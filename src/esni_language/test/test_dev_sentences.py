"""
Development sentences in users' own words (data/dev_sentences.yaml) and the rules they led to.

Nothing trains on dev_sentences.yaml; the blind set (esni_eval) was never read to write or fix
them. Accuracy reached when they were written and fixed (2026-12-17): 98/110 typed, 96/110 as
transcripts (first 88: 60/88 typed and as transcripts before the fixes, 80/88 and 78/88 after
the first fixes; the 12 of the second batch: 4/12 before its fixes, 9/12 after; the 10 of
the third: 0/10 before, 8/10 after; then a rule found on other sentences, "me" after the last
room, made one more right; the 68 of the fourth: 54/68 typed and as transcripts before its
fixes, 63/68 both ways after the first rules, 68/68 with knowledge-base synonyms and numbers
typed as digits (the old 110: 105/110 both ways); the 37 of the fifth: 33/37 both ways
before its fixes, 35/37 after; then statements of going somewhere, "yourself" and nothing
to carry but furniture the user is at: 211/215 both ways; then rules found on other
sentences: 213/215; the 44 of the sixth: 35/44 both ways before its fixes, 41/44 after
the first, 43/44 after the second; then rules found on other sentences: 257/259); the test
fails below that.
"""

import pathlib

from esni_language.corpus import parse_expectation
from esni_language.normalise import as_transcript
from esni_language.parser import parse
import pytest
import yaml

DEV = yaml.safe_load((pathlib.Path(__file__).parent / 'data' / 'dev_sentences.yaml')
                     .read_text())['dev']
REACHED = {'typed': 257, 'transcript': 257}  # of 259


def test_the_dev_sentences_are_well_formed():
    assert len(DEV) == 259
    for example in DEV:
        assert set(example) == {'text', 'expect'}, example
        parse_expectation(example['expect'])


@pytest.mark.parametrize('form', ['typed', 'transcript'])
def test_dev_sentences_accuracy(form):
    right, wrong = 0, []
    for example in DEV:
        text = example['text'] if form == 'typed' else as_transcript(example['text'])
        got = parse(text).expect
        if got == example['expect']:
            right += 1
        else:
            wrong.append(f'{text!r}: {got}, want {example["expect"]}')
    assert right >= REACHED[form], f'{right}/{len(DEV)} {form}; wrong:\n' + '\n'.join(wrong)


@pytest.mark.parametrize('text', [
    'forget about it', "don't bother", "no, don't do that", "I've changed my mind",
    'no need, thank you', 'scratch that', 'oh leave it', "don't worry about it",
    "it doesn't matter", 'ignore that', 'that is enough', "no, please don't",
    'forget what I said', "I don't need it any more"])
def test_cancel_phrases(text):
    assert parse(text).expect == 'Cancel'
    assert parse(as_transcript(text)).expect == 'Cancel'


def test_a_cancel_phrase_with_an_object_is_a_request():
    assert parse('leave it in the kitchen, bring me the apple').query is not None


@pytest.mark.parametrize('text, expect', [
    # "I am <adverb> in the X" is still a statement
    ("I'm out on the balcony", 'Statement[balcony]'),
    ('I am just in the kitchen', 'Statement[kitchen]'),
    # "I am <words> in the X", and furniture that stands in one room, are statements
    ("I'm having a rest in the bedroom", 'Statement[bedroom]'),
    ("I'm on the sofa", 'Statement[living_room]'),
    ("I'm at the desk, bring me my glasses", 'Bring[glasses, studio]'),
    ("I'm by the armchair, bring me my glasses", 'Bring[glasses, user]'),  # 3 rooms
    # a word after a subject is a verb, never a misspelt name ("wander" is no "washer")
    ('could you wander over to the kitchen', 'Navigate[kitchen]'),
    ('can you brng me the cup', 'Bring[cup, user]'),
    # a sentence that only corrects keeps the request it corrects
    ('Bring me the cup. Oh no, sorry, I meant the book.', 'Bring[book, user]'),
    ('Take the towel to the kitchen. No wait, the bedroom.', 'Bring[towel, bedroom]'),
    ('Go to the kitchen. No, go to the studio.', 'Navigate[studio]'),
    # "it" / "them" takes the thing of an earlier sentence, whatever that one asked
    ("Where's my phone? Bring it here.", 'Bring[phone, user]'),
    ("I can't reach my keys. Could you bring them over?", 'Bring[keys, user]'),
    # not having is no negation: "I haven't got my glasses" asks for them
    ("I haven't got my keys, could you bring them", 'Bring[keys, user]'),
    ("I don't have my pills", 'Bring[medicine, user]'),
    ("I don't want the orange, I want an apple", 'Bring[apple, user]'),
    # "me" or "here" after the last room: the thing comes to the user ("for me" is a favour)
    ('Go to the kitchen and fetch me an apple', 'Bring[apple, user]'),
    ('I left my keys in the bedroom. Could you bring them to me?', 'Bring[keys, user]'),
    ('bring me the book to the studio', 'Bring[book, studio]'),
    ('take the towel to the bathroom for me', 'Bring[towel, bathroom]'),
    # "they're in the bedroom": where the thing is, not where it should go
    ("I need my glasses, they're in the bedroom", 'Bring[glasses, user]'),
])
def test_rules(text, expect):
    assert parse(text).expect == expect


@pytest.mark.parametrize('text, expect', [
    # "they're in the bedroom" as a sentence of its own says where the thing is
    ("I need my glasses, they're in the bedroom", 'Bring[glasses, user]'),
    ("I'd like my book. It's in the studio.", 'Bring[book, user]'),
    ("Can you bring me my glasses? They're on the desk in the study.", 'Bring[glasses, user]'),
    # not knowing, not seeing, not minding and a polite "if not" take nothing back
    ("I don't know where I left the remote", 'Find[remote]'),
    ("I don't see my keys anywhere", 'Find[keys]'),
    ("I wouldn't mind the newspaper", 'Bring[newspaper, user]'),
    ("if it's not too much bother, bring me a banana", 'Bring[banana, user]'),
    # the verb says what is asked, whatever the politeness before it
    ('would you be able to find my phone', 'Find[phone]'),
    ('can you check whether the book is in the studio', 'Find[book]'),
    ('any chance of an apple', 'Bring[apple, user]'),
    # a name said as a verb names nothing; a plain word is no typo of another
    ('please water the plants', 'Refusal[outside]'),
    ('could you phone the doctor', 'Refusal[outside]'),
    ('could you make me a sandwich', 'Refusal[outside]'),
    # a thing as the verb's object, then where it goes: carrying it, not a trip
    ('move the sofa into the kitchen', 'Refusal[immovable]'),
    ('where did I leave the remote', 'Find[remote]'),
    # the user says where they go
    ("I've gone into the kitchen", 'Statement[kitchen]'),
    ("I'm off to bed, could you bring my glasses", 'Bring[glasses, bedroom]'),
    ("I'm going to the lounge, bring me my book", 'Bring[book, living_room]'),
    # "yourself": the robot goes; nothing to carry but furniture the user is at: refused
    ('take yourself off to the kitchen', 'Navigate[kitchen]'),
    # a request to carry that names only where to go is a trip; "it" or "something" asks what
    ('Would you pop through to the kitchen', 'Navigate[kitchen]'),
    ('bring it to the kitchen', 'Refusal[missing]'),
    ('bring something to the kitchen', 'Refusal[missing]'),
    # "I left it in the kitchen" says where the thing is, not where it goes
    ('Could you get my phone, I left it in the kitchen', 'Bring[phone, user]'),
    ('I put my keys in the kitchen, can you get them', 'Bring[keys, user]'),
    ('put my keys in the kitchen', 'Bring[keys, kitchen]'),
    # "I'll sit in the lounge": where the user will be
    ("I think I'll sit in the lounge for a while", 'Statement[living_room]'),
    ("I'll wait in the kitchen, bring me the apple", 'Bring[apple, kitchen]'),
    # what a cancel's negation covers is dropped with it
    ("don't bother with the apple", 'Cancel'),
    # beside a statement, asides and a clause telling not to ask for nothing
    ("Hello love, just letting you know I'm in the kitchen", 'Statement[kitchen]'),
    ("I'm in the bathroom, please don't come in", 'Statement[bathroom]'),
    # only "here", no thing and no "me": the robot comes
    ('Get over here', 'Navigate[user]'),
    ('bring it here', 'Refusal[missing]'),
    # what the user would like to do is no request ("I'd like to read it")
    ("Where's the newspaper? I'd like to read it.", 'Find[newspaper]'),
    # "come and find me" is the robot coming to the user; "along" is a preposition
    ("Can you come and find me? I'm in the lounge", 'Navigate[living_room]'),
    ('find me my book', 'Find[book]'),
    ('Pop along to the bathroom, would you', 'Navigate[bathroom]'),
    ("Thank you, that's all", 'Cancel'),
    # an unknown thing in a list with a known one is not left out
    ('Would you bring me my cardigan and my glasses', 'Refusal[unknown_word]'),
    ('find my keys or my wallet', 'Refusal[unknown_word]'),
    ('bring me my glasses and scram', 'Bring[glasses, user]'),
    ('get me off the sofa', 'Refusal[outside]'),
    ('bring me something from the fridge', 'Refusal[missing]'),
    ('can you drive me to the shops', 'Refusal[unknown_word]'),
    ('bring the armchair closer', 'Refusal[immovable]'),  # "closer" is no "closet"
    # an unknown word is no evidence of a boundary; a pronoun ends a negation's scope
    ("No, I didn't ask for the remote, I want my glasses", 'Bring[glasses, user]'),
    ("don't fetch anything, just find the remote", 'Find[remote]'),
    ('never mind the apple, get me an orange', 'Bring[orange, user]'),
    # an unseen inflection of a command word is known
    ('would you mind finding my keys', 'Find[keys]'),
    # "find it and bring it" brings it
    ('can you find the remote and bring it here', 'Bring[remote, user]'),
    ('find my keys and then take them to the kitchen', 'Bring[keys, kitchen]'),
    # two things alone make no swap; each said twice does
    ('find the cup and the book', 'Refusal[ambiguous]'),
    ('where are my keys and my phone', 'Refusal[ambiguous]'),
    ('move the cup to where the book is and the book to where the cup was',
     'Swap[cup, book]'),
    # a command verb that cannot attach to the word before it opens a sentence
    ("I'm not feeling well, bring me my pills", 'Bring[medicine, user]'),
    ("Where's my phone? Bring it here.", 'Bring[phone, user]'),
    # "I meant", "don't forget", "it" after a negation, "I'm not in the kitchen"
    ("I didn't mean the book, I meant the newspaper", 'Bring[newspaper, user]'),
    ("Don't take the cup to the kitchen, take it to the lounge", 'Bring[cup, living_room]'),
    ("I'm not in the kitchen, I'm in the lounge", 'Statement[living_room]'),
    ("I'm not in the kitchen, bring me a cup", 'Bring[cup, user]'),
    # an unknown word after a bare "to" elsewhere is a verb; "next to my X" is where it is
    ('Sorry to bother you, but could you get my book', 'Bring[book, user]'),
    ("Could you fetch my glasses, they're next to my crossword", 'Bring[glasses, user]'),
    ('take the cup to the garage', 'Refusal[unknown_word]'),
    ('what have I done with my glasses', 'Find[glasses]'),
    # where the user is, with other words around it
    ("I'll be in the study for a bit", 'Statement[studio]'),
    ("I've come back through to the kitchen", 'Statement[kitchen]'),
    ("I've just sat down on the sofa", 'Statement[living_room]'),
    ("I'm in the kitchen now, dear", 'Statement[kitchen]'),
    ("I'm having a nap, so I'm in the bedroom", 'Statement[bedroom]'),
    # what a user who says where they are is doing names nothing asked for, unless sought
    ("We're all in the lounge watching telly", 'Statement[living_room]'),
    ("I'm reading my book, so I'm in the study", 'Statement[studio]'),
    ("I'm in the study reading my book, could you bring me my glasses",
     'Bring[glasses, studio]'),
    ("I'm in the kitchen looking for my keys", 'Find[keys]'),
    ("I'm in the kitchen, bring me the apple", 'Bring[apple, kitchen]'),
    ("Just so you know, I'm on the balcony if you want me", 'Statement[balcony]'),
    ("I'm in the lounge if you want me to bring the book", 'Bring[book, living_room]'),
    # "why don't you": a suggestion, no negation
    ("Why don't you take the cup to the kitchen", 'Bring[cup, kitchen]'),
    ("Don't take the cup to the kitchen, take it to the lounge", 'Bring[cup, living_room]'),
    # another language: no command word, only unknown ones, is an unknown word, not "outside"
    ('¿me traes un plátano?', 'Refusal[unknown_word]'),
    ('sing me a song', 'Refusal[outside]'),
    # a word after a subject and its auxiliaries is a verb ("bend" is no "bed")
    ("I can't bend down, could you bring me my book", 'Bring[book, user]'),
    ("I'm resting in the bedroom, dear", 'Statement[bedroom]'),  # "resting" is no "reading"
    ("I've nipped out onto the balcony for some air", 'Statement[balcony]'),
    # a word between an article and a noun is no verb ("my walking frame")
    ('could you find my walking stick', 'Refusal[unknown_word]'),
    # coming back after another request ends that one's trip; "and then" splits, typed or not
    ('Take the towel to the bathroom, please, and then come back here',
     'Bring[towel, bathroom]'),
    ('take the cup to the kitchen and then come straight back to me', 'Bring[cup, kitchen]'),
    ('come back here', 'Navigate[user]'),
    # told not to, and nothing else asked: drop it
    ("Don't go to the kitchen", 'Cancel'),
    ("don't take the cup to the kitchen", 'Cancel'),
    ('no, not the bathroom', 'Refusal[missing]'),
])
def test_rules_typed_and_heard(text, expect):
    assert parse(text).expect == expect
    assert parse(as_transcript(text)).expect == expect


@pytest.mark.parametrize('text, expect', [
    ('take the cup to the room where I cook', 'Bring[cup, kitchen]'),
    ('go to the room where I sleep', 'Navigate[bedroom]'),
])
def test_rooms_by_description_stay_one_phrase(text, expect):
    assert parse(text).expect == expect
    assert parse(as_transcript(text)).expect == expect


@pytest.mark.parametrize('text, expect', [
    ('bring me the telly remote', 'Bring[remote, user]'),
    ('get me a glass of water', 'Bring[water_bottle, user]'),
    # things by what they are for, rooms by other names
    ('could you get me something to read with', 'Bring[glasses, user]'),
    ('bring me the thing I watch tv with', 'Bring[remote, user]'),
    ('where is the thing for the tv', 'Find[remote]'),
    ('bring me something to drink out of', 'Bring[cup, user]'),
    ('I need something to keep me warm', 'Bring[blanket, user]'),
    ('take the towel to the spare room', 'Bring[towel, bedroom]'),
    ('I have a headache', 'Bring[medicine, user]'),
])
def test_synonyms(text, expect):
    assert parse(text).expect == expect
