"""
Speech: synthesised commands (espeak-ng) through pocketsphinx and the domain model.

espeak-ng is required (``apt-get install -y espeak-ng``; ``./esni test`` installs it): these
tests fail, not skip, without it, so a green run always includes speech.
"""

import pathlib
import sys
import wave

from esni_core.knowledge import load_knowledge_base, parse_knowledge_base
from esni_language import language_model
from esni_language.corpus import load_corpus
from esni_language.parser import Parser
from esni_language.speech_synth import espeak_path, synthesise
from esni_language.transcribe import (read_wav, resample, SAMPLE_RATE, StreamTranscriber,
                                      to_pcm16, Transcriber)
from esni_ros.qos import EVENTS
from esni_ros.testing import ClientNode, NodeProcess, wait_for
import numpy as np
import pytest
from std_msgs.msg import String

# Measured on this machine (espeak-ng 1.51, pocketsphinx 5.1.1, ngram model): 24 of 25
# commands give the same parse as their text (96 %), word error rate 7.5 %. The floor leaves
# room for other espeak-ng voices/versions.
SPEECH_FLOOR = 0.80
COMMANDS_SPOKEN = [
    'bring me a banana', 'I want a banana. I am at bedroom',
    'can you come to my bedroom to serve me', 'where is my computer',
    'can you swap my cloth and toothbrush', 'bring some fruit to the balcony',
    'go to the kitchen', 'please go to the living room', 'find my keys',
    'where are my glasses', 'bring my medicine to the bedroom', 'take the book to the studio',
    'come here', 'I am in the bathroom', 'swap the apple and the banana', 'fetch my phone',
    'bring me a cup of water', 'navigate to the balcony', 'look for the remote', 'stop',
    'bring the towel to the bathroom', 'where is the newspaper', 'go to the study',
    'I need my pills', 'tell me a joke',
]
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


def test_intent_accuracy_on_synthesised_speech(wavs, transcriber, parser):
    assert len(wavs) >= 20
    results = [(text, transcriber.transcribe_wav(path))
               for text, path in zip(COMMANDS_SPOKEN, wavs)]
    wrong = [(text, heard) for text, heard in results
             if parser.parse(heard).expect != parser.parse(text).expect]
    accuracy = 1 - len(wrong) / len(results)
    assert accuracy >= SPEECH_FLOOR, f'intent accuracy {accuracy:.0%}; wrong: {wrong}'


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
    assert jsgf.transcribe_wav(wavs[0]) == 'bring me a banana'


def test_domain_sentences_come_from_the_knowledge_base_and_templates():
    kb = parse_knowledge_base({
        'sections': {'kitchen': {'letter': 'K'}, 'cellar': {'letter': 'C'}},
        'objects': {'wine': {'sections': {'cellar': 1.0}, 'movable': True,
                             'synonyms': ['claret']}}})
    sentences = language_model.domain_sentences(kb, load_corpus())
    assert 'bring me the claret' in sentences and 'go to the cellar' in sentences
    assert not any('toothbrush' in sentence for sentence in sentences
                   if sentence.startswith('bring me the '))


def test_wav_formats_are_mixed_down_and_resampled(tmp_path, wavs, transcriber):
    samples, rate = read_wav(wavs[0])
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
    assert transcriber.transcribe_wav(path) == transcriber.transcribe_wav(wavs[0])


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


def test_a_stream_is_cut_into_utterances(wavs, transcriber, parser):
    first, _ = read_wav(wavs[6])   # go to the kitchen
    second, _ = read_wav(wavs[3])  # where is my computer
    pause = np.random.default_rng(2).normal(0, 0.002, SAMPLE_RATE)
    audio = to_pcm16(np.concatenate([first, pause, second, pause]))
    listener = StreamTranscriber(transcriber)
    heard = []
    for start in range(0, len(audio), 2000):
        heard.extend(listener.feed(audio[start:start + 2000]))
    heard.extend(listener.close())
    assert len(heard) == 2, heard
    assert parser.parse(heard[1]).expect == 'Find[computer]'


def test_speech_node_publishes_what_it_hears(wavs, cache):
    command = [sys.executable, '-m', 'esni_language.speech_node', '--ros-args', '-p',
               f'cache_dir:={cache}']
    with NodeProcess(command) as process, ClientNode('speech_test_client') as client:
        node = client.node
        heard = []
        node.create_subscription(String, 'esni/command', lambda msg: heard.append(msg.data),
                                 EVENTS)
        publisher = node.create_publisher(String, 'esni/audio_file', EVENTS)

        def spin():
            client.spin()
            assert process.alive(), process.output()

        wait_for(lambda: publisher.get_subscription_count() > 0
                 and node.count_publishers('/esni/command') > 0, TIMEOUT, spin,
                 'the speech node')
        publisher.publish(String(data=str(wavs[0].parent / 'missing.wav')))
        publisher.publish(String(data=str(wavs[0])))
        wait_for(lambda: heard, TIMEOUT, spin, 'a transcript on esni/command')
        assert heard == ['bring me a banana']
        wait_for(lambda: 'cannot transcribe' in process.output(), TIMEOUT, spin,
                 'the error line for the missing file')
