"""Regressor structures F and w_bar of the paper's examples (the controller's side)."""

from adaptive_ros.structures.regressors import FlexibleJointStructure
from adaptive_ros.structures.regressors import OneLinkStructure
from adaptive_ros.structures.regressors import Structure
from adaptive_ros.structures.regressors import STRUCTURES
from adaptive_ros.structures.regressors import TwoLinkStructure
from adaptive_ros.structures.regressors import VanDerPolStructure

__all__ = ['STRUCTURES', 'FlexibleJointStructure', 'OneLinkStructure', 'Structure',
           'TwoLinkStructure', 'VanDerPolStructure']
