"""Plant models (simulation only: the controller never imports them)."""

from adaptive_ros.models.base import InputDisturbance, MeasurementNoise, ParameterEvent, Plant
from adaptive_ros.models.plants import PLANTS, FlexibleJoint, OneLink, VanDerPol

__all__ = ['PLANTS', 'FlexibleJoint', 'InputDisturbance', 'MeasurementNoise', 'OneLink',
           'ParameterEvent', 'Plant', 'VanDerPol']
