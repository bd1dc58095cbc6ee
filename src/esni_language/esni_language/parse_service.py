"""
The ``esni/parse_command`` service (``esni_interfaces/srv/ParseCommand``) on any node.

Kept apart from the parser node so that the commander node can serve the same service with
the same behaviour: ``ParseCommandService(node, parser, rooms)``.
"""

from typing import Callable, Optional

from esni_core.room_names import Rooms
from esni_interfaces.srv import ParseCommand
from esni_language.conversions import fill_parse_response
from esni_language.parser import Parser, ParseResult

SERVICE_NAME = 'esni/parse_command'


class ParseCommandService:
    """Answer ParseCommand requests with the parser: a plan, or success false and why."""

    def __init__(self, node, parser: Parser, rooms: Callable[[], Optional[Rooms]],
                 name: str = SERVICE_NAME, callback_group=None,
                 on_result: Optional[Callable[[ParseResult], None]] = None):
        """
        Create the service on ``node``.

        :param node: the rclpy node that serves it.
        :param parser: a built :class:`esni_language.parser.Parser`.
        :param rooms: returns the rooms of the current section map (None before one), so
            that the names the person gave rooms parse ("go to Anna's room").
        :param name: service name, relative so that namespaces apply.
        :param on_result: called with every parse result (e.g. to remember the user's
            location); exceptions in it are logged, never returned to the client.
        """
        self._node = node
        self.parser = parser
        self.rooms = rooms
        self.on_result = on_result
        self.service = node.create_service(ParseCommand, name, self._on_request,
                                           callback_group=callback_group)

    def _on_request(self, request: ParseCommand.Request,
                    response: ParseCommand.Response) -> ParseCommand.Response:
        result = self.parser.parse(request.text, self.rooms())
        logger = self._node.get_logger()
        if result.ok:
            logger.info(f'parsed {request.text!r}: {result.outcome}')
        else:
            logger.info(f'refused {request.text!r}: {result.refusal.reason}')
        if self.on_result is not None:
            try:
                self.on_result(result)
            except Exception as error:  # noqa: B902 - a hook must not break the service
                logger.error(f'parse result hook failed: {error}')
        return fill_parse_response(response, result, self.parser.knowledge_base,
                                   self._node.get_clock().now().to_msg())
