"""Numerical core: the adaptive law, matrix checks and integration. Imports no ROS module."""

from adaptive_ros.core.adaptive_law import AdaptiveLaw
from adaptive_ros.core.adaptive_law import AdaptiveState
from adaptive_ros.core.integrate import rk4_zoh
from adaptive_ros.core.matrices import ConfigurationError

__all__ = ['AdaptiveLaw', 'AdaptiveState', 'ConfigurationError', 'rk4_zoh']
