"""
Synthesised test speech: espeak-ng, resampled to 16 kHz mono, over a faint noise floor.

Used by the speech tests and the benchmark. espeak's exact digital silence between words
badly confuses the recogniser (no real microphone is that quiet), so a seeded Gaussian
noise floor about 36 dB below the speech level is added, with a little padding around it.
``colour='pink'`` makes it room-like noise (power falling as 1/f, as fans, traffic and
voices far away), whose level ``noise_db`` is minus the signal-to-noise ratio.
"""

import pathlib
import shutil
import subprocess
import tempfile
from typing import Union
import wave

from esni_language.transcribe import read_wav, resample, SAMPLE_RATE, to_pcm16
import numpy as np

ESPEAK = 'espeak-ng'
NOISE_COLOURS = ('white', 'pink')
INSTALL_HINT = 'espeak-ng is not installed: run `apt-get install -y espeak-ng` (Debian)'


def espeak_path() -> str:
    """
    Return the espeak-ng executable.

    :raises RuntimeError: naming the install command if espeak-ng is missing.
    """
    path = shutil.which(ESPEAK)
    if path is None:
        raise RuntimeError(INSTALL_HINT)
    return path


def synthesise(text: str, path: Union[str, pathlib.Path], noise_db: float = -36.0,
               seed: int = 0, voice: str = 'en-us', words_per_minute: int = 150,
               padding: float = 0.3, colour: str = 'white') -> pathlib.Path:
    """
    Write ``text`` spoken by espeak-ng to a 16 kHz mono 16-bit WAV file.

    :param noise_db: level of the noise floor relative to the speech RMS [dB].
    :param seed: seed of the noise.
    :param padding: noise-only time before and after the speech [s].
    :param colour: ``white`` or ``pink`` (1/f) noise.
    :returns: ``path``.
    :raises RuntimeError: if espeak-ng is missing or fails.
    :raises ValueError: for another colour.
    """
    if colour not in NOISE_COLOURS:
        raise ValueError(f'noise colour {colour!r}: use one of {", ".join(NOISE_COLOURS)}')
    path = pathlib.Path(path)
    with tempfile.TemporaryDirectory() as directory:
        raw = pathlib.Path(directory) / 'espeak.wav'
        done = subprocess.run([espeak_path(), '-v', voice, '-s', str(words_per_minute), '-w',
                               str(raw), text], capture_output=True, text=True, timeout=60)
        if done.returncode != 0 or not raw.exists():
            raise RuntimeError(f'espeak-ng failed on {text!r}: {done.stderr.strip()}')
        samples, rate = read_wav(raw)
    speech = resample(samples, rate, SAMPLE_RATE)
    pad = np.zeros(int(padding * SAMPLE_RATE))
    speech = np.concatenate([pad, speech, pad])
    level = float(np.sqrt(np.mean(samples ** 2))) if samples.size else 0.1
    noise = np.random.default_rng(seed).normal(0.0, 1.0, speech.size)
    if colour == 'pink':
        spectrum = np.fft.rfft(noise)
        spectrum[1:] /= np.sqrt(np.arange(1, spectrum.size))
        spectrum[0] = 0.0
        noise = np.fft.irfft(spectrum, n=speech.size)
        noise /= max(float(np.std(noise)), 1e-12)
    noise *= level * 10 ** (noise_db / 20)
    with wave.open(str(path), 'wb') as stream:
        stream.setnchannels(1)
        stream.setsampwidth(2)
        stream.setframerate(SAMPLE_RATE)
        stream.writeframes(to_pcm16(speech + noise))
    return path
