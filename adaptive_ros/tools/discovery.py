"""
Discovery settings for the processes the tools start: loopback only, and quick.

Fast DDS announces a new participant five times in its first half second, then every 3 s
(its lease announcement). Processes started together can miss each other's first
announcements, and one is then found some 3 s late: 6 of 11 starts of four nodes beside a
lifecycle client here, so that the first command came 1.6-4.7 s after the start. The
profile shipped beside this module (``fastdds_discovery.xml``) makes the first
announcements 30 over 3 s; with it, every node was found within 1.3 s in 11 starts.

A user's own settings win: a profile file already named by either of Fast DDS's variables,
or another discovery range, is kept.
"""

from __future__ import annotations

import os

#: The Fast DDS profile of more initial announcements.
PROFILE = os.path.join(os.path.dirname(os.path.abspath(__file__)), 'fastdds_discovery.xml')
#: Fast DDS 2.x reads this one (FASTDDS_DEFAULT_PROFILES_FILE only from 3.x on).
PROFILE_VARIABLE = 'FASTRTPS_DEFAULT_PROFILES_FILE'


def discovery_env(env) -> dict:
    """
    Set the discovery defaults in ``env`` (a dict or ``os.environ``) and return it.

    ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST (this machine must not send DDS traffic off
    loopback) and the profile above, each unless already set.
    """
    env.setdefault('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
    if not env.get(PROFILE_VARIABLE) and not env.get('FASTDDS_DEFAULT_PROFILES_FILE'):
        env[PROFILE_VARIABLE] = PROFILE
    return env
