"""
The parser node: commands to contextual queries and task plans, without executing them.

``ros2 run esni_language parser_node --ros-args --params-file config/parser_node.yaml``

Serves ``esni/parse_command`` (``esni_interfaces/srv/ParseCommand``): ``text`` in;
``success``, ``message`` (the refusal sentence, or the reply) and ``plan`` (query, args and
basic tasks) out. The commander node serves the same service with the same class. Follows
``esni/sections`` (latched) for the names the person gave rooms ("Anna's room").
"""

import sys
import threading
from typing import Any, Optional

from esni_core.knowledge import load_knowledge_base
from esni_core.room_names import Rooms
from esni_interfaces.msg import SectionMap
from esni_language.corpus import load_corpus
from esni_language.parse_service import ParseCommandService
from esni_language.parser import Parser
from esni_ros.conversions import section_map_to_rooms
from esni_ros.node_main import run_node
from esni_ros.parameters import declare_parameters, Param
from esni_ros.qos import LATCHED
from rclpy.node import Node

PARAMETERS = [
    Param('knowledge_base', '', 'knowledge base YAML file (objects, places and their words); '
          'empty: the one shipped with esni_core', read_only=True),
    Param('corpus', '', 'command corpus YAML whose training part teaches the intent '
          'classifier; empty: the one shipped with esni_language', read_only=True),
]


class ParserNode(Node):
    """Serve esni/parse_command with a parser built from the knowledge base and corpus."""

    def __init__(self, **kwargs: Any):
        super().__init__('parser', **kwargs)
        values = declare_parameters(self, PARAMETERS)
        knowledge_base = load_knowledge_base(values['knowledge_base'] or None)
        corpus = load_corpus(values['corpus'] or None)
        self.parser = Parser(knowledge_base, corpus)
        self._lock = threading.Lock()  # the section map arrives while a request is parsed
        self._rooms: Optional[Rooms] = None
        self.create_subscription(SectionMap, 'esni/sections', self._on_sections, LATCHED)
        self.service = ParseCommandService(self, self.parser, self.rooms)
        self.get_logger().info(
            f'serving {self.service.service.service_name} ({len(knowledge_base.objects)} '
            f'objects, {len(knowledge_base.sections)} sections, {len(corpus.train)} training '
            'commands)')

    def _on_sections(self, msg: SectionMap) -> None:
        try:
            rooms = section_map_to_rooms(msg)
        except ValueError as error:
            self.get_logger().warning(f'ignored a section map: {error}')
            return
        with self._lock:
            self._rooms = rooms

    def rooms(self) -> Optional[Rooms]:
        """Return the rooms of the last section map (their given names), or None."""
        with self._lock:
            return self._rooms


def main(args: Optional[list[str]] = None) -> int:
    """Run the parser node until Ctrl-C."""
    return run_node(lambda: ParserNode(), args)


if __name__ == '__main__':
    sys.exit(main())
