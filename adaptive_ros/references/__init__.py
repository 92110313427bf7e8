"""Reference signals (27), (41)-(42) and the plain ones a robot user needs."""

from adaptive_ros.references.signals import ARM_SIGNALS
from adaptive_ros.references.signals import Constant
from adaptive_ros.references.signals import FlexibleJointTrajectory
from adaptive_ros.references.signals import JointMove
from adaptive_ros.references.signals import NoReference
from adaptive_ros.references.signals import PointToPoint
from adaptive_ros.references.signals import Reference
from adaptive_ros.references.signals import ReferenceModel
from adaptive_ros.references.signals import REFERENCES
from adaptive_ros.references.signals import Sine
from adaptive_ros.references.signals import Step
from adaptive_ros.references.signals import TRAJECTORY_SIGNALS

__all__ = ['ARM_SIGNALS', 'REFERENCES', 'TRAJECTORY_SIGNALS', 'Constant',
           'FlexibleJointTrajectory', 'JointMove', 'NoReference', 'PointToPoint', 'Reference',
           'ReferenceModel', 'Sine', 'Step']
