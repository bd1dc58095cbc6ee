"""
Measure spoken commands end to end: espeak-ng voices, speeds and room noise, to a decision.

Usage: source env.sh && python3 bench/speech_bench.py [--blind] [--voices ...] [--speeds ...]
       [--snr ...] [--limit N] [--jobs N] [--threshold X | --sweep] [--write [FILE]]
Runs from the sources (every src/* package goes first on the path, as tools/dev-pytest does).

Each sentence is synthesised by espeak-ng in every voice and speed, with pink (1/f) room
noise at every signal-to-noise ratio, then heard by pocketsphinx with ESNI's domain language
model (n-best list and word posteriors), rescored by the parser (:mod:`esni_language.hearing`)
and judged by the commander's own policy (``esni_commander.confirmation.ConfirmationPolicy``):
a query heard below the confidence threshold, or parsed below ``min_parse_confidence``, is
asked back; anything else is acted on. Against the sentence's expected parse, each utterance is:

- **right**: acted on, and its parse is the expected one (a right refusal counts);
- **asked**: a question ("Did you say ...?"); *asked, right* when its proposal is right (the
  user's yes makes it right), otherwise the user's no costs nothing but a repeat;
- **wrong action**: a robot task started on another parse than the expected one;
- **missed**: refused, or the wrong statement or cancel, where a task was expected.

Data sets: the development speech set (the parser's development sentences and the corpus's
held-out commands, less any sentence of the language model's training text) or, with
``--blind``, the frozen blind speech set (``esni_eval/data/language``: never tune to it; its
failing sentences are never printed). Hearings are cached (``$ESNI_CACHE_DIR/speech-bench``)
so that a threshold sweep on the development set costs no decoding. Prints one table per
voice and one per noise level, with the real-time factor (decoding time / audio duration).
"""

import argparse
import hashlib
import json
import multiprocessing
import os
import pathlib
import statistics
import sys
import tempfile
import time
import zlib

ROOT = pathlib.Path(__file__).resolve().parent.parent
SOURCES = [str(path) for path in sorted((ROOT / 'src').iterdir()) if (path / 'setup.py').exists()]
sys.path[:0] = SOURCES
from result_file import add_write_argument, write_result  # noqa: E402

VOICES = ('en-us', 'en-us+f3', 'en-gb', 'en-us+m3')
SPEEDS = (140, 175)
SNRS = (30, 20, 10)
OUTCOMES = ('right', 'asked_right', 'asked_wrong', 'wrong', 'missed')


def development_set() -> list[tuple[str, str]]:
    """Return ``(text, expect)`` of the development sentences and held-out commands."""
    import yaml
    from esni_language.corpus import load_corpus
    from esni_language.language_model import corpus_sentences, words_of
    corpus = load_corpus()
    trained = set(corpus_sentences(corpus))
    path = ROOT / 'src' / 'esni_language' / 'test' / 'data' / 'dev_sentences.yaml'
    items = [(item['text'], item['expect']) for item in yaml.safe_load(path.read_text())['dev']]
    items += [(example.text, example.expect) for example in corpus.heldout]

    def trained_on(text: str) -> bool:
        return any(' '.join(words_of(part)) in trained
                   for part in text.replace('?', '.').replace('!', '.').split('.'))
    return [item for item in dict.fromkeys(items) if not trained_on(item[0])]


def blind_set() -> list[tuple[str, str]]:
    """Return ``(text, expect)`` of the frozen blind speech set."""
    from esni_eval.language_sets import load_language_set
    return [(example.text, example.expect) for example in
            load_language_set('blind_speech').examples]


def cache_dir() -> pathlib.Path:
    """Return the directory of cached hearings."""
    from esni_language.language_model import default_cache_dir
    return default_cache_dir() / 'speech-bench'


def model_key() -> str:
    """Return a digest of what a hearing depends on: the language model and the synthesis."""
    from esni_core.knowledge import load_knowledge_base
    from esni_language.corpus import load_corpus
    from esni_language.language_model import build_model_files
    files = build_model_files(load_knowledge_base(), load_corpus())
    digest = hashlib.sha256()
    for name in sorted(files):
        digest.update(pathlib.Path(files[name]).read_bytes())
    digest.update((ROOT / 'src/esni_language/esni_language/speech_synth.py').read_bytes())
    digest.update((ROOT / 'src/esni_language/esni_language/transcribe.py').read_bytes())
    return digest.hexdigest()[:16]


_WORKER: dict = {}


def _hear(job: tuple) -> dict:
    """Synthesise and hear one utterance (in a worker process); return its record."""
    text, voice, speed, snr, seed = job
    from esni_language.speech_synth import synthesise
    from esni_language.transcribe import read_wav, Transcriber
    if 'transcriber' not in _WORKER:
        _WORKER['transcriber'] = Transcriber()
    with tempfile.TemporaryDirectory() as directory:
        path = synthesise(text, pathlib.Path(directory) / 'spoken.wav', noise_db=-snr,
                          seed=seed, voice=voice, words_per_minute=speed, colour='pink')
        samples, rate = read_wav(path)
    start = time.perf_counter()
    hearing = _WORKER['transcriber'].hear_pcm(samples, rate)
    seconds = time.perf_counter() - start
    return {'alternatives': list(hearing.alternatives), 'words': [list(w) for w in hearing.words],
            'seconds': seconds, 'audio_seconds': samples.size / rate}


def hear_all(items: list[tuple[str, str]], voices, speeds, snrs, jobs: int) -> list[dict]:
    """Return a record per (sentence, voice, speed, SNR), decoding only what is not cached."""
    key = model_key()
    directory = cache_dir()
    directory.mkdir(parents=True, exist_ok=True)
    records, todo = [], []
    for text, expect in items:
        # The noise's seed follows the sentence, not its place: leaving a sentence out of a
        # set changes no other sentence's noise.
        seed = zlib.crc32(text.encode('utf-8'))
        for voice in voices:
            for speed in speeds:
                for snr in snrs:
                    job = (text, voice, speed, snr, seed)
                    name = hashlib.sha256(repr((key,) + job).encode()).hexdigest()[:24]
                    record = {'text': text, 'expect': expect, 'voice': voice, 'speed': speed,
                              'snr': snr, 'file': directory / f'{name}.json'}
                    if record['file'].exists():
                        record.update(json.loads(record['file'].read_text()))
                    else:
                        todo.append((record, job))
                    records.append(record)
    if todo:
        print(f'hearing {len(todo)} utterances ({len(records) - len(todo)} cached), '
              f'{jobs} process(es)', flush=True)
        with multiprocessing.Pool(jobs) as pool:
            for done, ((record, _), heard) in enumerate(
                    zip(todo, pool.imap(_hear, [job for _, job in todo], chunksize=4)), 1):
                record['file'].write_text(json.dumps(heard))
                record.update(heard)
                if done % 50 == 0 or done == len(todo):
                    print(f'  {done}/{len(todo)}', flush=True)
    return records


def understand_all(records: list[dict]) -> None:
    """Give each record its ``understanding``: the rescored choice and its confidence."""
    from esni_language.hearing import Hearing, understand
    from esni_language.parser import Parser
    parser = Parser()
    for record in records:
        hearing = Hearing(tuple(record['alternatives']),
                          tuple((word, p) for word, p in record['words']))
        record['understanding'] = understand(hearing, parser.parse)


def judge(records: list[dict], threshold: float) -> None:
    """Give each understood record its ``outcome`` under the commander's policy."""
    from esni_commander.confirmation import ConfirmationPolicy
    policy = ConfirmationPolicy(min_speech_confidence=threshold)
    for record in records:
        understanding = record['understanding']
        got = understanding.result.expect if understanding.result else 'Refusal[empty]'
        query = understanding.result is not None and understanding.result.query is not None
        right = got == record['expect']
        if query and policy.asks(understanding.result, understanding.confidence):
            record['outcome'] = 'asked_right' if right else 'asked_wrong'
        elif right:
            record['outcome'] = 'right'
        elif query:
            record['outcome'] = 'wrong'
        else:
            record['outcome'] = 'missed'


def summary(records: list[dict]) -> dict:
    """Return the outcome counts, their rates per 100 and the real-time factor."""
    count = {outcome: sum(r['outcome'] == outcome for r in records) for outcome in OUTCOMES}
    total = len(records)
    audio = sum(r['audio_seconds'] for r in records)
    return {'commands': total, **count,
            'right_rate': (count['right'] + count['asked_right']) / total,
            'right_first_rate': count['right'] / total,
            'questions_per_100': 100 * (count['asked_right'] + count['asked_wrong']) / total,
            'wrong_per_100': 100 * count['wrong'] / total,
            'rtf': sum(r['seconds'] for r in records) / audio if audio else 0.0,
            'rtf_worst': max(r['seconds'] / r['audio_seconds'] for r in records)}


def print_table(title: str, groups: dict[str, list[dict]]) -> dict:
    """Print one row per group; return the summaries."""
    print(f'\n{title:<12} {"commands":>8} {"right":>7} {"first":>7} {"asked/100":>10} '
          f'{"wrong/100":>10} {"RTF":>6} {"worst":>6}')
    figures = {}
    for name, records in groups.items():
        row = figures[name] = summary(records)
        print(f'{name:<12} {row["commands"]:>8} {row["right_rate"]:>7.1%} '
              f'{row["right_first_rate"]:>7.1%} {row["questions_per_100"]:>10.1f} '
              f'{row["wrong_per_100"]:>10.1f} {row["rtf"]:>6.2f} {row["rtf_worst"]:>6.2f}')
    return figures


def main() -> int:
    """Run the benchmark; exit 0."""
    from esni_language.hearing import CONFIRM_BELOW
    arguments = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    arguments.add_argument('--blind', action='store_true', help='the frozen blind speech set')
    arguments.add_argument('--voices', nargs='+', default=list(VOICES))
    arguments.add_argument('--speeds', nargs='+', type=int, default=list(SPEEDS),
                           help='words per minute')
    arguments.add_argument('--snr', nargs='+', type=float, default=list(SNRS),
                           help='signal-to-noise ratios [dB]')
    arguments.add_argument('--limit', type=int, default=0, help='first N sentences only')
    arguments.add_argument('--jobs', type=int, default=min(2, os.cpu_count() or 1))
    arguments.add_argument('--threshold', type=float, default=CONFIRM_BELOW,
                           help='confidence below which a query is asked back (default: '
                                "the commander's confirm.min_speech_confidence)")
    arguments.add_argument('--sweep', action='store_true',
                           help='print wrong actions and questions per threshold (not with '
                                '--blind: thresholds are chosen on the development set)')
    add_write_argument(arguments, 'speech')
    args = arguments.parse_args()
    if args.sweep and args.blind:
        arguments.error('--sweep chooses thresholds: use it on the development set only')
    started = time.perf_counter()
    items = blind_set() if args.blind else development_set()
    items = items[:args.limit] if args.limit else items
    name = 'blind_speech' if args.blind else 'development_speech'
    print(f'{name}: {len(items)} sentences x {len(args.voices)} voices x {len(args.speeds)} '
          f'speeds x {len(args.snr)} SNRs, threshold {args.threshold}')
    records = hear_all(items, args.voices, args.speeds, args.snr, args.jobs)
    understand_all(records)
    if args.sweep:
        print(f'\n{"threshold":>9} {"right":>7} {"first":>7} {"asked/100":>10} '
              f'{"wrong/100":>10}   (all conditions; wrong/100 at the lowest SNR)')
        for step in range(0, 21):
            threshold = step / 20
            judge(records, threshold)
            row = summary(records)
            low = summary([r for r in records if r['snr'] == min(args.snr)])
            print(f'{threshold:>9.2f} {row["right_rate"]:>7.1%} {row["right_first_rate"]:>7.1%}'
                  f' {row["questions_per_100"]:>10.1f} {row["wrong_per_100"]:>10.1f}   '
                  f'{low["wrong_per_100"]:.1f}')
    judge(records, args.threshold)
    by_voice = print_table('voice', {v: [r for r in records if r['voice'] == v]
                                     for v in args.voices})
    by_snr = print_table('SNR [dB]', {f'{s:g}': [r for r in records if r['snr'] == s]
                                      for s in args.snr})
    by_speed = print_table('words/min', {str(s): [r for r in records if r['speed'] == s]
                                         for s in args.speeds})
    overall = print_table('all', {'all': records})['all']
    if not args.blind:
        failures = [r for r in records if r['outcome'] in ('wrong', 'missed')]
        print(f'\n{len(failures)} wrong or missed (development set):')
        for record in failures[:40]:
            got = record['understanding'].result.expect if record['understanding'].result \
                else '-'
            print(f"  [{record['voice']} {record['speed']} {record['snr']:g} dB] "
                  f"{record['text']!r} want {record['expect']}, heard "
                  f"{record['understanding'].text!r} -> {got}")
    print(f'\ndecode time per utterance: median '
          f'{statistics.median(r["seconds"] for r in records):.2f} s')
    if args.write:
        command = ('python3 bench/speech_bench.py' + (' --blind' if args.blind else '')
                   + ' --write')
        payload = {'threshold': args.threshold, 'sentences': len(items),
                   'voices': args.voices, 'speeds': args.speeds, 'snr': args.snr,
                   'data_set': name, 'overall': overall, 'by_voice': by_voice,
                   'by_snr': by_snr, 'by_speed': by_speed}
        write_result(args.write, 'bench/speech_bench.py', command,
                     {'blind': args.blind, 'threshold': args.threshold},
                     time.perf_counter() - started, [name], payload)
    return 0


if __name__ == '__main__':
    sys.exit(main())
