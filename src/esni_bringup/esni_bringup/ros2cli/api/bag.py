"""
Pure logic of ``ros2 bag info``: an MCAP file's rosbag2 metadata, and the text rosbag2 prints.

rosbag2 has no wheels, so this re-implements what ``ros2 bag info FILE.mcap`` does (Jazzy):

- the metadata is what rosbag2's MCAP storage plugin reads from a file
  (``rosbag2_storage_mcap/src/mcap_storage.cpp``, ``get_metadata``): the file path as given,
  its size, storage id ``mcap``; the message count, the first message's log time and the
  span to the last one from the summary's Statistics record; one topic per channel (name,
  its schema's name as the type, the message encoding as serialization format, the
  channel's message count); the ROS distro from the ``ROS_DISTRO`` key of a metadata record
  named ``rosbag2``, if any. A file without a summary (a recording cut short) is scanned,
  as rosbag2's reader does (``AllowFallbackScan``).
- the text is ``rosbag2_py/src/rosbag2_py/format_bag_metadata.cpp``
  (``format_bag_meta_data``) as ``ros2bag/verb/info.py`` prints it: a blank line, then
  fields labelled in 19 columns; sizes in binary units (``B`` without decimals, else one
  decimal of KiB, MiB, GiB, TiB); times in local time as ``%b %e %Y %H:%M:%S.<ns>
  (<s>.<ns>)``; the topics sorted by name, one ``Topic: X | Type: T | Count: N |
  Serialization Format: F`` line each, continuation lines indented to the first; service
  event topics (``<service>/_service_event`` of a ``*_Event`` type, recorded by
  ``ros2 bag record --services``) left out of the topics and the message count and listed
  as ``Service: S | Type: T | Event Count: N | Serialization Format: F`` under
  ``Service information:`` (continuation lines indented by 21).

The MCAP reading needs the ``mcap`` library only, no rclpy.
"""

from dataclasses import dataclass, field
import os
import struct
import time
from typing import Iterable, Optional

from mcap.exceptions import McapError
from mcap.reader import make_reader
from mcap.records import Channel, Message, Metadata, Schema
from mcap.stream_reader import StreamReader

STORAGE_ID = 'mcap'
ROSBAG2_METADATA_NAME = 'rosbag2'
ROS_DISTRO_KEY = 'ROS_DISTRO'
SERVICE_EVENT_TOPIC_SUFFIX = '/_service_event'
SERVICE_EVENT_TYPE_SUFFIX = '_Event'
INDENTATION = 19  # rosbag2: the longest label ('Topic information:') and a space
SIZE_UNITS = ('B', 'KiB', 'MiB', 'GiB', 'TiB')


@dataclass(frozen=True)
class TopicInformation:
    """One recorded topic and its message count (rosbag2_storage's TopicInformation)."""

    name: str
    type: str  # noqa: A003  rosbag2's field name
    serialization_format: str
    message_count: int


@dataclass(frozen=True)
class BagMetadata:
    """What ``ros2 bag info`` shows of a bag (rosbag2_storage's BagMetadata, in part)."""

    relative_file_paths: list[str]
    bag_size: int
    """[bytes]"""
    storage_identifier: str = STORAGE_ID
    ros_distro: str = ''
    starting_time_ns: int = 0
    """Log time of the first message [ns since the epoch]."""
    duration_ns: int = 0
    message_count: int = 0
    topics: list[TopicInformation] = field(default_factory=list)


# --- reading an MCAP file -------------------------------------------------------------------

def read_mcap_metadata(path: str) -> BagMetadata:
    """
    Return the rosbag2 metadata of the MCAP file ``path`` (see the module docstring).

    :raises OSError: if the file cannot be opened (the error names it).
    :raises ValueError: ``'<path>' is not a readable MCAP file: <reason>``, for a file that
        is not one or that reading fails in (the mcap library's errors, an OSError such as
        the seek to the footer of a file too short to have one).
    """
    size = os.path.getsize(path)
    with open(path, 'rb') as stream:
        try:
            reader = make_reader(stream)
            summary = _summary(reader)
            if summary is not None and summary.statistics is not None:
                stats = summary.statistics
                topics = [_topic(channel, summary.schemas.get(channel.schema_id),
                                 stats.channel_message_counts.get(channel_id, 0))
                          for channel_id, channel in summary.channels.items()]
                distro = _ros_distro(reader.iter_metadata())
                return BagMetadata(
                    relative_file_paths=[path], bag_size=size, ros_distro=distro,
                    starting_time_ns=stats.message_start_time,
                    duration_ns=stats.message_end_time - stats.message_start_time,
                    message_count=stats.message_count, topics=topics)
            stream.seek(0)
            return _scanned(stream, path, size)
        except (McapError, EOFError, OSError, struct.error) as error:
            raise ValueError(f"'{path}' is not a readable MCAP file: {error}") from error


def _summary(reader):
    try:
        return reader.get_summary()
    except (McapError, EOFError, ValueError, struct.error):
        return None  # no (complete) summary section: scan the file


def _topic(channel: Channel, schema: Optional[Schema], count: int) -> TopicInformation:
    if schema is None:
        raise ValueError(f'Could not find schema for topic {channel.topic}')
    return TopicInformation(name=channel.topic, type=schema.name,
                            serialization_format=channel.message_encoding,
                            message_count=count)


def _ros_distro(records: Iterable[Metadata]) -> str:
    for record in records:
        if record.name == ROSBAG2_METADATA_NAME:
            return record.metadata.get(ROS_DISTRO_KEY, '')
    return ''


def _scanned(stream, path: str, size: int) -> BagMetadata:
    """Build the metadata from the records themselves, up to where a cut file ends."""
    schemas: dict[int, Schema] = {}
    channels: dict[int, Channel] = {}
    counts: dict[int, int] = {}
    metadata: list[Metadata] = []
    first = last = None
    records = StreamReader(stream, skip_magic=False).records
    while True:
        try:
            record = next(records)
        except StopIteration:
            break
        except (McapError, EOFError, ValueError, struct.error):
            if not channels and not schemas:
                raise
            break  # a truncated last record ends the file
        if isinstance(record, Schema):
            schemas[record.id] = record
        elif isinstance(record, Channel):
            channels.setdefault(record.id, record)
        elif isinstance(record, Message):
            counts[record.channel_id] = counts.get(record.channel_id, 0) + 1
            first = record.log_time if first is None else min(first, record.log_time)
            last = record.log_time if last is None else max(last, record.log_time)
        elif isinstance(record, Metadata):
            metadata.append(record)
    topics = [_topic(channel, schemas.get(channel.schema_id), counts.get(channel_id, 0))
              for channel_id, channel in channels.items()]
    return BagMetadata(relative_file_paths=[path], bag_size=size,
                       ros_distro=_ros_distro(metadata), starting_time_ns=first or 0,
                       duration_ns=(last or 0) - (first or 0),
                       message_count=sum(counts.values()), topics=topics)


# --- the info text --------------------------------------------------------------------------

def format_file_size(size: int) -> str:
    """Return a size as rosbag2 writes it: ``512 B``, ``1.5 KiB``, ... (up to TiB)."""
    value = float(size)
    index = 0
    while value >= 1024 and index < len(SIZE_UNITS) - 1:
        value /= 1024
        index += 1
    return f'{value:.{0 if index == 0 else 1}f} {SIZE_UNITS[index]}'


def format_seconds(nanoseconds: int) -> str:
    """Return a time or duration as rosbag2's ``time_in_sec``: ``<s>.<9-digit ns>``."""
    seconds, rest = divmod(nanoseconds, 1_000_000_000)
    return f'{seconds}.{rest:09d}'


def format_time_point(nanoseconds: int) -> str:
    """Return a time as rosbag2 does: ``Jun  3 2024 14:05:09.000000123 (1717416309.000000123)``."""
    seconds, rest = divmod(nanoseconds, 1_000_000_000)
    local = time.localtime(seconds)
    return (f"{time.strftime('%b %e %Y', local)} {time.strftime('%H:%M:%S', local)}"
            f'.{rest:09d} ({format_seconds(nanoseconds)})')


def is_service_event_topic(name: str, type_name: str) -> bool:
    """Return whether a topic carries a service's events (rosbag2_cpp's service_utils)."""
    return (len(name) > len(SERVICE_EVENT_TOPIC_SUFFIX)
            and name.endswith(SERVICE_EVENT_TOPIC_SUFFIX)
            and len(type_name) > len(SERVICE_EVENT_TYPE_SUFFIX)
            and type_name.endswith(SERVICE_EVENT_TYPE_SUFFIX))


def _lines(first_label: str, lines: list[str], indentation: int) -> str:
    if not lines:
        return first_label + '\n'
    return first_label + lines[0] + '\n' + ''.join(' ' * indentation + line + '\n'
                                                   for line in lines[1:])


def topic_names(metadata: BagMetadata) -> list[str]:
    """Return the topic names ``ros2 bag info -t`` prints: sorted, no service events."""
    return [topic.name for topic in sorted(metadata.topics, key=lambda t: t.name)
            if not is_service_event_topic(topic.name, topic.type)]


def format_bag_metadata(metadata: BagMetadata) -> str:
    """Return ``ros2 bag info``'s text (rosbag2's ``format_bag_meta_data``), see above."""
    topics = sorted(metadata.topics, key=lambda topic: topic.name)
    services = [topic for topic in topics if is_service_event_topic(topic.name, topic.type)]
    plain = [topic for topic in topics if topic not in services]
    service_messages = sum(topic.message_count for topic in services)
    end = metadata.starting_time_ns + metadata.duration_ns
    text = '\n' + _lines('Files:'.ljust(INDENTATION), metadata.relative_file_paths, INDENTATION)
    text += ''.join(f'{label:<{INDENTATION}}{value}\n' for label, value in (
        ('Bag size:', format_file_size(metadata.bag_size)),
        ('Storage id:', metadata.storage_identifier),
        ('ROS Distro:', metadata.ros_distro or 'unknown'),
        ('Duration:', format_seconds(metadata.duration_ns) + 's'),
        ('Start:', format_time_point(metadata.starting_time_ns)),
        ('End:', format_time_point(end)),
        ('Messages:', metadata.message_count - service_messages)))
    text += _lines('Topic information: ', [
        f'Topic: {topic.name} | Type: {topic.type} | Count: {topic.message_count} | '
        f'Serialization Format: {topic.serialization_format}' for topic in plain], INDENTATION)
    text += f'{"Service:":<{INDENTATION}}{len(services)}\n'
    text += 'Service information: '
    if services:
        text += _lines('', [
            f'Service: {topic.name[:-len(SERVICE_EVENT_TOPIC_SUFFIX)]} | '
            f'Type: {topic.type[:-len(SERVICE_EVENT_TYPE_SUFFIX)]} | '
            f'Event Count: {topic.message_count} | '
            f'Serialization Format: {topic.serialization_format}' for topic in services],
            INDENTATION + 2)
    return text
