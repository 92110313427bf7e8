"""Reference signals (27), (41)-(42) and the plain ones a robot user needs."""

from adaptive_ros.references.signals import (
    REFERENCES, TRAJECTORY_SIGNALS, Constant, FlexibleJointTrajectory, NoReference, Reference,
    ReferenceModel, Sine, Step)

__all__ = ['REFERENCES', 'TRAJECTORY_SIGNALS', 'Constant', 'FlexibleJointTrajectory',
           'NoReference', 'Reference', 'ReferenceModel', 'Sine', 'Step']
