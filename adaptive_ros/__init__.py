"""
adaptive_ros: the direct adaptive controller of Fu & Cheng for ROS 2.

Layout: ``core`` (adaptive law, checks, integration), ``models`` (plants),
``structures`` (the controller's regressors F, w_bar), ``references``,
``config`` (YAML loading and validation), ``loop`` (the lock-step closed loop
in one process), ``recording`` (MCAP), ``nodes`` (ROS 2 wrappers), ``tools``
(command-line programs). Only ``nodes`` and parts of ``recording``/``tools``
import ROS.
"""

__version__ = '0.1.0'
