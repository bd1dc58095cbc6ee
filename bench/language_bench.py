"""
Measure esni_language: parse latency over the command corpus, and speech real-time factor.

Usage: source env.sh && python3 bench/language_bench.py [--repeat N] [--wavs N]
       [--modes ngram jsgf default]
Runs from the sources (every src/* package goes first on the path, as tools/dev-pytest does).
Prints:
- the parser's build time (knowledge base, corpus, tagger, classifier), then the latency of
  ``Parser.parse`` over every corpus command (train and held-out), N times each: median,
  p95 and max [ms], and the held-out exact accuracy;
- for each speech mode: the language model build time (a fresh cache), the decoder start,
  and over N commands synthesised with espeak-ng (16 kHz, noise floor -36 dB): real-time
  factor (processing time / audio duration), word error rate and intent accuracy (the parse
  of the transcript equals the parse of the text).

``--write [FILE]`` also writes the figures to a JSON result file (default
``bench/results/language.json``, the file ``./esni report`` renders into the READMEs;
format: ``esni_bringup.report``). Data sets: ``heldout_corpus`` (the corpus's held-out
split) and ``synthesised_speech`` (the commands above, synthesised with espeak-ng).
"""

import argparse
import pathlib
import statistics
import sys
import tempfile
import time

ROOT = pathlib.Path(__file__).resolve().parent.parent
SOURCES = [str(path) for path in sorted((ROOT / 'src').iterdir()) if (path / 'setup.py').exists()]
sys.path[:0] = SOURCES
from result_file import add_write_argument, write_result  # noqa: E402

SPOKEN = [
    'bring me a banana', 'I want a banana. I am at bedroom', 'where is my computer',
    'can you swap my cloth and toothbrush', 'go to the kitchen', 'find my keys',
    'bring my medicine to the bedroom', 'take the book to the studio', 'come here',
    'I am in the bathroom', 'fetch my phone', 'navigate to the balcony',
]


def percentile(values: list[float], share: float) -> float:
    """Return the ``share`` quantile of ``values`` (nearest rank)."""
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, max(0, round(share * len(ordered)) - 1))]


def bench_parser(repeat: int) -> dict:
    """Print and return the parser's build time, parse latency and held-out accuracy."""
    from esni_language.parser import Parser
    start = time.perf_counter()
    parser = Parser()
    built = time.perf_counter() - start
    print(f'parser build: {built:.2f} s')
    texts = [example.text for example in parser.corpus.train + parser.corpus.heldout]
    latencies = []
    for _ in range(repeat):
        for text in texts:
            start = time.perf_counter()
            parser.parse(text)
            latencies.append((time.perf_counter() - start) * 1000)
    print(f'parse latency over {len(texts)} commands x {repeat}: median '
          f'{statistics.median(latencies):.2f} ms, p95 {percentile(latencies, 0.95):.2f} ms, '
          f'max {max(latencies):.2f} ms')
    heldout = parser.corpus.heldout
    exact = sum(parser.parse(example.text).expect == example.expect for example in heldout)
    print(f'held-out exact: {exact}/{len(heldout)} ({exact / len(heldout):.1%})')
    return {'build_seconds': built, 'commands': len(texts), 'repeat': repeat,
            'latency_ms': {'median': statistics.median(latencies),
                           'p95': percentile(latencies, 0.95), 'max': max(latencies)},
            'heldout': {'data_set': 'heldout_corpus', 'exact': int(exact),
                        'total': len(heldout)}}


def score_set(parser, examples, name: str, show_failures: bool) -> dict:
    """
    Print and return a set's exact score, typed and as a recogniser returns it.

    Per expected kind only, for a blind set: its failing sentences are never printed, so that
    nobody tunes to them (``esni_eval/data/language/README.md``).
    """
    from collections import Counter
    from esni_language.normalise import as_transcript
    figures = {}
    for form, prepare in (('typed', str), ('transcript', as_transcript)):
        right = Counter()
        total = Counter()
        confusions = Counter()
        failures = []
        for example in examples:
            got = parser.parse(prepare(example.text))
            total[example.kind] += 1
            if got.expect == example.expect:
                right[example.kind] += 1
            else:
                confusions[(example.kind, got.expect.split('[')[0])] += 1
                failures.append((prepare(example.text), example.expect, got.expect))
        exact = sum(right.values())
        print(f'{name} {form}: {exact}/{len(examples)} exact ({exact / len(examples):.1%}); '
              + ', '.join(f'{kind} {right[kind]}/{total[kind]}' for kind in total))
        if confusions:
            print('  expected -> got (kinds): ' + ', '.join(
                f'{want}->{got} {count}' for (want, got), count in confusions.most_common()))
        if show_failures:
            for text, want, got in failures:
                print(f'  {text!r}: want {want}, got {got}')
        figures[form] = {'exact': exact, 'total': len(examples),
                         'per_kind': {kind: [right[kind], total[kind]] for kind in total}}
    return figures


def bench_sets(parser_figures: dict, blind: bool, show_failures: bool) -> dict:
    """Score the corpus's held-out split (development) and, with ``blind``, the blind set."""
    from esni_language.parser import Parser
    parser = Parser()
    figures = {'heldout': {'data_set': 'heldout_corpus',
                           **score_set(parser, parser.corpus.heldout, 'held-out corpus',
                                       show_failures)}}
    if blind:
        from esni_eval.language_sets import load_language_set
        blind_set = load_language_set('blind_text')
        print(f'blind text set, frozen {blind_set.frozen} ({len(blind_set.left_out)} left out: '
              'tuned on since, esni_eval.language_sets.TUNED_ON):')
        figures['blind'] = {'data_set': 'blind_text', 'frozen': str(blind_set.frozen),
                            **score_set(parser, blind_set.examples, 'blind', False)}
    return figures


def bench_speech(count: int, modes: list[str]) -> list[dict]:
    """Print and return the speech model build time, real-time factor, WER and intent."""
    from esni_core.knowledge import load_knowledge_base
    from esni_language.language_model import words_of
    from esni_language.parser import Parser
    from esni_language.speech_synth import synthesise
    from esni_language.transcribe import read_wav, Transcriber
    from nltk.metrics.distance import edit_distance
    parser = Parser()
    knowledge_base = load_knowledge_base()
    texts = (SPOKEN * (count // len(SPOKEN) + 1))[:count]
    figures = []
    with tempfile.TemporaryDirectory() as directory:
        wavs = [synthesise(text, pathlib.Path(directory) / f'{n}.wav', seed=n)
                for n, text in enumerate(texts)]
        audio = sum(read_wav(path)[0].size / read_wav(path)[1] for path in wavs)
        for mode in modes:
            start = time.perf_counter()
            transcriber = Transcriber(knowledge_base, mode, pathlib.Path(directory) / mode)
            built = time.perf_counter() - start
            processing = errors = words = right = 0
            for text, path in zip(texts, wavs):
                start = time.perf_counter()
                heard = transcriber.transcribe_wav(path)
                processing += time.perf_counter() - start
                reference = words_of(text)
                errors += edit_distance(reference, heard.split())
                words += len(reference)
                right += parser.parse(heard).expect == parser.parse(text).expect
            print(f'speech {mode}: model + decoder {built:.2f} s; {len(wavs)} commands, '
                  f'{audio:.1f} s of audio: real-time factor {processing / audio:.3f}, '
                  f'WER {errors / words:.1%}, intent {right}/{len(wavs)}')
            figures.append({'mode': mode, 'data_set': 'synthesised_speech',
                            'commands': len(wavs), 'audio_seconds': audio,
                            'model_seconds': built, 'real_time_factor': processing / audio,
                            'word_error_rate': errors / words, 'intent_right': int(right)})
    return figures


def main() -> int:
    """Run the benchmarks and print their figures."""
    arguments = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    arguments.add_argument('--repeat', type=int, default=5, help='parses per command')
    arguments.add_argument('--wavs', type=int, default=12, help='synthesised commands')
    arguments.add_argument('--modes', nargs='+', default=['ngram'],
                           choices=['ngram', 'jsgf', 'default'], help='speech models')
    arguments.add_argument('--blind', action='store_true',
                           help='also score the frozen blind text set (counts only)')
    arguments.add_argument('--failures', action='store_true',
                           help="print the held-out corpus's failures (never the blind ones)")
    add_write_argument(arguments, 'language')
    args = arguments.parse_args()
    started = time.perf_counter()
    parser = bench_parser(args.repeat)
    parser['sets'] = bench_sets(parser, args.blind, args.failures)
    speech = bench_speech(args.wavs, args.modes) if args.wavs > 0 else []
    if args.write:
        command = (f'python3 bench/language_bench.py --repeat {args.repeat} --wavs '
                   f'{args.wavs} --modes {" ".join(args.modes)}'
                   + (' --blind' if args.blind else '') + ' --write')
        write_result(args.write, 'bench/language_bench.py', command,
                     {'repeat': args.repeat, 'wavs': args.wavs, 'modes': args.modes,
                      'blind': args.blind},
                     time.perf_counter() - started,
                     ['heldout_corpus'] + (['blind_text'] if args.blind else [])
                     + (['synthesised_speech'] if speech else []),
                     {'parser': parser, 'speech': speech})
    return 0


if __name__ == '__main__':
    sys.exit(main())
