"""
Speech to text with pocketsphinx and ESNI's domain language model (no rclpy).

``Transcriber(kb).transcribe_wav(path)`` returns what was said, in lower case;
``hear_wav``/``hear_pcm`` also return the n-best list and the word posteriors
(:class:`esni_language.hearing.Hearing`). Any PCM WAV
is accepted (8/16/32-bit, mono or stereo, any rate); it is mixed to mono and resampled to
the acoustic model's 16 kHz. The language model is built from the knowledge base and the
command corpus on first use (:mod:`esni_language.language_model`).
"""

import os
import pathlib
import threading
from typing import Optional, Union
import wave

from esni_core.knowledge import KnowledgeBase, load_knowledge_base
from esni_language.corpus import Corpus, load_corpus
from esni_language.hearing import DEPTH, distinct, Hearing, word_posteriors
from esni_language.language_model import build_model_files, model_dir
import numpy as np
from pocketsphinx import Decoder

SAMPLE_RATE = 16000  # the en-US acoustic model's rate [Hz]
MODES = ('ngram', 'jsgf', 'default')
DEFAULT_MODE = 'ngram'


def resample(samples: np.ndarray, rate: int, target: int = SAMPLE_RATE) -> np.ndarray:
    """
    Return ``samples`` (float, mono) resampled from ``rate`` to ``target`` Hz.

    Band-limited (FFT) resampling: the whole signal is transformed, cut or padded to the new
    length's spectrum and transformed back; fine for commands of a few seconds.
    """
    if rate == target or samples.size == 0:
        return samples.astype(np.float64)
    length = max(1, int(round(samples.size * target / rate)))
    spectrum = np.fft.rfft(samples)
    bins = length // 2 + 1
    if bins <= spectrum.size:
        spectrum = spectrum[:bins]
    else:
        spectrum = np.concatenate([spectrum, np.zeros(bins - spectrum.size, complex)])
    return np.fft.irfft(spectrum, n=length) * (length / samples.size)


def read_wav(path: Union[str, pathlib.Path]) -> tuple[np.ndarray, int]:
    """
    Return a WAV file's samples as mono floats in [-1, 1] and its rate [Hz].

    :raises OSError: if the file cannot be read.
    :raises ValueError: if it is not an uncompressed PCM WAV file.
    """
    try:
        with wave.open(str(path), 'rb') as stream:
            width, channels = stream.getsampwidth(), stream.getnchannels()
            rate, frames = stream.getframerate(), stream.readframes(stream.getnframes())
    except (wave.Error, EOFError) as error:
        raise ValueError(f'{path}: not a PCM WAV file ({error})') from None
    if width == 1:
        data = (np.frombuffer(frames, np.uint8).astype(np.float64) - 128.0) / 128.0
    elif width == 2:
        data = np.frombuffer(frames, '<i2').astype(np.float64) / 32768.0
    elif width == 4:
        data = np.frombuffer(frames, '<i4').astype(np.float64) / 2147483648.0
    else:
        raise ValueError(f'{path}: {8 * width}-bit samples are not supported (8, 16 or 32)')
    if rate <= 0 or channels <= 0:
        raise ValueError(f'{path}: the header says {rate} Hz and {channels} channel(s); a WAV '
                         'file needs a positive rate and at least one channel')
    if channels > 1:
        data = data[:data.size - data.size % channels].reshape(-1, channels).mean(axis=1)
    return data, rate


def to_pcm16(samples: np.ndarray) -> bytes:
    """Return float samples in [-1, 1] as 16-bit little-endian PCM bytes."""
    return (np.clip(samples, -1.0, 1.0) * 32767.0).astype('<i2').tobytes()


class Transcriber:
    """A pocketsphinx decoder with ESNI's domain language model; thread-safe."""

    def __init__(self, knowledge_base: Optional[KnowledgeBase] = None, mode: str = DEFAULT_MODE,
                 cache_dir: Union[str, pathlib.Path, None] = None,
                 corpus: Optional[Corpus] = None):
        """
        Build (or load from the cache) the language model and start a decoder.

        :param mode: ``ngram`` (default: a trigram model of the domain sentences), ``jsgf``
            (a grammar: only sentences of the templates and corpus) or ``default``
            (pocketsphinx's general English model).
        :raises ValueError: for an unknown mode.
        """
        if mode not in MODES:
            raise ValueError(f'unknown speech mode {mode!r}: use one of {", ".join(MODES)}')
        self.knowledge_base = knowledge_base or load_knowledge_base()
        self.mode = mode
        self.files = build_model_files(self.knowledge_base, corpus or load_corpus(), mode,
                                       cache_dir)
        self._decoder = Decoder(hmm=str(model_dir() / 'en-us'), loglevel='FATAL',
                                logfn=os.devnull, **self.files)
        self._lock = threading.Lock()

    def transcribe_pcm(self, samples: np.ndarray, sample_rate: int = SAMPLE_RATE) -> str:
        """Return the words in ``samples`` (float mono in [-1, 1], or int16), lower case."""
        return self.hear_pcm(samples, sample_rate, depth=1).text

    def hear_pcm(self, samples: np.ndarray, sample_rate: int = SAMPLE_RATE,
                 depth: int = DEPTH) -> Hearing:
        """
        Return what ``samples`` hold (float mono in [-1, 1], or int16).

        Up to ``depth`` distinct n-best transcripts, best first, and the best one's word
        posteriors.
        """
        samples = np.asarray(samples)
        if samples.dtype == np.int16:
            samples = samples.astype(np.float64) / 32768.0
        audio = to_pcm16(resample(samples.astype(np.float64).ravel(), sample_rate))
        with self._lock:
            self._decoder.start_utt()
            self._decoder.process_raw(audio, no_search=False, full_utt=True)
            self._decoder.end_utt()
            hypothesis = self._decoder.hyp()
            if hypothesis is None or not hypothesis.hypstr.strip():
                return Hearing(())
            best = hypothesis.hypstr
            words = word_posteriors((segment.word, segment.prob)
                                    for segment in self._decoder.seg())
            alternatives = [best]
            if depth > 1:
                # The A* search over the lattice can offer the same words many times.
                for number, entry in enumerate(self._decoder.nbest()):
                    if number >= 4 * depth:
                        break
                    if entry is not None:  # an A* path that ended without words
                        alternatives.append(entry.hypstr)
        return Hearing(distinct(alternatives, depth), words)

    def hear_wav(self, path: Union[str, pathlib.Path], depth: int = DEPTH) -> Hearing:
        """
        Return what a WAV file holds (:meth:`hear_pcm`).

        :raises OSError: if the file cannot be read.
        :raises ValueError: if it is not a PCM WAV file.
        """
        samples, rate = read_wav(path)
        return self.hear_pcm(samples, rate, depth)

    def transcribe_wav(self, path: Union[str, pathlib.Path]) -> str:
        """
        Return the words said in a WAV file, lower case ('' for silence).

        :raises OSError: if the file cannot be read.
        :raises ValueError: if it is not a PCM WAV file.
        """
        return self.hear_wav(path, depth=1).text


class StreamTranscriber:
    """
    Cut a live 16 kHz 16-bit stream into utterances and hear each one.

    pocketsphinx's ``Endpointer`` (voice activity detection over a sliding window) finds
    where speech starts and stops; each finished utterance goes to the transcriber. Feed it
    blocks of any size; :meth:`close` ends an utterance still open (the stream stopped).
    """

    def __init__(self, transcriber: Transcriber, window: float = 0.3, ratio: float = 0.9,
                 depth: int = DEPTH):
        self.transcriber = transcriber
        self.depth = depth
        self._window, self._ratio = window, ratio
        self.reset()

    def reset(self) -> None:
        """Forget the open utterance and start listening afresh (after an error)."""
        from pocketsphinx import Endpointer
        self._endpointer = Endpointer(window=self._window, ratio=self._ratio,
                                      sample_rate=SAMPLE_RATE)
        self._pending = b''
        self._speech: list[bytes] = []

    @property
    def in_speech(self) -> bool:
        """Return whether an utterance is open."""
        return bool(self._endpointer.in_speech)

    def feed(self, pcm: bytes) -> list[Hearing]:
        """Add audio; return the hearings of the utterances it completed (with words)."""
        self._pending += pcm
        size = self._endpointer.frame_bytes
        heard = []
        while len(self._pending) >= size:
            frame, self._pending = self._pending[:size], self._pending[size:]
            was_speech = self._endpointer.in_speech
            speech = self._endpointer.process(frame)
            if speech is not None:
                self._speech.append(speech)
            if was_speech and not self._endpointer.in_speech:
                heard.extend(self._finish())
        return heard

    def close(self) -> list[Hearing]:
        """End the stream; return the hearing of an utterance still open."""
        if self._endpointer.in_speech:
            # end_stream needs at least one sample: the blocks fed may have filled whole
            # frames exactly (30 ms blocks), leaving nothing pending.
            rest = self._endpointer.end_stream(self._pending or bytes(2))
            if rest is not None:
                self._speech.append(rest)
        self._pending = b''
        return self._finish()

    def _finish(self) -> list[Hearing]:
        audio, self._speech = b''.join(self._speech), []
        if not audio:
            return []
        hearing = self.transcriber.hear_pcm(np.frombuffer(audio, '<i2'), SAMPLE_RATE,
                                            self.depth)
        return [hearing] if hearing.text else []
