"""QoS profiles used across ESNI, named for what they are for."""

from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

# Maps, section maps, graphs and object memory: a late subscriber gets the last one at once,
# like map_server's /map.
LATCHED = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1,
                     reliability=ReliabilityPolicy.RELIABLE,
                     durability=DurabilityPolicy.TRANSIENT_LOCAL)

# Commands, statuses, plans, replies and per-step events: none may be dropped, none
# replayed. Deep, because commands arrive in bursts (200 at once in the load test) and a
# burst gives 200+ statuses at once: with depth 10 a subscriber that fell behind lost some
# of them (bench/reliability.py, burst). One profile: a command is an event too.
EVENTS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1000,
                    reliability=ReliabilityPolicy.RELIABLE,
                    durability=DurabilityPolicy.VOLATILE)

# The sim's per-step observations: none dropped, and a node that starts late (or restarts)
# still receives the recent ones, so it learns what the robot sees now without a move.
OBSERVATIONS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=100,
                          reliability=ReliabilityPolicy.RELIABLE,
                          durability=DurabilityPolicy.TRANSIENT_LOCAL)

# Raw microphone audio (esni/audio): every block counts, none replayed to a late listener;
# deep enough for 10 s of 20 ms blocks while the listener hears the last utterance.
AUDIO = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=500,
                   reliability=ReliabilityPolicy.RELIABLE,
                   durability=DurabilityPolicy.VOLATILE)

# The sim's world events (esni/sim/events: objects moved, doors closed and opened): none
# dropped, and a viewer that starts late still gets the recent ones, so it knows which doors
# are closed now (a door's last event says).
WORLD_EVENTS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=200,
                          reliability=ReliabilityPolicy.RELIABLE,
                          durability=DurabilityPolicy.TRANSIENT_LOCAL)
