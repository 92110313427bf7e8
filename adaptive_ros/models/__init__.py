"""Plant models (simulation only: the controller never imports them)."""

from adaptive_ros.models.base import InputDisturbance
from adaptive_ros.models.base import MeasurementNoise
from adaptive_ros.models.base import ParameterEvent
from adaptive_ros.models.base import Plant
from adaptive_ros.models.plants import FlexibleJoint
from adaptive_ros.models.plants import OneLink
from adaptive_ros.models.plants import PLANTS
from adaptive_ros.models.plants import VanDerPol

__all__ = ['PLANTS', 'FlexibleJoint', 'InputDisturbance', 'MeasurementNoise', 'OneLink',
           'ParameterEvent', 'Plant', 'VanDerPol']
