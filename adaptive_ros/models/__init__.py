"""
Plant models.

The simulation's side: no controller code imports a plant. The two-link arm's equations
(models.two_link) are written once, and the two-link structure builds its nominal model
from those functions with nominal parameters.
"""

from adaptive_ros.models.base import InputDisturbance
from adaptive_ros.models.base import MeasurementNoise
from adaptive_ros.models.base import ParameterEvent
from adaptive_ros.models.base import Plant
from adaptive_ros.models.mujoco_plant import MujocoPlant
from adaptive_ros.models.plants import FlexibleJoint
from adaptive_ros.models.plants import OneLink
from adaptive_ros.models.plants import VanDerPol
from adaptive_ros.models.two_link import TwoLinkArm

PLANTS = {'van_der_pol': VanDerPol, 'one_link': OneLink, 'flexible_joint': FlexibleJoint,
          'two_link': TwoLinkArm, 'mujoco': MujocoPlant}

__all__ = ['PLANTS', 'FlexibleJoint', 'InputDisturbance', 'MeasurementNoise', 'MujocoPlant',
           'OneLink',
           'ParameterEvent', 'Plant', 'TwoLinkArm', 'VanDerPol']
