"""
Speech: synthesised commands (espeak-ng) through pocketsphinx and the domain model.

espeak-ng is required (``apt-get install -y espeak-ng``; ``./esni test`` installs it): these
tests fail, not skip, without it, so a green run always includes speech.
"""

import pathlib
import sys
import wave

from esni_core.knowledge import load_knowledge_base, parse_knowledge_base
from esni_interfaces.msg import Utterance
from esni_language import language_model
from esni_language.corpus import load_corpus, PAPER_COMMANDS
from esni_language.hearing import CONFIRM_BELOW, understand
from esni_language.parser import Parser
from esni_language.plans import make_plan
from esni_language.speech_synth import espeak_path, synthesise
from esni_language.transcribe import (read_wav, resample, SAMPLE_RATE, StreamTranscriber,
                                      to_pcm16, Transcriber)
from esni_ros.qos import AUDIO, EVENTS
from esni_ros.testing import ClientNode, NodeProcess, wait_for
import numpy as np
import pytest
from std_msgs.msg import String, UInt8MultiArray

# Commands that share no sentence with the language model's training text (a test checks),
# so that the recogniser is tried on words in an order it has not seen whole. Measured on
# this machine (espeak-ng 1.51, pocketsphinx 5.1.1, ngram model, 10-best rescoring): see the
# floor's comment below.
COMMANDS_SPOKEN = [
    'could i have a banana in here please', 'could you fetch my glasses from the bedroom please',
    'i would like the remote brought to the living room', 'where did i put my phone',
    'please take the towel into the bathroom', 'head over to the balcony',
    'can you look for my keys', 'would you carry the book to the studio',
    'go to the kitchen and wait there', 'swap the cup and the plate please',
    'i am sitting in the bedroom', 'fetch me an apple would you',
    'find the newspaper for me', 'my medicine is needed in the bedroom',
    'please stop now', 'take my computer to the studio please',
    'could you come over here', 'bring the water bottle to the kitchen',
    'where have my glasses gone', 'sing me a little song',
]
# 17 of the 20 commands give the parse of their text (85 %, espeak-ng's en-us voice); the
# floor leaves room for other espeak-ng versions.
SPEECH_FLOOR = 0.75
# The voices of the speech benchmark (bench/speech_bench.py), as espeak-ng names them.
VOICES = ('en-us', 'en-us+f3', 'en-gb', 'en-us+m3')
TIMEOUT = 60.0


@pytest.fixture(scope='module')
def espeak():
    try:
        return espeak_path()
    except RuntimeError as error:
        pytest.fail(f'{error}. The speech tests need it to synthesise commands.')


@pytest.fixture(scope='module')
def wavs(espeak, tmp_path_factory):
    directory = tmp_path_factory.mktemp('speech')
    return [synthesise(text, directory / f'{number}.wav', seed=number)
            for number, text in enumerate(COMMANDS_SPOKEN)]


@pytest.fixture(scope='module')
def cache(tmp_path_factory):
    return tmp_path_factory.mktemp('lm-cache')


@pytest.fixture(scope='module')
def transcriber(cache):
    return Transcriber(load_knowledge_base(), 'ngram', cache)


@pytest.fixture(scope='module')
def parser():
    return Parser()


def test_synthesised_wavs_are_16_khz_mono_with_a_noise_floor(wavs):
    with wave.open(str(wavs[0])) as stream:
        assert (stream.getframerate(), stream.getnchannels(), stream.getsampwidth()) == \
            (SAMPLE_RATE, 1, 2)
    samples, _ = read_wav(wavs[0])
    lead = samples[:int(0.2 * SAMPLE_RATE)]
    assert 0 < np.sqrt(np.mean(lead ** 2)) < 0.05 * np.sqrt(np.mean(samples ** 2))


def test_the_spoken_commands_are_not_in_the_language_models_training_text():
    trained = set(language_model.domain_sentences(load_knowledge_base(), load_corpus()))
    assert not [text for text in COMMANDS_SPOKEN if ' '.join(language_model.words_of(text))
                in trained]


def test_intent_accuracy_on_synthesised_speech(wavs, transcriber, parser):
    assert len(wavs) >= 20
    results = [(text, understand(transcriber.hear_wav(path), parser.parse).text)
               for text, path in zip(COMMANDS_SPOKEN, wavs)]
    wrong = [(text, heard) for text, heard in results
             if parser.parse(heard).expect != parser.parse(text).expect]
    accuracy = 1 - len(wrong) / len(results)
    assert accuracy >= SPEECH_FLOOR, f'intent accuracy {accuracy:.0%}; wrong: {wrong}'


# Of the paper's five commands in the four voices, 17 of 20 end in the right plan (en-us and
# en-us+m3 5/5, en-gb 4/5, en-us+f3 3/5): "I am at bedroom" is misheard in two voices and
# "computer" in one. None of the three would be acted on: one is refused, two are asked.
PAPER_RIGHT_FLOOR = 17


def test_the_papers_five_commands_spoken_in_each_voice_end_in_the_right_plan_or_a_question(
        espeak, tmp_path, transcriber, parser):
    right, wrong = [], []
    for voice in VOICES:
        for number, text in enumerate(PAPER_COMMANDS):
            path = synthesise(text, tmp_path / f'{voice}-{number}.wav', seed=number, voice=voice)
            heard = understand(transcriber.hear_wav(path), parser.parse)
            query = heard.result.query if heard.result is not None else None
            want = make_plan(text, parser.parse(text).query, parser.knowledge_base)
            if query is not None and \
                    make_plan(heard.text, query, parser.knowledge_base).steps == want.steps:
                right.append((voice, text))
            elif query is not None and heard.confidence >= CONFIRM_BELOW:
                wrong.append((voice, text, heard.text, heard.confidence))
    assert not wrong, f'acted on a wrong plan without asking: {wrong}'
    assert len(right) >= PAPER_RIGHT_FLOOR, right


def test_a_hearing_has_ranked_alternatives_and_word_posteriors(wavs, transcriber):
    hearing = transcriber.hear_wav(wavs[1])
    assert 1 < len(hearing.alternatives) <= 10
    assert len(set(hearing.alternatives)) == len(hearing.alternatives)
    assert hearing.text == transcriber.transcribe_wav(wavs[1])
    assert [word for word, _ in hearing.words] == hearing.text.split()
    assert all(0.0 <= probability <= 1.0 for _, probability in hearing.words)
    assert any(probability < 0.999 for _, probability in hearing.words)  # not all sure


def test_the_language_model_is_generated_once_into_the_cache(cache, transcriber):
    files = transcriber.files
    assert set(files) == {'lm', 'dict'}
    assert all(pathlib.Path(path).parent == pathlib.Path(cache) for path in files.values())
    stamp = pathlib.Path(files['lm']).stat().st_mtime_ns
    again = language_model.build_model_files(load_knowledge_base(), load_corpus(), 'ngram',
                                             cache)
    assert again == files and pathlib.Path(files['lm']).stat().st_mtime_ns == stamp
    assert '\\data\\' in pathlib.Path(files['lm']).read_text()


def test_a_jsgf_grammar_can_be_used_instead(cache, wavs):
    jsgf = Transcriber(load_knowledge_base(), 'jsgf', cache)
    assert 'jsgf' in jsgf.files
    path = synthesise(PAPER_COMMANDS[1], cache / 'paper.wav')  # the grammar holds it
    assert jsgf.transcribe_wav(path) == 'can you come to my bedroom to serve me'


def test_domain_sentences_come_from_the_knowledge_base_and_templates():
    kb = parse_knowledge_base({
        'sections': {'kitchen': {'letter': 'K'}, 'cellar': {'letter': 'C'}},
        'objects': {'wine': {'sections': {'cellar': 1.0}, 'movable': True,
                             'synonyms': ['claret']}}})
    sentences = language_model.domain_sentences(kb, load_corpus())
    assert 'bring me the claret' in sentences and 'go to the cellar' in sentences
    assert not any('toothbrush' in sentence for sentence in sentences
                   if sentence.startswith('bring me the '))


def test_every_knowledge_base_word_has_a_pronunciation():
    pronunciations = language_model.load_pronunciations()
    words = {word for names in language_model.slot_words(load_knowledge_base()).values()
             for name in names for word in language_model.words_of(name)}
    missing = sorted(word for word in words if word not in pronunciations)
    assert not missing, f'add them to esni_language/data/pronunciations.dict: {missing}'
    assert 'duvet' in pronunciations and 'wc' in pronunciations  # not in the CMU dictionary
    # ... and ours use the acoustic model's phones (no stress marks), or pocketsphinx drops them
    phones = {phone for lines in language_model.load_pronunciations(
        language_model.model_dir() / 'cmudict-en-us.dict').values()
        for line in lines for phone in line.split()[1:]}
    own = language_model.load_pronunciations(language_model.OWN_PRONUNCIATIONS)
    assert {phone for lines in own.values() for line in lines
            for phone in line.split()[1:]} <= phones


def test_the_background_vocabulary_takes_a_share_of_the_unigram_probability():
    from pocketsphinx.lm import ArpaBoLM
    arpa = ArpaBoLM(text='go to the kitchen\nbring me the apple\n', add_start=True)
    arpa.compute()
    chunks = []
    arpa.write(type('Sink', (), {'write': lambda self, chunk: chunks.append(chunk)})())
    vocabulary = [('grateful', -4.0), ('the', -1.4), ('dear', -4.3)]

    def unigrams(text: str) -> dict[str, float]:
        lines = text.split('\\1-grams:\n')[1].split('\n\n')[0].splitlines()
        return {line.split()[1]: 10 ** float(line.split()[0]) for line in lines}

    before = unigrams(''.join(chunks))
    text = language_model.add_background(''.join(chunks), vocabulary, 0.05)
    after = unigrams(text)
    assert f'ngram 1={len(after)}' in text and set(after) == set(before) | {'grateful', 'dear'}
    assert after['grateful'] + after['dear'] == pytest.approx(0.05, abs=1e-3)
    assert after['grateful'] > after['dear']
    assert all(after[word] == pytest.approx(0.95 * before[word], rel=1e-3) for word in before)


def test_wav_formats_are_mixed_down_and_resampled(tmp_path, wavs, transcriber):
    samples, rate = read_wav(wavs[6])  # can you look for my keys
    stereo = resample(samples, rate, 22050)
    path = tmp_path / 'stereo.wav'
    with wave.open(str(path), 'wb') as stream:
        stream.setnchannels(2)
        stream.setsampwidth(2)
        stream.setframerate(22050)
        frames = np.frombuffer(to_pcm16(stereo), '<i2')
        stream.writeframes(np.repeat(frames, 2).astype('<i2').tobytes())
    mono, rate = read_wav(path)
    assert rate == 22050 and abs(mono.size - stereo.size) <= 1
    assert transcriber.transcribe_wav(path) == transcriber.transcribe_wav(wavs[6])


def test_resampling_keeps_the_frequency():
    seconds = np.arange(22050) / 22050
    tone = resample(np.sin(2 * np.pi * 440 * seconds), 22050, SAMPLE_RATE)
    assert tone.size == SAMPLE_RATE
    assert abs(int(np.argmax(np.abs(np.fft.rfft(tone)))) - 440) <= 1


def test_bad_files_raise_os_or_value_errors(tmp_path, transcriber):
    with pytest.raises(OSError):
        transcriber.transcribe_wav(tmp_path / 'missing.wav')
    (tmp_path / 'text.wav').write_text('not audio')
    with pytest.raises(ValueError, match='not a PCM WAV'):
        transcriber.transcribe_wav(tmp_path / 'text.wav')


def test_silence_is_no_words(tmp_path, transcriber):
    path = tmp_path / 'silence.wav'
    noise = np.random.default_rng(1).normal(0, 0.001, SAMPLE_RATE)
    with wave.open(str(path), 'wb') as stream:
        stream.setnchannels(1)
        stream.setsampwidth(2)
        stream.setframerate(SAMPLE_RATE)
        stream.writeframes(to_pcm16(noise))
    assert transcriber.transcribe_wav(path) in ('', 'stop')  # at most one short word


@pytest.mark.parametrize('block', [640, 960, 3200])
def test_a_stream_that_stops_mid_speech_is_heard_at_close(wavs, transcriber, parser, block):
    samples, _ = read_wav(wavs[6])  # can you look for my keys
    audio = to_pcm16(samples[:int(0.75 * samples.size)])
    audio = audio[:len(audio) - len(audio) % 960]  # whole frames: nothing left pending
    listener = StreamTranscriber(transcriber)
    heard = []
    for start in range(0, len(audio), block):
        heard.extend(listener.feed(audio[start:start + block]))
    assert listener.in_speech
    heard.extend(listener.close())
    assert heard and not listener.in_speech
    assert 'look' in heard[-1].text or 'keys' in heard[-1].text, heard


def test_a_wav_header_without_a_rate_is_a_value_error(tmp_path, transcriber):
    path = tmp_path / 'zero.wav'
    path.write_bytes(b'RIFF' + (36).to_bytes(4, 'little') + b'WAVEfmt ' +
                     (16).to_bytes(4, 'little') + (1).to_bytes(2, 'little') +
                     (1).to_bytes(2, 'little') + (0).to_bytes(4, 'little') +
                     (0).to_bytes(4, 'little') + (2).to_bytes(2, 'little') +
                     (16).to_bytes(2, 'little') + b'data' + (0).to_bytes(4, 'little'))
    with pytest.raises(ValueError, match='positive rate'):
        transcriber.transcribe_wav(path)


def test_a_stream_is_cut_into_utterances(wavs, transcriber, parser):
    first, _ = read_wav(wavs[6])   # can you look for my keys
    second, _ = read_wav(wavs[7])  # would you carry the book to the studio
    pause = np.random.default_rng(2).normal(0, 0.002, SAMPLE_RATE)
    audio = to_pcm16(np.concatenate([first, pause, second, pause]))
    listener = StreamTranscriber(transcriber)
    heard = []
    for start in range(0, len(audio), 2000):
        heard.extend(listener.feed(audio[start:start + 2000]))
    heard.extend(listener.close())
    assert len(heard) == 2, heard
    assert parser.parse(heard[0].text).expect == 'Find[keys]'
    assert parser.parse(heard[1].text).expect == 'Bring[book, studio]'


def test_speech_node_publishes_what_it_hears_from_files_and_a_pcm_stream(wavs, cache):
    command = [sys.executable, '-m', 'esni_language.speech_node', '--ros-args', '-p',
               f'cache_dir:={cache}', '-p', 'stream.idle_timeout:=0.3']
    with NodeProcess(command) as process, ClientNode('speech_test_client') as client:
        node = client.node
        heard = []
        node.create_subscription(Utterance, 'esni/heard', heard.append, EVENTS)
        files = node.create_publisher(String, 'esni/audio_file', EVENTS)
        stream = node.create_publisher(UInt8MultiArray, 'esni/audio', AUDIO)

        def spin():
            client.spin()
            assert process.alive(), process.output()

        wait_for(lambda: files.get_subscription_count() > 0
                 and stream.get_subscription_count() > 0
                 and node.count_publishers('/esni/heard') > 0, TIMEOUT, spin,
                 'the speech node')
        files.publish(String(data=str(wavs[0].parent / 'missing.wav')))
        files.publish(String(data=str(wavs[6])))
        wait_for(lambda: heard, TIMEOUT, spin, 'an utterance on esni/heard')
        assert heard[0].text == COMMANDS_SPOKEN[6]
        assert heard[0].source == str(wavs[6])
        assert 0.0 <= heard[0].confidence <= 1.0 and heard[0].text in heard[0].alternatives
        wait_for(lambda: 'cannot transcribe' in process.output(), TIMEOUT, spin,
                 'the error line for the missing file')

        # The stream: an odd block is refused and dropped; then one utterance in 100 ms
        # blocks, and no more audio: the pause ends it.
        stream.publish(UInt8MultiArray(data=b'\x01\x02\x03'))
        wait_for(lambda: 'no whole number of 16-bit samples' in process.output(), TIMEOUT,
                 spin, 'the error line for the odd block')
        samples, _ = read_wav(wavs[7])  # would you carry the book to the studio
        audio = to_pcm16(samples)
        for start in range(0, len(audio), 3200):
            stream.publish(UInt8MultiArray(data=audio[start:start + 3200]))
        wait_for(lambda: len(heard) > 1, TIMEOUT, spin, 'the streamed utterance')
        assert heard[1].source.startswith('esni/audio')
        assert Parser().parse(heard[1].text).expect == 'Bring[book, studio]'
