"""
The speech node: spoken commands to text on ``esni/command``.

``ros2 run esni_language speech_node --ros-args --params-file config/speech_node.yaml``

Subscribes ``esni/audio_file`` (std_msgs/String: the path of a WAV file), transcribes it with
pocketsphinx and ESNI's domain language model, and publishes the text on ``esni/command``
(std_msgs/String), where the commander takes it like a typed command. With
``microphone.enabled`` it also listens to a live input device, when sounddevice (PortAudio)
and a device exist; without them it says so and goes on with files only.
"""

import queue
import sys
import threading
from typing import Any, Optional

from esni_core.knowledge import load_knowledge_base
from esni_language.corpus import load_corpus
from esni_language.transcribe import MODES, SAMPLE_RATE, StreamTranscriber, Transcriber
from esni_ros.node_main import run_node
from esni_ros.parameters import declare_parameters, Param
from esni_ros.qos import EVENTS
from rclpy.node import Node
from std_msgs.msg import String

PARAMETERS = [
    Param('knowledge_base', '', 'knowledge base YAML file (the words of the language model); '
          'empty: the one shipped with esni_core', read_only=True),
    Param('corpus', '', 'command corpus YAML (commands and templates of the language model); '
          'empty: the one shipped with esni_language', read_only=True),
    Param('mode', 'ngram', 'language model: ngram (trigrams of the domain sentences), jsgf (a '
          'grammar of them) or default (general English)', read_only=True, choices=MODES),
    Param('cache_dir', '', 'directory for the generated language model files; empty: '
          '$ESNI_CACHE_DIR or ~/.cache/esni', read_only=True),
    Param('microphone.enabled', False, 'also listen to a live input device (needs '
          'sounddevice and PortAudio)', read_only=True),
    Param('microphone.device', '', 'input device name or index for sounddevice; empty: the '
          'default input', read_only=True),
]


class SpeechNode(Node):
    """Transcribe WAV files (and optionally a microphone) onto esni/command."""

    def __init__(self, **kwargs: Any):
        super().__init__('speech', **kwargs)
        values = declare_parameters(self, PARAMETERS)
        knowledge_base = load_knowledge_base(values['knowledge_base'] or None)
        corpus = load_corpus(values['corpus'] or None)
        self.transcriber = Transcriber(knowledge_base, values['mode'],
                                       values['cache_dir'] or None, corpus)
        self._publisher = self.create_publisher(String, 'esni/command', EVENTS)
        self.create_subscription(String, 'esni/audio_file', self._on_audio_file, EVENTS)
        self._microphone = None
        self._stop = threading.Event()
        if values['microphone.enabled']:
            self._start_microphone(values['microphone.device'])
        self.get_logger().info(f'listening on {self.resolve_topic_name("esni/audio_file")} '
                               f'({values["mode"]} language model)')

    def _publish(self, text: str, source: str) -> None:
        self.get_logger().info(f'heard {text!r} ({source})')
        self._publisher.publish(String(data=text))

    def _on_audio_file(self, msg: String) -> None:
        try:
            text = self.transcriber.transcribe_wav(msg.data)
        except (OSError, ValueError) as error:
            self.get_logger().error(f'cannot transcribe {msg.data!r}: {error}')
            return
        if not text:
            self.get_logger().warning(f'heard no words in {msg.data}')
            return
        self._publish(text, msg.data)

    def _start_microphone(self, device: str) -> None:
        try:
            import sounddevice
        except (ImportError, OSError) as error:  # PortAudio missing raises OSError
            self.get_logger().warning(f'no microphone: sounddevice unavailable ({error}); '
                                      'transcribing files only')
            return
        blocks: queue.Queue = queue.Queue()
        try:
            stream = sounddevice.RawInputStream(
                samplerate=SAMPLE_RATE, channels=1, dtype='int16',
                device=(int(device) if device.isdigit() else device) or None,
                callback=lambda data, frames, time, status: blocks.put(bytes(data)))
            stream.start()
        except Exception as error:  # noqa: B902 - sounddevice raises PortAudioError et al.
            self.get_logger().warning(f'no microphone: {error}; transcribing files only')
            return
        self._microphone = stream
        listener = StreamTranscriber(self.transcriber)

        def work() -> None:
            while not self._stop.is_set():
                try:
                    block = blocks.get(timeout=0.2)
                except queue.Empty:
                    continue
                for text in listener.feed(block):
                    self._publish(text, 'microphone')

        threading.Thread(target=work, name='esni-microphone', daemon=True).start()
        self.get_logger().info('listening to the microphone')

    def destroy_node(self) -> None:
        """Stop the microphone, then the node."""
        self._stop.set()
        if self._microphone is not None:
            self._microphone.stop()
            self._microphone.close()
        super().destroy_node()


def main(args: Optional[list[str]] = None) -> int:
    """Run the speech node until Ctrl-C."""
    return run_node(lambda: SpeechNode(), args)


if __name__ == '__main__':
    sys.exit(main())
