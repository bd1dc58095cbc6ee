"""
The speech node: spoken commands to what was heard, with how sure, on ``esni/heard``.

``ros2 run esni_language speech_node --ros-args --params-file config/speech_node.yaml``

Three sources of speech, each transcribed by pocketsphinx with ESNI's domain language model:

- ``esni/audio_file`` (std_msgs/String): the path of a WAV file, one utterance;
- ``esni/audio`` (std_msgs/UInt8MultiArray): a live stream of raw PCM, **16 kHz, mono,
  signed 16-bit little-endian**, in blocks of any size (``layout`` is ignored), as a web
  page's microphone sends it. Voice-activity detection ends an utterance on silence, and
  ``stream.idle_timeout`` seconds without audio end one still open (push-to-talk released);
- with ``microphone.enabled``, a live input device (sounddevice and PortAudio).

Each utterance's n-best list is rescored by the parser, and the result is published on
``esni/heard`` (esni_interfaces/Utterance: the chosen text, its confidence, the n-best
list, the source), where the commander acts on it or asks back
(:mod:`esni_language.hearing`).
"""

import queue
import sys
import threading
from typing import Any, Callable, Optional

from esni_core.knowledge import load_knowledge_base
from esni_interfaces.msg import Utterance
from esni_language.corpus import load_corpus
from esni_language.hearing import DEPTH, Hearing, understand
from esni_language.parser import Parser
from esni_language.transcribe import MODES, SAMPLE_RATE, StreamTranscriber, Transcriber
from esni_ros.node_main import run_node
from esni_ros.parameters import declare_parameters, Param
from esni_ros.qos import AUDIO, EVENTS
from rclpy.callback_groups import MutuallyExclusiveCallbackGroup
from rclpy.node import Node
from std_msgs.msg import Header, String, UInt8MultiArray

PARAMETERS = [
    Param('knowledge_base', '', 'knowledge base YAML file (the words of the language model); '
          'empty: the one shipped with esni_core', read_only=True),
    Param('corpus', '', 'command corpus YAML (commands and templates of the language model); '
          'empty: the one shipped with esni_language', read_only=True),
    Param('mode', 'ngram', 'language model: ngram (trigrams of the domain sentences), jsgf (a '
          'grammar of them) or default (general English)', read_only=True, choices=MODES),
    Param('cache_dir', '', 'directory for the generated language model files; empty: '
          '$ESNI_CACHE_DIR or ~/.cache/esni', read_only=True),
    Param('nbest', DEPTH, 'n-best transcripts of an utterance parsed to choose the one that '
          "is understood (1: the recogniser's best only)", bounds=(1, 50), read_only=True),
    Param('stream.idle_timeout', 0.5, 'seconds without audio on esni/audio that end an '
          'utterance still open (push-to-talk released) [s]', bounds=(0.05, 60.0),
          read_only=True),
    Param('stream.max_seconds', 30.0, 'longest utterance kept from esni/audio; a longer one '
          'is heard as it stands [s]', bounds=(1.0, 600.0), read_only=True),
    Param('microphone.enabled', False, 'also listen to a live input device (needs '
          'sounddevice and PortAudio)', read_only=True),
    Param('microphone.device', '', 'input device name or index for sounddevice; empty: the '
          'default input', read_only=True),
]

BYTES_PER_SECOND = 2 * SAMPLE_RATE
# Blocks waiting for the listener thread: 30 s of audio in 20 ms blocks; more is dropped.
MAX_WAITING_BLOCKS = 1500


class _Listener:
    """A stream of PCM blocks on its own thread: cut into utterances, each one heard."""

    def __init__(self, node: 'SpeechNode', source: str, idle_timeout: Optional[float]):
        self._node = node
        self._source = source
        self._idle_timeout = idle_timeout
        self._blocks: queue.Queue = queue.Queue(MAX_WAITING_BLOCKS)
        self._stop = threading.Event()
        self._stream = StreamTranscriber(node.transcriber, depth=node.nbest)
        self._bytes = 0
        self._thread = threading.Thread(target=self._work, name=f'esni-{source}', daemon=True)
        self._thread.start()

    def put(self, block: bytes) -> bool:
        """Queue a block; return False when the listener is too far behind (block dropped)."""
        try:
            self._blocks.put_nowait(block)
        except queue.Full:
            return False
        return True

    def stop(self) -> None:
        """Stop the thread; an utterance still open is dropped (the node is going)."""
        self._stop.set()
        self._thread.join(timeout=10.0)

    def _work(self) -> None:
        while not self._stop.is_set():
            try:
                block = self._blocks.get(timeout=self._idle_timeout or 0.2)
            except queue.Empty:
                if self._idle_timeout is not None and self._stream.in_speech:
                    self._step(self._stream.close, 'the stream paused')
                continue
            self._bytes += len(block)
            self._step(lambda: self._stream.feed(block), 'silence')
            if self._bytes > self._node.max_stream_bytes and self._stream.in_speech:
                self._step(self._stream.close, 'the longest utterance')

    def _step(self, work: Callable[[], list[Hearing]], ended_by: str) -> None:
        """Run one feed or close and publish what it heard; an error costs one utterance."""
        try:
            hearings = work()
        except Exception as error:  # noqa: B902 - pocketsphinx raises various; keep listening
            self._node.get_logger().error(f'{self._source}: could not hear an utterance '
                                          f'({type(error).__name__}: {error}); listening on')
            self._stream.reset()
            hearings = []
        if not self._stream.in_speech:
            self._bytes = 0
        for hearing in hearings:
            if not self._stop.is_set():
                self._node.publish_hearing(hearing, f'{self._source} (ended by {ended_by})')


class SpeechNode(Node):
    """Hear WAV files, a PCM stream (and optionally a microphone); publish esni/heard."""

    def __init__(self, **kwargs: Any):
        super().__init__('speech', **kwargs)
        values = declare_parameters(self, PARAMETERS)
        knowledge_base = load_knowledge_base(values['knowledge_base'] or None)
        corpus = load_corpus(values['corpus'] or None)
        self.transcriber = Transcriber(knowledge_base, values['mode'],
                                       values['cache_dir'] or None, corpus)
        self.parser = Parser(knowledge_base, corpus)
        self.nbest = values['nbest']
        self.max_stream_bytes = values['stream.max_seconds'] * BYTES_PER_SECOND
        self._publisher = self.create_publisher(Utterance, 'esni/heard', EVENTS)
        # A file takes seconds to hear: it has its own group, so the stream's blocks are
        # taken meanwhile.
        self.create_subscription(String, 'esni/audio_file', self._on_audio_file, EVENTS,
                                 callback_group=MutuallyExclusiveCallbackGroup())
        self._stream = _Listener(self, 'esni/audio', values['stream.idle_timeout'])
        self.create_subscription(UInt8MultiArray, 'esni/audio', self._on_audio, AUDIO,
                                 callback_group=MutuallyExclusiveCallbackGroup())
        self._dropped = 0
        self._microphone = None
        self._microphone_listener: Optional[_Listener] = None
        if values['microphone.enabled']:
            self._start_microphone(values['microphone.device'])
        self.get_logger().info(
            f'listening on {self.resolve_topic_name("esni/audio_file")} and '
            f'{self.resolve_topic_name("esni/audio")} (16 kHz mono s16le); '
            f'{values["mode"]} language model, {self.nbest}-best rescoring')

    def publish_hearing(self, hearing: Hearing, source: str) -> None:
        """Rescore a hearing with the parser and publish what it most likely says."""
        understanding = understand(hearing, self.parser.parse, self.nbest)
        rescored = f', rescored from {hearing.text!r}' if understanding.rescored else ''
        self.get_logger().info(f'heard {understanding.text!r} (confidence '
                               f'{understanding.confidence:.2f}{rescored}; {source})')
        self._publisher.publish(Utterance(
            header=Header(stamp=self.get_clock().now().to_msg()), text=understanding.text,
            confidence=float(understanding.confidence),
            alternatives=list(hearing.alternatives), source=source))

    def _on_audio_file(self, msg: String) -> None:
        try:
            hearing = self.transcriber.hear_wav(msg.data, self.nbest)
        except (OSError, ValueError) as error:
            self.get_logger().error(f'cannot transcribe {msg.data!r}: {error}')
            return
        if not hearing.text:
            self.get_logger().warning(f'heard no words in {msg.data}')
            return
        self.publish_hearing(hearing, msg.data)

    def _on_audio(self, msg: UInt8MultiArray) -> None:
        block = bytes(msg.data)
        if len(block) % 2:
            self.get_logger().error(
                f'esni/audio: a block of {len(block)} bytes is no whole number of 16-bit '
                'samples; send 16 kHz mono signed 16-bit little-endian PCM (2 bytes a '
                'sample). Block dropped', throttle_duration_sec=5.0)
            return
        if not self._stream.put(block):
            self._dropped += 1
            self.get_logger().warning(f'esni/audio: hearing is {MAX_WAITING_BLOCKS} blocks '
                                      f'behind; {self._dropped} block(s) dropped',
                                      throttle_duration_sec=5.0)

    def _start_microphone(self, device: str) -> None:
        try:
            import sounddevice
        except (ImportError, OSError) as error:  # PortAudio missing raises OSError
            self.get_logger().warning(f'no microphone: sounddevice unavailable ({error}); '
                                      'hearing files and esni/audio only')
            return
        listener = _Listener(self, 'microphone', None)
        try:
            stream = sounddevice.RawInputStream(
                samplerate=SAMPLE_RATE, channels=1, dtype='int16',
                device=(int(device) if device.isdigit() else device) or None,
                callback=lambda data, frames, time, status: listener.put(bytes(data)))
            stream.start()
        except Exception as error:  # noqa: B902 - sounddevice raises PortAudioError et al.
            listener.stop()
            self.get_logger().warning(f'no microphone: {error}; hearing files and esni/audio '
                                      'only')
            return
        self._microphone, self._microphone_listener = stream, listener
        self.get_logger().info('listening to the microphone')

    def destroy_node(self) -> None:
        """Stop the microphone and the stream listeners, then the node."""
        if self._microphone is not None:
            self._microphone.stop()
            self._microphone.close()
        for listener in (self._microphone_listener, self._stream):
            if listener is not None:
                listener.stop()
        super().destroy_node()


def main(args: Optional[list[str]] = None) -> int:
    """Run the speech node until Ctrl-C."""
    return run_node(lambda: SpeechNode(), args, threads=2)  # a file and the stream at once


if __name__ == '__main__':
    sys.exit(main())
